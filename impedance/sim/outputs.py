"""A run's outputs, reconstructed from its sampled states: every field of the
result, with the controller's quantities recomputed by the controller itself
from what it measured."""

from __future__ import annotations

import time

import numpy as np

from ..control.output import Kinematics
from ..environment.sensor import Reading
from ..results.result import SimulationResult
from ..results.saturation import SATURATION_DIAGNOSTICS, saturation_record
from ..signals import SignalSpec
from .actuators import saturate
from .closed_loop import ClosedLoop
from .integration import ContactTrace, Integration

__all__ = ["LIMIT_DIAGNOSTICS", "assemble"]

LIMIT_DIAGNOSTICS = {
    "tau_requested": SignalSpec("N m", "the law's torque before the limits", "joint"),
    "limited": SignalSpec("", "a torque limit acted on the joint (1) or not (0)", "joint"),
}
"""What a sampled run with ``[limits]`` records beside the law's diagnostics; its
``tau`` is the torque the plant got (after the limits)."""


def assemble(loop: ClosedLoop, run: Integration, start: float) -> SimulationResult:
    """The result of ``run``: the plant's signals from its states, the
    controller's torques and diagnostics recomputed from what it measured
    (``run.measured``, the sensor's readings in sampled mode; the true state
    and force otherwise). ``stats["wall_time_s"]`` is the time since ``start``
    (checks, integration and outputs)."""
    p = loop.p
    t, Y = run.t, run.Y
    q, dq, xc = loop.split(Y)
    N, m = len(t), p.plant.task_dim
    plant_kinematics = Kinematics(*p.plant.kinematics_batch(q, dq))
    r, dr = plant_kinematics.r, plant_kinematics.dr
    f = p.contact.force(t, r, dr) if run.force is None else run.force
    ref = p.desired.evaluate(t)
    measured = Reading(q, dq, f) if run.measured is None else run.measured
    # The controller's too when it measures the true state of the same robot (an
    # ideal sensor's readings are the states, bit for bit): computed once.
    shared = p.plant.same_robot(p.controller.model) and (
        run.measured is None or (np.array_equal(measured.q, q) and np.array_equal(measured.dq, dq))
    )
    kinematics = (
        plant_kinematics if shared else p.controller.kinematics_batch(measured.q, measured.dq)
    )
    tau, law = p.controller.compute_batch(*measured, ref, xc, kinematics)
    specs = dict(p.controller.diagnostic_specs)
    recorded = p.controller.diagnostics(law)
    if run.torque is not None:  # the torque limits acted: the plant got the limited torque
        tau = run.torque.tau
        recorded["tau_requested"] = run.torque.requested
        recorded["limited"] = run.torque.limited.astype(float)
        specs.update(LIMIT_DIAGNOSTICS)
    # the torque map's own (cond(J), damping, orientation error), where they apply
    recorded.update(p.controller.task_diagnostics(kinematics, measured.f, xc))
    stats = dict(run.stats)
    effort, velocity = loop.effort, p.plant.velocity_limit
    if effort is not None or velocity is not None:
        if effort is not None and np.any(over := np.abs(tau) > effort):  # what the joints got
            recorded["tau_commanded"], recorded["saturated"] = tau, over.astype(float)
            specs.update(SATURATION_DIAGNOSTICS)
            tau = saturate(tau, effort)
        count = run.saturation
        stats["saturation"] = saturation_record(
            t,
            recorded.get("tau_commanded", tau),
            effort,
            dq,
            velocity,
            p.plant.joint_names,
            counts=None if count is None else (count.instants, count.saturated, count.first),
            on_saturation=p.actuators.on_saturation,
        ).as_dict()
    diagnostics = {name: (values, specs[name]) for name, values in recorded.items()}
    stats["wall_time_s"] = time.perf_counter() - start
    return SimulationResult(
        t=t,
        q=q,
        dq=dq,
        tau=tau,
        r=r,
        dr=dr,
        r_d=ref.p,
        dr_d=ref.v,
        r_e=p.contact.rest_position(t),
        f=f,
        f_d=np.broadcast_to(p.f_d, (N, m)).copy(),
        f_dist=p.disturbance.force(t),
        e=ref.p - r,
        de=ref.v - dr,
        diagnostics=diagnostics,
        controller=p.controller.name,
        controller_parameters={**p.controller.parameters(), **p.controller.task_parameters()},
        controller_state=xc,
        robot=p.plant.spec,
        environment=p.contact.as_dict(),
        scenario=p.scenario,
        stats=stats,
        complete=run.failure is None,
        message=run.failure or "",
        contact_state=None if run.contact is None else run.contact.touching,
        contact_intervals=None if run.contact is None else intervals(run.contact, t),
    )


def intervals(trace: ContactTrace, t: np.ndarray) -> np.ndarray:
    """The contact intervals ``[start, end]`` [s] of a run, (K, 2), from its events:
    one per stretch of contact; a run that starts in contact starts its first one
    at ``t[0]``, one that ends in contact ends its last one at ``t[-1]`` (its
    last sample). A contact that begins and ends at the same instant (a graze)
    is an interval of length zero."""
    out: list[list[float]] = []
    start = float(t[0]) if trace.initial and len(t) else None
    for when, state in trace.switches:
        if state and start is None:
            start = float(when)
        elif not state and start is not None:
            out.append([start, float(when)])
            start = None
    if start is not None and len(t):
        out.append([start, float(t[-1])])
    return np.array(out, dtype=float).reshape(-1, 2)
