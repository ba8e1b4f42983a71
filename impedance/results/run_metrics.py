"""A run's one summary, :class:`~impedance.results.metrics.Metrics`, from its
record: :func:`run_metrics` (what :meth:`SimulationResult.metrics
<impedance.results.result.SimulationResult.metrics>` returns).

It puts together the tracking metrics (:func:`~impedance.results.metrics.compute_metrics`),
the actuators' saturation cell (:func:`~impedance.results.saturation.saturation_cell`)
and, for a run on a unilateral surface, the contact metrics
(:func:`~impedance.results.contact_metrics.compute_contact_metrics`) in the
surface's frame (the result's ``contact_frame()``). On a unilateral surface a
controller without a desired force (the adaptive law: ``regulates_force``
false) has no force error: its ``f_d − f`` numbers are nan (``n/a`` in the
tables), as its normal-force errors are.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from .._validate import readonly
from .contact_metrics import compute_contact_metrics, regulates_force
from .metrics import SETTLING_TOLERANCE, Metrics, compute_metrics
from .saturation import saturation_cell

__all__ = ["run_metrics"]


def run_metrics(
    run: Any,
    window: tuple[float, float] | None = None,
    *,
    settling_tolerance: float = SETTLING_TOLERANCE,
    normal: Any = None,
) -> Metrics:
    """The :class:`~impedance.results.metrics.Metrics` of ``run``, a
    :class:`~impedance.results.result.SimulationResult` (its signals, contact
    record, ``environment`` and controller parameters); ``window``,
    ``settling_tolerance`` [m] and ``normal`` as
    :meth:`~impedance.results.result.SimulationResult.metrics` documents them."""
    frame = run.contact_frame() if run.contact_state is not None else None
    regulates = regulates_force(run.controller_parameters)
    if frame is not None:  # a surface: its normal-force error in its frame, or none
        normal = frame.normal if regulates else None
    base = compute_metrics(
        run.t,
        run.e,
        run.f,
        run.f_d,
        run.tau,
        window=window,
        settling_tolerance=settling_tolerance,
        normal=normal,
        complete=run.complete,
        message=run.message,
    )
    base = dataclasses.replace(base, saturated_run=saturation_cell(run))
    if frame is None:
        return base
    if not regulates:  # no f_d to err from: ‖f_d − f‖ would be ‖f‖ under another name
        base = dataclasses.replace(
            base,
            force_error_max_window=readonly(np.full(run.task_dim, math.nan)),
            force_error_norm_max_window=math.nan,
            force_error_norm_max_run=math.nan,
        )
    curved = run.environment.get("kind") == "surface"
    contact = compute_contact_metrics(
        run.t,
        run.r,
        run.r_e,
        run.f,
        run.f_d if regulates else None,
        frame.normal if curved else run.environment["normal"],
        run.contact_state,
        run.contact_intervals,
        penetration=frame.penetration if curved else None,
        r_d=run.r_d if curved else None,
        tool_axis=run.diagnostics.get("tool_axis"),
    )
    return dataclasses.replace(base, contact=contact)
