"""The adaptive impedance controller of Section 4 (Huang, Ge & Lee).

The task-space law (the torque map is shared, see :mod:`impedance.control_law`)::

    u_0 = r_ddot_d + A_hat (r_dot_d - r_dot) + B_hat (r_d - r) - c_hat

Substituted into the control law it gives the closed loop (7),
``e_ddot + A_hat e_dot + B_hat e = c_hat``.

Reference model (8): ``e_m_ddot + A_m e_m_dot + B_m e_m = 0``.

Adaptation laws, PI type, with ``xi = e - e_m`` and
``varpi = P_1^T xi + P_2^T xi_dot``::

    c_hat = c_hat(0) - Q_c (int varpi + varpi)                               (21)
    A_hat = A_hat(0) + Q_a (int varpi e_dot^T + varpi e_dot^T)               (22)
    B_hat = B_hat(0) + Q_b (int varpi e^T + varpi e^T)                       (23)

The controller's evolving state is therefore ``(e_m, e_m_dot, int varpi,
int varpi e_dot^T, int varpi e^T)`` (SPEC-NOTES): a flat vector of length
``3m + 2m^2`` that the simulator integrates with the plant.

:func:`adaptive_law` is the task-space part (eqs. 8, 21-23 and ``u_0``) as a
plain function of arrays; it broadcasts over leading axes, so a whole run's
diagnostics are recomputed from its states in one call. Its arithmetic is one
numba-compiled kernel written index by index (on 2 x 2 arrays NumPy's
per-call overhead would be most of a step's cost); ``NUMBA_DISABLE_JIT=1``
runs the same code as plain Python for debugging.
"""

from __future__ import annotations

from typing import NamedTuple

import numba
import numpy as np

from .control_law import LawOutput, TaskSpaceController
from .errors import InvalidInputError
from .gains import AdaptiveGains
from .robot import RobotModel
from .trajectory import TrajectoryPoint

__all__ = ["AdaptiveImpedanceController", "AdaptiveState", "adaptive_law"]


class AdaptiveState(NamedTuple):
    """Named views into the controller state vector (leading axes allowed)."""

    e_m: np.ndarray
    """Reference-model error e_m [m], (..., m)."""
    de_m: np.ndarray
    """Its rate e_m_dot [m/s], (..., m)."""
    int_varpi: np.ndarray
    """``int varpi dt``, (..., m)."""
    int_varpi_de: np.ndarray
    """``int varpi e_dot^T dt``, (..., m, m)."""
    int_varpi_e: np.ndarray
    """``int varpi e^T dt``, (..., m, m)."""

    @staticmethod
    def size(m: int) -> int:
        """Length of the flat state for task dimension m."""
        return 3 * m + 2 * m * m

    @classmethod
    def view(cls, x: np.ndarray, m: int) -> AdaptiveState:
        """Views (no copies) into a flat state ``x`` of shape (..., 3m + 2m^2)."""
        lead = x.shape[:-1]
        mm = m * m
        return cls(
            e_m=x[..., 0:m],
            de_m=x[..., m : 2 * m],
            int_varpi=x[..., 2 * m : 3 * m],
            int_varpi_de=x[..., 3 * m : 3 * m + mm].reshape(*lead, m, m),
            int_varpi_e=x[..., 3 * m + mm :].reshape(*lead, m, m),
        )

    def flat(self) -> np.ndarray:
        """The flat vector (..., 3m + 2m^2)."""
        lead = self.e_m.shape[:-1]
        return np.concatenate(
            [
                self.e_m,
                self.de_m,
                self.int_varpi,
                self.int_varpi_de.reshape(*lead, -1),
                self.int_varpi_e.reshape(*lead, -1),
            ],
            axis=-1,
        )


def adaptive_law(
    gains: AdaptiveGains,
    reference: TrajectoryPoint,
    r: np.ndarray,
    r_dot: np.ndarray,
    state: np.ndarray,
) -> LawOutput:
    """The task-space part of the controller: ``u_0``, eqs. (8) and (21)-(23).

    ``reference`` holds ``r_d, r_dot_d, r_ddot_d``; ``r`` [m], ``r_dot`` [m/s]
    are the measured tip position and velocity; ``state`` is the flat
    controller state. All broadcast over leading axes. Evaluated by the
    compiled kernel :func:`_law_kernel` (one sample) or :func:`_law_rows` (a run).
    """
    m = gains.dim
    mats, c_hat0 = gains.law_parameters
    p, v, a, r, r_dot, x = [
        np.asarray(arg, dtype=float)
        for arg in (reference.p, reference.v, reference.a, r, r_dot, state)
    ]
    try:
        if p.ndim == v.ndim == a.ndim == r.ndim == r_dot.ndim == x.ndim == 1:  # one sample
            out = np.empty(_output_size(m))
            _law_kernel(mats, c_hat0, p, v, a, r, r_dot, x, out)
            return _unpack(out, x, m)
        # A run: broadcast the leading axes, flatten them to rows, evaluate row by row.
        lead = np.broadcast_shapes(*(arg.shape[:-1] for arg in (p, v, a, r, r_dot, x)))
        rows = [
            np.ascontiguousarray(
                np.broadcast_to(arg, (*lead, arg.shape[-1])).reshape(-1, arg.shape[-1])
            )
            for arg in (p, v, a, r, r_dot, x)
        ]
        out = np.empty((len(rows[0]), _output_size(m)))
        _law_rows(mats, c_hat0, *rows, out)
    except ValueError as exc:  # the kernel's length check, or broadcasting
        raise InvalidInputError(
            f"adaptive_law: {exc}; expected r_d, r_dot_d, r_ddot_d, r, r_dot of length "
            f"{m} and a state of length {AdaptiveState.size(m)} (leading axes broadcast), got "
            f"shapes {[arg.shape for arg in (p, v, a, r, r_dot, x)]}"
        ) from None
    return _unpack(out.reshape(*lead, -1), rows[-1].reshape(*lead, -1), m)


def _output_size(m: int) -> int:
    """Length of the kernel's output: u_0, e, e_dot, varpi, A_hat, B_hat, c_hat, state_dot."""
    return 5 * m + 2 * m * m + AdaptiveState.size(m)


def _unpack(out: np.ndarray, state: np.ndarray, m: int) -> LawOutput:
    """Named views into the kernel's output (..., 5m + 2m^2 + 3m + 2m^2) and the state."""
    mm, square = m * m, (*out.shape[:-1], m, m)
    return LawOutput(  # positional, in LawOutput's order (keywords cost a microsecond)
        out[..., 0:m],  # u0
        out[..., m : 2 * m],  # e
        out[..., 2 * m : 3 * m],  # de
        out[..., 3 * m : 4 * m],  # varpi
        out[..., 4 * m : 4 * m + mm].reshape(square),  # A_hat
        out[..., 4 * m + mm : 4 * m + 2 * mm].reshape(square),  # B_hat
        out[..., 4 * m + 2 * mm : 5 * m + 2 * mm],  # c_hat
        state[..., 0:m],  # e_m
        state[..., m : 2 * m],  # de_m
        out[..., 5 * m + 2 * mm :],  # state_dot
    )


@numba.njit(cache=True, nogil=True)
def _law_kernel(mats, c_hat0, p_d, v_d, a_d, r, r_dot, x, out):
    """One sample of the adaptive law, written out by index (compiled by numba:
    on 2 x 2 arrays NumPy's per-call overhead is most of the cost).

    ``mats`` is :attr:`AdaptiveGains.law_parameters`' stack ``(P_1, P_2, Q_a,
    Q_b, Q_c, A_m, B_m, A_hat0, B_hat0)``; ``x`` the flat state (e_m, e_m_dot,
    int varpi, int varpi e_dot^T, int varpi e^T); ``out`` receives u_0, e,
    e_dot, varpi, A_hat, B_hat, c_hat (row-major) and the state derivative.
    """
    m = c_hat0.shape[0]
    if not (
        p_d.shape[0] == v_d.shape[0] == a_d.shape[0] == r.shape[0] == r_dot.shape[0] == m
        and x.shape[0] == 3 * m + 2 * m * m
        and out.shape[0] == 8 * m + 4 * m * m
    ):  # compiled code does not check bounds: refuse rather than read past an array
        raise ValueError("wrong input lengths")
    P_1, P_2, Q_a, Q_b, Q_c = mats[0], mats[1], mats[2], mats[3], mats[4]
    A_m, B_m, A_0, B_0 = mats[5], mats[6], mats[7], mats[8]
    e, de, varpi = out[m : 2 * m], out[2 * m : 3 * m], out[3 * m : 4 * m]
    o_A, o_B, o_c, o_x = 4 * m, 4 * m + m * m, 4 * m + 2 * m * m, 5 * m + 2 * m * m
    i_w, i_wde, i_we = 2 * m, 3 * m, 3 * m + m * m  # offsets of the integrals in x
    for i in range(m):
        e[i] = p_d[i] - r[i]
        de[i] = v_d[i] - r_dot[i]
    # varpi = P_1^T xi + P_2^T xi_dot, xi = e - e_m
    for i in range(m):
        w = 0.0
        for j in range(m):
            w += P_1[j, i] * (e[j] - x[j]) + P_2[j, i] * (de[j] - x[m + j])
        varpi[i] = w
    # The state derivative: (8) for (e_m, e_m_dot), then the integrands of (21)-(23).
    for i in range(m):
        out[o_x + i] = x[m + i]
        acc = 0.0
        for j in range(m):
            acc -= A_m[i, j] * x[m + j] + B_m[i, j] * x[j]
        out[o_x + m + i] = acc
        out[o_x + i_w + i] = varpi[i]
        for k in range(m):
            out[o_x + i_wde + i * m + k] = varpi[i] * de[k]  # varpi e_dot^T
            out[o_x + i_we + i * m + k] = varpi[i] * e[k]  # varpi e^T
    for i in range(m):
        # (21): c_hat = c_hat(0) - Q_c (int varpi + varpi)
        c = c_hat0[i]
        for j in range(m):
            c -= Q_c[i, j] * (x[i_w + j] + varpi[j])
        out[o_c + i] = c
        u0 = a_d[i] - c
        for k in range(m):
            # (22), (23): A_hat = A_hat(0) + Q_a (int varpi e_dot^T + varpi e_dot^T), B_hat alike
            a_ik, b_ik = A_0[i, k], B_0[i, k]
            for j in range(m):
                a_ik += Q_a[i, j] * (x[i_wde + j * m + k] + varpi[j] * de[k])
                b_ik += Q_b[i, j] * (x[i_we + j * m + k] + varpi[j] * e[k])
            out[o_A + i * m + k] = a_ik
            out[o_B + i * m + k] = b_ik
            u0 += a_ik * de[k] + b_ik * e[k]
        out[i] = u0  # u_0 = r_ddot_d + A_hat e_dot + B_hat e - c_hat


@numba.njit(cache=True, nogil=True)
def _law_rows(mats, c_hat0, p_d, v_d, a_d, r, r_dot, x, out):
    """:func:`_law_kernel` on every row of (N, .) arrays."""
    for n in range(out.shape[0]):
        _law_kernel(mats, c_hat0, p_d[n], v_d[n], a_d[n], r[n], r_dot[n], x[n], out[n])


class AdaptiveImpedanceController(TaskSpaceController):
    """Adaptive impedance control of a constrained robot (Huang, Ge & Lee, Section 4).

    Parameters
    ----------
    model:
        The controller's model of the robot (it may differ from the plant's).
        Needs a square task Jacobian (as many task axes as joints).
    gains:
        :class:`~impedance.gains.AdaptiveGains` of the model's task dimension.
    """

    name = "adaptive"

    def __init__(self, model: RobotModel, gains: AdaptiveGains) -> None:
        super().__init__(model)
        if not isinstance(gains, AdaptiveGains):
            raise InvalidInputError(f"gains must be AdaptiveGains, got {type(gains).__name__}")
        if gains.dim != model.task_dim:
            raise InvalidInputError(
                f"gains are for task dimension {gains.dim}, the model's is {model.task_dim}"
            )
        self._gains = gains

    @property
    def gains(self) -> AdaptiveGains:
        return self._gains

    @property
    def state_size(self) -> int:
        """Length of the controller's flat state vector, 3m + 2m^2."""
        return AdaptiveState.size(self._gains.dim)

    def initial_state(self, e0, de0) -> np.ndarray:
        """SPEC-NOTES: ``e_m(0) = e(0)``, ``e_m_dot(0) = e_dot(0)``, integrals zero."""
        m = self._gains.dim
        e0 = self._model.check_r(e0, "e(0) [m]")
        de0 = self._model.check_r(de0, "e_dot(0) [m/s]")
        zeros = np.zeros((m, m))
        return AdaptiveState(e0, de0, np.zeros(m), zeros, zeros).flat()

    def view(self, state: np.ndarray) -> AdaptiveState:
        """Named views into a flat controller state (or a run of them)."""
        return AdaptiveState.view(np.asarray(state), self._gains.dim)

    def law(self, reference, r, r_dot, f, state) -> LawOutput:
        """:func:`adaptive_law`; the measured force enters only the torque map."""
        return adaptive_law(self._gains, reference, r, r_dot, state)
