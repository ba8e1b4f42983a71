"""Continuous mode: the controller is part of the ODE right-hand side, which
:func:`scipy.integrate.solve_ivp` integrates over the whole horizon, stopping
at a singularity (a terminal event on cond(J)) when the law inverts ``J``
undamped. With the controller's damped inverse on there is no such event: the
damped law handles a singular ``J`` and the plant needs none inverted
(:attr:`ClosedLoop.stops_at_singularity`).

With a unilateral contact the run is integrated piecewise between contact
events (:func:`impedance.sim.events.integrate`, same method and tolerances),
so that the contact force's kinks fall on step boundaries.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from .closed_loop import ClosedLoop
from .events import integrate
from .integration import ContactTrace, Integration
from .options import IMPLICIT_METHODS

__all__ = ["run_continuous"]


def run_continuous(loop: ClosedLoop, y0: np.ndarray) -> Integration:
    """Integrate ``loop.rhs`` from ``y0`` over the horizon, sampled on the result grid."""
    if loop.unilateral:
        return _run_with_events(loop, y0)
    opts = loop.p.options
    grid = opts.sample_times()

    def event(t: float, y: np.ndarray) -> float:
        return loop.singularity_event(t, y)

    event.terminal = True  # type: ignore[attr-defined]
    event.direction = -1  # type: ignore[attr-defined]
    events = event if loop.stops_at_singularity else None
    method = opts.solver()
    implicit = {"jac": loop.jacobian} if method in IMPLICIT_METHODS else {}
    sol = solve_ivp(
        loop.rhs,
        (0.0, grid[-1]),
        y0,
        method=method,
        t_eval=grid,
        rtol=opts.rtol,
        atol=opts.atol,
        events=events,
        **implicit,
    )
    stats = {
        "mode": "continuous",
        "method": method,
        "rtol": opts.rtol,
        "atol": opts.atol,
        "nfev": int(sol.nfev),
        "njev": int(sol.njev),
        "nlu": int(sol.nlu),
        "status": int(sol.status),
        "solver_message": str(sol.message),
    }
    failure = None
    if sol.status == 1:
        loop.singular_at = float(sol.t_events[0][0])
        failure = _singular(loop, loop.singular_at)
    elif sol.status != 0:
        failure = loop.failure_reason(str(sol.message))
    Y = sol.y.T
    if len(Y):  # the known initial state, not its interpolant (LSODA's differs by rounding)
        Y[0] = y0
    return Integration(sol.t, Y, None, stats, failure)


def _singular(loop: ClosedLoop, t: float) -> str:
    """Why an undamped run stopped at ``t`` [s], and what to do."""
    return (
        f"the arm reached a singularity at t = {t:.6g} s (cond(J) > the controller's "
        f"max_condition {loop.p.controller.max_condition:.3g}), where the undamped law "
        "cannot invert J: "
        "damp the inverse ([controller.singularity] threshold, max_damping) or keep "
        "the reference away from the singularity"
    )


def _run_with_events(loop: ClosedLoop, y0: np.ndarray) -> Integration:
    """The continuous run of a unilateral contact: piecewise between contact events."""
    opts = loop.p.options
    grid = opts.sample_times()
    method = opts.solver()
    touching0 = loop.gap(0.0, y0) < 0.0
    run = integrate(
        lambda touching: lambda t, y: loop.rhs(t, y, touching),
        loop.gap,
        0.0,
        y0,
        float(grid[-1]),
        touching0,
        method=method,
        rtol=opts.rtol,
        atol=opts.atol,
        t_eval=grid[1:],
        jac=(lambda touching: lambda t, y: loop.jacobian(t, y, touching))
        if method in IMPLICIT_METHODS
        else None,
        stop=loop.singularity_event if loop.stops_at_singularity else None,
    )
    failure = None
    if run.stopped is not None:
        loop.singular_at = float(run.stopped)
        failure = _singular(loop, run.stopped)
    elif run.failure is not None:
        failure = loop.failure_reason(run.failure)
    stats = {
        "mode": "continuous",
        "method": method,
        "rtol": opts.rtol,
        "atol": opts.atol,
        "nfev": run.nfev,
        "njev": run.njev,
        "nlu": run.nlu,
        "status": 0 if failure is None else -1,
        "solver_message": failure or "ok",
        "contact_events": len(run.switches),
    }
    t = np.concatenate(([0.0], run.t))
    Y = np.vstack([y0[None, :], *(row[None, :] for row in run.y)])
    switches = np.array([(ts, float(state)) for ts, state in run.switches]).reshape(-1, 2)
    touching = np.array([touching0, *run.touching], dtype=bool)
    trace = ContactTrace(touching, switches, bool(touching0))
    return Integration(t, Y, None, stats, failure, trace)
