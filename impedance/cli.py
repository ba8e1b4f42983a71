"""The ``impedance`` command line.

::

    impedance list
    impedance show SCENARIO [--set key=value ...]
    impedance run SCENARIO [--out DIR] [--set key=value ...] [--force] [--html]
                  [--figures png|svg|png,svg|none] [--csv]
    impedance paper [--out DIR] [--force] [--figures ...]
    impedance view RESULT_DIR (--html FILE | --live [--port N])
    impedance export RESULT_DIR [--csv FILE]
    impedance compare SCENARIO [--controllers adaptive,classical,force-tracking] [--out DIR]
                      [--set key=value ...] [--force] [--figures ...]
    impedance sweep SCENARIO [--grid key=v1,v2,... ...] [--seeds N] [--set key=value ...]
                    [--workers K] [--executor process|dask] [--scheduler ADDRESS] [--out DIR]
                    [--force]
    impedance --version

Exit status: 0 on success, 2 on bad input or a failed run (the message says
what and where; a failed run's partial result is still written, marked
incomplete). A command that fails after its run was saved (writing a figure,
the CSV or the player) marks the saved result incomplete, with the reason, so
that a folder never reads as a complete result of a command that failed.

Figures are PNG unless ``--figures`` says otherwise (``svg``, ``png,svg``, or
``none`` for no figure at all); the time series as CSV only with ``--csv``
(or later, ``impedance export``).

Each command imports what it needs when it runs: ``impedance list``, ``show``'s
parsing and ``--help`` do not load NumPy, Pinocchio or matplotlib (``make
bench`` times them).
"""

from __future__ import annotations

import argparse
import sys
import tomllib
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ._version import __version__
from .errors import ImpedanceError, OutputExistsError, ScenarioError, SimulationError
from .resources import bundled_scenarios

__all__ = ["EXECUTOR_CHOICES", "FIGURE_FORMATS", "PAPER_RUNS", "build_parser", "main"]

PAPER_RUNS = (("paper", (2, 3, 4)), ("paper_disturbed", (5, 6, 7)))
"""The paper's two simulations and the figure numbers they reproduce."""

FIGURE_FORMATS = ("png", "svg")
"""What ``--figures`` may name (comma-separated), besides ``none``."""

FIGURE_NAMES = ("position", "force", "torque", "gains", "error", "path", "lyapunov", "contact")
"""The figures ``impedance run`` may write (:data:`impedance.plotting.figures.FIGURE_KINDS`,
written out so that a run without figures does not import matplotlib; a test
checks they agree)."""

EXECUTOR_CHOICES = ("process", "dask")
"""``--executor``'s choices: :data:`impedance.studies.sweeps.EXECUTORS`, written
out so that parsing does not import the sweeps (a test checks they agree)."""


def _parse_overrides(items: Sequence[str]) -> dict[str, object]:
    from .scenario.scenario import parse_value

    overrides: dict[str, object] = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise ScenarioError(f"--set expects key=value (e.g. gains.Q_a=2.0), got {item!r}")
        overrides[key.strip()] = parse_value(value.strip())
    return overrides


def _scenario(args: argparse.Namespace) -> Any:
    """The command's scenario with its ``--set`` overrides."""
    from .scenario.scenario import load_scenario

    scenario = load_scenario(args.scenario)
    if getattr(args, "set", None):
        scenario = scenario.with_overrides(_parse_overrides(args.set))
    return scenario


def _draw_offscreen() -> None:
    """Figures go to files: matplotlib's Agg backend, whatever the environment says."""
    import matplotlib

    matplotlib.use("Agg")


def figure_formats(text: str) -> tuple[str, ...]:
    """``--figures``' value as the formats to write: ``png``, ``svg``, both
    comma-separated, or ``none`` (no figure)."""
    if text.strip() == "none":
        return ()
    formats = tuple(dict.fromkeys(part.strip() for part in text.split(",")))
    unknown = [f for f in formats if f not in FIGURE_FORMATS]
    if unknown or not formats:
        raise argparse.ArgumentTypeError(
            f"unknown figure format {', '.join(unknown) or repr(text)}: "
            f"choose {', '.join(FIGURE_FORMATS)}, png,svg or none"
        )
    return formats


def _outputs_failed(result: Any, out: Path, exc: BaseException, command: str) -> None:
    """The run was saved, then writing its outputs failed: save it again,
    marked incomplete with the reason, so the folder does not vouch for a
    command that failed."""
    import dataclasses

    message = f"impedance {command}: writing the outputs failed after the run: {exc}"
    try:
        dataclasses.replace(result, complete=False, message=message).save(out, overwrite=True)
    except Exception:  # the original failure is the one to report
        (out / "meta.json").unlink(missing_ok=True)


def _remove_earlier_outputs(out: Path) -> None:
    """A result replaced with ``--force`` takes its CSV, player and figures with
    it: nothing in the folder describes another run."""
    stale = ["result.csv", "playback.html"]
    stale += [f"{kind}.{fmt}" for kind in FIGURE_NAMES for fmt in FIGURE_FORMATS]
    for name in stale:
        (out / name).unlink(missing_ok=True)


def _draw_figures(result: Any, out: Path, formats: tuple[str, ...]) -> None:
    """Every figure that applies to ``result``, in ``formats``, into ``out``."""
    from .plotting.figures import FIGURE_KINDS, applicable_kinds
    from .plotting.save import save_figure

    _draw_offscreen()
    for kind in applicable_kinds(result):
        save_figure(FIGURE_KINDS[kind](result), out / kind, formats)


def _run_one(
    scenario: Any,
    out: Path,
    *,
    force: bool,
    html: bool,
    csv: bool = False,
    figures: tuple[str, ...] = ("png",),
    command: str = "run",
) -> tuple[Any, Any]:
    """Simulate, then write the result, its figures (``figures``: formats),
    and with ``csv`` / ``html`` the CSV and the player. Returns the result and
    its metrics (computed before anything is written: a run whose metrics
    cannot be computed leaves no result that reads as complete)."""
    from .results.storage import check_save_target
    from .scenario.run import simulate

    check_save_target(out, overwrite=force)
    try:
        result = simulate(scenario)
    except SimulationError as exc:
        if exc.result is not None:
            exc.result.save(out, overwrite=force)
            print(f"partial result (incomplete) written to {out}", file=sys.stderr)
        raise
    metrics = result.metrics()
    result.save(out, overwrite=force)
    _remove_earlier_outputs(out)
    try:
        if csv:
            result.to_csv(out / "result.csv")
        if html:
            from .viewer import write_html

            write_html(result, out / "playback.html")
        if figures and command == "run":
            _draw_figures(result, out, figures)
    except BaseException as exc:
        _outputs_failed(result, out, exc, command)
        raise
    return result, metrics


def _cmd_list(args: argparse.Namespace) -> int:
    """Each bundled scenario's name, description and file, read as plain TOML
    (``impedance show NAME`` validates and resolves one)."""
    scenarios = bundled_scenarios()
    width = max((len(name) for name in scenarios), default=0)
    for name, path in scenarios.items():
        try:
            description = str(tomllib.loads(path.read_text(encoding="utf-8")).get("description"))
        except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
            description = f"(unreadable: {exc})"
        print(f"{name:{width}s}  {description}\n{'':{width}s}  {path}")
    return 0


def _cmd_show(args: argparse.Namespace) -> int:
    from .scenario.toml_text import scenario_toml

    sys.stdout.write(scenario_toml(_scenario(args)))
    return 0


def _cmd_run(args: argparse.Namespace) -> int:
    from .results.storage import check_save_target
    from .results.tables import metrics_table

    scenario = _scenario(args)
    out = Path(args.out) if args.out else Path("out") / scenario.name
    check_save_target(out, overwrite=args.force)
    _, metrics = _run_one(
        scenario, out, force=args.force, html=args.html, csv=args.csv, figures=args.figures
    )
    print(metrics_table({scenario.name: metrics}))
    print(f"\nwritten to {out}")
    return 0


def _cmd_paper(args: argparse.Namespace) -> int:
    from .io import atomic_write_text, remove_stale_temps
    from .plotting.paper import paper_figures
    from .results.storage import check_save_target
    from .results.tables import metrics_table
    from .scenario.scenario import load_scenario

    _draw_offscreen()
    out = Path(args.out)
    for name, _ in PAPER_RUNS:
        check_save_target(out / name, overwrite=args.force)
    remove_stale_temps(out)
    rows = {}
    for name, numbers in PAPER_RUNS:
        result, metrics = _run_one(
            load_scenario(name), out / name, force=args.force, html=True, command="paper"
        )
        if args.figures:
            try:
                paper_figures(result, out, numbers, name=name, formats=args.figures)
            except BaseException as exc:
                _outputs_failed(result, out / name, exc, "paper")
                raise
        rows[name] = metrics
        print(
            f"{name}: {result.stats['wall_time_s']:.2f} s wall, {result.stats['nfev']} evaluations"
        )
    table = metrics_table(rows)
    atomic_write_text(out / "metrics.md", table + "\n")
    print()
    print(table)
    drawn = "Figures 2-7, the path and Lyapunov figures and the" if args.figures else "The"
    print(f"\n{drawn} players written to {out}")
    return 0


def _cmd_export(args: argparse.Namespace) -> int:
    from .results.result import SimulationResult

    result = SimulationResult.load(args.result)
    path = Path(args.csv) if args.csv else Path(args.result) / "result.csv"
    print(f"CSV written to {result.to_csv(path)}")
    return 0


def _cmd_compare(args: argparse.Namespace) -> int:
    from .studies.comparison import compare

    _draw_offscreen()
    scenario = _scenario(args)
    out = Path(args.out) if args.out else Path("out") / "compare" / scenario.name
    controllers = args.controllers.split(",") if args.controllers is not None else None
    comparison = compare(scenario, controllers, out, overwrite=args.force, formats=args.figures)
    print(comparison.table)
    figures = " and overlay figures" if args.figures else ""
    print(f"\nresults, metrics.md, metrics.csv{figures} written to {out}")
    if comparison.failed:
        stopped = "; ".join(f"{name}: {why}" for name, why in comparison.failed.items())
        raise SimulationError(f"some runs stopped early (kept, marked incomplete): {stopped}")
    return 0


def _cmd_sweep(args: argparse.Namespace) -> int:
    from .studies.sweeps import (
        check_executor,
        check_sweep_folder,
        describe_executor,
        parse_grid,
        plan_sweep,
        progress_line,
        run_sweep,
    )

    _draw_offscreen()
    check_executor(args.workers, args.executor, args.scheduler)
    scenario = _scenario(args)
    plan = plan_sweep(scenario, parse_grid(args.grid), args.seeds)
    out = Path(args.out) if args.out else Path("out") / "sweep" / scenario.name
    check_sweep_folder(plan, out, overwrite=args.force)
    pending = len(plan.tasks) if args.force else len(plan.pending(out))
    where = describe_executor(pending, args.workers, args.executor, args.scheduler)
    print(
        f"sweep: {plan.describe()} into {out}; {len(plan.tasks) - pending} already done "
        f"(skipped), {pending} to run in {where}",
        file=sys.stderr,
    )
    result = run_sweep(
        plan,
        out,
        workers=args.workers,
        executor=args.executor,
        scheduler=args.scheduler,
        progress=progress_line(sys.stderr),
        overwrite=args.force,
    )
    print(
        f"sweep: {result.ran} ran, {result.skipped} skipped, {result.failed} incomplete; "
        f"{result.wall_time_s:.1f} s ({result.throughput:.1f} runs/min)",
        file=sys.stderr,
    )
    for path in result.paths:
        print(path)
    return 0


def _cmd_view(args: argparse.Namespace) -> int:
    from .viewer import play_live, write_html

    if args.live:
        play_live(
            args.result,
            port=args.port,
            fps=args.fps,
            open_browser=args.open,
            duration=args.duration,
        )
    else:
        path = write_html(args.result, args.html, fps=args.fps)
        print(f"player written to {path}")
    return 0


def _add_set(parser: argparse.ArgumentParser, text: str) -> None:
    """The repeatable ``--set KEY=VALUE`` scenario override."""
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help=text)


def _add_figures(parser: argparse.ArgumentParser) -> None:
    """``--figures``: the formats of the figures written."""
    parser.add_argument(
        "--figures",
        type=figure_formats,
        default=("png",),
        metavar="png|svg|png,svg|none",
        help="figure formats to write (default png; none: no figure)",
    )


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="impedance",
        description="Adaptive impedance control of constrained robots (Huang, Ge & Lee).",
    )
    parser.add_argument("--version", action="version", version=f"impedance {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("list", help="list the bundled scenarios: name, description, file")
    p.set_defaults(func=_cmd_list)

    p = sub.add_parser(
        "show",
        help="print a scenario with every key resolved (defaults filled, units as comments) "
        "as TOML, to start a new one from",
    )
    p.add_argument("scenario", help="bundled scenario name or TOML path")
    _add_set(p, "override a scenario key first, e.g. --set gains.Q_a=2.0 (repeatable)")
    p.set_defaults(func=_cmd_show)

    p = sub.add_parser("run", help="simulate one scenario and write its result and figures")
    p.add_argument("scenario", help="bundled scenario name or TOML path")
    p.add_argument("--out", help="output folder (default out/<scenario name>)")
    _add_set(p, "override a scenario key, e.g. --set gains.Q_a=2.0 (repeatable)")
    p.add_argument("--force", action="store_true", help="overwrite an existing result")
    p.add_argument("--html", action="store_true", help="also write playback.html (meshcat)")
    p.add_argument("--csv", action="store_true", help="also write result.csv (every signal)")
    _add_figures(p)
    p.set_defaults(func=_cmd_run)

    p = sub.add_parser("paper", help="reproduce the paper's Figures 2-7 and print the metrics")
    p.add_argument("--out", default="out/paper", help="output folder (default out/paper)")
    p.add_argument("--force", action="store_true", help="overwrite existing results")
    _add_figures(p)
    p.set_defaults(func=_cmd_paper)

    p = sub.add_parser("view", help="play a result in meshcat")
    p.add_argument("result", help="a result folder (holding result.npz and meta.json)")
    mode = p.add_mutually_exclusive_group(required=True)
    mode.add_argument("--html", metavar="FILE", help="write a self-contained HTML player")
    mode.add_argument("--live", action="store_true", help="serve on 127.0.0.1 and play")
    p.add_argument("--port", type=int, default=None, help="live server port (default: free)")
    p.add_argument("--fps", type=float, default=30.0, help="frames per second (default 30)")
    p.add_argument("--open", action="store_true", help="live: open the viewer in the web browser")
    p.add_argument(
        "--duration", type=float, default=None, help="live: seconds to serve (default: Ctrl-C)"
    )
    p.set_defaults(func=_cmd_view)

    p = sub.add_parser("export", help="write a saved result's signals as CSV")
    p.add_argument("result", help="a result folder (holding result.npz and meta.json)")
    p.add_argument("--csv", metavar="FILE", help="CSV file (default RESULT_DIR/result.csv)")
    p.set_defaults(func=_cmd_export)

    p = sub.add_parser("compare", help="run several controllers on one scenario and compare them")
    p.add_argument("scenario", help="bundled scenario name or TOML path")
    p.add_argument(
        "--controllers",
        default=None,
        metavar="KIND,KIND,...",
        help="comma-separated controller kinds, e.g. adaptive,classical,force-tracking "
        "(default: every registered kind)",
    )
    p.add_argument("--out", help="output folder (default out/compare/<scenario name>)")
    _add_set(
        p, "override a scenario key for every run, e.g. --set simulation.horizon=5 (repeatable)"
    )
    p.add_argument("--force", action="store_true", help="overwrite existing results")
    _add_figures(p)
    p.set_defaults(func=_cmd_compare)

    p = sub.add_parser("sweep", help="run a grid / Monte Carlo sweep in parallel (resumable)")
    p.add_argument("scenario", help="bundled scenario name or TOML path")
    p.add_argument(
        "--grid",
        action="append",
        default=[],
        metavar="KEY=V1,V2,...",
        help="a scenario key and its values, e.g. --grid mismatch.mass_scale=0.5,1,2 (repeatable)",
    )
    p.add_argument(
        "--seeds",
        type=int,
        default=None,
        metavar="N",
        help="repeat every grid point with seeds 0..N-1 (sensor.seed, and disturbance.seed "
        "for a band_limited disturbance)",
    )
    _add_set(p, "override a scenario key for every run (repeatable)")
    p.add_argument(
        "--workers", type=int, default=1, metavar="K", help="worker processes (default 1)"
    )
    p.add_argument(
        "--executor",
        choices=EXECUTOR_CHOICES,
        default="process",
        help="process: worker processes here (default); dask: a Dask cluster (local without "
        "--scheduler)",
    )
    p.add_argument("--scheduler", metavar="ADDRESS", help="Dask scheduler (with --executor dask)")
    p.add_argument(
        "--out", help="output folder (default out/sweep/<scenario name>); rerun to resume"
    )
    p.add_argument(
        "--force",
        action="store_true",
        help="replace a different sweep in --out (its records, tables and figures are deleted)",
    )
    p.set_defaults(func=_cmd_sweep)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except OutputExistsError as exc:
        # The Python API's refusal names `overwrite=True`; here the flag is --force.
        print(f"impedance {args.command}: error: {exc.message('--force')}", file=sys.stderr)
        return 2
    except ImpedanceError as exc:
        print(f"impedance {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"impedance {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
