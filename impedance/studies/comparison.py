"""Several controllers on one scenario, side by side (``impedance compare``).

:func:`compare` runs the scenario once per controller kind (the scenario's
``controller.kind`` replaced, everything else unchanged), and with an output
folder writes::

    DIR/<controller>/result.npz, meta.json   every run (SimulationResult.save)
    DIR/metrics.md, DIR/metrics.csv          one row per controller (COMPARE_COLUMNS)
    DIR/overlay_<kind>.png                   the runs overlaid (OVERLAY_KINDS), in ``formats``

The numbers are the runs' :class:`~impedance.results.metrics.Metrics`, with
the normal-force error along the scenario's constraint normal
(``controller.force_tracking.normal``, in the sign convention of ``f``, eq. 5).
"""

from __future__ import annotations

import difflib
import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .._validate import as_path
from ..errors import ScenarioError, SimulationError
from ..io import atomic_write_text, remove_stale_temps
from ..plotting.lazy_overlays import LazyOverlays
from ..plotting.overlay import OVERLAY_KINDS
from ..plotting.save import check_formats, save_figure
from ..results.metrics import Metrics
from ..results.result import SimulationResult
from ..results.storage import RESULT_FILE, check_save_target
from ..results.tables import COMPARE_COLUMNS, metrics_table, write_csv
from ..scenario.controllers import controller_kinds
from ..scenario.run import simulate
from ..scenario.scenario import Scenario, load_scenario

if TYPE_CHECKING:  # pragma: no cover - matplotlib is imported only to draw
    from matplotlib.figure import Figure

__all__ = ["Comparison", "check_controllers", "compare"]


def check_controllers(names: Iterable[str]) -> tuple[str, ...]:
    """``names`` (an iterable of names, or one comma-separated string) as a tuple, or
    :class:`ScenarioError` for an empty list, a repeated name or one that is not
    a controller kind (listing the known ones)."""
    known = controller_kinds()
    if isinstance(names, str):
        names = names.split(",")
    if not isinstance(names, Iterable):
        raise ScenarioError(
            f"controllers: expected a list of names from {', '.join(known)}, got "
            f"{type(names).__name__}"
        )
    names = tuple(str(n).strip() for n in names)
    if not names or any(not n for n in names):
        raise ScenarioError(f"controllers: expected a list of names from {', '.join(known)}")
    for name in names:
        if name not in known:
            near = difflib.get_close_matches(name, known, n=1)
            hint = f"did you mean {near[0]!r}? " if near else ""
            raise ScenarioError(
                f"unknown controller {name!r}; {hint}known controllers: {', '.join(known)}"
            )
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise ScenarioError(f"controllers: {', '.join(repeated)} given more than once")
    return names


@dataclass(frozen=True, eq=False)
class Comparison:
    """The outcome of :func:`compare`, by controller name in the order given."""

    results: dict[str, SimulationResult]
    """Every run (incomplete when it stopped early)."""
    metrics: dict[str, Metrics]
    """Every run's metrics (the normal-force error along the constraint normal)."""
    table: str
    """The Markdown table of the metrics (:data:`COMPARE_COLUMNS`)."""
    figures: Mapping[str, Figure]
    """The runs overlaid (:func:`~impedance.plotting.overlay.overlay_figures`'
    kinds and figures), each drawn when first read
    (:class:`~impedance.plotting.lazy_overlays.LazyOverlays`); empty for
    ``formats=()``."""
    paths: tuple[Path, ...] = ()
    """Files written (empty without an output folder)."""

    @property
    def failed(self) -> dict[str, str]:
        """Controllers whose run stopped early, with the reason."""
        return {name: m.message for name, m in self.metrics.items() if not m.complete}


def compare(
    scenario: Scenario | str | os.PathLike[str] | Mapping[str, Any],
    controllers: Sequence[str] | None = None,
    out: str | os.PathLike[str] | None = None,
    *,
    overwrite: bool = False,
    formats: Sequence[str] = ("png",),
) -> Comparison:
    """Run ``scenario`` once per controller kind (default: every registered
    kind but the ablations, which run when named) and compare the runs.

    A run that stops early (:class:`SimulationError` with a partial result)
    is kept, marked incomplete, and the others still run. With ``out`` the
    files of the module docstring are written; ``overwrite`` replaces earlier
    results there (else :class:`~impedance.errors.OutputError`, raised before
    any run). The overlays are drawn in ``formats`` (``("png", "svg")`` for
    both; ``()`` draws none, and :attr:`Comparison.figures` is empty); in
    memory (no ``out``) each is drawn when first read.
    """
    default = controller_kinds(ablations=False)
    names = check_controllers(default if controllers is None else controllers)
    formats = check_formats(formats, "compare") if formats else ()
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    # Every run's scenario and output folder is checked before the first run:
    # a scenario one controller cannot use, or a refusal to overwrite, should
    # not cost the other simulations.
    runs = {name: scenario.with_overrides({"controller.kind": name}) for name in names}
    if out is not None:
        out = as_path(out, "compare: out")
        for name in names:
            check_save_target(out / name, overwrite=overwrite)
        remove_stale_temps(out)  # left in the folder by a save that was killed
    results: dict[str, SimulationResult] = {}
    paths: list[Path] = []
    for name, run in runs.items():
        try:
            result = simulate(run)
        except SimulationError as exc:
            if exc.result is None:
                raise
            result = exc.result
        results[name] = result
        if out is not None:
            paths.append(result.save(Path(out) / name, overwrite=overwrite) / RESULT_FILE)
    normal = scenario.constraint_normal()
    metrics = {name: result.metrics(normal=normal) for name, result in results.items()}
    table = metrics_table(metrics, COMPARE_COLUMNS, label="controller")
    figures = LazyOverlays(results, normal, OVERLAY_KINDS if formats else ())
    if out is not None:
        out = Path(out)
        paths.append(atomic_write_text(out / "metrics.md", table + "\n"))
        rows = [{"controller": name, **m.row()} for name, m in metrics.items()]
        paths.append(write_csv(out / "metrics.csv", rows))
        for kind, figure in figures.items():
            paths.extend(save_figure(figure, out / f"overlay_{kind}", formats))
    return Comparison(results, metrics, table, figures, tuple(paths))
