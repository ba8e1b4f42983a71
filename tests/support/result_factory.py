"""Synthetic :class:`~impedance.results.result.SimulationResult` objects with known metrics.

Not a test module: ``from tests.support.result_factory import make_result`` in tests.

The signals are smooth and chosen so that the metrics have closed forms, with
``t = linspace(0, T, N)``, ``T = 10 s``:

* ``e(t) = E0 exp(-t) [1, ..., 1]``, so ``‖e‖ = E0 √m exp(-t)``;
* ``f = f_d + K_E e`` (``r_e = r_d + F_D / K_E``, ``f = K_E (r_e - r)``, eq. (5)),
  so ``f_d - f = -K_E e``;
* ``tau_j = (j + 1) cos(t)``, so ``max |tau_j| = j + 1`` (at ``t = 0``).

The other signals are smooth sinusoids with ``seed``-dependent phases.

The diagnostics are those of ``controller`` (with the controller's own
:attr:`~impedance.control.controller.TaskSpaceController.DIAGNOSTICS` specs):

Each kind also gets a few constant ``controller_parameters`` (JSON).

* ``"adaptive"``: ``u0, e_m, de_m, varpi, A_hat, B_hat, c_hat`` with
  ``e_m = E0 exp(-2t)``, and ``V = xᵀ P x`` with the paper's ``P`` (``P_0 =
  2649``, ``P_1 = 1.25``, ``P_2 = 6.56`` times ``I``), ``x = (ξ, ξ̇)``; state
  ``e_m, de_m`` and smooth integrals (``3m + 2m²``);
* ``"classical"``: ``u0`` and ``c = M_m⁻¹ (f_d - f) = -K_E e`` (``M_m = 1``); no state;
* ``"force-tracking"``: also ``z = ∫(f_d - f) dt = -K_E E0 (1 - exp(-t))`` per
  axis, which is its state.

The robot is the paper arm's :class:`~impedance.model.spec.RobotSpec` (the
bundled ``planar_2link.urdf``) with the first ``m`` of the axes ``x, y, z``
(its joint names only when ``n == 2``); ``None`` for ``m > 3``.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from impedance.control import (
    AdaptiveImpedanceController,
    ClassicalImpedanceController,
    ForceTrackingImpedanceController,
)
from impedance.model.spec import RobotSpec
from impedance.results import SimulationResult
from impedance.signals import SignalSpec

T_END = 10.0
"""Horizon [s]."""
E0 = 0.01
"""Amplitude [m] of each component of ``e``."""
K_E = 150.0
"""Environment stiffness [N/m]."""
F_D = 5.0
"""Desired force per axis [N]."""
AXES = ("x", "y", "z")
PAPER_GRAVITY = (0.0, -9.81, 0.0)

DIAGNOSTIC_SPECS: dict[str, dict[str, SignalSpec]] = {
    "adaptive": dict(AdaptiveImpedanceController.DIAGNOSTICS),
    "classical": dict(ClassicalImpedanceController.DIAGNOSTICS),
    "force-tracking": dict(ForceTrackingImpedanceController.DIAGNOSTICS),
}
"""The diagnostics each controller kind records, by name."""
ADAPTIVE_DIAGNOSTICS = tuple(DIAGNOSTIC_SPECS["adaptive"])
"""``u0, e_m, de_m, varpi, A_hat, B_hat, c_hat, V``."""


def e_norm(t: np.ndarray | float, m: int = 2) -> np.ndarray | float:
    """‖e(t)‖ [m] of :func:`make_result`."""
    return E0 * np.sqrt(m) * np.exp(-np.asarray(t))


def robot_spec(n: int = 2, m: int = 2) -> RobotSpec | None:
    """The paper arm's spec with ``m`` task axes (see the module docstring)."""
    if m > len(AXES):
        return None
    return RobotSpec(
        source="urdf",
        name="planar_2link.urdf",
        frame="tip",
        task_axes=AXES[:m],
        gravity=PAPER_GRAVITY,
        joint_names=("joint1", "joint2") if n == 2 else (),
    )


def make_arrays(
    n_samples: int = 200, n: int = 2, m: int = 2, seed: int = 0, controller: str = "adaptive"
) -> dict[str, Any]:
    """The keyword arguments of :func:`make_result` before overrides: the plant's
    fields, each diagnostic of ``controller`` by name, ``controller_state`` and
    the metadata."""
    if controller not in DIAGNOSTIC_SPECS:
        raise ValueError(f"make_arrays: unknown controller {controller!r}")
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
    q = 0.5 + 0.3 * np.sin(tc + phase_q)
    dq = 0.3 * np.cos(tc + phase_q)
    tau = np.cos(tc) * np.arange(1, n + 1)
    f_dist = 0.25 * np.cos(5 * tc + phase_r)
    u0 = -0.4 * np.cos(2 * tc + phase_r)

    diagnostics: dict[str, np.ndarray]
    if controller == "adaptive":
        e_m = E0 * np.exp(-2 * tc) * ones
        de_m = -2 * e_m
        xi, dxi = e - e_m, de - de_m
        eye = np.eye(m)
        diagnostics = {
            "u0": u0,
            "e_m": e_m,
            "de_m": de_m,
            "varpi": 1.25 * xi + 6.56 * dxi,
            "A_hat": 45.0 * eye + 0.1 * np.sin(tc)[:, :, None] * np.ones((m, m)),
            "B_hat": 30.0 * eye + 0.2 * np.cos(tc)[:, :, None] * np.ones((m, m)),
            "c_hat": 1.0 - 0.05 * np.sin(3 * tc + phase_r),
            "V": np.sum(2649.0 * xi**2 + 2.5 * xi * dxi + 6.56 * dxi**2, axis=1),
        }
        integrals = np.sin(tc + np.arange(m + 2 * m * m)) * 1e-3
        state: np.ndarray | None = np.hstack([e_m, de_m, integrals])
        parameters: dict[str, Any] = {"A_m": 20.0, "B_m": 400.0, "P_1": 1.25, "P_2": 6.56}
    else:
        diagnostics = {"u0": u0, "c": -K_E * e}
        state = None
        eye = np.eye(m).tolist()
        parameters = {"M_m": eye, "D_m": 20.0, "K_m": 400.0, "f_d": [F_D] * m}
        if controller == "force-tracking":
            z = -K_E * E0 * (1.0 - np.exp(-tc)) * ones
            diagnostics["z"] = z
            state = z.copy()
            parameters.update(K_I=5.0, normal=[1.0] + [0.0] * (m - 1))
    contact = {
        "kind": "linear_spring",
        "stiffness": (K_E * np.eye(m)).tolist(),
        "rest": {"kind": "synthetic"},
    }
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
        **diagnostics,
        "controller": controller,
        "controller_parameters": parameters,
        "controller_state": state,
        "robot": robot_spec(n, m),
        "environment": contact,
        "scenario": {"name": "synthetic", "horizon": T_END, "f_d": [F_D] * m},
        "stats": {"nfev": 1234, "n_steps": 321, "wall_time_s": 0.5, "method": "LSODA"},
        "complete": True,
        "message": "",
    }


def make_result(
    n_samples: int = 200,
    n: int = 2,
    m: int = 2,
    seed: int = 0,
    controller: str = "adaptive",
    **overrides: Any,
) -> SimulationResult:
    """A synthetic result (see the module docstring); ``overrides`` replace any
    constructor argument or any one diagnostic's array by name, e.g.
    ``make_result(q=np.zeros((3, 2)))`` or ``make_result(A_hat=...)``;
    ``diagnostics=`` replaces them all."""
    kwargs = make_arrays(n_samples, n, m, seed, controller)
    unknown = set(overrides) - set(kwargs) - {"diagnostics"}
    if unknown:
        raise TypeError(f"make_result: unknown override(s) {sorted(unknown)}")
    kwargs.update(overrides)
    specs = DIAGNOSTIC_SPECS[controller]
    diagnostics = {name: (kwargs.pop(name), spec) for name, spec in specs.items()}
    if "diagnostics" in kwargs:
        diagnostics = kwargs.pop("diagnostics")
    return SimulationResult(**kwargs, diagnostics=diagnostics)


def truncated(result: SimulationResult, k: int) -> SimulationResult:
    """The first ``k`` samples of ``result`` (every array, diagnostics and state),
    marked incomplete: what a run that stopped early looks like."""
    return dataclasses.replace(
        result,
        **{name: arr[:k] for name, arr in result.arrays().items()},
        diagnostics={n: (a[:k], result.diagnostics.spec(n)) for n, a in result.diagnostics.items()},
        controller_state=result.controller_state[:k],
        complete=False,
        message="stopped at t_fail",
    )


def held(result: SimulationResult, horizon: float) -> SimulationResult:
    """``result`` held at its last sample until ``horizon`` [s] after its start
    (every array, diagnostic and the controller's state repeated at the run's
    sample period): a run that comes to rest, e.g. a long animation for a
    player, without simulating the rest. A contact on at the end stays on."""
    t = result.t
    dt = float(t[1] - t[0])
    extra = round((t[0] + horizon - t[-1]) / dt)
    if extra < 1:
        raise ValueError(f"held: the run already covers {result.horizon} s >= {horizon} s")
    t_held = t[-1] + dt * np.arange(1, extra + 1)

    def more(a: np.ndarray) -> np.ndarray:
        return np.concatenate([a, np.repeat(a[-1:], extra, axis=0)])

    arrays = {name: more(arr) for name, arr in result.arrays().items()}
    arrays["t"] = np.concatenate([t, t_held])
    intervals = result.contact_intervals
    if intervals is not None and len(intervals) and intervals[-1, 1] == t[-1]:
        intervals = intervals.copy()
        intervals[-1, 1] = t_held[-1]
    return dataclasses.replace(
        result,
        **arrays,
        diagnostics={
            n: (more(a), result.diagnostics.spec(n)) for n, a in result.diagnostics.items()
        },
        controller_state=more(result.controller_state),
        contact_state=None if result.contact_state is None else more(result.contact_state),
        contact_intervals=intervals,
    )
