"""Synthetic :class:`~impedance.result.SimulationResult` objects with known metrics.

Not a test module: ``from result_factory import make_result`` in tests
(``tests/`` is on ``sys.path``, see ``conftest.py``).

The signals are smooth and chosen so that the metrics have closed forms, with
``t = linspace(0, T, N)``, ``T = 10 s``:

* ``e(t) = E0 exp(-t) [1, ..., 1]``, so ``‖e‖ = E0 √m exp(-t)``;
* ``f = f_d + K_E e`` (``r_e = r_d + F_D / K_E``, ``f = K_E (r_e - r)``, eq. (5)),
  so ``f_d - f = -K_E e``;
* ``tau_j = (j + 1) cos(t)``, so ``max |tau_j| = j + 1`` (at ``t = 0``).

The other signals are smooth sinusoids with ``seed``-dependent phases.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from impedance.result import SimulationResult

T_END = 10.0
"""Horizon [s]."""
E0 = 0.01
"""Amplitude [m] of each component of ``e``."""
K_E = 150.0
"""Environment stiffness [N/m]."""
F_D = 5.0
"""Desired force per axis [N]."""
AXES = ("x", "y", "z")


def e_norm(t: np.ndarray | float, m: int = 2) -> np.ndarray | float:
    """‖e(t)‖ [m] of :func:`make_result`."""
    return E0 * np.sqrt(m) * np.exp(-np.asarray(t))


def make_arrays(n_samples: int = 200, n: int = 2, m: int = 2, seed: int = 0) -> dict[str, Any]:
    """The keyword arguments of :func:`make_result` before overrides."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, T_END, n_samples)
    tc = t[:, None]
    ones = np.ones(m)
    phase_q = rng.uniform(0, 2 * np.pi, n)
    phase_r = rng.uniform(0, 2 * np.pi, m)

    e = E0 * np.exp(-tc) * ones
    de = -e
    r_d = 0.3 + 0.1 * np.cos(2 * tc + phase_r)
    dr_d = -0.2 * np.sin(2 * tc + phase_r)
    r = r_d - e
    dr = dr_d - de
    r_e = r_d + F_D / K_E
    f = K_E * (r_e - r)
    f_d = np.full((n_samples, m), F_D)
    e_m = E0 * np.exp(-2 * tc) * ones
    de_m = -2 * e_m
    xi, dxi = e - e_m, de - de_m
    varpi = 1.25 * xi + 6.56 * dxi
    eye = np.eye(m)
    A_hat = 45.0 * eye + 0.1 * np.sin(tc)[:, :, None] * np.ones((m, m))
    B_hat = 30.0 * eye + 0.2 * np.cos(tc)[:, :, None] * np.ones((m, m))
    c_hat = 1.0 - 0.05 * np.sin(3 * tc + phase_r)
    u0 = -0.4 * np.cos(2 * tc + phase_r)
    q = 0.5 + 0.3 * np.sin(tc + phase_q)
    dq = 0.3 * np.cos(tc + phase_q)
    tau = np.cos(tc) * np.arange(1, n + 1)
    f_dist = 0.25 * np.cos(5 * tc + phase_r)
    robot: dict[str, Any] = {"urdf": "planar_2link.urdf"}
    if m <= len(AXES):
        robot["task_axes"] = list(AXES[:m])
    return {
        "t": t,
        "q": q,
        "dq": dq,
        "tau": tau,
        "r": r,
        "dr": dr,
        "r_d": r_d,
        "dr_d": dr_d,
        "r_e": r_e,
        "f": f,
        "f_d": f_d,
        "f_dist": f_dist,
        "e": e,
        "de": de,
        "e_m": e_m,
        "de_m": de_m,
        "varpi": varpi,
        "A_hat": A_hat,
        "B_hat": B_hat,
        "c_hat": c_hat,
        "u0": u0,
        "scenario": {"name": "synthetic", "robot": robot, "horizon": T_END, "f_d": [F_D] * m},
        "stats": {"nfev": 1234, "n_steps": 321, "wall_time_s": 0.5, "method": "LSODA"},
        "complete": True,
        "message": "",
    }


def make_result(
    n_samples: int = 200, n: int = 2, m: int = 2, seed: int = 0, **overrides: Any
) -> SimulationResult:
    """A synthetic result (see the module docstring); ``overrides`` replace any
    constructor argument, e.g. ``make_result(q=np.zeros((3, 2)))``."""
    kwargs = make_arrays(n_samples, n, m, seed)
    unknown = set(overrides) - set(kwargs)
    if unknown:
        raise TypeError(f"make_result: unknown override(s) {sorted(unknown)}")
    kwargs.update(overrides)
    return SimulationResult(**kwargs)
