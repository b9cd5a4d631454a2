"""Sphinx configuration of colourgym's documentation site.

Build it with ``python -m sphinx -W --keep-going -b html docs docs/_build/html`` (the
``docs`` extra installs what it needs). The API reference is generated from each public
package's ``__all__`` (:func:`write_api_pages`), the command-line reference from the parser
(sphinx-argparse), the tutorials run as the site is built (sphinx-gallery) and the citations
come from ``references.bib`` (sphinxcontrib-bibtex).
"""

from __future__ import annotations

import importlib
import os
import re
import shutil
from pathlib import Path

os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
os.environ.setdefault("MPLBACKEND", "Agg")

import colourgym  # noqa: E402

HERE = Path(__file__).parent

project = "colourgym"
author = "colourgym developers"
copyright = "2026, colourgym developers"
release = version = colourgym.__version__

extensions = [
    "myst_parser",
    "numpydoc",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx_gallery.gen_gallery",
    "sphinxarg.ext",
    "sphinxcontrib.bibtex",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
templates_path = ["_templates"]
exclude_patterns = ["_build", "oracle-report", "illuminant-report", "sheets", "README.md"]
root_doc = "index"

# Markdown: headings get anchors two levels down, so the guide's links between pages resolve.
myst_enable_extensions = ["colon_fence", "deflist", "dollarmath"]
myst_heading_anchors = 3

# API reference: numpydoc docstrings, members listed by autosummary, signatures as written.
autosummary_generate = True
autosummary_imported_members = True
autodoc_typehints = "none"
autodoc_member_order = "bysource"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

bibtex_bibfiles = ["references.bib"]
bibtex_default_style = "alpha"
bibtex_reference_style = "author_year"

html_theme = "furo"
html_title = f"colourgym {release}"
html_static_path: list[str] = []

#: The public packages, in the order the reference lists them.
PACKAGES = (
    "colourgym.envs",
    "colourgym.scene",
    "colourgym.render",
    "colourgym.optics",
    "colourgym.names",
    "colourgym.oracle",
    "colourgym.learners",
    "colourgym.strategies",
    "colourgym.bench",
    "colourgym.deploy",
    "colourgym.teach",
    "colourgym.utils",
)


def write_api_pages(out: Path = HERE / "api") -> None:
    """One reference page per public package: an autosummary of its ``__all__``, in order.

    The stubs autosummary made before are removed first: a name that left ``__all__`` (a
    renamed class) must not keep a page.
    """
    shutil.rmtree(out / "generated", ignore_errors=True)
    out.mkdir(exist_ok=True)
    index = ["# API reference", "", "Every name below is in its package's `__all__`.", ""]
    index += ["```{toctree}", ":maxdepth: 1", ""] + [name for name in PACKAGES] + ["```", ""]
    (out / "index.md").write_text("\n".join(index))
    for name in PACKAGES:
        module = importlib.import_module(name)
        lines = [name, "=" * len(name), "", f".. automodule:: {name}", "   :no-members:", ""]
        lines += [".. currentmodule:: " + name, "", ".. autosummary::", "   :toctree: generated",
                  "   :nosignatures:", ""]  # fmt: skip
        lines += [f"   {member}" for member in module.__all__]
        (out / f"{name}.rst").write_text("\n".join(lines) + "\n")


write_api_pages()

sphinx_gallery_conf = {
    "examples_dirs": str(HERE.parent / "examples"),
    "gallery_dirs": "tutorials",
    "filename_pattern": r"/tutorial_",
    "download_all_examples": False,
    "remove_config_comments": True,
    "abort_on_example_error": True,
    "only_warn_on_example_error": False,
    "within_subsection_order": "FileNameSortKey",
}


def gymnasium_sections(app, what, name, obj, options, lines) -> None:
    """Environments' docstrings follow Gymnasium's ``## Description`` headings: rubrics here."""
    out = []
    for line in lines:
        found = re.match(r"^(\s*)## (.+)$", line)
        if found:
            out += ["", f"{found.group(1)}.. rubric:: {found.group(2)}", ""]
        else:
            out.append(line)
    lines[:] = out


_COMMENTS: dict[str, list[str]] = {}


def _doc_comments() -> dict[str, list[str]]:
    """Each module-level constant's ``#:`` comment in the package's source, by name."""
    if not _COMMENTS:
        for path in sorted((HERE.parent / "colourgym").rglob("*.py")):
            block: list[str] = []
            for line in path.read_text(encoding="utf-8").splitlines():
                if line.startswith("#:"):
                    block.append(line[2:].strip())
                    continue
                found = re.match(r"^([A-Z][A-Z0-9_]*)\s*(:[^=]+)?=", line)
                if found and block:
                    _COMMENTS.setdefault(found.group(1), block)
                block = []
    return _COMMENTS


def constant_docs(app, what, name, obj, options, lines) -> None:
    """A re-exported constant's own ``#:`` comment, not its type's docstring (an ndarray's)."""
    if what not in ("data", "attribute") or obj is None:
        return
    import inspect

    def words(text: str) -> str:
        return " ".join(text.split())

    theirs = [words(d) for d in (inspect.getdoc(type(obj)), getattr(obj, "__doc__", None)) if d]
    if lines and theirs and not any(words("\n".join(lines)) in d for d in theirs):
        return  # a docstring of its own
    comment = _doc_comments().get(name.rsplit(".", 1)[-1])
    lines[:] = list(comment) if comment else []


def setup(app) -> None:
    """Sphinx's hook: the docstring rewrites above, before numpydoc reads the docstrings."""
    app.connect("autodoc-process-docstring", gymnasium_sections, priority=100)
    app.connect("autodoc-process-docstring", constant_docs, priority=100)
