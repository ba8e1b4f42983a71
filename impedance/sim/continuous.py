"""Continuous mode: the controller is part of the ODE right-hand side, which
:func:`scipy.integrate.solve_ivp` integrates over the whole horizon, stopping
at a singularity (a terminal event on cond(J))."""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from .closed_loop import ClosedLoop
from .integration import Integration
from .options import IMPLICIT_METHODS

__all__ = ["run_continuous"]


def run_continuous(loop: ClosedLoop, y0: np.ndarray) -> Integration:
    """Integrate ``loop.rhs`` from ``y0`` over the horizon, sampled on the result grid."""
    opts = loop.p.options
    grid = opts.sample_times()

    def event(t: float, y: np.ndarray) -> float:
        return loop.singularity_event(t, y)

    event.terminal = True  # type: ignore[attr-defined]
    event.direction = -1  # type: ignore[attr-defined]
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
        events=event,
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
        t_event = float(sol.t_events[0][0])
        failure = (
            f"the arm reached a singularity at t = {t_event:.6g} s (cond(J) > "
            f"{loop.p.plant.max_condition:.3g})"
        )
    elif sol.status != 0:
        cause = f" ({loop.errors[0]})" if loop.errors else ""
        failure = f"the solver failed: {sol.message}{cause}"
    Y = sol.y.T
    if len(Y):  # the known initial state, not its interpolant (LSODA's differs by rounding)
        Y[0] = y0
    return Integration(sol.t, Y, None, stats, failure)
