"""The deploy commands of ``colourgym``: pretrain, evaluate, export, model info, dataset."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from colourgym.utils._errors import ColourGymError


def _names(text: str) -> tuple[str, ...]:
    names = tuple(n.strip() for n in text.split(",") if n.strip())
    if not names:
        raise argparse.ArgumentTypeError("expected a comma-separated list of names")
    return names


def _int(lo: int, hi: int):
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if not lo <= value <= hi:
            raise argparse.ArgumentTypeError(f"expected an integer within {lo}-{hi}, got {value}")
        return value

    return parse


def _options(text: str) -> dict:
    """``key=value,key=value`` with values read as JSON where they parse (numbers, true)."""
    out = {}
    for part in (p for p in text.split(",") if p.strip()):
        if "=" not in part:
            raise argparse.ArgumentTypeError(f"expected key=value pairs, got {part!r}")
        key, value = (s.strip() for s in part.split("=", 1))
        try:
            out[key] = json.loads(value)
        except json.JSONDecodeError:
            out[key] = value
    return out


def add_commands(sub) -> None:
    """Add the deploy subcommands to ``colourgym``'s subparsers."""
    pre = sub.add_parser(
        "pretrain", help="pre-train a colour model on simulated people under many lights"
    )
    pre.add_argument("--scenario", type=_names, required=True,
                     help="comma-separated scenarios (see `colourgym list`)")  # fmt: skip
    pre.add_argument("--regimes", type=_names, help="comma-separated lighting regimes "
                     "(default: every regime of a day at sea, noon to blue hour, cloud, haze, "
                     "fog and glare; an indoor scenario's default)")  # fmt: skip
    pre.add_argument("--white-balance-cct", type=_cct_range,
                     help="range the camera's fixed white balance is drawn from per cell, "
                     "LOW-HIGH kelvin (default 4500-6500), or 'default' for the default "
                     "camera (5500 K) everywhere")  # fmt: skip
    pre.add_argument("--learner", default="paper-knn", help="learner (default paper-knn)")
    pre.add_argument("--features", default=None,
                     help="feature pipeline ESTIMATOR+SPACE[+light][+sun], e.g. "
                     "grey-world+lab (default: the seed paper's mean sRGB); the model file "
                     "records it and ColourNamer, the lookup table and the ROS node correct "
                     "each frame by it; +light gives the learner the frame's light too, +sun "
                     "the sun's position (lab+sun with --learner knn --learner-options "
                     "n_neighbors=15 holds best through the day)")  # fmt: skip
    pre.add_argument("--learner-options", type=_options, default={},
                     help="hyperparameters, key=value,... (e.g. n_neighbors=5)")  # fmt: skip
    pre.add_argument("--oracle", default="population",
                     help="who names the objects (default population: many people)")  # fmt: skip
    pre.add_argument("--oracle-options", type=_options, default={}, help="key=value,...")
    pre.add_argument("--people", type=_int(1, 10_000), default=20,
                     help="population members who name (default 20)")  # fmt: skip
    pre.add_argument("--n", type=_int(1, 1_000_000), default=2000,
                     help="simulated objects in all (default 2000)")  # fmt: skip
    pre.add_argument("--seed", type=_int(0, 2**32 - 1), default=0, help="seed (default 0)")
    pre.add_argument("--obs-mode", default="features",
                     help="'features' (patch sampler, default) or 'image' (pyrender)")  # fmt: skip
    pre.add_argument("--data", type=Path, action="append", default=[],
                     help="real labelled samples to add (CSV, COCO folder, image folder, "
                     ".bag); repeatable")  # fmt: skip
    pre.add_argument("--vocabulary", default="paper9", help="names (default paper9)")
    pre.add_argument("--out", type=Path, required=True, help="the model file to write")

    ev = sub.add_parser("evaluate", help="score a model file on simulated people or on data")
    ev.add_argument("--model", type=Path, required=True, help="model file")
    ev.add_argument("--scenario", type=_names, help="comma-separated scenarios")
    ev.add_argument("--regime", "--regimes", dest="regimes", type=_names,
                    help="comma-separated lighting regimes")  # fmt: skip
    ev.add_argument("--data", type=Path, help="real labelled samples instead")
    ev.add_argument("--oracle", default="person", help="who names the test objects")
    ev.add_argument("--oracle-options", type=_options, default={}, help="key=value,...")
    ev.add_argument("--n", type=_int(1, 1_000_000), default=500, help="test objects (500)")
    ev.add_argument("--seed", type=_int(0, 2**32 - 1), default=0, help="seed (default 0)")
    ev.add_argument("--obs-mode", default="features", help="'features' or 'image'")
    ev.add_argument("--json", action="store_true", help="print the result as JSON")
    ev.add_argument("--out", type=Path, help="also write evaluation.json and confusion.png here")
    ev.add_argument("--no-verify", action="store_true", help="load a model that refits "
                    "differently here (another scikit-learn)")  # fmt: skip

    ex = sub.add_parser("export", help="export a model file as a lookup table or ONNX")
    ex.add_argument("--model", type=Path, required=True, help="model file")
    ex.add_argument("--format", required=True, help="'lut' (every learner) or 'onnx'")
    ex.add_argument("--cells", type=int, default=256, help="lookup-table cells per channel: "
                    "256 (every 8-bit colour, the default), 128, 64, 32 or 16")  # fmt: skip
    ex.add_argument("--out", type=Path, required=True, help="file to write")
    ex.add_argument("--no-verify", action="store_true", help="see evaluate")

    model = sub.add_parser("model", help="about a model file: `colourgym model info MODEL`")
    msub = model.add_subparsers(dest="model_command", metavar="ACTION")
    info = msub.add_parser("info", help="everything a model file says about itself")
    info.add_argument("model", type=Path, help="model file")
    info.add_argument("--json", action="store_true", help="print as JSON")

    data = sub.add_parser("dataset", help="datasets: `colourgym dataset export ...`")
    dsub = data.add_subparsers(dest="dataset_command", metavar="ACTION")
    dex = dsub.add_parser("export", help="rendered frames as COCO: images, masks, annotations")
    dex.add_argument("--scenario", required=True, help="scenario")
    dex.add_argument("--regimes", type=_names, help="comma-separated lighting regimes")
    dex.add_argument("--n", type=_int(1, 100_000), default=20, help="frames per regime (20)")
    dex.add_argument("--seed", type=_int(0, 2**32 - 1), default=0, help="seed (default 0)")
    dex.add_argument("--oracle", default="person", help="who names the objects")
    dex.add_argument("--out", type=Path, required=True, help="folder to write")


def _bar(total: int, desc: str, unit: str):
    """A bar on a terminal, stage lines elsewhere, nothing with ``--quiet``."""
    from colourgym.utils._progress import Progress

    return Progress(total, desc, unit)


def _read_data(paths):
    from colourgym.deploy._data import read_samples

    out = None
    for p in paths:
        s = read_samples(p)
        out = s if out is None else _concat(out, s)
    return out


def _concat(a, b):
    import numpy as np

    from colourgym.deploy._data import Samples

    return Samples(np.vstack([a.X, b.X]), np.concatenate([a.labels, b.labels]),
                   np.concatenate([a.group, b.group + len(a.groups)]),
                   a.groups + b.groups)  # fmt: skip


def _cct_range(text: str):
    """``LOW-HIGH`` kelvin (checked by ``pretrain``), or ``"default"``: the default camera."""
    if text.strip() == "default":
        return "default"
    try:
        lo, hi = (float(v) for v in text.split("-"))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected LOW-HIGH kelvin (e.g. 4500-6500) or 'default', got {text!r}"
        ) from None
    return (lo, hi)


def _pretrain(args) -> int:
    from colourgym.deploy._model import save_model
    from colourgym.deploy._pretrain import (
        PRETRAIN_WHITE_BALANCE_CCT,
        check_cells,
        describe_drawn,
        pretrain,
    )

    out = args.out
    if out.is_dir():
        raise ColourGymError(f"--out {out} is a folder; give a file name for the model")
    if not out.parent.is_dir():
        raise ColourGymError(f"--out {out}: folder {out.parent} does not exist")
    cells = check_cells(args.scenario, args.regimes, day=True)
    white = {None: PRETRAIN_WHITE_BALANCE_CCT, "default": None}.get(
        args.white_balance_cct, args.white_balance_cct
    )
    data = _read_data(args.data) if args.data else None
    bar = _bar(len(cells), "pretrain", "cell")

    def progress(done, total, what):
        bar.update(1, what)

    with bar:
        model = pretrain(
            args.scenario, args.regimes, learner=args.learner,
            learner_options=args.learner_options, oracle=args.oracle,
            oracle_options=args.oracle_options, people=args.people, n=args.n, seed=args.seed,
            obs_mode=args.obs_mode, vocabulary=args.vocabulary, data=data, progress=progress,
            white_balance_cct=white, features=args.features,
        )  # fmt: skip
    save_model(model, out)
    real = int(model.real.sum())
    extra = f" and {real} real samples" if real else ""
    print(
        f"pre-trained {model.learner} on {len(model) - real} simulated objects{extra} in "
        f"{len(cells)} cells; wrote {out}"
    )
    print("drawn from:")
    for line in describe_drawn(model):
        print(f"  {line}")
    return 0


def _evaluate(args) -> int:
    from colourgym.deploy._evaluate import evaluate, format_evaluation, plot_confusion
    from colourgym.deploy._namer import ColourNamer

    if (args.data is None) == (args.scenario is None):
        raise ColourGymError("give --scenario S [--regime R] or --data FILE, one of them")
    if args.out is not None and args.out.exists() and not args.out.is_dir():
        raise ColourGymError(f"--out {args.out} is a file; give a folder")
    namer = ColourNamer.load(args.model, verify=not args.no_verify)
    with _bar(1 + (args.data is not None), "evaluate", "stage") as bar:
        data = None
        if args.data is not None:
            data = _read_data([args.data])
            bar.update(1, f"read {args.data.name}")
        result = evaluate(
            namer, scenarios=args.scenario, regimes=args.regimes, data=data,
            oracle=args.oracle, oracle_options=args.oracle_options, n=args.n, seed=args.seed,
            obs_mode=args.obs_mode,
        )  # fmt: skip
        bar.update(1, "scored")
    print(json.dumps(result, indent=2) if args.json else format_evaluation(result))
    if args.out is not None:
        try:
            args.out.mkdir(parents=True, exist_ok=True)
            (args.out / "evaluation.json").write_text(json.dumps(result, indent=2) + "\n")
        except OSError as exc:
            raise ColourGymError(f"cannot write in {args.out}: {exc.strerror or exc}") from None
        plot_confusion(result, args.out / "confusion.png")
        print(f"wrote {args.out / 'evaluation.json'} and {args.out / 'confusion.png'}",
              file=sys.stderr)  # fmt: skip
    return 0


def _export(args) -> int:
    from colourgym.deploy._export import EXPORT_FORMATS, export_lut, export_onnx
    from colourgym.deploy._namer import ColourNamer

    if args.format not in EXPORT_FORMATS:
        raise ColourGymError(f"unknown format {args.format!r}; valid: {', '.join(EXPORT_FORMATS)}")
    namer = ColourNamer.load(args.model, verify=not args.no_verify, lut_cells=args.cells)
    if args.format == "lut":
        r = export_lut(namer, args.out, cells=args.cells)
        print(f"wrote {r['path']}: a {r['cells']}^3 lookup table ({r['bytes']:,} bytes)")
    else:
        r = export_onnx(namer, args.out)
        print(
            f"wrote {r['path']} ({r['bytes']:,} bytes); onnxruntime names "
            f"{r['agreement']:.2%} of {r['checked']:,} test colours as the model does"
        )
    return 0


def _model(args) -> int:
    from colourgym.deploy._model import describe_model, format_model_info

    if args.model_command != "info":
        raise ColourGymError("give an action: colourgym model info MODEL")
    info = describe_model(args.model)
    print(json.dumps(info, indent=2) if args.json else format_model_info(info, args.model))
    return 0


def _dataset(args) -> int:
    from colourgym.deploy._data import export_dataset

    if args.dataset_command != "export":
        raise ColourGymError("give an action: colourgym dataset export ...")
    from colourgym.deploy._pretrain import check_cells

    cells = check_cells([args.scenario], args.regimes)
    bar = _bar(len(cells) * args.n, "dataset export", "frame")

    def progress(done, total):
        bar.update(1)

    with bar:
        r = export_dataset(args.out, args.scenario, args.regimes, n=args.n, seed=args.seed,
                           oracle=args.oracle, progress=progress)  # fmt: skip
    print(f"wrote {r['images']} frames with {r['annotations']} objects: {r['path']}")
    return 0


#: Command name to its handler.
COMMANDS = {
    "pretrain": _pretrain, "evaluate": _evaluate, "export": _export, "model": _model,
    "dataset": _dataset,
}  # fmt: skip
