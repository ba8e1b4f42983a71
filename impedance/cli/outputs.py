"""What ``impedance run`` and ``impedance paper`` write after a run: the
result, its figures, the CSV and the player, in an order that never leaves a
folder that loads as a complete result of a command that failed."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ..errors import SimulationError
from .options import FIGURE_FORMATS, FIGURE_NAMES

__all__ = ["draw_figures", "draw_offscreen", "figure_formats", "outputs_failed", "run_one"]


def draw_offscreen() -> None:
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


def outputs_failed(result: Any, out: Path, exc: BaseException, command: str) -> None:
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


def draw_figures(result: Any, out: Path, formats: tuple[str, ...]) -> None:
    """Every figure that applies to ``result``, in ``formats``, into ``out``."""
    from ..plotting.figures import FIGURE_KINDS, applicable_kinds
    from ..plotting.save import save_figure

    draw_offscreen()
    for kind in applicable_kinds(result):
        save_figure(FIGURE_KINDS[kind](result), out / kind, formats)


def run_one(
    scenario: Any,
    out: Path,
    *,
    force: bool,
    html: bool,
    csv: bool = False,
    figures: tuple[str, ...] = ("png",),
    command: str = "run",
) -> tuple[Any, Any]:
    """Simulate, then write the result, its figures (``figures``: formats;
    ``()`` for none) and with ``csv`` / ``html`` the CSV and the player.
    Returns the result and its metrics (computed before anything is written: a
    run whose metrics cannot be computed leaves no result that reads as
    complete). ``command`` names the command in a failure's message."""
    from ..results.storage import check_save_target
    from ..scenario.run import simulate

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
            from ..viewer import write_html

            write_html(result, out / "playback.html")
        if figures:
            draw_figures(result, out, figures)
    except BaseException as exc:
        outputs_failed(result, out, exc, command)
        raise
    return result, metrics


def warn_saturated(results: Mapping[str, Any]) -> None:
    """One warning line on standard error per run that saturated an actuator or
    exceeded a velocity limit (:meth:`SaturationRecord.warning
    <impedance.results.saturation.SaturationRecord.warning>`)."""
    from ..results.saturation import saturation_of

    for name, result in results.items():
        record = saturation_of(result)
        line = None if record is None else record.warning(name)
        if line is not None:
            print(line, file=sys.stderr)
