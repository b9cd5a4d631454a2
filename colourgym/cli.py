"""The ``colourgym`` command."""

from __future__ import annotations

import argparse
import json
import logging
import sys
from collections.abc import Sequence
from pathlib import Path

from colourgym._version import __version__
from colourgym.utils._errors import ColourGymError, ColourGymException, exit_status
from colourgym.utils._files import check_out


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors: ``colourgym: error: <what was wrong>``."""

    def error(self, message: str):  # noqa: D102
        raise ColourGymError(message)


def _names(text: str) -> tuple[str, ...]:
    names = tuple(n.strip() for n in text.split(",") if n.strip())
    if not names:
        raise argparse.ArgumentTypeError("expected a comma-separated list of names")
    return names


def _non_negative_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a non-negative integer, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"expected a non-negative integer, got {text!r}")
    return value


def _positive_int(text: str) -> int:
    value = _non_negative_int(text)
    if value == 0:
        raise argparse.ArgumentTypeError("expected a positive integer, got 0")
    return value


#: The widest or tallest image rendered, pixels; the most bootstrap resamples of a report.
MAX_PIXELS = 8192
MAX_BOOT = 100_000

#: The most lines of the bench's table by group printed when it is also written to --out.
MAX_TABLE_LINES = 48

#: The largest base seed: seeds are written as 64-bit integers.
MAX_SEED = 2**63 - 1


def _seed(text: str) -> int:
    value = _non_negative_int(text)
    if value > MAX_SEED:
        raise argparse.ArgumentTypeError(f"expected a seed within 0-{MAX_SEED}, got {text!r}")
    return value


def _bounded(hi: int):
    def parse(text: str) -> int:
        value = _positive_int(text)
        if value > hi:
            raise argparse.ArgumentTypeError(f"expected an integer within 1-{hi}, got {text!r}")
        return value

    return parse


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``colourgym``."""
    parser = _Parser(
        prog="colourgym",
        description="Robots learn colour names from (simulated) people; measure how many "
        "answers they need.",
    )
    parser.add_argument("--version", action="version", version=f"colourgym {__version__}")
    _add_output_flags(parser, argparse.SUPPRESS)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    bench = sub.add_parser("bench", help="run a benchmark suite (default: quick)")
    bench.add_argument(
        "--suite", default="quick", help="suite name (see `colourgym list`) or a TOML file"
    )
    bench.add_argument("--seed", type=_seed, default=0, help="base seed (default 0)")
    bench.add_argument(
        "--out", type=Path,
        help="write curves.csv, curves.parquet, summary.csv/.json, curves.png here",
    )  # fmt: skip
    bench.add_argument("--json", action="store_true", help="print the summary as JSON on stdout")
    bench.add_argument(
        "--resume", action="store_true", help="continue an interrupted run in --out DIR"
    )
    bench.add_argument("--scenarios", type=_names, help="comma-separated scenarios to run")
    bench.add_argument("--regimes", type=_names, help="comma-separated lighting regimes")
    bench.add_argument("--oracles", type=_names, help="comma-separated oracles (who answers)")
    bench.add_argument("--learners", type=_names, help="comma-separated learners to run")
    bench.add_argument("--strategies", type=_names, help="comma-separated strategies to run")
    bench.add_argument("--seeds", type=_positive_int, help="number of seeds per combination")
    bench.add_argument("--budget", type=_positive_int, help="answers per run")
    bench.add_argument(
        "--obs-mode", help="'image' (pyrender, the default) or 'features' (patch sampler, no GL)"
    )
    bench.add_argument(
        "--backend", choices=("local", "dask", "ray"), default="local",
        help="where runs execute: local processes (joblib, the default), a dask cluster or "
        "a Ray cluster (pip install 'colourgym[cluster]'); the results are the same",
    )  # fmt: skip
    bench.add_argument(
        "--workers", type=_non_negative_int, default=0,
        help="processes to run on (default 0: one per core; 1: in this process); for dask "
        "and Ray without --address, the size of the local cluster started",
    )  # fmt: skip
    bench.add_argument(
        "--address", help="a running cluster: tcp://HOST:8786 (dask), HOST:6379 or auto (Ray)"
    )

    info = sub.add_parser("info", help="version and the headless GL backend found")
    info.add_argument("--json", action="store_true", help="print as JSON")
    info.add_argument(
        "--require-gl", action="store_true", help="exit with status 1 if no GL backend works"
    )

    render = sub.add_parser(
        "render", help="render a scenario: PNG image, masks and a ground-truth JSON"
    )
    render.add_argument("scenario", help="scenario name (see `colourgym list`)")
    render.add_argument("--seed", type=_seed, default=0, help="scene seed (default 0)")
    render.add_argument("--regime", help="lighting regime (default: the scenario's default)")
    render.add_argument("--out", type=Path, default=Path("render"), help="output folder")
    render.add_argument(
        "--grid", action="store_true", help="a contact sheet of the scenario across all regimes"
    )
    render.add_argument("--rows", type=_bounded(100), default=3, help="scenes per regime in --grid")
    render.add_argument("--scale", type=_bounded(16), default=2, help="tile enlargement in --grid")
    render.add_argument("--width", type=_bounded(MAX_PIXELS), help="image width, pixels")
    render.add_argument("--height", type=_bounded(MAX_PIXELS), help="image height, pixels")
    render.add_argument("--spectra", action="store_true", help="put spectra in the JSON too")

    report = sub.add_parser(
        "oracle-report",
        help="how the simulated people agree, repeat themselves, resist lighting, and what "
        "colour blindness changes",
    )
    report.add_argument("--json", action="store_true", help="print the report as JSON")
    report.add_argument(
        "--out", type=Path, help="also write oracle-report.json, .txt and .png here"
    )
    report.add_argument("--people", type=_positive_int, default=20, help="population size")
    report.add_argument("--surfaces", type=_positive_int, default=300, help="surfaces named")
    report.add_argument("--seed", type=_non_negative_int, default=0, help="seed (default 0)")
    report.add_argument("--vocabulary", default="basic11", help="vocabulary name")
    report.add_argument(
        "--scenes", type=_non_negative_int, default=300,
        help="scenes per scenario of the categorical-constancy table (0: none; default 300)",
    )  # fmt: skip

    lights = sub.add_parser(
        "illuminant-report",
        help="how well each illuminant estimator recovers the light, on simulated frames whose "
        "light is known",
    )
    lights.add_argument("--train", type=_bounded(10_000),
                        help="frames per scenario and regime fitting the learned estimator "
                        "(default 90; twice as many at golden hour and sunset)")  # fmt: skip
    lights.add_argument("--test", type=_bounded(10_000),
                        help="held-out frames per scenario and regime (default 12)")  # fmt: skip
    lights.add_argument("--scenarios", type=_names, help="default: totems,buoys,dock,deliver")
    lights.add_argument("--regimes", type=_names, help="default: the nine outdoor regimes")
    lights.add_argument("--width", type=_bounded(MAX_PIXELS), default=640, help="pixels")
    lights.add_argument("--height", type=_bounded(MAX_PIXELS), default=480, help="pixels")
    lights.add_argument("--json", action="store_true", help="print the report as JSON")
    lights.add_argument("--out", type=Path, help="also write illuminant-report.json and .txt here")
    lights.add_argument("--save-estimators", type=Path, metavar="DIR",
                        help="write the fitted learned estimators (of frames, and of the patch "
                        "sampler's thumbnails; .npz files of arrays) into this folder; at the "
                        "defaults they are the ones colourgym ships")  # fmt: skip

    replicate = sub.add_parser("replicate", help="reproduce a paper's protocol in simulation")
    replicate.add_argument("paper", help="which paper: 'paper' (the seed paper's KNN protocol)")
    replicate.add_argument("--seed", type=_non_negative_int, default=0, help="seed (default 0)")
    replicate.add_argument(
        "--paints",
        help="only 'prototypes' (everyday objects) or only 'uniform' (the full colour range); "
        "default: both",
    )
    replicate.add_argument(
        "--seeds", type=_non_negative_int, default=5,
        help="seeds of the active strategies' runs (default 5; 0 skips them)",
    )  # fmt: skip
    replicate.add_argument(
        "--k-seeds", type=_non_negative_int, default=30,
        help="sessions (seeds) over which to report the K the protocol picks (default 30; "
        "0 skips it)",
    )  # fmt: skip
    replicate.add_argument(
        "--white-balance", default="grey-world",
        help="the webcam's 'grey-world' (automatic, on the frame: the default) or 'daylight' "
        "(a fixed 5500 K preset)",
    )  # fmt: skip
    replicate.add_argument(
        "--regime", default="session",
        help="'session' (one lamp of any kind per session: the default), 'indoor' (a lamp "
        "per card) or a lamp: A, FL2, FL11, LED, window",
    )  # fmt: skip
    replicate.add_argument(
        "--obs-mode", default=None,
        help="'features' (the patch sampler, the frame's statistics computed: the default) "
        "or 'image' (pyrender frames)",
    )  # fmt: skip
    replicate.add_argument("--json", action="store_true", help="print the report as JSON")
    replicate.add_argument("--out", type=Path, help="also write paper.json and paper.txt here")

    results_report = sub.add_parser(
        "report", help="a Markdown report with figures of a results folder (bench --out DIR)"
    )
    results_report.add_argument("results", type=Path, help="folder with curves.csv")
    results_report.add_argument(
        "--out", type=Path, help="write report.md and its figures here (default: RESULTS)"
    )
    results_report.add_argument(
        "--no-data-figures", action="store_true",
        help="leave out Table I, Fig. 3 and the decision regions (they redo one run's objects)",
    )  # fmt: skip
    results_report.add_argument(
        "--boot",
        type=_bounded(MAX_BOOT),
        default=2000,
        help=f"bootstrap resamples (default 2000, at most {MAX_BOOT})",
    )

    sub.add_parser("list", help="the names of scenarios, learners, strategies, oracles, suites")
    _add_ros_parser(sub)
    from colourgym.deploy._commands import add_commands

    add_commands(sub)
    from colourgym.teach._command import add_teach_parser

    add_teach_parser(sub)
    from colourgym.deploy._oracle_fit import add_command as add_oracle_fit

    add_oracle_fit(sub)
    _output_flags_everywhere(sub)
    return parser


# --- output: progress, --quiet, --verbose and logging ------------------------------------


def _add_output_flags(parser: argparse.ArgumentParser, default) -> None:
    """``-q/--quiet`` and ``-v/--verbose`` on ``parser``, unless it has them already."""
    taken = parser._option_string_actions
    for flags, help_ in (
        (("-q", "--quiet"), "no progress bar or stage lines; warnings and errors only"),
        (("-v", "--verbose"), "also debug lines (what each step did, and how long it took)"),
    ):  # fmt: skip
        if flags[1] not in taken:
            names = [f for f in flags if f not in taken]
            parser.add_argument(*names, action="store_true", default=default, help=help_)


def _output_flags_everywhere(sub) -> None:
    """The output flags on every subcommand too, before or after its name: both work.

    Their defaults are left out of the namespace, so a subcommand's unset flag never hides
    the same flag given before the subcommand's name.
    """
    for parser in dict.fromkeys(sub.choices.values()):
        _add_output_flags(parser, argparse.SUPPRESS)
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                _output_flags_everywhere(action)


class _StderrHandler(logging.Handler):
    """Log records on standard error as ``colourgym: ...`` lines, clear of progress bars."""

    def emit(self, record: logging.LogRecord) -> None:  # noqa: D102
        try:
            from tqdm import tqdm

            tqdm.write(self.format(record), file=sys.stderr)
        except Exception:  # noqa: BLE001 - logging's own contract
            self.handleError(record)


class _Formatter(logging.Formatter):
    def format(self, record: logging.LogRecord) -> str:  # noqa: D102
        text = record.getMessage()
        if record.levelno >= logging.WARNING:
            return f"colourgym: {record.levelname.lower()}: {text}"
        if record.levelno < logging.INFO:
            return f"colourgym: debug: {record.name}: {text}"
        return f"colourgym: {text}"


def setup_logging(quiet: bool = False, verbose: bool = False) -> logging.Handler:
    """Send the ``colourgym`` logger to standard error: the command's handler.

    ``INFO`` (stage lines and progress) by default, ``WARNING`` with ``quiet``, ``DEBUG`` with
    ``verbose``. Returns the handler, for :func:`teardown_logging`.
    """
    logger = logging.getLogger("colourgym")
    handler = _StderrHandler()
    handler.setFormatter(_Formatter())
    handler._colourgym_level = logger.level  # restored on teardown
    logger.addHandler(handler)
    logger.setLevel(logging.WARNING if quiet else logging.DEBUG if verbose else logging.INFO)
    return handler


def teardown_logging(handler: logging.Handler) -> None:
    """Remove the handler of :func:`setup_logging` and restore the logger's level."""
    logger = logging.getLogger("colourgym")
    logger.removeHandler(handler)
    logger.setLevel(getattr(handler, "_colourgym_level", logging.NOTSET))


class _Terminated(KeyboardInterrupt):
    """SIGTERM, raised in the main thread: the bench stops as on Ctrl-C, workers shut down."""


def _on_sigterm(signum, frame):
    raise _Terminated


def _bench(args) -> int:
    import signal

    old = signal.signal(signal.SIGTERM, _on_sigterm)
    try:
        return _run_bench(args)
    finally:
        signal.signal(signal.SIGTERM, old)


def _run_bench(args) -> int:
    from colourgym.bench._metrics import PAIR_COLUMNS as PAIR_FIELDS
    from colourgym.bench._pooled import format_pooled
    from colourgym.bench._results import format_table
    from colourgym.bench._run import run
    from colourgym.bench._suites import load_suite, make_suite, replace_fields

    overrides = {}
    for field, value in (
        ("scenarios", args.scenarios), ("regimes", args.regimes), ("oracles", args.oracles),
        ("learners", args.learners), ("strategies", args.strategies),
        ("n_seeds", args.seeds), ("obs_mode", args.obs_mode),
    ):  # fmt: skip
        if value:
            overrides[field] = value
    if args.suite.endswith(".toml") or Path(args.suite).is_file():
        suite = load_suite(args.suite, **overrides)
    else:
        suite = make_suite(args.suite, **overrides)
    if args.budget:
        kept = tuple(c for c in suite.checkpoints if c <= args.budget) or (args.budget,)
        suite = replace_fields(suite, budget=args.budget, checkpoints=kept)
    from colourgym.utils._progress import Progress

    bars = []
    log = logging.getLogger("colourgym.bench")

    def on_start(resumed_units: int) -> None:
        # On stderr: a bar on a terminal, lines elsewhere; none with --quiet. Runs read back
        # count from the start, so that the time left is the rate of the runs still to do.
        bars.append(Progress(suite.n_runs, f"{suite.name} suite", "run",
                             initial=resumed_units * suite.runs_per_unit))  # fmt: skip

    def on_unit(unit) -> None:
        what = f"{unit.scenario} {unit.regime} seed {unit.seed}"
        log.debug("finished %s (%d runs)", what, suite.runs_per_unit)
        bars[0].update(suite.runs_per_unit, what)

    def on_note(line: str) -> None:
        print(f"colourgym: note: {line}", file=sys.stderr)

    try:
        result = run(suite, args.seed, out=args.out, resume=args.resume, backend=args.backend,
                     workers=args.workers, address=args.address, on_start=on_start,
                     on_unit=on_unit, on_note=on_note)  # fmt: skip
    finally:
        for bar in bars:
            bar.close()
    summary, pooled, wall, paths = result.summary, result.pooled, result.wall_time, result.files
    workers = result.workers
    if args.json:
        payload = {"suite": suite.name, "base_seed": args.seed, "wall_time_s": round(wall, 3),
                   "runs": suite.n_runs, "summary": summary, "pooled": pooled,
                   "files": {k: str(v) for k, v in paths.items()}}  # fmt: skip
        print(json.dumps(payload, indent=2))
    else:
        cells = suite.cells()
        regimes = sorted({c.regime for c in cells})
        tests = sorted({c.test_regime for c in cells})
        light = ", ".join(regimes) + (f" (scored under {', '.join(tests)})" if tests != regimes
                                      else "")  # fmt: skip
        print(
            f"{suite.name} suite on {suite.scenario} in {light}, answered by {suite.oracle}: "
            f"{_count(suite.learners, 'learner')} x {_count(suite.strategies, 'strateg')} x "
            f"{_count(range(suite.n_seeds), 'seed')} (base seed {args.seed}), "
            f"{suite.budget} answers each, {suite.n_test} held-out objects: {suite.n_runs} runs"
        )
        groups = len({tuple(rec[f] for f in PAIR_FIELDS) for rec in summary})
        if len(summary) <= MAX_TABLE_LINES or args.out is None:
            print(format_table(summary, suite))
        else:
            print(f"the table by group has {len(summary)} lines: see {args.out / 'summary.csv'} "
                  f"or `colourgym report {args.out}`")  # fmt: skip
        if groups > 1:
            print()
            print(format_pooled(pooled))
        print(f"wall time {wall:.1f} s ({args.backend}, {_count(range(workers), 'worker')})")
        for path in paths.values():
            print(f"wrote {path}")
    return 0


def _count(items, stem: str) -> str:
    n = len(items)
    if stem.endswith("g"):
        return f"{n} {stem}{'y' if n == 1 else 'ies'}"
    return f"{n} {stem}{'' if n == 1 else 's'}"


def _render(args) -> int:
    import numpy as np

    from colourgym.render import PyrenderRenderer, contact_sheet, write_frame, write_png
    from colourgym.scene import make_scenario, scene_to_dict
    from colourgym.scene._lighting import REGIME_ALIASES
    from colourgym.scene._scenarios import SCENARIOS, scenario_regimes
    from colourgym.utils import spawn_streams

    SCENARIOS.check_name(args.scenario)
    size = {k: v for k, v in (("width", args.width), ("height", args.height)) if v}
    if args.regime is not None:
        valid = scenario_regimes(args.scenario)
        if args.regime not in valid and REGIME_ALIASES.get(args.regime) not in valid:
            raise ColourGymError(
                f"unknown regime {args.regime!r} for {args.scenario}; valid regimes: "
                + ", ".join(valid)
            )
        size["regime"] = args.regime
    scenario = make_scenario(args.scenario, **size)
    check_out(args.out)
    with PyrenderRenderer(scenario.config.width, scenario.config.height) as renderer:
        if args.grid:
            from colourgym.utils._progress import Progress

            regimes = scenario_regimes(args.scenario)
            rows = []
            with Progress(args.rows * len(regimes), f"{args.scenario} grid", "frame") as bar:
                for r in range(args.rows):
                    row = []
                    for regime in regimes:
                        streams = spawn_streams(args.seed + r)
                        sc = make_scenario(args.scenario, **{**size, "regime": regime})
                        scene = sc.sample(streams.scene)
                        row.append(renderer.render(scene, streams.render).image)
                        bar.update(1, f"seed {args.seed + r} {regime}")
                    rows.append(row)
            labels = [f"seed {args.seed + r}" for r in range(args.rows)]
            args.out.mkdir(parents=True, exist_ok=True)
            path = args.out / f"{args.scenario}_regimes.png"
            write_png(path, contact_sheet(rows, list(regimes), labels, scale=args.scale))
            print(f"wrote {path}")
            return 0
        streams = spawn_streams(args.seed)
        scene = scenario.sample(streams.scene)
        frame = renderer.render(scene, streams.render)
        truth = {"scenario": args.scenario, "seed": args.seed,
                 **scene_to_dict(scene, spectra=args.spectra)}  # fmt: skip
        paths = write_frame(args.out, frame, truth, stem=f"{args.scenario}_seed{args.seed}")
    n_vis = int(np.sum(frame.visible_pixels() > 0))
    print(f"{args.scenario} seed {args.seed}: {len(scene.objects)} objects, {n_vis} visible")
    for key in ("image", "labels", "truth"):
        print(f"wrote {paths[key]}")
    return 0


def _oracle_report(args) -> int:
    from colourgym.bench._oracle_report import (
        format_oracle_report,
        oracle_report,
        plot_oracle_report,
    )
    from colourgym.names._vocabulary import VOCABULARIES
    from colourgym.utils._progress import Progress

    VOCABULARIES.check_name(args.vocabulary)
    with Progress(1, "oracle report", "stage") as bar:
        report = oracle_report(
            n_people=args.people, n_surfaces=args.surfaces, seed=args.seed,
            vocabulary=args.vocabulary, n_scenes=args.scenes,
        )  # fmt: skip
        bar.update(1, f"{args.people} people x {args.surfaces} surfaces")
    text = format_oracle_report(report)
    print(json.dumps(report, indent=2) if args.json else text)
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        (args.out / "oracle-report.json").write_text(json.dumps(report, indent=2) + "\n")
        (args.out / "oracle-report.txt").write_text(text + "\n")
        plot_oracle_report(report, args.out / "oracle-report.png")
        print(f"wrote {args.out / 'oracle-report.json'}", file=sys.stderr)
    return 0


def _illuminant_report(args) -> int:
    from colourgym.bench._illuminants import (
        ILLUMINANT_REGIMES,
        ILLUMINANT_SCENARIOS,
        N_TEST,
        N_TRAIN,
        format_illuminant_report,
        illuminant_report,
    )
    from colourgym.scene._scenarios import SCENARIOS, scenario_regimes
    from colourgym.utils._progress import Progress

    scenarios = args.scenarios or ILLUMINANT_SCENARIOS
    regimes = args.regimes or ILLUMINANT_REGIMES
    for name in scenarios:
        SCENARIOS.check_name(name)
        outdoor = [r for r in regimes if r not in scenario_regimes(name)]
        if outdoor:
            raise ColourGymError(
                f"unknown regime {outdoor[0]!r} for {name}; valid regimes: "
                + ", ".join(scenario_regimes(name))
            )
    if args.out is not None:
        check_out(args.out)
    if args.save_estimators is not None and not args.save_estimators.is_dir():
        raise ColourGymError(f"--save-estimators {args.save_estimators}: no such folder")
    with Progress(len(scenarios) * len(regimes), "illuminant report", "cell") as bar:
        report = illuminant_report(
            n_train=args.train or N_TRAIN, n_test=args.test or N_TEST, scenarios=scenarios,
            regimes=regimes,
            width=args.width, height=args.height, on_stage=lambda cell: bar.update(1, cell),
            save_estimators=args.save_estimators,
        )  # fmt: skip
    text = format_illuminant_report(report)
    print(json.dumps(report, indent=2) if args.json else text)
    if args.out is not None:
        (args.out / "illuminant-report.json").write_text(json.dumps(report) + "\n")
        (args.out / "illuminant-report.txt").write_text(text + "\n")
        print(f"wrote {args.out / 'illuminant-report.json'}", file=sys.stderr)
    return 0


def _replicate(args) -> int:
    if args.paper != "paper":
        raise ColourGymError(f"unknown paper {args.paper!r}; valid: paper")
    if args.paints not in (None, "prototypes", "uniform"):
        raise ColourGymError(f"unknown paints {args.paints!r}; valid: prototypes, uniform")
    if args.obs_mode not in (None, "features", "image"):
        raise ColourGymError(f"unknown obs mode {args.obs_mode!r}; valid: features, image")
    from colourgym.bench._replicate import DISTRIBUTIONS, format_study, replicate_study

    study = replicate_study(
        seed=args.seed, distributions=(args.paints,) if args.paints else DISTRIBUTIONS,
        n_seeds=args.seeds, obs_mode=args.obs_mode or "features", k_seeds=args.k_seeds,
        white_balance=args.white_balance, regime=args.regime,
    )  # fmt: skip
    text = format_study(study)
    print(json.dumps(study, indent=2) if args.json else text)
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        (args.out / "paper.json").write_text(json.dumps(study, indent=2) + "\n")
        (args.out / "paper.txt").write_text(text + "\n")
    return 0


def _results_report(args) -> int:
    from colourgym.bench._report import load_results, report_data_from_manifest, write_report

    if args.results.exists() and not args.results.is_dir():
        raise ColourGymError(f"{str(args.results)!r} is a file; give the results folder")
    from colourgym.bench._pooled import format_pooled
    from colourgym.utils._progress import LOGGER

    rows, meta = load_results(args.results)
    check_out(args.out or args.results)
    data = None
    if not args.no_data_figures:
        LOGGER.info("report: observing the objects of one run for the data figures")
        data = report_data_from_manifest(meta)
    paths = write_report(rows, args.out or args.results, manifest=meta, data=data, n_boot=args.boot)
    print(format_pooled(json.loads(paths["pooled"].read_text())))
    for path in paths.values():
        print(f"wrote {path}")
    return 0


def _info(args) -> int:
    import os
    import platform as _platform

    from colourgym.render._gl import egl_device_index, is_software, probe_backends

    probes = probe_backends()
    # The platform rendering will use: PYOPENGL_PLATFORM if set, else EGL (see render._gl).
    selected = os.environ.get("PYOPENGL_PLATFORM", "egl").lower()
    if selected not in probes:
        from colourgym.render._gl import probe_platform

        probes[selected] = probe_platform(selected)
    found = selected if probes[selected].get("ok") else None
    data = {
        "colourgym": __version__,
        "python": _platform.python_version(),
        "gl_backend": {"egl": "EGL", "osmesa": "OSMesa"}.get(found, found) if found else "none",
        "gl_platform_selected": selected,
        "gl_renderer": probes[found]["renderer"] if found else None,
        "gl_version": probes[found]["version"] if found else None,
        "probes": probes,
    }
    devices = probes.get("egl", {}).get("devices", [])
    if selected == "egl":
        data["egl_device"] = egl_device_index()
        data["egl_devices"] = devices
        if "Invalid device ID" in probes["egl"].get("error", ""):
            probes["egl"]["error"] = (
                f"EGL_DEVICE_ID={data['egl_device']} is not a device here; "
                f"EGL lists {len(devices)}, below"
            )
    # A CPU rasteriser in use while this machine has a GPU that EGL can open.
    hint = None
    if found == "egl" and is_software(data["gl_renderer"] or ""):
        gpus = [i for i, d in enumerate(devices) if d.get("ok") and not is_software(d["renderer"])]
        if gpus:
            hint = (
                f"EGL device {data['egl_device']} draws on the CPU, but device {gpus[0]} is "
                f"{devices[gpus[0]]['renderer']}: set EGL_DEVICE_ID={gpus[0]} to render on it"
            )
    data["hint"] = hint
    from colourgym.learners._fastpaths import fast_paths_status

    data["fast_paths"] = fast_paths_status()
    if args.json:
        print(json.dumps(data, indent=2))
    else:
        print(f"colourgym {data['colourgym']} (Python {data['python']})")
        fast = data["fast_paths"]
        print(f"learners' speed paths through scikit-learn's private code: "
              f"{'on' if fast['enabled'] else 'off'} ({fast['reason']})")  # fmt: skip
        print(f"GL backend in use: {data['gl_backend']} (PYOPENGL_PLATFORM={selected})")
        if found:
            print(f"GL renderer: {data['gl_renderer']} ({data['gl_version']})")
        for name, p in probes.items():
            state = p["renderer"] if p.get("ok") else f"unavailable: {p.get('error')}"
            print(f"  {name}: {state}")
        if "egl_devices" in data:
            print(f"EGL devices (EGL_DEVICE_ID, in use: {data['egl_device']}):")
            for i, d in enumerate(devices):
                state = d["renderer"] if d.get("ok") else f"unusable: {d.get('error')}"
                print(f"  {i}: {state}")
            if not devices:
                print(f"  none listed ({probes['egl'].get('devices_error', 'EGL lists none')})")
        if hint:
            print(f"note: {hint}")
    if args.require_gl and not found:
        works = [n for n, p in probes.items() if p.get("ok")]
        hint = f"; working: {', '.join(works)}" if works else " (tried EGL and OSMesa)"
        print(f"colourgym: error: the GL platform {selected!r} does not work{hint}",
              file=sys.stderr)  # fmt: skip
        return 1
    return 0


def _add_ros_parser(sub) -> None:
    ros = sub.add_parser(
        "ros",
        help="run the ROS 1 colour-naming node (Debian's rospy)",
        description="Name the regions of camera frames (sensor_msgs/Image) and publish "
        "colourgym_msgs/NamedRegions; ~add_answer and ~train services add a person's answer and "
        "retrain. Topics, rate and the rest are private parameters (_max_rate:=15).",
    )
    ros.add_argument("--model", help="the model file (default: the ~model private parameter)")
    ros.add_argument(
        "ros_args",
        nargs="*",
        metavar="ROS_ARG",
        help="ROS remappings and private parameters, e.g. image:=/camera/image_raw _max_rate:=15",
    )


def _ros(args) -> int:
    from colourgym.deploy._ros import run_node

    return run_node(args.model, args.ros_args)


def _list(args) -> int:
    from colourgym.bench._suites import SUITES
    from colourgym.learners._registry import LEARNERS
    from colourgym.names._vocabulary import VOCABULARIES
    from colourgym.oracle._registry import ORACLES
    from colourgym.scene._scenarios import SCENARIOS
    from colourgym.strategies._strategies import STRATEGIES

    for reg in (SCENARIOS, LEARNERS, STRATEGIES, ORACLES, VOCABULARIES, SUITES):
        print(f"{reg.kind_plural}:")
        for name, doc in reg.describe().items():
            print(f"  {name:12s} {doc}")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``colourgym``; returns the exit status (2 for bad input, 1 for a failure)."""
    parser = build_parser()
    argv_list = list(sys.argv[1:] if argv is None else argv)
    handler = None
    try:
        args = parser.parse_args(argv)
        if args.command is None:
            parser.print_help()
            return 0
        args.quiet = getattr(args, "quiet", False)
        args.verbose = getattr(args, "verbose", False)
        if args.quiet and args.verbose:
            raise ColourGymError("--quiet and --verbose contradict each other: give one")
        handler = setup_logging(args.quiet, args.verbose)
        commands = {
            "bench": _bench, "info": _info, "list": _list, "render": _render,
            "oracle-report": _oracle_report, "replicate": _replicate,
            "illuminant-report": _illuminant_report,
            "report": _results_report, "ros": _ros,
        }  # fmt: skip
        from colourgym.deploy._commands import COMMANDS

        commands.update(COMMANDS)
        from colourgym.teach._command import COMMANDS as TEACH_COMMANDS

        commands.update(TEACH_COMMANDS)
        from colourgym.deploy._oracle_fit import COMMANDS as ORACLE_FIT

        commands.update(ORACLE_FIT)
        return commands[args.command](args)
    except ColourGymException as exc:  # bad input exits 2, a state at run time 1
        print(f"colourgym: error: {exc}", file=sys.stderr)
        return exit_status(exc)
    except KeyboardInterrupt:
        hint = " (the runs that finished are kept: add --resume to continue)" if (
            argv_list[:1] == ["bench"] and "--out" in argv_list
        ) else ""  # fmt: skip
        print(f"colourgym: interrupted{hint}", file=sys.stderr)
        return 130
    except BrokenPipeError:  # output piped into `head` and the like
        sys.stderr.close()
        return 0
    finally:
        if handler is not None:
            teardown_logging(handler)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
