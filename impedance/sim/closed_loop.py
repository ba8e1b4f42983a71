"""The closed loop's right-hand sides: plant, environment and controller.

The simulated state is ``y = [q, dq, x_c]``: the plant's joint positions
[rad] and velocities [rad/s] and the controller's own state ``x_c``
(for the adaptive law, :class:`~impedance.control.adaptive.state.AdaptiveState`).
The plant is eq. (1) with the contact force and the unmeasured disturbance::

    M(q) ddq + C dq + G = tau + J_t^T (f + f_tilde),   f = contact(t, r, dr)

(``J_t``: the task Jacobian's translation rows; a pose task's angular rows
carry no contact force: the environment pushes on the tool's point.)

evaluated by Pinocchio's ABA on the plant's own :class:`RobotModel` (the
controller may hold a different one), ``tau`` the controller's torque saturated
at the actuators' effort limits (:mod:`impedance.sim.actuators`). The controller
sees ``(q, dq)``, the measured ``f`` and the reference, never ``f_tilde``.

The right-hand side never mutates anything the next call reads: adaptive
solvers evaluate it at trial points that they may reject. For a contact that
switches (a unilateral surface), every right-hand side takes the contact state
``touching`` of the segment being integrated (:mod:`impedance.sim.events`):
the force is then one smooth branch of the contact law; ``None`` is the
physical force, the only one a bilateral contact has.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from ..environment.disturbance import NoDisturbance
from ..errors import ImpedanceError, InvalidInputError
from ..model.terms import singular_values
from .actuators import exceeds, saturate
from .problem import Problem

__all__ = ["FD_STEP", "ClosedLoop", "PlantSample"]

FD_STEP = float(np.sqrt(np.finfo(float).eps))
"""Relative forward-difference step of the Jacobian (about 1.5e-8)."""


class PlantSample(NamedTuple):
    """What the plant hands the controller at one instant (and the next hold's
    first stage): the one record of the state's kinematics and contact force,
    computed once (:meth:`ClosedLoop.sample`)."""

    t: float
    """The time [s] it was computed at (a hold's end: ``t_k + T``)."""
    J: np.ndarray
    """The plant's task Jacobian at ``q`` (m, n)."""
    f: np.ndarray
    """The contact force [N] on the tip, on the branch it was computed for."""
    kinematics: tuple[np.ndarray, ...] | None
    """The controller model's ``kinematics(q, dq)`` when plant and controller are
    one robot (:attr:`ClosedLoop.shared_kinematics`), else ``None`` (the
    controller computes its own)."""


class ClosedLoop:
    """The plant + environment + controller right-hand sides of one problem:
    :meth:`rhs` and :meth:`jacobian` of ``y = [q, dq, x_c]`` in continuous
    mode (usable with any integrator), :meth:`plant_rhs` under a held torque.

    ``errors`` collects, for the failure message only, the package errors met
    at trial points (a trajectory returning NaN, an exactly singular J): the
    right-hand side then returns NaN, and the solver stops with a failure if
    it cannot step around them. Nothing the dynamics reads is ever mutated.
    """

    def __init__(self, problem: Problem) -> None:
        if not isinstance(problem, Problem):
            raise InvalidInputError(
                f"ClosedLoop: expected a Problem (Scenario.build()), got {type(problem).__name__}"
            )
        self.p = problem
        self.n = problem.plant.nq
        self.errors: list[str] = []
        self.force_failure: str | None = None
        """The first non-finite contact force met, when and why (for the failure message)."""
        self.shared_kinematics = problem.plant.same_robot(problem.controller.model)
        """Plant and controller models are identical: one kinematics pass serves both."""
        self._force_rows = slice(0, problem.plant.task_dim) if problem.plant.task.is_pose else None
        """The rows of J the contact force acts on (all of them but for a pose task)."""
        # The right-hand side's callees, bound once (it runs thousands of times a run).
        self._kinematics = problem.controller.model.kinematics
        self._contact_force = problem.contact.force
        self._reference = problem.desired.evaluate
        self._compute = problem.controller._compute  # the unchecked twin (hot path)
        self._position_and_jacobian = problem.plant.position_and_jacobian
        self._aba = problem.plant._aba
        self._disturbance = problem.disturbance.force
        self._disturbed = not isinstance(problem.disturbance, NoDisturbance)
        """Whether the plant feels an unmeasured ``f_tilde`` (the hot paths skip a zero one)."""
        self.unilateral = bool(problem.contact.unilateral)
        """The contact switches: the drivers locate its events (:mod:`.events`)."""
        self.stops_at_singularity = not problem.controller.damping.enabled
        """The law inverts ``J`` undamped, so a run stops where ``J`` becomes singular
        (:meth:`singularity_event`; in sampled mode the controller's step refuses).
        With the controller's damped inverse on (``[controller.singularity]``) the
        law handles a singular ``J`` and nothing else needs it inverted (the plant's
        rigid-body dynamics and contact do not): the run passes through."""
        self._controller_jacobian = problem.controller.model.position_and_jacobian
        self._max_condition = problem.controller.max_condition
        self.singular_at: float | None = None
        """The time [s] a run stopped at a singularity (set by the drivers), else ``None``."""
        self.effort = problem.actuators.effort
        """The plant's effort limits [N m] (:mod:`.actuators`), or ``None``."""

    def applied(self, tau: np.ndarray) -> np.ndarray:
        """The torque [N m] the joints get for the command ``tau``: saturated at
        the effort limits (``tau`` itself when within them)."""
        effort = self.effort
        if effort is not None and exceeds(tau, effort):
            return saturate(tau, effort)
        return tau

    def split(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        n = self.n
        return y[..., :n], y[..., n : 2 * n], y[..., 2 * n :]

    def plant_acceleration(
        self, t: float, q: np.ndarray, dq: np.ndarray, tau: np.ndarray, J, f
    ) -> np.ndarray:
        """Eq. (1) with ``f + f_tilde`` on the tip (ABA; ``f_tilde`` skipped when
        the problem has none)."""
        J_t = J if self._force_rows is None else J[self._force_rows]
        if self._disturbed:
            f = f + self._disturbance(t)
        return self._aba(q, dq, tau + J_t.T @ f)

    def contact(
        self, t: float, q: np.ndarray, dq: np.ndarray, touching: bool | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """Plant tip Jacobian and contact force ``f(t, r, dr)``, e.g. eq. (5)."""
        r, J = self._position_and_jacobian(q)
        J_t = J if self._force_rows is None else J[self._force_rows]
        return J, self._contact_force(t, r, J_t @ dq, touching)

    def _translation(self, J: np.ndarray) -> np.ndarray:
        """The rows of ``J`` the contact acts on (a pose task's translation rows)."""
        return J if self._force_rows is None else J[self._force_rows]

    def gap(self, t: float, y: np.ndarray) -> float:
        """The contact's signed gap [m] at the state ``y`` (negative: the surface pushes)."""
        n = self.n
        q, dq = y[:n], y[n : 2 * n]
        r, J = self.p.plant.position_and_jacobian(q)
        try:
            return float(self.p.contact.gap(t, r, self._translation(J) @ dq))
        except ImpedanceError as exc:
            self._contact_failed(t, exc, y)
            return float("nan")

    def _tip(self, t: float, q: np.ndarray, dq: np.ndarray, touching: bool | None = None):
        """``(controller kinematics or None, plant J, contact f)`` at ``(t, q, dq)``:
        the controller's kinematics when they are the plant's (else it computes its own)."""
        if self.shared_kinematics:
            kinematics = self._kinematics(q, dq)
            f = self._contact_force(t, kinematics[0], kinematics[1], touching)
            return kinematics, kinematics[2], f
        return None, *self.contact(t, q, dq, touching)

    def _bad_force(self, t: float, f: np.ndarray) -> bool:
        """True (and the reason recorded once) when the contact force is not finite."""
        if np.isfinite(f).all():
            return False
        if self.force_failure is None:
            self.force_failure = f"at t = {t:.6g} s {self.force_problem(t, f)}"
        return True

    def _contact_failed(self, t: float, exc: ImpedanceError, y: np.ndarray) -> np.ndarray:
        """Record why the contact model failed at ``t`` (once); NaN for the solver."""
        if self.force_failure is None:
            self.force_failure = f"at t = {t:.6g} s the contact model failed: {exc}"
        return np.full_like(y, np.nan)

    def failure_reason(self, solver_message: str) -> str:
        """Why a run whose solver failed with ``solver_message`` stopped: a
        non-finite contact force if one was met, else the solver's message with
        the first error met at a trial point."""
        if self.force_failure is not None:
            return self.force_failure
        cause = f" ({self.errors[0]})" if self.errors else ""
        return f"the solver failed: {solver_message}{cause}"

    def force_problem(self, t: float, f: np.ndarray) -> str:
        """Why the contact force ``f`` at ``t`` is not finite, for the failure message."""
        rest = np.asarray(self.p.contact.rest_position(t))
        if not np.isfinite(rest).all():
            why = f"the surface's point r_e(t) = {rest.tolist()} m is not finite"
        else:
            why = "the contact law overflowed (check its stiffness, damping and exponent)"
        return f"the contact force became non-finite, f = {np.asarray(f).tolist()} N: {why}"

    def rhs(self, t: float, y: np.ndarray, touching: bool | None = None) -> np.ndarray:
        """Continuous mode: d/dt [q, dq, x_c] (``touching``: the contact branch)."""
        n = self.n
        q, dq, xc = y[:n], y[n : 2 * n], y[2 * n :]
        try:
            kinematics, J, f = self._tip(t, q, dq, touching)
        except ImpedanceError as exc:  # the contact model refused (e.g. its trajectory)
            return self._contact_failed(t, exc, y)
        if self._bad_force(t, f):
            return np.full_like(y, np.nan)
        try:
            out = self._compute(t, q, dq, f, self._reference(t), xc, kinematics)
        except ImpedanceError as exc:
            if not self.errors:
                self.errors.append(f"at t = {t:.6g} s: {exc}")
            return np.full_like(y, np.nan)
        tau, effort = out.tau, self.effort
        if effort is not None and exceeds(tau, effort):  # the actuators saturate
            tau = saturate(tau, effort)
        ddq = self.plant_acceleration(t, q, dq, tau, J, f)
        return np.concatenate((dq, ddq, out.dstate))

    def jacobian(self, t: float, y: np.ndarray, touching: bool | None = None) -> np.ndarray:
        """``d rhs / d y`` by forward differences, for the implicit solvers
        (LSODA's stiff mode, BDF, Radau), which would otherwise difference the
        right-hand side column by column themselves.

        Each plant column (``q``, ``dq``) costs one right-hand side. The
        controller-state columns share everything that does not depend on
        ``x_c`` (kinematics, contact force, reference) and evaluate the
        controller for all of them in one batched call
        (:meth:`TaskSpaceController.compute_states`); the laws here are affine
        in ``x_c``, so those columns are exact up to rounding (a followed
        normal's filter state enters the torque through the target, smoothly:
        a forward difference there).
        """
        n, p = self.n, self.p
        f0 = self.rhs(t, y, touching)
        size = len(y)
        jac = np.empty((size, size))
        for j in range(2 * n):
            h = FD_STEP * max(1.0, abs(y[j]))
            shifted = y.copy()
            shifted[j] += h
            jac[:, j] = (self.rhs(t, shifted, touching) - f0) / h
        q, dq, xc = self.split(y)
        k = len(xc)
        if k == 0:
            return jac
        steps = FD_STEP * np.maximum(1.0, np.abs(xc))
        kinematics, J, f = self._tip(t, q, dq, touching)
        if kinematics is None:
            kinematics = p.controller.model.kinematics(q, dq)

        try:  # errors at trial points: as in rhs (recorded there), NaN for the solver
            tau, law = p.controller.compute_states(
                q, dq, f, self._reference(t), xc + np.diag(steps), kinematics
            )
        except ImpedanceError:
            return np.full((size, size), np.nan)
        ddq = np.array(
            [self.plant_acceleration(t, q, dq, self.applied(tau_i), J, f) for tau_i in tau]
        )
        jac[:n, 2 * n :] = 0.0  # dq/dt = dq
        jac[n : 2 * n, 2 * n :] = (ddq - f0[n : 2 * n]).T / steps
        jac[2 * n :, 2 * n :] = (law.dstate - f0[2 * n :]).T / steps
        return jac

    def sample(self, t: float, y: np.ndarray, touching: bool | None = None) -> PlantSample:
        """The plant's :class:`PlantSample` at ``(t, y = [q, dq])``: its Jacobian and
        contact force on ``touching``'s branch, with the controller's kinematics
        when plant and controller are one robot (one kinematics pass serves both).
        Unchecked (the hot path): raises the contact model's
        :class:`~impedance.errors.ImpedanceError`; a non-finite force propagates."""
        n = self.n
        q, dq = y[:n], y[n : 2 * n]
        if self.shared_kinematics:
            kinematics = self._kinematics(q, dq)
            f = self._contact_force(t, kinematics[0], kinematics[1], touching)
            return PlantSample(t, kinematics[2], f, kinematics)
        return PlantSample(t, *self.contact(t, q, dq, touching), None)

    def plant_derivative(
        self,
        t: float,
        y: np.ndarray,
        tau: np.ndarray,
        touching: bool | None = None,
        at: PlantSample | None = None,
    ) -> np.ndarray:
        """Sampled mode: d/dt [q, dq] under the held torque ``tau`` [N m] (eq. 1 with
        the contact force on ``touching``'s branch), the one plant derivative: every
        hold's stages and, checked, :meth:`plant_rhs`. ``at``: the
        :class:`PlantSample` of ``(t, y)`` on that branch, when the caller has it
        (its ``J`` and ``f``: no kinematics pass). No check: the fixed-step hold
        checks the state it reaches instead (a non-finite force propagates as NaN)."""
        n = self.n
        q, dq = y[:n], y[n:]
        if at is None:
            J, f = self.contact(t, q, dq, touching)
        else:
            J, f = at.J, at.f
        return np.concatenate((dq, self.plant_acceleration(t, q, dq, tau, J, f)))

    def plant_rhs(
        self, tau: np.ndarray, touching: bool | None = None
    ) -> Callable[[float, np.ndarray], np.ndarray]:
        """:meth:`plant_derivative` checked, as a right-hand side ``rhs(t, y)`` for
        a solver (the adaptive hold, the event-locating one): a contact model that
        raises, or a force that is not finite, gives NaN and records why."""
        derivative, n = self.plant_derivative, self.n

        def rhs(t: float, y: np.ndarray) -> np.ndarray:
            try:
                J, f = self.contact(t, y[:n], y[n:], touching)
            except ImpedanceError as exc:
                return self._contact_failed(t, exc, y)
            if self._bad_force(t, f):
                return np.full_like(y, np.nan)
            return derivative(t, y, tau, touching, PlantSample(t, J, f, None))

        return rhs

    def singularity_event(self, t: float, y: np.ndarray) -> float:
        """Crosses zero (downwards) when cond(J) exceeds the controller's
        ``max_condition``: the undamped law's own check (what its ``compute`` and
        ``step`` refuse), on the controller model's ``J`` at the state's ``q``. The
        terminal event of a continuous run whose law is undamped
        (:attr:`stops_at_singularity`; the drivers add it only then)."""
        J = self._controller_jacobian(y[: self.n])[1]
        sigma = singular_values(J)
        return float(sigma[-1] / sigma[0] - 1.0 / self._max_condition)
