"""The plant over one hold of the sampled mode: ``[q, dq]`` from ``t_k`` to
``t_k + T`` under a held torque, on Pinocchio (:class:`PinocchioPlant`).

Three integrators (``simulation.hold``):

* ``"rk4"`` (the default): the classical fourth-order Runge-Kutta method with
  a fixed step ``h = T / hold_steps``. The torque is constant over the hold
  and the plant smooth, so the method keeps its order: on the paper's run at
  1 kHz with one step per hold its tip differs from the adaptive solver's by
  9e-13 m (tested to 1e-9 m), against the 1.9e-5 m by which the hold itself
  (and the controller's Euler step) moves the run away from the continuous
  mode. The first stage reuses the control instant's kinematics and force.
* ``"heun"``: Heun's method (the explicit trapezoidal rule, second order) with
  the same fixed step, each step closed by the derivative at the state it
  reaches, "first same as last": that derivative is the next step's first
  stage, gives the stiffness estimate below, and at the end of the hold its
  kinematics and contact force are the next control instant's (one
  kinematics pass serves plant and controller). Two plant derivatives per
  step, against RK4's three plus the control instant's kinematics, so a run
  takes less time than with RK4, except under stiff friction (it divides more
  holds; timings on the documentation's benchmark page). Its
  error is second order: the paper's tip moves by 3.4e-7 m from the adaptive hold's (tested
  to 1e-6 m), still 50 times under the hold's own 1.9e-5 m (against the
  continuous mode it is 1.86e-5 m); on the stiff contacts the force differs
  by 15 mN of 50-100 N (RK4: 0.1 mN). For sweeps; RK4 for reference numbers.
* ``"adaptive"``: :func:`scipy.integrate.solve_ivp`'s ``simulation.method``
  (RK45 by default) at ``rtol``, ``atol`` on every hold, restarted at each
  control instant: what the sampled mode did before, and several times
  slower than either fixed step on the paper's run (the benchmark page).

A fixed step must not step over what it cannot resolve; two guards hand a
hold to a finer step or to the error-controlled solver:

* **contact switches.** A unilateral contact's force has a kink (and, with
  damping, a jump) where the contact begins or ends; a fixed step over it
  would lose its order and smear the switch over the step. A fixed-step hold
  integrates in the contact state of the hold's start, on that state's smooth
  branch, and checks the contact's gap after every step; when the gap crosses
  zero, or comes within one step's change of it (a contact could begin and end
  inside the step), it drops the hold and integrates it again with the
  event-locating solver (:func:`impedance.sim.events.integrate`), which finds
  the switch to rounding. Only those few holds (6 of the 10 000 of
  ``sims/approach_press_slide.toml``: around the touch-down and the lift-off)
  cost the adaptive price; ``stats["located_holds"]`` counts them.
* **stiffness.** Three derivatives of a step estimate its ``h |λ|`` along the
  stage direction, ``2 |k3 - k2| / |k2 - k1|``: for RK4 ``k3 - k2 =
  f(y + h/2 k2) - f(y + h/2 k1) ≈ (h/2) J_f (k2 - k1)``, the stiffness test of
  Hairer's codes; for Heun, with ``k3`` the derivative at the step's end, the
  end state minus the Euler predictor is ``(h/2)(k2 - k1)``, the same
  relation; both at no extra evaluation, and in the same units top and bottom
  (the ratio of two derivative differences). Above the method's limit
  (:data:`STIFFNESS_LIMIT` for RK4, :data:`HEUN_LIMIT` for Heun, where each
  method's local error is about 1e-7 and 2e-5 of the state's change) the
  hold is taken again with as many more steps as the estimate asks for (the
  next hold starts from there, and halves back when the stretch is over), up
  to :data:`MAX_FIXED_STEPS`, past which the adaptive solver takes it
  (``stats["stiff_holds"]`` counts those). The paper's run never needs it
  (its largest ``h |λ|`` is 0.035); a regularised Coulomb friction (6000 N s/m
  on the tip while sliding on ``approach_press_slide``, ``h |λ| ≈ 2`` at 1 ms)
  does: RK4 divides 1 900 of its holds and hands 1 820 to the adaptive
  solver, and the run stays cheaper than the adaptive hold at its accuracy
  (tip 1e-8 m, force 0.3 mN). ``stats["refined_holds"]`` counts the holds
  that took more steps.

The vector arithmetic of the stages is compiled (:mod:`impedance.sim.stages`).
A fixed-step pass that a guard refuses says why with a :class:`Guard` (no
:class:`Hold` is built for it); a hold that fails says why with a
:class:`HoldFailure` beside the user's message.
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

from .._validate import all_finite
from .closed_loop import ClosedLoop, PlantSample
from .events import NonFiniteDerivativeError, finite_rhs, integrate
from .hold_result import Guard, Hold, HoldBudgetError, HoldFailure, Rejected, budgeted
from .stages import axpy, rk4_step, stiffness_estimate, trapezoid

__all__ = ["HOLD_METHODS", "Guard", "Hold", "HoldFailure", "PinocchioPlant", "hold_failure"]

HOLD_METHODS = ("heun", "rk4", "adaptive")
"""``simulation.hold`` values (module docstring)."""
STIFFNESS_LIMIT = 0.1
"""The largest ``h |λ|`` a fixed RK4 step takes, ``λ`` the plant's fastest rate
along the step as its stages estimate it (module docstring): above it the hold
is taken again with twice the steps. RK4's error per step is ``(h |λ|)^5 / 120``
of the state's change: 8e-8 at the limit."""
HEUN_LIMIT = 0.05
"""The largest ``h |λ|`` a fixed Heun step takes (module docstring). Heun's
error per step is about ``(h |λ|)^3 / 6`` of the state's change: 2e-5 at the
limit, which the paper's run (0.035 at most) stays under."""
MAX_FIXED_STEPS = 8
"""The most fixed steps per hold; a hold that would need more goes to the
error-controlled solver, which is then the cheaper one: through a stiff
stretch RK45 at the default tolerances takes about 14 derivatives a hold,
RK4 with 8 steps 24 and its retries. With 64 as the limit the Panda's
``panda_approach_press_slide`` in sampled mode took several times the
adaptive hold's time; with 8 it takes about as long (the benchmark page)."""
MAX_HOLD_STEPS = 10_000
"""The most steps the event-locating solver may take over one hold: beyond
them the contact is too stiff to integrate (a run fails instead of hanging)."""


MAX_HOLD_EVALUATIONS = 6 * MAX_HOLD_STEPS
"""The most plant derivatives the error-controlled solver may take over one
hold of a bilateral contact (``MAX_HOLD_STEPS`` steps of RK45's six): beyond
them the plant is too stiff to integrate at the control period (huge gains or
initial estimates), and the run fails instead of running for hours."""


_NONE: tuple[tuple[float, bool], ...] = ()
"""A fixed-step hold's contact events: none (it refuses a hold with a switch)."""


class PinocchioPlant:
    """The package's own plant (eq. 1 on the plant's :class:`RobotModel`, the
    contact and disturbance of the problem) under a held torque: what the
    sampled driver (:func:`impedance.sim.sampled.run_sampled`) advances."""

    engine = "pinocchio"

    def __init__(self, loop: ClosedLoop) -> None:
        opts = loop.p.options
        self.loop = loop
        self._method = opts.hold
        self._steps = opts.hold_steps
        self._solver = opts.solver()
        self._rtol, self._atol = opts.rtol, opts.atol
        self._current = self._steps
        """The fixed steps the next hold starts with (more through a stiff stretch)."""
        self._unchecked = (loop.plant_derivative, loop.sample)
        """The fixed-step passes' plant derivative and end-of-hold sample (:meth:`_stages`)."""
        self._fixed = (
            (self._heun, HEUN_LIMIT) if self._method == "heun" else (self._rk4, STIFFNESS_LIMIT)
        )
        """The fixed-step method of ``simulation.hold`` and its stiffness limit."""

    def describe(self) -> dict[str, object]:
        """The integrator's settings, for the run's statistics."""
        if self._method != "adaptive":
            return {"hold": self._method, "hold_steps": self._steps}
        return {"hold": "adaptive", "method": self._solver, "rtol": self._rtol, "atol": self._atol}

    def advance(
        self,
        t: float,
        y: np.ndarray,
        tau: np.ndarray,
        T: float,
        touching: bool,
        start: PlantSample | None = None,
    ) -> Hold:
        """``[q, dq]`` from ``(t, y)`` over ``T`` [s] under ``tau`` [N m], in contact
        state ``touching``. ``start`` is the plant's :class:`PlantSample` at ``(t,
        y)`` when the caller has it, on the hold's branch (a bilateral contact's
        physical force): the first stage's Jacobian and force."""
        if self._method == "adaptive":
            return self._adaptive(t, y, tau, T, touching)
        branch = touching if self.loop.unilateral else None
        fixed, limit = self._fixed
        steps = self._current
        hold = fixed(t, y, tau, T, steps, branch, start)
        if steps == self._steps and type(hold) is Hold:
            return hold  # the common case: one pass at the scenario's step
        nfev = hold.nfev
        # a finer step where it must
        while isinstance(hold, Rejected) and hold.guard is Guard.STIFF:
            ratio = hold.stiffness / limit  # > 1: the step's h |λ| over the limit
            needed = steps * 2 ** max(1, int(np.ceil(np.log2(ratio))))
            if needed > MAX_FIXED_STEPS:
                break  # the error-controlled solver, below
            steps = needed
            hold = fixed(t, y, tau, T, steps, branch, start)
            nfev += hold.nfev
        if isinstance(hold, Hold) and steps > self._steps and hold.stiffness < limit / 4:
            steps //= 2  # the stiff stretch is over: try a longer step on the next hold
        self._current = steps
        if isinstance(hold, Hold):
            return hold._replace(nfev=nfev, refined=steps > self._steps)
        if hold.guard is Guard.NON_FINITE:  # NaN or overflow: the checked right-hand side says why
            fixed(t, y, tau, T, steps, branch, None, checked=True)
            failed = np.full_like(y, np.nan)
            reason = HoldFailure.NON_FINITE
            return Hold(failed, bool(branch), [], nfev, "non-finite state", reason=reason)
        # too stiff for a fixed step, or a contact switch near: the error-controlled solver
        solved = self._adaptive(t, y, tau, T, touching, nfev)
        return solved._replace(stiff=hold.guard is Guard.STIFF, located=hold.guard is Guard.SWITCH)

    def _heun(self, t, y, tau, T, steps, branch, start, *, checked=False) -> Hold | Rejected:
        """``steps`` Heun steps over the hold (the explicit trapezoidal rule),
        each closed by the derivative at its end state (first-same-as-last: the
        next step's first stage, and at the hold's end the next control
        instant's :class:`PlantSample`). Refused as in :meth:`_rk4`, with
        :data:`HEUN_LIMIT`; the stiffness estimate from the step's three
        derivatives."""
        loop = self.loop
        derivative, sampler = self._stages(tau, branch, checked)
        h = T / steps
        half = 0.5 * h
        stiffness = 0.0
        g_old = loop.gap(t, y) if branch is not None else 0.0
        k1 = derivative(t, y, tau, branch, start)
        nfev = 1 if start is None else 0
        sample = None
        for i in range(steps):
            ts = t + (i + 1) * h
            k2 = derivative(ts, axpy(y, h, k1), tau, branch)
            y = trapezoid(y, half, k1, k2)
            if i == steps - 1:
                sample = sampler(ts, y, branch)
                k3 = derivative(ts, y, tau, branch, sample)
            else:
                k3 = derivative(ts, y, tau, branch)
            nfev += 2
            # h |λ| from the step's derivatives: y_end - (y + h k1) = (h/2)(k2 - k1), so
            # k3 - k2 ≈ (h/2) Jf (k2 - k1), the estimate of the RK4 hold
            estimate = stiffness_estimate(k1, k2, k3, 2.0)
            if not estimate <= stiffness:  # larger, or NaN: a derivative is not finite
                if estimate != estimate:
                    return Rejected(Guard.NON_FINITE, stiffness, nfev)
                stiffness = estimate
                if stiffness > HEUN_LIMIT:
                    return Rejected(Guard.STIFF, stiffness, nfev)
            if branch is not None:
                g_new = loop.gap(ts, y)
                if _switch_near(g_old, g_new, branch):
                    return Rejected(_switch_guard(g_new, y), stiffness, nfev)
                g_old = g_new
            k1 = k3
        if not all_finite(y):
            return Rejected(Guard.NON_FINITE, stiffness, nfev)
        return Hold(y, bool(branch), _NONE, nfev, None, False, False, False, stiffness, sample)

    def _rk4(self, t, y, tau, T, steps, branch, start, *, checked=False) -> Hold | Rejected:
        """``steps`` classical RK4 steps over the hold. Refused
        (:class:`Rejected`) with :attr:`Guard.STIFF` where a step's stiffness
        estimate exceeds :data:`STIFFNESS_LIMIT`, for a unilateral contact with
        :attr:`Guard.SWITCH` where the gap contradicts ``branch`` or comes near
        zero after a step (module docstring), and with :attr:`Guard.NON_FINITE`
        where a derivative or the state reached is not finite. ``checked``:
        through :meth:`ClosedLoop.plant_rhs`, which records why a force is not
        finite (the failure message)."""
        loop = self.loop
        derivative = self._stages(tau, branch, checked)[0]
        h = T / steps
        half = 0.5 * h
        stiffness = 0.0
        g_old = loop.gap(t, y) if branch is not None else 0.0
        k1 = derivative(t, y, tau, branch, start)
        nfev = 1 if start is None else 0
        for i in range(steps):
            ts = t + i * h
            if i > 0:
                k1 = derivative(ts, y, tau, branch)
                nfev += 1
            k2 = derivative(ts + half, axpy(y, half, k1), tau, branch)
            k3 = derivative(ts + half, axpy(y, half, k2), tau, branch)
            # h |λ| along the stages: k3 - k2 = f(y + h/2 k2) - f(y + h/2 k1) ≈ (h/2) Jf (k2 - k1)
            estimate = stiffness_estimate(k1, k2, k3, 2.0)
            if not estimate <= stiffness:  # larger, or NaN: a derivative is not finite
                if estimate != estimate:
                    return Rejected(Guard.NON_FINITE, stiffness, nfev + 2)
                stiffness = estimate
                if stiffness > STIFFNESS_LIMIT:
                    return Rejected(Guard.STIFF, stiffness, nfev + 2)
            k4 = derivative(ts + h, axpy(y, h, k3), tau, branch)
            y = rk4_step(y, h, k1, k2, k3, k4)
            nfev += 3
            if branch is not None:
                g_new = loop.gap(ts + h, y)
                if _switch_near(g_old, g_new, branch):
                    return Rejected(_switch_guard(g_new, y), stiffness, nfev)
                g_old = g_new
        if not all_finite(y):
            return Rejected(Guard.NON_FINITE, stiffness, nfev)
        return Hold(y, bool(branch), _NONE, nfev, None, False, False, False, stiffness)

    def _stages(self, tau: np.ndarray, branch: bool | None, checked: bool) -> tuple[Any, Any]:
        """The fixed-step passes' plant derivative and end-of-hold sample
        (:meth:`ClosedLoop.plant_derivative`, :meth:`ClosedLoop.sample`):
        unchecked (the hot path), or with ``checked`` through
        :meth:`ClosedLoop.plant_rhs`, which records why a force is not finite
        (and gives no sample)."""
        if not checked:
            return self._unchecked
        rhs = self.loop.plant_rhs(tau, branch)

        def derivative(t, y, tau, branch, at=None):
            return rhs(t, y)

        def sampler(t, y, branch):
            return None

        return derivative, sampler

    def _adaptive(self, t, y, tau, T, touching, nfev: int = 0) -> Hold:
        """The hold by ``solve_ivp``'s method (the event-locating solver for a
        unilateral contact), error-controlled at ``rtol``, ``atol``; ``nfev``
        derivatives spent on it before (refused fixed-step passes)."""
        loop = self.loop
        if loop.unilateral:
            run = integrate(
                functools.partial(loop.plant_rhs, tau),
                loop.gap,
                t,
                y,
                t + T,
                touching,
                method=self._solver,
                rtol=self._rtol,
                atol=self._atol,
                first_step=T,
                max_steps=MAX_HOLD_STEPS,
                check_finite=True,
            )
            return _solved(run.y_end, run.state, run.switches, nfev + run.nfev, run.failure)
        try:
            sol = solve_ivp(
                budgeted(finite_rhs(loop.plant_rhs(tau)), MAX_HOLD_EVALUATIONS),
                (t, t + T),
                y,
                method=self._solver,
                rtol=self._rtol,
                atol=self._atol,
                first_step=(t + T) - t,  # the hold: no initial-step search (error-controlled)
            )
        except (NonFiniteDerivativeError, HoldBudgetError) as exc:
            failed = np.full_like(y, np.nan)
            return Hold(failed, False, [], nfev, str(exc), reason=HoldFailure.SOLVER)
        failure = None if sol.status == 0 else str(sol.message)
        return _solved(sol.y[:, -1], False, [], nfev + int(sol.nfev), failure)

    def measure(self, t: float, y: np.ndarray) -> np.ndarray:
        """The contact force [N] on the tip at ``(t, y)``: what an ideal sensor reads.
        Raises the contact model's :class:`~impedance.errors.ImpedanceError`."""
        n = self.loop.n
        return self.loop.contact(t, y[:n], y[n:])[1]


def _solved(y_end, touching, switches, nfev, failure: str | None) -> Hold:
    """The error-controlled solver's hold: its failure (the solver's message), or a
    non-finite end state's."""
    if failure is not None:
        return Hold(y_end, touching, switches, nfev, failure, reason=HoldFailure.SOLVER)
    if not np.isfinite(y_end).all():
        reason = HoldFailure.NON_FINITE
        return Hold(y_end, touching, switches, nfev, "non-finite state", reason=reason)
    return Hold(y_end, touching, switches, nfev, None)


def _switch_near(g_old: float, g_new: float, touching: bool) -> bool:
    """After a fixed step from gap ``g_old`` to ``g_new`` [m] on the ``touching``
    branch: the gap contradicts the branch, comes within one step's change of
    zero (a contact could begin and end inside the step), or is not finite."""
    wrong = g_new > 0.0 if touching else g_new < 0.0
    near = min(abs(g_old), abs(g_new)) <= abs(g_new - g_old)
    return wrong or near or not np.isfinite(g_new)


def _switch_guard(g_new: float, y: np.ndarray) -> Guard:
    """A switch near, or (a gap or state that is not finite) a failing hold."""
    return Guard.SWITCH if np.isfinite(g_new) and all_finite(y) else Guard.NON_FINITE


def hold_failure(loop: ClosedLoop, t_k: float, message: str) -> str:
    """Why the plant's integration over the hold from ``t_k`` [s] failed."""
    if loop.force_failure is not None:
        return loop.force_failure
    return f"the solver failed at t = {t_k:.6g} s: {message}"
