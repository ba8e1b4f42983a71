"""A sweep's progress: what is reported after every run, and a one-line bar."""

from __future__ import annotations

import math
import sys
from collections.abc import Callable
from typing import NamedTuple, TextIO

__all__ = ["SweepProgress", "progress_line"]


class SweepProgress(NamedTuple):
    """Reported after every finished run."""

    done: int
    """Runs with a record, skipped ones included."""
    total: int
    skipped: int
    """Runs found finished at the start."""
    ran: int
    """Runs finished by this call."""
    failed: int
    """Runs of this call that did not complete (stopped early or could not start)."""
    elapsed_s: float
    """Wall time since the start of this call [s]."""


def progress_line(stream: TextIO = sys.stderr) -> Callable[[SweepProgress], None]:
    """A ``progress`` callback drawing a one-line bar on ``stream``: redrawn in
    place on a terminal, one line per run otherwise."""
    tty = stream.isatty()

    def show(p: SweepProgress) -> None:
        width = 24
        filled = round(width * p.done / p.total)
        rate = p.ran / p.elapsed_s if p.elapsed_s > 0 else 0.0
        eta = (p.total - p.done) / rate if rate > 0 else math.nan
        eta_text = "--" if math.isnan(eta) else f"{int(eta) // 60}m{int(eta) % 60:02d}s"
        line = (
            f"[{'#' * filled}{'.' * (width - filled)}] {p.done}/{p.total} runs, "
            f"{p.failed} incomplete, {60 * rate:.1f} runs/min, ETA {eta_text}"
        )
        stream.write(f"\r{line}" + ("\n" if p.done == p.total else "") if tty else line + "\n")
        stream.flush()

    return show
