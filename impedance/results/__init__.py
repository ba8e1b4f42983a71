"""The record of a run: the result container, its files, and the one summary
system (metrics and tables) every table of the package is made from."""

from .. import _exports
from .diagnostics import Diagnostics as Diagnostics
from .fields import FIELDS as FIELDS
from .metrics import DEFAULT_WINDOW as DEFAULT_WINDOW
from .metrics import SETTLING_TOLERANCE as SETTLING_TOLERANCE
from .metrics import Metrics as Metrics
from .metrics import compute_metrics as compute_metrics
from .result import SimulationResult as SimulationResult
from .saturation import SaturationRecord as SaturationRecord
from .saturation import saturation_of as saturation_of
from .storage import FORMAT_VERSION as FORMAT_VERSION
from .storage import check_save_target as check_save_target
from .tables import COLUMNS as COLUMNS
from .tables import COMPARE_COLUMNS as COMPARE_COLUMNS
from .tables import RUN_COLUMNS as RUN_COLUMNS
from .tables import Column as Column
from .tables import metrics_table as metrics_table
from .tables import render_markdown as render_markdown
from .tables import rows_table as rows_table
from .tables import write_csv as write_csv

_exports.define_all(globals())
