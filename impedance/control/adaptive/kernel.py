"""The adaptive law's arithmetic, compiled by numba and written index by index.

On 2 x 2 arrays NumPy's per-call overhead would be most of a controller
step's cost; the kernel does one sample in a fraction of it (timings on the
documentation's benchmark page). ``NUMBA_DISABLE_JIT=1`` runs the same code as plain Python for
debugging. The vectors' layouts come from :mod:`~impedance.control.adaptive.layout`.
Each kernel has one signature (:mod:`impedance.control.kernel_types`): one
compiled version, whatever layout and read-only flags its callers' arrays have,
compiled (or loaded from numba's cache) by :func:`compile_kernels` on first use.
"""

from __future__ import annotations

import numba
from numba import types

from ..kernel_types import IN1, IN2, IN3, OUT1, OUT2, compiler
from .layout import output_offsets, state_offsets

__all__ = ["LAW_KERNEL", "LAW_ROWS", "compile_kernels", "law_kernel", "law_rows"]

LAW_KERNEL = types.void(IN3, IN1, IN1, IN1, IN1, IN1, IN1, IN1, OUT1)
""":func:`law_kernel`'s one signature."""
LAW_ROWS = types.void(IN3, IN1, IN2, IN2, IN2, IN2, IN2, IN2, OUT2)
""":func:`law_rows`' one signature."""


@numba.njit(cache=True, nogil=True)
def law_kernel(mats, c_hat0, p_d, v_d, a_d, r, dr, x, out):
    """One sample of the adaptive law: eqs. (8), (21)-(23) and ``u_0``.

    ``mats`` is :attr:`AdaptiveGains.law_parameters`' stack ``(P_1, P_2, Q_a,
    Q_b, Q_c, A_m, B_m, A_hat0, B_hat0)``; ``x`` the flat state; ``out``
    receives u_0, e, de, varpi, A_hat, B_hat, c_hat (row-major) and the state
    derivative. Raises ``ValueError`` on a wrong length: compiled code does
    not check bounds, so it refuses rather than read past an array.
    """
    m = c_hat0.shape[0]
    i_em, i_dem, i_w, i_wde, i_we, x_end = state_offsets(m)
    _, o_e, o_de, o_w, o_A, o_B, o_c, o_x, o_end = output_offsets(m)
    if not (
        p_d.shape[0] == v_d.shape[0] == a_d.shape[0] == r.shape[0] == dr.shape[0] == m
        and x.shape[0] == x_end
        and out.shape[0] == o_end
    ):
        raise ValueError("wrong input lengths")
    P_1, P_2, Q_a, Q_b, Q_c = mats[0], mats[1], mats[2], mats[3], mats[4]
    A_m, B_m, A_0, B_0 = mats[5], mats[6], mats[7], mats[8]
    e, de, varpi = out[o_e:o_de], out[o_de:o_w], out[o_w:o_A]
    for i in range(m):
        e[i] = p_d[i] - r[i]
        de[i] = v_d[i] - dr[i]
    # varpi = P_1^T xi + P_2^T dxi, xi = e - e_m
    for i in range(m):
        w = 0.0
        for j in range(m):
            w += P_1[j, i] * (e[j] - x[i_em + j]) + P_2[j, i] * (de[j] - x[i_dem + j])
        varpi[i] = w
    # The state derivative: (8) for (e_m, de_m), then the integrands of (21)-(23).
    for i in range(m):
        out[o_x + i_em + i] = x[i_dem + i]
        acc = 0.0
        for j in range(m):
            acc -= A_m[i, j] * x[i_dem + j] + B_m[i, j] * x[i_em + j]
        out[o_x + i_dem + i] = acc
        out[o_x + i_w + i] = varpi[i]
        for k in range(m):
            out[o_x + i_wde + i * m + k] = varpi[i] * de[k]  # varpi de^T
            out[o_x + i_we + i * m + k] = varpi[i] * e[k]  # varpi e^T
    for i in range(m):
        # (21): c_hat = c_hat(0) - Q_c (int varpi + varpi)
        c = c_hat0[i]
        for j in range(m):
            c -= Q_c[i, j] * (x[i_w + j] + varpi[j])
        out[o_c + i] = c
        u0 = a_d[i] - c
        for k in range(m):
            # (22), (23): A_hat = A_hat(0) + Q_a (int varpi de^T + varpi de^T), B_hat alike
            a_ik, b_ik = A_0[i, k], B_0[i, k]
            for j in range(m):
                a_ik += Q_a[i, j] * (x[i_wde + j * m + k] + varpi[j] * de[k])
                b_ik += Q_b[i, j] * (x[i_we + j * m + k] + varpi[j] * e[k])
            out[o_A + i * m + k] = a_ik
            out[o_B + i * m + k] = b_ik
            u0 += a_ik * de[k] + b_ik * e[k]
        out[i] = u0  # u_0 = ddr_d + A_hat de + B_hat e - c_hat


@numba.njit(cache=True, nogil=True)
def law_rows(mats, c_hat0, p_d, v_d, a_d, r, dr, x, out):
    """:func:`law_kernel` on every row of (N, .) arrays."""
    for n in range(out.shape[0]):
        law_kernel(mats, c_hat0, p_d[n], v_d[n], a_d[n], r[n], dr[n], x[n], out[n])


compile_kernels = compiler((law_kernel, LAW_KERNEL), (law_rows, LAW_ROWS))
"""Compile the kernels for their signatures, or load them from numba's cache
(once a process): called before their first use."""
