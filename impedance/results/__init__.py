"""The record of a run: the result container, its files, and the one summary
system (metrics and tables) every table of the package is made from."""

from .diagnostics import Diagnostics
from .fields import FIELDS
from .metrics import DEFAULT_WINDOW, SETTLING_TOLERANCE, Metrics, compute_metrics
from .result import SimulationResult
from .storage import FORMAT_VERSION, check_save_target
from .tables import (
    COLUMNS,
    COMPARE_COLUMNS,
    RUN_COLUMNS,
    Column,
    metrics_table,
    render_markdown,
    rows_table,
    write_csv,
)

__all__ = [
    "COLUMNS",
    "COMPARE_COLUMNS",
    "DEFAULT_WINDOW",
    "FIELDS",
    "FORMAT_VERSION",
    "RUN_COLUMNS",
    "SETTLING_TOLERANCE",
    "Column",
    "Diagnostics",
    "Metrics",
    "SimulationResult",
    "check_save_target",
    "compute_metrics",
    "metrics_table",
    "render_markdown",
    "rows_table",
    "write_csv",
]
