"""The adaptive impedance law of Section 4 as a plain function of arrays.

::

    u_0 = r̈_d + Â (dr_d - dr) + B̂ (r_d - r) - ĉ

with the reference model (8), ``ë_m + A_m ė_m + B_m e_m = 0``, and the PI
adaptation laws, ``ξ = e - e_m``, ``ϖ = P₁ᵀ ξ + P₂ᵀ ξ̇``::

    ĉ = ĉ(0) - Q_c (∫ϖ + ϖ)                                                  (21)
    Â = Â(0) + Q_a (∫ϖ ėᵀ + ϖ ėᵀ)                                            (22)
    B̂ = B̂(0) + Q_b (∫ϖ eᵀ + ϖ eᵀ)                                            (23)

Optionally (:mod:`~impedance.control.adaptive.free_space`, not the paper's)
the integrals freeze or leak while the measured force says "out of contact";
an ablation (:attr:`AdaptiveGains.adapting`, not the paper's) zeroes the rate
``Q`` of an estimate in the kernel's parameters, which holds it at its
initial value.

Substituted into the control law it gives the closed loop (7),
``ë + Â ė + B̂ e = ĉ``. :func:`adaptive_law` broadcasts over leading axes, so a
whole run's diagnostics are recomputed from its states in one call; its
arithmetic is the compiled :mod:`~impedance.control.adaptive.kernel`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ...errors import InvalidInputError
from ...model.trajectory import TrajectoryPoint
from .free_space import OutOfContact
from .gains import AdaptiveGains
from .kernel import compile_kernels, law_kernel, law_rows
from .layout import output_layout, state_layout

__all__ = ["AdaptiveLawOutput", "adaptive_law"]


class AdaptiveLawOutput(NamedTuple):
    """What :func:`adaptive_law` computes (shapes (..., m) or (..., m, m))."""

    u0: np.ndarray
    """Commanded task acceleration u_0 [m/s^2]."""
    e: np.ndarray
    """Position error r_d - r [m]."""
    de: np.ndarray
    """Velocity error dr_d - dr [m/s]."""
    varpi: np.ndarray
    """Adaptation signal ϖ = P₁ᵀ ξ + P₂ᵀ ξ̇ (unit set by P, eq. 11)."""
    A_hat: np.ndarray
    """Adapted damping Â [1/s], eq. (22)."""
    B_hat: np.ndarray
    """Adapted stiffness B̂ [1/s^2], eq. (23)."""
    c_hat: np.ndarray
    """Adapted offset ĉ [m/s^2], eq. (21)."""
    e_m: np.ndarray
    """Reference-model error e_m [m], eq. (8)."""
    de_m: np.ndarray
    """Its rate de_m [m/s]."""
    dstate: np.ndarray
    """Time derivative of the flat controller state."""


def adaptive_law(
    gains: AdaptiveGains,
    reference: TrajectoryPoint,
    r: np.ndarray,
    dr: np.ndarray,
    state: np.ndarray,
    f: np.ndarray | None = None,
    out_of_contact: OutOfContact | None = None,
) -> AdaptiveLawOutput:
    """The task-space part of the controller: ``u_0``, eqs. (8) and (21)-(23).

    ``reference`` holds ``r_d, dr_d, ddr_d``; ``r`` [m], ``dr`` [m/s] are the
    measured tip position and velocity; ``state`` is the flat controller
    state. All broadcast over leading axes. ``out_of_contact`` (with the
    measured force ``f`` [N]) freezes or leaks the integrals while
    ``‖f‖`` is below its threshold; ``None`` or ``"adapt"``: the paper's law.
    Raises :class:`InvalidInputError` on inputs of the wrong length.
    """
    compile_kernels()  # the first call of a process only
    m = gains.dim
    mats, c_hat0 = gains.law_parameters
    p, v, a, r, dr, x = [
        np.asarray(arg, dtype=float)
        for arg in (reference.p, reference.v, reference.a, r, dr, state)
    ]
    size = output_layout(m)[-1]
    try:
        if p.ndim == v.ndim == a.ndim == r.ndim == dr.ndim == x.ndim == 1:  # one sample
            out = np.empty(size)
            law_kernel(mats, c_hat0, p, v, a, r, dr, x, out)
            if out_of_contact is not None and out_of_contact.active:
                _out_of_contact(out, x, f, out_of_contact, m)
            return _unpack(out, x, m)
        # A run: broadcast the leading axes, flatten them to rows, evaluate row by row.
        lead = np.broadcast_shapes(*(arg.shape[:-1] for arg in (p, v, a, r, dr, x)))
        rows = [
            np.ascontiguousarray(
                np.broadcast_to(arg, (*lead, arg.shape[-1])).reshape(-1, arg.shape[-1])
            )
            for arg in (p, v, a, r, dr, x)
        ]
        out = np.empty((len(rows[0]), size))
        law_rows(mats, c_hat0, *rows, out)  # type: ignore[call-arg]  # numba stub vs *args
    except ValueError as exc:  # the kernel's length check, or broadcasting
        raise InvalidInputError(
            f"adaptive_law: {exc}; expected r_d, dr_d, ddr_d, r, dr of length "
            f"{m} and a state of length {state_layout(m)[-1]} (leading axes broadcast), got "
            f"shapes {[arg.shape for arg in (p, v, a, r, dr, x)]}"
        ) from None
    out = out.reshape(*lead, -1)
    x = rows[-1].reshape(*lead, -1)
    if out_of_contact is not None and out_of_contact.active:
        _out_of_contact(out, x, f, out_of_contact, m)
    return _unpack(out, x, m)


def _out_of_contact(
    out: np.ndarray, x: np.ndarray, f: np.ndarray | None, option: OutOfContact, m: int
) -> None:
    """Freeze or leak, in place in the kernel's output ``out``, the derivatives of
    the integrals ``∫ϖ, ∫ϖ ėᵀ, ∫ϖ eᵀ`` where ``‖f‖ < option.force_threshold``."""
    if f is None:
        raise InvalidInputError("adaptive_law: out_of_contact needs the measured force f")
    free = np.linalg.norm(np.asarray(f, dtype=float), axis=-1) < option.force_threshold
    if not np.any(free):
        return
    start, end = state_layout(m)[2], state_layout(m)[-1]
    offset = output_layout(m)[7]
    rate = out[..., offset + start : offset + end]
    free = np.broadcast_to(free, rate.shape[:-1])
    if option.mode == "freeze":
        rate[free] = 0.0
    else:
        rate[free] = -option.leakage * np.broadcast_to(x[..., start:end], rate.shape)[free]


def _unpack(out: np.ndarray, state: np.ndarray, m: int) -> AdaptiveLawOutput:
    """Named views into the kernel's output and the state."""
    u0, e, de, w, A, B, c, dx, end = output_layout(m)
    e_m, de_m, iv = state_layout(m)[:3]
    square = (*out.shape[:-1], m, m)
    return AdaptiveLawOutput(  # positional, in field order (keywords cost a microsecond)
        out[..., u0:e],
        out[..., e:de],
        out[..., de:w],
        out[..., w:A],
        out[..., A:B].reshape(square),
        out[..., B:c].reshape(square),
        out[..., c:dx],
        state[..., e_m:de_m],
        state[..., de_m:iv],
        out[..., dx:end],
    )
