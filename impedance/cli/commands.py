"""The commands of ``impedance``: each a function of the parsed arguments
that returns the exit status, importing what it needs when it runs."""

from __future__ import annotations

import argparse
import sys
import tomllib
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ..errors import ScenarioError, SimulationError
from ..resources import bundled_scenarios
from .options import PAPER_RUNS
from .outputs import draw_offscreen, outputs_failed, run_one, warn_saturated

__all__ = [
    "cmd_compare",
    "cmd_export",
    "cmd_list",
    "cmd_paper",
    "cmd_run",
    "cmd_show",
    "cmd_sweep",
    "cmd_view",
]


def _parse_overrides(items: Sequence[str]) -> dict[str, object]:
    from ..scenario.scenario import parse_value

    overrides: dict[str, object] = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise ScenarioError(f"--set expects key=value (e.g. gains.Q_a=2.0), got {item!r}")
        overrides[key.strip()] = parse_value(value.strip())
    return overrides


def _scenario(args: argparse.Namespace) -> Any:
    """The command's scenario with its ``--set`` overrides."""
    from ..scenario.scenario import load_scenario

    scenario = load_scenario(args.scenario)
    if getattr(args, "set", None):
        scenario = scenario.with_overrides(_parse_overrides(args.set))
    return scenario


def cmd_list(args: argparse.Namespace) -> int:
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


def cmd_show(args: argparse.Namespace) -> int:
    from ..scenario.toml_text import scenario_toml

    sys.stdout.write(scenario_toml(_scenario(args)))
    return 0


def cmd_run(args: argparse.Namespace) -> int:
    from ..results.storage import check_save_target
    from ..results.tables import metrics_table

    scenario = _scenario(args)
    out = Path(args.out) if args.out else Path("out") / scenario.name
    check_save_target(out, overwrite=args.force)
    result, metrics = run_one(
        scenario, out, force=args.force, html=args.html, csv=args.csv, figures=args.figures
    )
    warn_saturated({scenario.name: result})
    print(metrics_table({scenario.name: metrics}))
    print(f"\nwritten to {out}")
    return 0


def cmd_paper(args: argparse.Namespace) -> int:
    from ..io import atomic_write_text, remove_stale_temps
    from ..plotting.paper import paper_figures
    from ..results.storage import check_save_target
    from ..results.tables import metrics_table
    from ..scenario.scenario import load_scenario

    draw_offscreen()
    out = Path(args.out)
    for name, _ in PAPER_RUNS:
        check_save_target(out / name, overwrite=args.force)
    remove_stale_temps(out)
    rows = {}
    for name, numbers in PAPER_RUNS:
        result, metrics = run_one(
            load_scenario(name),
            out / name,
            force=args.force,
            html=True,
            figures=(),
            command="paper",
        )
        if args.figures:
            try:
                paper_figures(result, out, numbers, name=name, formats=args.figures)
            except BaseException as exc:
                outputs_failed(result, out / name, exc, "paper")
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


def cmd_export(args: argparse.Namespace) -> int:
    from ..results.result import SimulationResult

    result = SimulationResult.load(args.result)
    path = Path(args.csv) if args.csv else Path(args.result) / "result.csv"
    print(f"CSV written to {result.to_csv(path)}")
    return 0


def cmd_compare(args: argparse.Namespace) -> int:
    from ..studies.comparison import compare

    draw_offscreen()
    scenario = _scenario(args)
    out = Path(args.out) if args.out else Path("out") / "compare" / scenario.name
    controllers = args.controllers.split(",") if args.controllers is not None else None
    comparison = compare(scenario, controllers, out, overwrite=args.force, formats=args.figures)
    warn_saturated(comparison.results)
    print(comparison.table)
    figures = " and overlay figures" if args.figures else ""
    print(f"\nresults, metrics.md, metrics.csv{figures} written to {out}")
    if comparison.failed:
        stopped = "; ".join(f"{name}: {why}" for name, why in comparison.failed.items())
        raise SimulationError(f"some runs stopped early (kept, marked incomplete): {stopped}")
    return 0


def cmd_sweep(args: argparse.Namespace) -> int:
    from ..studies.sweeps import (
        check_executor,
        check_sweep_folder,
        describe_executor,
        parse_grid,
        plan_sweep,
        progress_line,
        run_sweep,
    )

    draw_offscreen()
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
        formats=args.figures,
    )
    print(
        f"sweep: {result.ran} ran, {result.skipped} skipped, {result.failed} incomplete; "
        f"{result.wall_time_s:.1f} s ({result.throughput:.1f} runs/min)",
        file=sys.stderr,
    )
    for path in result.paths:
        print(path)
    return 0


def cmd_view(args: argparse.Namespace) -> int:
    from ..viewer import play_live, write_html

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
