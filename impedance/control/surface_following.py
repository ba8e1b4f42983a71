"""Following a surface: the orientation target from the measured contact force.

A pose task's orientation impedance (:mod:`impedance.control.orientation`)
holds the tool at a constant target ``R_0`` (``[orientation] target_rpy``).
With :class:`SurfaceFollowing` the target turns the tool axis ``a_0 = R_0 ê``
(``ê`` the tool axis in the tool frame, its z axis by default) onto ``-n̂``,
the opposite of the surface normal the controller estimates, by the
shortest rotation, blended in with the measured force::

    f_c = f - g (fᵀ ṙ) ṙ / (‖ṙ‖² + v_s²)   friction removed (slip_speed v_s > 0; else f_c = f)
    n̂   = f_c / ‖f_c‖                        the estimated outward normal
    b   = -n̂,   θ = atan2(‖a_0 × b‖, a_0ᵀ b),   k = (a_0 × b) / ‖a_0 × b‖
    w   = s(min(‖f‖ / f_s, 1)),   s(x) = 35 x⁴ - 84 x⁵ + 70 x⁶ - 20 x⁷
    R_d = exp(w θ k) R_0

**What the controller knows.** Only what it measures: the contact force
``f`` (world axes, on the tip by the environment) and the tip velocity
``ṙ = J q̇``. It never reads the surface's shape or placement: the normal
is the measured force's direction, which is what a real controller with a
wrist sensor has.

**Friction.** The force is not along ``n``: sliding against Coulomb friction
``f = f_n n + f_t`` with ``‖f_t‖ = μ f_n`` tilts ``f/‖f‖`` from ``n`` by
``atan(μ)`` (16.7° at ``μ = 0.3``), away from the direction of motion. With
``slip_speed`` ``v_s > 0`` the component of ``f`` along the tool's velocity
is removed first: friction on a fixed surface is along ``-ṙ`` and ``ṙ`` is
tangent while the tool slides, so ``f_c = f_n n`` up to the fraction
``v_s² / (‖ṙ‖² + v_s²)`` of ``f_t`` that is left (the regularisation, which
keeps ``f_c`` smooth at rest). While the tool moves into or out of the
surface ``ṙ`` has a normal part, and removing ``f`` along it would remove the
normal force itself; ``f`` and ``ṙ`` alone cannot tell the two apart (``n``,
``μ`` and the normal speed are three unknowns in the plane of ``f`` and
``ṙ``), so the gate ``g`` (:func:`tangent_gate`) takes ``ṙ`` as tangent while
it makes more than 53° with ``f`` (``|cos| <= 0.6``: sliding with ``μ <=
0.75``) and removes nothing once it is within 32° of it (``|cos| >= 0.85``:
pressing in, lifting off), where the estimate is ``f/‖f‖``, tilted by the
friction of whatever slip there is. The assumption is a surface at rest (a
moving one drags the friction off ``-ṙ``). ``slip_speed = 0`` uses
``f/‖f‖`` itself.

**Smoothness.** Without the filter (``normal_time_constant`` 0, the
default) the target is a function of the measurement at the same instant: no
filter state, so the continuous mode (ODE) and the sampled mode (each control
step) evaluate the same function and a result recomputes it sample by sample.
It is as smooth as ``f`` and ``ṙ``: the blend ``s`` is the septic of
:mod:`impedance.model.waypoints` (C³, flat at 0 and 1), so the target leaves
``R_0`` smoothly as the force grows from 0 to ``f_s`` and comes back to it as
the force vanishes (out of contact ``f = 0`` and ``R_d = R_0`` exactly: the
fallback). Where ``f`` jumps (a Kelvin–Voigt law at impact jumps to ``D_e
δ̇``) the target jumps by at most the blend of that force. The tool then
turns toward the target through the orientation impedance, a critically
damped rotation (``K_R = ω_R²``, ``D_R = 2 ω_R``): a time constant ``1 /
ω_R`` between the target and the tool. A noisy sensor's force is low-passed
by the sensor model (``[sensor] filter_cutoff``, sampled mode) before the law
and this target see it.

**The normal's filter** (``normal_time_constant`` ``τ`` [s] > 0; scenario key
``orientation.normal_time_constant``). A first-order low-pass of the
friction-compensated force, three states ``z`` [N] (world axes) appended to
the controller's state (:attr:`state_size`; the simulator integrates them
with the plant, the sampled mode and
:meth:`~impedance.control.controller.TaskSpaceController.step` by forward
Euler like the rest of the controller's state)::

    dz/dt = (f_c(f, ṙ) - z) / τ,     z(0) = 0
    n̂ = z / ‖z‖,   w = s(min(‖z‖ / f_s, 1)),   R_d = exp(w θ k) R_0   (θ, k from n̂ as above)

``z`` replaces ``f_c`` in the normal and ``‖f‖`` in the blend weight, so the
target is as smooth as ``z`` (continuous: no step at an impact or a lift-off),
and out of contact (``f = 0``) ``z`` decays as ``e^{-t/τ}``: ``R_d`` returns
to ``R_0`` (the fallback) within a few ``τ``, exactly once ``‖z‖`` is 0.
``z(0) = 0``: the run, or :meth:`~impedance.control.controller.TaskSpaceController.reset`,
starts as if out of contact (the initial state is built from the errors, not
the force); one that starts in contact turns the target in with ``τ``.
**What τ means**: a step of the force reaches ``1 - e^{-1}`` (63 %) of its
new value after ``τ`` (95 % after ``3 τ``); a normal that turns steadily at
``ω_n`` [rad/s] (sliding along a curved surface at speed ``v`` on radius
``ρ``: ``ω_n = v / ρ``) is lagged by ``τ ω_n`` rad, on top of the orientation
impedance's ``(D_R / K_R) ω_n``; a force ripple at ``ω`` is attenuated by
``1 / √(1 + (ω τ)²)``. Forward Euler (the sampled mode) is stable and
monotone only for a control period ``T <= τ``: a smaller ``τ`` is refused
there. ``τ = 0`` is the stateless target above, bit for bit.

**Error it makes.** The target assumes ``ω_d = 0`` (the orientation damping
acts on ``ω``): while the normal turns at a rate ``ω_n`` the tool lags it by
about ``(D_R / K_R) ω_n``. With ``v_s`` set the friction tilt left is
``atan(μ v_s² / (‖ṙ‖² + v_s²))``-sized at the slip speed ``‖ṙ‖``; the
filter adds ``τ ω_n``.

A tool axis opposite to ``-n̂`` (``θ = π``: the tool upside down on the
surface) has no shortest rotation; the target is then ``R_0``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pinocchio as pin

from .._params import Number, check_fields, param
from .._validate import as_vector, readonly
from ..errors import GainsError

__all__ = [
    "NORMAL_COSINE",
    "TANGENT_COSINE",
    "SurfaceFollowing",
    "blend_weight",
    "tangent_gate",
]

_TINY = 1e-12
"""Below this ``‖a_0 × b‖`` (or ``‖f_c‖`` [N]) the rotation is taken as none."""

_Turn = tuple[float, float, float]
"""A rotation vector ``w θ k`` [rad] in Python floats (world axes)."""


def blend_weight(force: Any, force_scale: float) -> Any:
    """``w = s(min(‖f‖ / f_s, 1))``, the septic ``35 x⁴ - 84 x⁵ + 70 x⁶ - 20 x⁷``
    of ``x = force / force_scale`` (``force`` [N] >= 0, scalar or array): 0 at
    no force, 1 from ``f_s`` on, C³ (module docstring)."""
    x = np.minimum(np.asarray(force, dtype=float) / force_scale, 1.0)
    return x**4 * (35.0 + x * (-84.0 + x * (70.0 - 20.0 * x)))


TANGENT_COSINE = 0.6
"""At most this ``|cos|`` between ``f`` and ``ṙ``, the velocity is taken as tangent
(friction removed fully): sliding against ``μ`` gives ``μ / √(1 + μ²)``, 0.29 at 0.3."""
NORMAL_COSINE = 0.85
"""From this ``|cos|`` on (``ṙ`` within 32° of ``f``: the tool moving into or out of
the surface), nothing is removed."""


def tangent_gate(cosine: float) -> float:
    """1 for ``|cos(f, ṙ)| <= TANGENT_COSINE``, 0 from ``NORMAL_COSINE`` on, the
    septic between (C³): how much of ``f`` along ``ṙ`` is taken as friction."""
    x = min(max((NORMAL_COSINE - cosine) / (NORMAL_COSINE - TANGENT_COSINE), 0.0), 1.0)
    return x**4 * (35.0 + x * (-84.0 + x * (70.0 - 20.0 * x)))


@dataclass(frozen=True, eq=False)
class SurfaceFollowing:
    """The orientation target that aligns the tool axis with ``-n̂``, the
    measured force's direction (module docstring). ``force_scale`` ``f_s``
    [N] > 0: the force from which the estimate takes over fully;
    ``slip_speed`` ``v_s`` [m/s] >= 0: the friction removal's regularisation
    (0: none); ``normal_time_constant`` ``τ`` [s] >= 0: the normal's
    first-order filter (0: none, the stateless target); ``tool_axis``: the
    axis in the tool frame, a nonzero 3-vector (normalised)."""

    force_scale: float = param(
        2.0,
        Number(0.0, strict_low=True),
        "follow_surface: |f| from which the measured normal sets the target",
        unit="[N]",
        key="orientation.force_scale",
    )
    slip_speed: float = param(
        0.01,
        Number(0.0),
        "follow_surface: remove f along the tool velocity, weighted |v|^2/(|v|^2+v_s^2); 0 = no",
        unit="[m/s]",
        key="orientation.slip_speed",
    )
    normal_time_constant: float = param(
        0.0,
        Number(0.0),
        "follow_surface: first-order filter of the normal (63 % of a step in this time); 0 = none",
        unit="[s]",
        key="orientation.normal_time_constant",
    )
    tool_axis: Any = (0.0, 0.0, 1.0)
    """The tool axis ``ê`` in the tool (task) frame; it is aligned with ``-n̂``."""
    _kept_axis: tuple[np.ndarray, tuple[float, float, float]] | None = field(
        default=None, init=False, repr=False, compare=False
    )
    """:meth:`_axis`'s scratch: the last ``R_0`` and its tool axis."""

    def __post_init__(self) -> None:
        check_fields(self, error=GainsError)
        axis = as_vector(self.tool_axis, 3, "orientation.tool_axis", error=GainsError)
        length = float(np.linalg.norm(axis))
        if not length > 0.0:
            raise GainsError(f"orientation.tool_axis: must be nonzero, got {axis.tolist()}")
        object.__setattr__(self, "tool_axis", readonly(axis / length))

    def normal(self, f: np.ndarray, dr: np.ndarray) -> np.ndarray:
        """``f_c`` [N] (3,): the measured force ``f`` with its component along the
        tip velocity ``dr`` [m/s] removed (``slip_speed > 0``, while ``dr`` is
        tangent enough: :func:`tangent_gate`), unnormalised."""
        return np.array(self._removed(f.tolist(), dr.tolist()))

    def _removed(self, f: list[float], dr: list[float]) -> list[float]:
        """:meth:`normal` in Python floats (the hot path: 3-vectors)."""
        v_s = self.slip_speed
        v2 = dr[0] * dr[0] + dr[1] * dr[1] + dr[2] * dr[2]
        if v_s > 0.0 and v2 > 0.0:
            fv = f[0] * dr[0] + f[1] * dr[1] + f[2] * dr[2]
            f2 = f[0] * f[0] + f[1] * f[1] + f[2] * f[2]
            gate = tangent_gate(abs(fv) / math.sqrt(f2 * v2)) if f2 > 0.0 else 0.0
            k = gate * fv / (v2 + v_s * v_s)
            return [f[0] - k * dr[0], f[1] - k * dr[1], f[2] - k * dr[2]]
        return list(f)

    def rotation_vector(self, R_0: np.ndarray, f: np.ndarray, dr: np.ndarray) -> np.ndarray:
        """``w θ k`` [rad] (3,), world axes: the rotation that takes the target
        ``R_0`` to the followed one at the measured ``f`` [N], ``dr`` [m/s]
        (the stateless target: the blend of ``‖f‖``, the normal of ``f_c``)."""
        phi = self._stateless(R_0, f, dr)
        return np.zeros(3) if phi is None else np.array(phi)

    def filtered_rotation_vector(self, R_0: np.ndarray, z: np.ndarray) -> np.ndarray:
        """``w θ k`` [rad] (3,) from the filter's state ``z`` [N] (3,): the normal
        ``z / ‖z‖`` and the blend of ``‖z‖`` (module docstring, the normal's filter)."""
        phi = self._filtered(R_0, z)
        return np.zeros(3) if phi is None else np.array(phi)

    def _stateless(self, R_0: np.ndarray, f: np.ndarray, dr: np.ndarray) -> _Turn | None:
        forces = f.tolist()
        size = math.sqrt(forces[0] ** 2 + forces[1] ** 2 + forces[2] ** 2)
        if size == 0.0:
            return None
        return self._rotation(R_0, self._removed(forces, dr.tolist()), size)

    def _filtered(self, R_0: np.ndarray, z: np.ndarray) -> _Turn | None:
        c = z.tolist()
        size = math.sqrt(c[0] ** 2 + c[1] ** 2 + c[2] ** 2)
        if size == 0.0:
            return None
        return self._rotation(R_0, c, size)

    def _rotation(self, R_0: np.ndarray, c: list[float], size: float) -> _Turn | None:
        """``w θ k`` for the force ``c`` [N] whose direction is ``-b`` and the blend's
        force ``size`` [N] > 0, in Python floats (the hot path); ``None`` for no turn."""
        cx, cy, cz = c
        length = math.sqrt(cx * cx + cy * cy + cz * cz)
        if length < _TINY:
            return None
        bx, by, bz = -cx / length, -cy / length, -cz / length
        ax, ay, az = self._axis(R_0)
        kx, ky, kz = ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx
        sin = math.sqrt(kx * kx + ky * ky + kz * kz)
        if sin < _TINY:
            return None
        x = min(size / self.force_scale, 1.0)
        w = x**4 * (35.0 + x * (-84.0 + x * (70.0 - 20.0 * x)))  # blend_weight, in floats
        scale = w * math.atan2(sin, ax * bx + ay * by + az * bz) / sin
        return (scale * kx, scale * ky, scale * kz)

    def _axis(self, R_0: np.ndarray) -> tuple[float, float, float]:
        """The tool axis ``R_0 ê`` (world axes) of the nominal target ``R_0``, kept
        for the last ``R_0`` seen (a task's is constant: one product a run)."""
        kept = self._kept_axis
        if kept is not None and kept[0] is R_0:
            return kept[1]
        ax, ay, az = (R_0 @ self.tool_axis).tolist()
        object.__setattr__(self, "_kept_axis", (R_0, (ax, ay, az)))  # one assignment: thread-safe
        return ax, ay, az

    def target(self, R_0: np.ndarray, f: np.ndarray, dr: np.ndarray) -> np.ndarray:
        """``R_d = exp(w θ k) R_0`` (3, 3) at the measured force ``f`` [N] and tip
        velocity ``dr`` [m/s] (world axes, the task's x, y, z): the stateless
        target (whatever :attr:`normal_time_constant` is). No validation."""
        return _turned(self._stateless(R_0, f, dr), R_0)

    def filtered_target(self, R_0: np.ndarray, z: np.ndarray) -> np.ndarray:
        """``R_d`` (3, 3) from the filter's state ``z`` [N] (3,). No validation."""
        return _turned(self._filtered(R_0, z), R_0)

    def targets(
        self, R_0: np.ndarray, f: np.ndarray, dr: np.ndarray, z: np.ndarray | None = None
    ) -> np.ndarray:
        """The target at every sample of a run (``f``, ``dr``: (N, 3)): (N, 3, 3);
        from the filter's states ``z`` (N, 3) when it has them (:attr:`filtered`)."""
        if z is not None:
            return np.array([self.filtered_target(R_0, z_k) for z_k in z]).reshape(-1, 3, 3)
        return np.array([self.target(R_0, f_k, v_k) for f_k, v_k in zip(f, dr, strict=True)])

    @property
    def filtered(self) -> bool:
        """Whether the normal is filtered (``normal_time_constant > 0``: 3 states)."""
        return self.normal_time_constant > 0.0

    @property
    def state_size(self) -> int:
        """The filter's states: 3 (``z`` [N], world axes) when :attr:`filtered`, else 0."""
        return 3 if self.filtered else 0

    def filter_derivative(self, f: np.ndarray, dr: np.ndarray, z: np.ndarray) -> np.ndarray:
        """``dz/dt = (f_c(f, ṙ) - z) / τ`` [N/s]: ``f`` [N] and ``dr`` [m/s] of one
        sample (3,) with ``z`` (3,) or k states at it (k, 3), or of N samples
        (N, 3) with their ``z`` (N, 3). Needs :attr:`filtered`; no validation."""
        if np.ndim(f) == 1:
            fc = self._removed(f.tolist(), dr.tolist())
            if np.ndim(z) == 1:  # one state (the simulator's hot path): in floats
                tau, (zx, zy, zz) = self.normal_time_constant, z.tolist()
                return np.array(((fc[0] - zx) / tau, (fc[1] - zy) / tau, (fc[2] - zz) / tau))
            c = np.array(fc)
        else:
            rows = zip(f.tolist(), dr.tolist(), strict=True)
            c = np.array([self._removed(f_k, v_k) for f_k, v_k in rows]).reshape(-1, 3)
        return (c - z) / self.normal_time_constant

    def check_period(self, dt: float, name: str = "the control period") -> None:
        """:class:`GainsError` naming ``orientation.normal_time_constant`` when
        the control period ``dt`` [s] (``name``: where it is set) exceeds ``τ > 0``:
        forward Euler of the filter multiplies ``z - f_c`` by ``1 - dt/τ`` per
        step, monotone only for ``dt <= τ`` (unstable past ``2 τ``)."""
        tau = self.normal_time_constant
        if tau > 0.0 and dt > tau:
            raise GainsError(
                f"orientation.normal_time_constant = {tau:g} s is shorter than {name} "
                f"({dt:g} s): the filter's forward-Euler step is monotone only for a period "
                f"<= its time constant; set orientation.normal_time_constant >= {dt:g} s "
                "(or 0: no filter)"
            )

    def as_dict(self) -> dict[str, Any]:
        """JSON-friendly parameters; ``normal_time_constant`` only when filtered
        (the stateless target's records keep their fields)."""
        out: dict[str, Any] = {
            "force_scale": self.force_scale,
            "slip_speed": self.slip_speed,
            "tool_axis": self.tool_axis.tolist(),
        }
        if self.filtered:
            out["normal_time_constant"] = self.normal_time_constant
        return out


def _turned(phi: _Turn | None, R_0: np.ndarray) -> np.ndarray:
    """``exp(φ) R_0``, ``R_0`` itself for no turn (``None``)."""
    if phi is None:
        return R_0
    return pin.exp3(np.array(phi)) @ R_0
