"""What the discrete-time controller API takes and gives: :class:`Measurement`,
:class:`StepState`, :class:`Command`, the torque limits and the input checks.

A digital controller running at a period ``dt`` (1 ms for a 1 kHz loop) does,
at each control instant ``t_k``::

    measure (q_k, dq_k, f_k); evaluate the reference (r_d, dr_d, ddr_d)(t_k)
    tau_k  = the law's torque (Section 4)                 held over [t_k, t_k + dt]
    x_k+1  = x_k + dt * dx_c(t_k)                         forward Euler
    tau_k  = clip(tau_k, tau_k-1 ± rate dt), then clip(., ±tau_max)   (the limits)

:meth:`TaskSpaceController.step <impedance.control.controller.TaskSpaceController.step>`
is that, and the sampled-data simulation (:mod:`impedance.sim.sampled`) calls
the same code (``_step``) at every control instant. Forward Euler is what a
digital implementation of the integrals of eqs. (8), (21)-(23) does; its
error against the continuous law is ``O(dt)`` (1.9e-5 m of tip position on
the paper's run at 1 kHz, README "The controller in a real loop").

Everything here is a value: a :class:`StepState` is never mutated, each step
returns the next one.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from .._validate import as_integer, as_number, as_vector, quote, readonly
from ..bounds import MAX_JOINTS
from ..errors import InvalidInputError
from ..model.trajectory import TrajectoryPoint

__all__ = [
    "Command",
    "Measurement",
    "StepState",
    "TorqueLimits",
    "as_limits",
    "as_measurement",
    "as_reference",
    "as_step_state",
    "checked_vector",
]


class Measurement(NamedTuple):
    """What the controller measures at one control instant."""

    q: np.ndarray
    """Joint positions [rad], (n,)."""
    dq: np.ndarray
    """Joint velocities [rad/s], (n,)."""
    f: np.ndarray
    """Contact force [N]: on the tip by the environment, world task axes, (m,);
    with a :class:`~impedance.control.force_sensor.ForceSensor` on the
    controller, the sensor's own reading (3,) or wrench (6,) in its frame."""


class StepState(NamedTuple):
    """The controller's state between two steps (a value: never mutated)."""

    x: np.ndarray
    """The law's flat state ``x_c`` (the simulator's ``y[2n:]``), (state_size,)."""
    t: float
    """The time [s] of the next step (a trajectory given as the reference is
    evaluated there): ``t_0`` after :meth:`reset`, then ``t_k + dt``."""
    tau: np.ndarray | None = None
    """The torque commanded at the previous step [N m] (what the rate limit
    starts from); ``None`` before the first step (no rate limit on it)."""


class Command(NamedTuple):
    """One control step: the torque to hold, the next state, what the law computed."""

    tau: np.ndarray
    """Joint torque to apply [N m], (n,), after the limits."""
    state: StepState
    """The state for the next step (``x + dt dx_c``, ``t + dt``, this ``tau``)."""
    law: Any
    """The law's output (:class:`~impedance.control.output.LawOutput`): ``u0``,
    ``e``, ``de``, ``dstate`` and the controller's diagnostics."""
    tau_requested: np.ndarray
    """The law's torque before the limits [N m], (n,) (``tau`` without limits)."""
    limited: np.ndarray
    """Per joint, whether a limit changed the torque (saturation or rate), (n,) bool."""

    @property
    def dstate(self) -> np.ndarray:
        """The state derivative the step integrated, (state_size,)."""
        return self.law.dstate


@dataclass(frozen=True, eq=False)
class TorqueLimits:
    """Per-joint torque saturation and torque-rate limits, applied in
    :meth:`~impedance.control.controller.TaskSpaceController.step` (and so in
    the sampled simulation): first the rate, then the saturation::

        tau = clip(tau_law, tau_prev - rate dt, tau_prev + rate dt)   (not on the first step)
        tau = clip(tau, -torque, torque)

    ``torque`` [N m] and ``torque_rate`` [N m/s] are a number (every joint)
    or one per joint; ``inf`` leaves a joint unlimited; ``None`` leaves that
    limit out. Franka's torque-rate limit, 1 N m per 1 ms cycle, is
    ``torque_rate = 1000``. The adaptive law is not told when a limit acts (no
    anti-windup): its integrals keep adapting to the error the limit causes.
    """

    dim: int
    """Number of joints n."""
    torque: Any = None
    """``|tau_i| <= torque_i`` [N m], (n,) (stored as a vector, ``inf``: unlimited)."""
    torque_rate: Any = None
    """``|tau_i(t_k) - tau_i(t_k-1)| <= torque_rate_i dt`` [N m/s], (n,)."""

    def __post_init__(self) -> None:
        as_integer(self.dim, "TorqueLimits.dim (joints)", low=1, high=MAX_JOINTS)
        for name, unit in (("torque", "[N m]"), ("torque_rate", "[N m/s]")):
            value = getattr(self, name)
            if value is None:
                object.__setattr__(self, name, None)
                continue
            where = f"limits.{name} {unit}"
            shape = np.shape(_real(value, where))
            if shape not in ((), (self.dim,)):
                raise InvalidInputError(
                    f"{where}: one number for every joint or one per joint ({self.dim}), "
                    f"got shape {shape}"
                )
            values = np.broadcast_to(np.asarray(value, dtype=float), (self.dim,))
            if np.any(np.isnan(values)) or np.any(values <= 0.0):
                raise InvalidInputError(
                    f"{where}: must be > 0 (inf: unlimited), got {np.asarray(value).tolist()}"
                )
            object.__setattr__(self, name, readonly(values.copy()))

    @property
    def active(self) -> bool:
        """Whether any limit is set."""
        return self.torque is not None or self.torque_rate is not None

    def apply(
        self, tau: np.ndarray, previous: np.ndarray | None, dt: float
    ) -> tuple[np.ndarray, np.ndarray]:
        """The limited torque and, per joint, whether a limit changed it (class docstring)."""
        out = tau
        if self.torque_rate is not None and previous is not None:
            step = self.torque_rate * dt
            out = np.clip(out, previous - step, previous + step)
        if self.torque is not None:
            out = np.clip(out, -self.torque, self.torque)
        return out, out != tau

    def as_dict(self) -> dict[str, Any]:
        return {
            "torque": None if self.torque is None else self.torque.tolist(),
            "torque_rate": None if self.torque_rate is None else self.torque_rate.tolist(),
        }


def as_limits(limits: Any, n: int) -> TorqueLimits | None:
    """``limits`` checked as a controller's option: :class:`TorqueLimits` of ``n``
    joints or ``None``; ``None`` too when no limit is set (nothing to apply)."""
    if limits is not None and (not isinstance(limits, TorqueLimits) or limits.dim != n):
        raise InvalidInputError(
            f"limits must be TorqueLimits of {n} joints (or None), got {limits!r}"
        )
    return limits if limits is not None and limits.active else None


def _real(value: Any, where: str) -> Any:
    try:
        kind = np.asarray(value).dtype.kind if not isinstance(value, bool) else "b"
    except (TypeError, ValueError):  # ragged
        kind = "O"
    if kind not in "iuf":
        raise InvalidInputError(
            f"{where}: expected a number or one number per joint, got {quote(value)}"
        )
    return value


# ---------------------------------------------------------------------- input checks
def checked_vector(value: Any, size: int, name: str) -> np.ndarray:
    """``value`` as a finite float vector of length ``size``, or
    :class:`InvalidInputError` naming ``name``. A float64 vector of the right
    shape is checked without a copy (the 1 kHz path); anything else goes
    through :func:`impedance._validate.as_vector` (a new array)."""
    if (
        type(value) is np.ndarray
        and value.dtype == np.float64
        and value.shape == (size,)
        and value.flags.c_contiguous
        and value.flags.writeable
    ):
        if not np.isfinite(value).all():
            raise InvalidInputError(f"{name}: must be finite, got {value.tolist()}")
        return value
    return as_vector(value, size, name)


def as_measurement(measurement: Any, n: int, force_size: int | tuple[int, ...]) -> Measurement:
    """``measurement`` (a :class:`Measurement`, a ``(q, dq, f)`` tuple or any
    object with ``q``, ``dq``, ``f``) checked: ``q`` [rad] and ``dq`` [rad/s]
    of length ``n``, ``f`` [N] of length ``force_size`` (or one of them)."""
    if isinstance(measurement, tuple) and len(measurement) == 3:
        q, dq, f = measurement
    elif all(hasattr(measurement, name) for name in ("q", "dq", "f")):
        q, dq, f = measurement.q, measurement.dq, measurement.f
    else:
        raise InvalidInputError(
            "measurement: expected a Measurement(q, dq, f), a (q, dq, f) tuple or an object "
            f"with q, dq and f, got {type(measurement).__name__}"
        )
    sizes = (force_size,) if isinstance(force_size, int) else force_size
    f_size = next((s for s in sizes if np.shape(f) == (s,)), sizes[0])
    return Measurement(
        checked_vector(q, n, "measurement.q [rad]"),
        checked_vector(dq, n, "measurement.dq [rad/s]"),
        checked_vector(f, f_size, "measurement.f [N]"),
    )


_POINT_NAMES = (("p", "v", "a"), ("position", "velocity", "acceleration"))


def as_reference(reference: Any, dim: int, t: float | None = None) -> TrajectoryPoint:
    """The reference ``(r_d, dr_d, ddr_d)`` [m, m/s, m/s^2] as a checked
    :class:`TrajectoryPoint` of ``dim`` axes, from a ``TrajectoryPoint``, a
    ``(p, v, a)`` tuple, any object with ``p, v, a`` or ``position, velocity,
    acceleration`` arrays, or a trajectory (anything with ``evaluate(t)``,
    evaluated at ``t`` [s])."""
    if isinstance(reference, TrajectoryPoint):
        values = tuple(reference)
    elif hasattr(reference, "evaluate") and not isinstance(reference, tuple):
        if t is None:
            raise InvalidInputError(
                "reference: a trajectory needs a time to be evaluated at; pass its point "
                "(trajectory.evaluate(t)) instead"
            )
        return as_reference(reference.evaluate(float(t)), dim)
    elif isinstance(reference, tuple) and len(reference) == 3:
        values = reference
    else:
        names = next((ns for ns in _POINT_NAMES if all(hasattr(reference, n) for n in ns)), None)
        if names is None:
            raise InvalidInputError(
                "reference: expected a TrajectoryPoint, a (p, v, a) tuple, an object with "
                "position, velocity and acceleration (or p, v, a) arrays, or a trajectory "
                f"with evaluate(t); got {type(reference).__name__}"
            )
        values = tuple(getattr(reference, n) for n in names)
    p, v, a = (
        checked_vector(value, dim, f"reference.{name} [{unit}]")
        for value, name, unit in zip(values, ("p", "v", "a"), ("m", "m/s", "m/s^2"), strict=True)
    )
    return TrajectoryPoint(p, v, a)


def as_step_state(state: Any, size: int, n: int) -> StepState:
    """``state`` checked: a :class:`StepState` with ``x`` of length ``size``,
    a finite ``t`` and ``tau`` ``None`` or of length ``n``."""
    if not isinstance(state, StepState):
        raise InvalidInputError(
            f"state: expected the StepState that controller.reset(...) or the last "
            f"Command.state returned, got {type(state).__name__}"
        )
    x = checked_vector(state.x, size, "state.x (the controller state)")
    t = as_number(state.t, "state.t [s]")
    tau = None if state.tau is None else checked_vector(state.tau, n, "state.tau [N m]")
    if x is state.x and t == state.t and tau is state.tau:
        return state
    return StepState(x, t, tau)
