"""Parameter sweeps: many runs of one scenario, in parallel, resumable (``impedance sweep``).

A sweep is a base scenario, a grid ``{dotted key: values}`` (keys as in
:meth:`~impedance.scenario.scenario.Scenario.with_overrides`) and optionally a number of
seeds ``N``. Its runs are every combination of the grid's values (the first
key varying slowest), each repeated with the seeds ``0 ... N-1`` when ``N`` is
given. :func:`plan_sweep` checks every run's scenario before any work.

**What the seed controls.** ``sensor.seed`` (the force-sensor noise,
:mod:`impedance.environment.sensor`) always, and ``disturbance.seed`` when the run's
``disturbance.kind`` is ``"band_limited"``. Nothing else in a run is random:
a run is a deterministic function of its scenario, so the same run gives the
same numbers on any worker (tested for 1 and 2 processes and Dask).

**Runs and resuming.** A run's id is the first 12 hex digits of the SHA-256
of the canonical JSON of its full scenario (validated, defaults filled, grid
values and seed applied), so equal runs share an id however their values were
spelled, and editing the base scenario changes every id. When a run finishes,
its record (id, grid values, seed, :meth:`~impedance.results.metrics.Metrics.row`,
wall time) is written atomically to ``DIR/runs/<id>.json``; a rerun skips every
id that already has a file, so an interrupted sweep loses only the runs that
were in flight. The worker processes only compute; the parent writes. A
folder holds one sweep: a different sweep into it is refused unless
``overwrite`` (``--force``) clears it first.

The modules, in the order a sweep goes through them: :mod:`.grid` (the
command line's ``--grid``), :mod:`.plan` (runs and ids), :mod:`.runs` (one
run and its record), :mod:`.executors` (processes, Dask), :mod:`.progress`,
:mod:`.summary` (figures) and :mod:`.runner` (the folder and its tables).
"""

from ... import _exports
from .executors import EXECUTORS as EXECUTORS
from .executors import check_executor as check_executor
from .executors import describe_executor as describe_executor
from .grid import parse_grid as parse_grid
from .plan import SEEDED_KEYS as SEEDED_KEYS
from .plan import SweepPlan as SweepPlan
from .plan import plan_sweep as plan_sweep
from .plan import run_id as run_id
from .progress import SweepProgress as SweepProgress
from .progress import progress_line as progress_line
from .runner import SWEEP_FORMAT as SWEEP_FORMAT
from .runner import SweepResult as SweepResult
from .runner import check_sweep_folder as check_sweep_folder
from .runner import clear_sweep_folder as clear_sweep_folder
from .runner import run_sweep as run_sweep
from .runner import sweep as sweep
from .runs import RunRecord as RunRecord
from .runs import RunTask as RunTask
from .runs import execute as execute
from .summary import summary_figures as summary_figures

_exports.define_all(globals())
