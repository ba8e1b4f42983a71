"""The ``impedance`` command's parser and entry point."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from .._version import __version__
from ..errors import ImpedanceError, OutputExistsError
from . import commands
from .options import EXECUTOR_CHOICES
from .outputs import figure_formats

__all__ = ["build_parser", "main"]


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
    p.set_defaults(func=commands.cmd_list)

    p = sub.add_parser(
        "show",
        help="print a scenario with every key resolved (defaults filled, units as comments) "
        "as TOML, to start a new one from",
    )
    p.add_argument("scenario", help="bundled scenario name or TOML path")
    _add_set(p, "override a scenario key first, e.g. --set gains.Q_a=2.0 (repeatable)")
    p.set_defaults(func=commands.cmd_show)

    p = sub.add_parser("run", help="simulate one scenario and write its result and figures")
    p.add_argument("scenario", help="bundled scenario name or TOML path")
    p.add_argument("--out", help="output folder (default out/<scenario name>)")
    _add_set(p, "override a scenario key, e.g. --set gains.Q_a=2.0 (repeatable)")
    p.add_argument("--force", action="store_true", help="overwrite an existing result")
    p.add_argument("--html", action="store_true", help="also write playback.html (meshcat)")
    p.add_argument("--csv", action="store_true", help="also write result.csv (every signal)")
    _add_figures(p)
    p.set_defaults(func=commands.cmd_run)

    p = sub.add_parser("paper", help="reproduce the paper's Figures 2-7 and print the metrics")
    p.add_argument("--out", default="out/paper", help="output folder (default out/paper)")
    p.add_argument("--force", action="store_true", help="overwrite existing results")
    _add_figures(p)
    p.set_defaults(func=commands.cmd_paper)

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
    p.set_defaults(func=commands.cmd_view)

    p = sub.add_parser("export", help="write a saved result's signals as CSV")
    p.add_argument("result", help="a result folder (holding result.npz and meta.json)")
    p.add_argument("--csv", metavar="FILE", help="CSV file (default RESULT_DIR/result.csv)")
    p.set_defaults(func=commands.cmd_export)

    p = sub.add_parser("compare", help="run several controllers on one scenario and compare them")
    p.add_argument("scenario", help="bundled scenario name or TOML path")
    p.add_argument(
        "--controllers",
        default=None,
        metavar="KIND,KIND,...",
        help="comma-separated controller kinds: adaptive, classical, force-tracking, and the "
        "adaptive law's ablations adaptive-frozen (A_hat, B_hat, c_hat held at their initial "
        "values) and adaptive-c-only (only c_hat adapts) (default: every registered kind but "
        "the ablations)",
    )
    p.add_argument("--out", help="output folder (default out/compare/<scenario name>)")
    _add_set(
        p, "override a scenario key for every run, e.g. --set simulation.horizon=5 (repeatable)"
    )
    p.add_argument("--force", action="store_true", help="overwrite existing results")
    _add_figures(p)
    p.set_defaults(func=commands.cmd_compare)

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
    _add_figures(p)
    p.set_defaults(func=commands.cmd_sweep)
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
    except (MemoryError, RecursionError) as exc:
        # The bounds (impedance/bounds.py) refuse what they can foresee; what
        # they cannot is still one line, not a traceback.
        what = "out of memory" if isinstance(exc, MemoryError) else "input nested too deeply"
        print(
            f"impedance {args.command}: error: {what} ({type(exc).__name__}); "
            "see docs/errors.md for the bounds the package enforces",
            file=sys.stderr,
        )
        return 2
    except KeyboardInterrupt:
        print(f"impedance {args.command}: interrupted", file=sys.stderr)
        return 130
