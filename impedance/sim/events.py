"""Contact events: integrating a closed loop whose contact force switches.

A unilateral contact's force has kinks (the clamp ``max(0, ·)``) and, for
Kelvin–Voigt with damping, a jump at impact. An integrator stepping over them
loses its order and smears the switch over a step. :func:`integrate` instead
integrates piecewise: between two events the contact state ``touching`` is
fixed and the right-hand side is the smooth branch of that state (the
unclamped law in contact, zero apart); after every step the contact's signed
gap is checked against the state, and where it crosses zero (either way)
the crossing is located on the step's dense output (Brent's method, to
rounding) and the integration restarts there in the other state.

This is what :func:`scipy.integrate.solve_ivp` does with terminal events in
both directions, with three additions it lacks: the restart itself, a check
of interior points of a step whose gap came near zero (so that a contact that
begins and ends inside one step is not missed), and a cap on switches at one
instant (chattering is an error, not a hang). Any
:class:`~scipy.integrate.OdeSolver` method works; output samples are taken on
the dense output, as ``solve_ivp`` takes its ``t_eval``.
"""

from __future__ import annotations

import enum
import itertools
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.integrate import BDF, DOP853, LSODA, RK23, RK45, OdeSolver, Radau
from scipy.optimize import brentq

__all__ = ["MAX_SWITCHES_AT_ONCE", "Hybrid", "NonFiniteDerivativeError", "finite_rhs", "integrate"]

SOLVERS: dict[str, type[OdeSolver]] = {
    "RK45": RK45,
    "RK23": RK23,
    "DOP853": DOP853,
    "Radau": Radau,
    "BDF": BDF,
    "LSODA": LSODA,
}

INTERIOR = (0.25, 0.5, 0.75)
"""Fractions of a step at which the gap is also checked when the step came near
the surface (see :func:`_near`)."""

MAX_SWITCHES_AT_ONCE = 50
"""More switches than this within :data:`_SAME_INSTANT` of each other is chattering."""
_SAME_INSTANT = 1e-12
"""Switches closer than this [s] count as one instant."""

Rhs = Callable[[float, np.ndarray], np.ndarray]


class _Event(enum.Enum):
    """What ended a segment of :func:`integrate` inside a step."""

    SWITCH = enum.auto()
    """The contact's gap crossed to the other state: restart in it."""
    STOP = enum.auto()
    """The terminal ``stop`` event fell through zero: the integration ends."""


@dataclass
class Hybrid:
    """The outcome of :func:`integrate`."""

    t: list[float] = field(default_factory=list)
    """Output times [s] reached."""
    y: list[np.ndarray] = field(default_factory=list)
    """The states at ``t``."""
    touching: list[bool] = field(default_factory=list)
    """The contact state at ``t`` (the state of the segment the sample lies in)."""
    switches: list[tuple[float, bool]] = field(default_factory=list)
    """Every event: its time [s] and the contact state after it."""
    state: bool = False
    """The contact state at the end."""
    t_end: float = 0.0
    """Time reached [s]."""
    y_end: np.ndarray = field(default_factory=lambda: np.zeros(0))
    """State reached."""
    nfev: int = 0
    njev: int = 0
    nlu: int = 0
    stopped: float | None = None
    """Time [s] of the terminal ``stop`` event, if it fired."""
    failure: str | None = None
    """Why the integration failed (solver message), or ``None``."""


def integrate(
    rhs: Callable[[bool], Rhs],
    gap: Callable[[float, np.ndarray], float],
    t0: float,
    y0: np.ndarray,
    t_bound: float,
    touching: bool,
    *,
    method: str,
    rtol: float,
    atol: float,
    t_eval: Sequence[float] | np.ndarray = (),
    jac: Callable[[bool], Any] | None = None,
    first_step: float | None = None,
    stop: Callable[[float, np.ndarray], float] | None = None,
    max_steps: int | None = None,
    check_finite: bool = False,
) -> Hybrid:
    """Integrate from ``(t0, y0)`` in contact state ``touching`` to ``t_bound``.

    ``rhs(touching)`` is the right-hand side of one contact state and
    ``jac(touching)`` its Jacobian (implicit methods); ``gap(t, y)`` the
    contact's signed gap [m] (negative in contact). Output samples are taken
    at ``t_eval`` (increasing, in ``(t0, t_bound]``). ``stop(t, y)`` is a
    terminal event: the integration ends where it falls through zero (the
    arm reaching a singularity). ``first_step`` as in ``solve_ivp``. With
    ``max_steps`` the integration fails after that many steps (a contact too
    stiff to integrate, whose steps shrink towards rounding). With
    ``check_finite`` a non-finite right-hand side ends the integration with a
    failure (SciPy's step-size control would otherwise shrink a NaN step forever).
    """
    out = Hybrid(state=touching, t_end=t0, y_end=np.array(y0, dtype=float))
    grid = np.asarray(t_eval, dtype=float)
    next_sample = int(np.searchsorted(grid, t0, side="right"))
    t, y = t0, out.y_end.copy()
    at_once, last_switch = 0, -np.inf
    cls = SOLVERS[method]
    step = first_step
    taken = 0
    while True:
        options: dict[str, Any] = {"rtol": rtol, "atol": atol}
        if step is not None:
            options["first_step"] = min(step, t_bound - t)
        step = None  # after a switch the solver picks its own first step
        if jac is not None and method in ("Radau", "BDF", "LSODA"):
            options["jac"] = jac(touching)
        fun = rhs(touching)
        try:
            solver = cls(finite_rhs(fun) if check_finite else fun, t, y, t_bound, **options)
        except NonFiniteDerivativeError as exc:
            out.failure = str(exc)
            break
        g_old = gap(t, y)
        s_old = stop(t, y) if stop is not None else None
        event: _Event | None = None
        while solver.status == "running":
            try:
                message = solver.step()
            except NonFiniteDerivativeError as exc:
                out.failure = str(exc)
                break
            if solver.status == "failed":
                out.failure = str(message)
                break
            taken += 1
            if max_steps is not None and taken > max_steps:
                out.failure = (
                    f"more than {max_steps} steps by t = {solver.t:.9g} s (step "
                    f"{solver.t - solver.t_old:.3g} s): the contact is too stiff to integrate"
                )
                break
            t_old, t_new = solver.t_old, solver.t
            g_new = gap(t_new, solver.y)
            if not (np.all(np.isfinite(solver.y)) and np.isfinite(g_new)):
                out.failure = (
                    f"the state or the contact's gap became non-finite at t = {t_new:.6g} s"
                )
                break
            dense = _Dense(solver)
            cut = t_new
            t_switch = _switch(gap, dense, t_old, t_new, g_old, g_new, touching)
            if t_switch is not None:
                cut, event = t_switch, _Event.SWITCH
            if stop is not None:
                s_new = stop(t_new, solver.y)
                if s_old is not None and s_old > 0.0 >= s_new:
                    t_stop = _root(_along(stop, dense()), t_old, t_new)
                    if t_stop <= cut:
                        cut, event = t_stop, _Event.STOP
                s_old = s_new
            stop_at = int(np.searchsorted(grid, cut, side="right"))
            if stop_at > next_sample:
                times = grid[next_sample:stop_at]
                values = dense()(times)
                out.t.extend(times.tolist())
                out.y.extend(values.T)
                out.touching.extend([touching] * len(times))
                next_sample = stop_at
            g_old = g_new
            if event is not None:
                y = dense()(cut)
                t = cut
                break
            t, y = t_new, solver.y
        out.nfev += solver.nfev
        out.njev += solver.njev
        out.nlu += solver.nlu
        out.t_end, out.y_end = t, np.array(y, dtype=float)
        if out.failure is not None or event is None:
            break
        if event is _Event.STOP:
            out.stopped = t
            break
        touching = not touching
        out.switches.append((t, touching))
        at_once = at_once + 1 if t - last_switch <= _SAME_INSTANT else 0
        last_switch = t
        if at_once > MAX_SWITCHES_AT_ONCE:
            out.failure = (
                f"the contact chatters: {at_once} switches at t = {t:.9g} s (the tip grazes "
                "the surface); loosen the tolerance or add damping"
            )
            break
        if t >= t_bound:
            break
    out.state = touching
    return out


class NonFiniteDerivativeError(ArithmeticError):
    """A right-hand side returned a non-finite derivative (see ``check_finite``)."""


def finite_rhs(fun: Rhs) -> Rhs:
    """``fun`` raising :class:`NonFiniteDerivativeError` instead of returning NaN or inf."""

    def checked(t: float, y: np.ndarray) -> np.ndarray:
        out = fun(t, y)
        if not np.isfinite(out).all():
            raise NonFiniteDerivativeError(
                f"the plant's derivative became non-finite at t = {t:.6g} s"
            )
        return out

    return checked


class _Dense:
    """The last step's dense output, built when first asked for."""

    def __init__(self, solver: OdeSolver) -> None:
        self._solver = solver
        self._sol: Any = None

    def __call__(self) -> Any:
        if self._sol is None:
            self._sol = self._solver.dense_output()
        return self._sol


def _along(fun: Callable[[float, np.ndarray], float], sol: Any) -> Callable[[float], float]:
    """``fun(t, sol(t))``: an event function along a step's dense output."""

    def value(t: float) -> float:
        return fun(t, sol(t))

    return value


def _root(fun: Callable[[float], float], a: float, b: float) -> float:
    """The zero of ``fun`` in ``[a, b]`` (a sign change), to rounding."""
    return float(brentq(fun, a, b, xtol=1e-14))


def _wrong_side(value: float, touching: bool) -> bool:
    """The gap's sign contradicts the contact state (zero contradicts neither)."""
    return value > 0.0 if touching else value < 0.0


def _near(g_old: float, g_new: float) -> bool:
    """The gap came within one step's change of zero: a contact (or a loss of
    contact) could have begun and ended inside the step."""
    return min(abs(g_old), abs(g_new)) <= abs(g_new - g_old)


def _switch(gap, dense, t_old, t_new, g_old, g_new, touching) -> float | None:
    """The first time in ``(t_old, t_new]`` at which the gap crosses to the side
    that contradicts ``touching``, or ``None``."""
    points = [(t_old, g_old)]
    if not _wrong_side(g_new, touching) and _near(g_old, g_new):
        sol = dense()
        for s in INTERIOR:
            ts = t_old + s * (t_new - t_old)
            points.append((ts, gap(ts, sol(ts))))
    points.append((t_new, g_new))
    for (ta, ga), (tb, gb) in itertools.pairwise(points):
        if _wrong_side(gb, touching):
            if ga == 0.0 or _wrong_side(ga, touching):  # a segment's start, off by rounding
                return ta
            return _root(_along(gap, dense()), ta, tb)
    return None
