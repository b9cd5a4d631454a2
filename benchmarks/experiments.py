"""The experiments pages' tables, made from the recorded runs kept under benchmarks/results/.

    python benchmarks/experiments.py record standard RUN_DIR   # keep a finished run's files
    python benchmarks/experiments.py tables                     # the pages' tables, rewritten
    python benchmarks/experiments.py tables --check             # exit 1 where one differs

Each table of the pages under ``docs/experiments/`` (and the README's one) stands between two marks,
``<!-- table: NAME -->`` and ``<!-- end of table: NAME -->`` (comments, unseen on the site and
on GitHub), and is written here from the result files of the run it reports: a suite's
``manifest.json`` (the suite, the seeds, the versions and the machine), its ``summary.csv``
and ``pooled.json``, and where a table reads every run's curve, ``curves.csv.gz``. So a table
is always the numbers of a run someone can look up and make again: the command that made each
run is in ``benchmarks/results/README.md``, and ``colourgym report`` reads the folders as they
are. The test suite runs ``tables --check``.
"""

from __future__ import annotations

import argparse
import contextlib
import gzip
import io
import json
import re
import shutil
import sys
from collections.abc import Callable
from pathlib import Path

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"
PAGES = HERE.parent / "docs" / "experiments"
#: The README, which holds one table too (``readme-day``).
README = HERE.parent / "README.md"

#: The files of a suite's run that are kept, and those kept only where a table reads curves.
KEPT = ("manifest.json", "summary.csv", "pooled.json")
CURVES = "curves.csv"


def _printed(main: Callable[[list[str]], int], argv: list[str]) -> str:
    """What a table script's ``main(argv)`` prints."""
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        if main(argv) != 0:
            raise RuntimeError(f"{main.__module__} {' '.join(argv)} failed")
    return out.getvalue()


def _folder(name: str) -> Path:
    path = RESULTS / name
    if not (path / "manifest.json").is_file():
        raise SystemExit(f"no recorded run {path} (see benchmarks/results/README.md)")
    return path


def _script(name: str):
    if str(HERE) not in sys.path:
        sys.path.insert(0, str(HERE))
    return __import__(name)


def standard() -> str:
    """The standard suite's pooled table, as `colourgym bench` and `colourgym report` print it."""
    from colourgym.bench._pooled import pooled_markdown

    records = json.loads((_folder("standard") / "pooled.json").read_text())
    return pooled_markdown(records).split("\n", 2)[2] + "\n"


def shift() -> str:
    """Learned at noon, scored in every outdoor light, on the fixed and the grey-world camera."""
    return _printed(_script("shift_table").main, [str(_folder("shift")),
                                                  str(_folder("shift-awb"))])  # fmt: skip


def persona_shift() -> str:
    """The persona-shift suite's table by group, as `colourgym bench` prints it."""
    from colourgym.bench._report import load_results
    from colourgym.bench._results import format_table, summarise
    from colourgym.bench._suites import _build

    rows, manifest = load_results(_folder("persona-shift"))
    suite = _build(dict(manifest["suite"]), " in the manifest")
    summary = summarise(rows, suite)
    return "```\n" + format_table(summary, suite) + "\n```\n"


def _day(strategy: str = "margin") -> dict[str, dict]:
    day = _script("day_table")
    return {"fixed 5500 K": day._load(_folder("day"), strategy),
            "metering": day._load(_folder("day-metering"), strategy)}  # fmt: skip


def day_compact() -> str:
    """The day suites' table: each pipeline by regime on both cameras."""
    return "\n".join(_script("day_table").compact_table(_day())) + "\n"


def day_learned() -> str:
    """The prior learner on the learned light, fixed camera."""
    return "\n".join(_script("day_table").learned_table(_day()["fixed 5500 K"])) + "\n"


def _day_sun(strategy: str = "margin") -> dict[str, dict]:
    day = _script("day_table")
    return {"fixed 5500 K": day._load(_folder("day-sun"), strategy),
            "metering": day._load(_folder("day-sun-metering"), strategy)}  # fmt: skip


def day_sun() -> str:
    """Pre-trained k-NN that knows the sun, fixed camera."""
    return "\n".join(_script("day_sun_table").sun_table(_day_sun()["fixed 5500 K"])) + "\n"


def low_sun() -> str:
    """k-NN on many of one person's answers in one light: what a colour allows at low sun."""
    path = RESULTS / "low-sun" / "scores.json"
    if not path.is_file():
        raise SystemExit(f"no recorded run {path} (see benchmarks/results/README.md)")
    return _script("low_sun").table(json.loads(path.read_text())["scores"])


def illuminant_pipelines() -> str:
    """Each light pipeline pre-trained across the day in image mode, asked nothing."""
    folder = RESULTS / "illuminant-pipelines"
    if not folder.is_dir():
        raise SystemExit(f"no recorded run {folder} (see benchmarks/results/README.md)")
    return _script("illuminant_pipelines").table(folder)


#: The cells of the day-sun summary: where the sun's position or the camera moves the loss.
SUN_SUMMARY_CELLS = (("totems", "golden-hour"), ("totems", "sunset"), ("buoys", "golden-hour"),
                     ("buoys", "sunset"), ("buoys", "fog"), ("dock", "sunset"))  # fmt: skip
#: Its columns: the camera's results and the pipeline.
SUN_SUMMARY_COLUMNS = (("fixed 5500 K", "prior-knn@lab+sun", "fixed: lab+sun"),
                       ("metering", "prior-knn@lab+sun", "metering: lab+sun"),
                       ("metering", "prior-knn@lab", "metering: lab"),
                       ("metering", "prior@lab", "metering: prior@lab"))  # fmt: skip


def day_sun_summary() -> str:
    """Points lost to noon after 20 answers where the sun or the camera matters, both cameras."""
    import numpy as np

    noon_gaps = _script("day_table").noon_gaps
    tables = _day_sun()
    lines = ["| scenario | regime | " + " | ".join(c[2] for c in SUN_SUMMARY_COLUMNS) + " |",
             "|---|---|" + "---|" * len(SUN_SUMMARY_COLUMNS)]  # fmt: skip
    for s, g in SUN_SUMMARY_CELLS:
        cells = [f"{np.mean(noon_gaps(tables[cam], s, g, learner)):+.1f}"
                 for cam, learner, _ in SUN_SUMMARY_COLUMNS]  # fmt: skip
        lines.append(f"| {s} | {g} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


#: The README's glance at the day: the best pipeline on the fixed camera, the regimes the
#: targets name.
README_DAY_PIPELINE = "prior-knn@lab+sun"
README_DAY_REGIMES = ("golden-hour", "overcast", "haze", "sunset")


def readme_day() -> str:
    """Pre-trained and topped up with 20 answers, the best pipeline's loss to noon by scenario."""
    import numpy as np

    day = _script("day_table")
    table = _day_sun()["fixed 5500 K"]
    learner = README_DAY_PIPELINE
    lines = ["| scenario | noon, +0 | noon, +20 | " + " | ".join(README_DAY_REGIMES)
             + " | +0 / ceiling, worst regime |",
             "|---|---|---|" + "---|" * (len(README_DAY_REGIMES) + 1)]  # fmt: skip
    for s in ("totems", "buoys", "dock"):
        noon = list(table[(s, "noon", learner)].values())
        before = np.mean([r.values["accuracy_before"] for r in noon])
        after = np.mean([day._at(r, 20) for r in noon])
        gaps = [f"{np.mean(day.noon_gaps(table, s, g, learner)):+.1f}" for g in README_DAY_REGIMES]
        share = min(np.mean([r.values["accuracy_before"] / r.values["ceiling"]
                             for r in table[key].values()])
                    for key in table if key[0] == s and key[2] == learner)  # fmt: skip
        lines.append(f"| {s} | {before:.3f} | {after:.3f} | " + " | ".join(gaps)
                     + f" | {share:.2f} |")  # fmt: skip
    return "\n".join(lines) + "\n"


#: Each table's name (its marks in the pages) and what makes it.
BUILDERS: dict[str, Callable[[], str]] = {
    "standard": standard,
    "shift": shift,
    "persona-shift": persona_shift,
    "day": day_compact,
    "day-learned": day_learned,
    "illuminant-pipelines": illuminant_pipelines,
    "low-sun": low_sun,
    "day-sun": day_sun,
    "day-sun-summary": day_sun_summary,
    "readme-day": readme_day,
}


def record(name: str, run: Path, curves: bool) -> Path:
    """Keep the files of the finished run ``run`` as ``benchmarks/results/<name>/``."""
    if not (run / "manifest.json").is_file():
        raise SystemExit(f"{run} holds no finished run (no manifest.json)")
    out = RESULTS / name
    out.mkdir(parents=True, exist_ok=True)
    for kept in KEPT:
        if (run / kept).is_file():
            shutil.copyfile(run / kept, out / kept)
    if curves:  # gzip without a time stamp or a name, so that the same run packs the same
        with (run / CURVES).open("rb") as src, (out / f"{CURVES}.gz").open("wb") as raw:
            with gzip.GzipFile(filename="", mode="wb", fileobj=raw, mtime=0) as dst:
                shutil.copyfileobj(src, dst)
    return out


def _marks(name: str) -> re.Pattern:
    return re.compile(rf"(<!-- table: {re.escape(name)} -->\n)(.*?)(<!-- end of table: "
                      rf"{re.escape(name)} -->)", re.S)  # fmt: skip


def tables(check: bool) -> int:
    """Rewrite every table in its page (or, with ``check``, say which differ); 1 if any do."""
    pages = {path: path.read_text() for path in [*sorted(PAGES.glob("*.md")), README]}
    stale, missing = [], []
    for name, build in BUILDERS.items():
        found = [path for path, text in pages.items() if _marks(name).search(text)]
        if len(found) != 1:
            missing.append(f"{name} ({len(found)} pages mark it)")
            continue
        path = found[0]
        text = build()
        old = _marks(name).search(pages[path])
        assert old is not None
        if old.group(2) != text:
            stale.append(name)
            pages[path] = pages[path][: old.start(2)] + text + pages[path][old.end(2) :]
            if not check:
                path.write_text(pages[path])
                print(f"wrote the {name} table in {path}")
    if missing:
        print(f"tables without one place in the pages: {', '.join(missing)}", file=sys.stderr)
        return 1
    if stale and check:
        print(f"not what the recorded runs give: {', '.join(stale)} (run `python "
              "benchmarks/experiments.py tables`)", file=sys.stderr)  # fmt: skip
        return 1
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="command", required=True)
    rec = sub.add_parser("record", help="keep a finished run's files under benchmarks/results/")
    rec.add_argument("name", help="the recorded run's name (the folder under results/)")
    rec.add_argument("run", type=Path, help="the folder `colourgym bench --out` wrote")
    rec.add_argument("--curves", action="store_true", help="keep curves.csv too (gzipped)")
    tab = sub.add_parser("tables", help="rewrite the pages' tables from the recorded runs")
    tab.add_argument("--check", action="store_true", help="write nothing; exit 1 if one differs")
    args = ap.parse_args(argv)
    if args.command == "record":
        print(f"kept {record(args.name, args.run, args.curves)}")
        return 0
    return tables(args.check)


if __name__ == "__main__":
    raise SystemExit(main())
