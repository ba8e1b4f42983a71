"""The baseline controllers (impedance.baselines) against closed forms.

With the exact model the control law gives ``r_ddot = u_0`` (SPEC-NOTES), so
every baseline's error obeys its target impedance exactly, and with the
paper's contact (eq. 5, ``K_e = 150 I``) and ``r_e - r_d = (0.05, -0.05) m``
constant, the steady states have closed forms derived in each test.
"""

from __future__ import annotations

import numpy as np
import pytest

from impedance import GainsError, RobotModel
from impedance.baselines import ClassicalImpedanceController, ForceTrackingImpedanceController
from impedance.compare import summarise
from impedance.scenario import load_scenario
from impedance.simulate import simulate
from impedance.trajectory import TrajectoryPoint

K_E = 150.0  # [N/m], the paper's K_e = 150 I
DELTA = np.array([0.05, -0.05])  # r_e - r_d [m], constant (SPEC-NOTES)
M_M, D_M, K_M = 1.0, 20.0, 400.0  # the scenarios' [controller.impedance]
K_I = 5.0  # [1/s], the scenarios' controller.force_tracking.K_I
N = np.array([1.0, -1.0]) / np.sqrt(2.0)  # constraint normal, sign of f (eq. 5)
T = np.array([1.0, 1.0]) / np.sqrt(2.0)  # its tangent
F_D_PAPER = np.array([5.0, 5.0])  # [N]
F_D_NORMAL = 10.0 * N  # [N], compare_normal_force.toml


def _run(name: str, kind: str):
    return simulate(load_scenario(name).with_overrides({"controller.kind": kind}))


@pytest.fixture(scope="module")
def classical_paper():
    return _run("paper", "classical")


@pytest.fixture(scope="module")
def classical_normal():
    return _run("compare_normal_force", "classical")


@pytest.fixture(scope="module")
def tracking_paper():
    return _run("paper", "force-tracking")


@pytest.fixture(scope="module")
def tracking_normal():
    return _run("compare_normal_force", "force-tracking")


def test_classical_steady_state_error_matches_eqs_4_and_5(classical_paper):
    """Eq. (4) with ``e = r_d - r`` is ``M_m e_ddot + D_m e_dot + K_m e = f_d - f``
    (the law realises it exactly: ``u_0 = r_ddot_d + M_m^-1 (D_m e_dot + K_m e - (f_d - f))``
    and ``r_ddot = u_0``). Eq. (5) gives ``f = K_e (r_e - r) = K_e (r_e - r_d) + K_e e``, so

        M_m e_ddot + D_m e_dot + (K_m + K_e) e = f_d - K_e (r_e - r_d) =: b,

    constant here. Hence ``e_ss = (K_m + K_e)^-1 b = ((5, 5) - 150 (0.05, -0.05)) / 550
    = (-2.5, 12.5) / 550 m``: neither the desired position nor the desired force.
    With scalar gains each axis is ``e'' + 20 e' + 550 e = b / 1``, and since the
    arm starts on ``r_d`` at rest (``e(0) = 0``, ``e_dot(0) = r_dot_d(0) = 0``)::

        e(t) = e_ss (1 - exp(-10 t) (cos(w t) + (10 / w) sin(w t))),   w = sqrt(450) rad/s.
    """
    result = classical_paper
    b = F_D_PAPER - K_E * DELTA
    e_ss = b / (K_M + K_E)
    np.testing.assert_allclose(e_ss, np.array([-2.5, 12.5]) / 550.0)
    np.testing.assert_allclose(result.e[-1], e_ss, rtol=0.0, atol=1e-7)
    w = np.sqrt(K_M + K_E - 100.0)
    t = result.t[:, None]
    closed = e_ss * (1.0 - np.exp(-10.0 * t) * (np.cos(w * t) + (10.0 / w) * np.sin(w * t)))
    np.testing.assert_allclose(result.e, closed, rtol=0.0, atol=1e-6)
    # ... and the force settles at K_e (r_e - r_d + e_ss), off its target f_d.
    np.testing.assert_allclose(result.f[-1], K_E * (DELTA + e_ss), rtol=0.0, atol=1e-5)


def test_force_tracking_reaches_normal_force_target_classical_cannot(
    tracking_normal, classical_normal
):
    """compare_normal_force.toml: ``f_d = 10 n`` N. Along ``n`` the force-tracking
    law is ``M e_n'' + D e_n' = (f_d - f)_n + K_I z_n``, ``z_n' = (f_d - f)_n``: at rest
    ``z_n' = 0`` forces ``(f_d - f)_n = 0`` (the loop ``s^3 + 20 s^2 + 150 s + 750``
    is stable, slowest pole -3.56 1/s, so after 5 s the error is ~1e-8 of the
    initial). The classical law settles (test above) at
    ``(f_d - f)_n = (f_dn - K_e delta_n) K_m / (K_m + K_e) = (10 - 10.607) 400 / 550
    = -0.441 N``, 4.4 % of the target."""
    target = float(F_D_NORMAL @ N)
    assert target == pytest.approx(10.0)
    tracking = summarise(tracking_normal)
    classical = summarise(classical_normal)
    assert tracking.window == (5.0, 10.0)
    assert tracking.normal_force_error < 0.01 * target
    assert classical.normal_force_error > 0.01 * target
    expected = (target - K_E * float(DELTA @ N)) * K_M / (K_M + K_E)
    assert classical.normal_force_error == pytest.approx(abs(expected), rel=1e-5)
    # the normal force itself, from the samples
    late = tracking_normal.t >= 5.0
    np.testing.assert_allclose(tracking_normal.f[late] @ N, target, rtol=0.0, atol=1e-3 * target)


@pytest.mark.parametrize(
    ("fixture", "f_d"),
    [("tracking_paper", F_D_PAPER), ("tracking_normal", F_D_NORMAL)],
)
def test_force_tracking_steady_state_split_along_normal_and_tangent(request, fixture, f_d):
    """Along ``n`` the force reaches its target: ``K_e (delta_n + e_n) = f_dn``, so
    ``e_n = f_dn / K_e - delta_n``. Along ``t`` the position impedance stays:
    ``(K_m + K_e) e_t = f_dt - K_e delta_t``. On paper.toml ``f_d = (5, 5)`` has no
    normal component, so the arm backs off until the normal force vanishes
    (``e_n = -0.0707 m``) and ``e_t = 5 sqrt(2) / 550 m``."""
    result = request.getfixturevalue(fixture)
    e_n = f_d @ N / K_E - DELTA @ N
    e_t = (f_d @ T - K_E * DELTA @ T) / (K_M + K_E)
    np.testing.assert_allclose(result.e[-1], e_n * N + e_t * T, rtol=0.0, atol=1e-6)


# --------------------------------------------------------------------------- the laws


def _reference(rng, lead=()):
    return TrajectoryPoint(
        rng.normal(size=(*lead, 2)), rng.normal(size=(*lead, 2)), rng.normal(size=(*lead, 2))
    )


def _spd(rng) -> np.ndarray:
    a = rng.normal(size=(2, 2))
    return a @ a.T + 2.0 * np.eye(2)


def test_classical_law_is_eq_4_solved_for_the_acceleration(paper_arm, rng):
    """``u_0 = r_ddot_d + M_m^-1 (D_m e_dot + K_m e - (f_d - f))``, with full matrices."""
    M_m, D_m, K_m = _spd(rng), _spd(rng), _spd(rng)
    f_d = rng.normal(size=2)
    law = ClassicalImpedanceController(paper_arm, M_m, D_m, K_m, f_d=f_d)
    ref = _reference(rng)
    r, r_dot, f = rng.normal(size=2), rng.normal(size=2), rng.normal(size=2)
    out = law.law(ref, r, r_dot, f, law.initial_state(np.zeros(2), np.zeros(2)))
    e, de = ref.p - r, ref.v - r_dot
    expected = ref.a + np.linalg.solve(M_m, D_m @ de + K_m @ e - (f_d - f))
    np.testing.assert_allclose(out.u0, expected, rtol=1e-12, atol=1e-12)
    # which is eq. (4) for the commanded acceleration r_ddot = u_0:
    residual = M_m @ (ref.a - out.u0) + D_m @ de + K_m @ e - (f_d - f)
    np.testing.assert_allclose(residual, 0.0, atol=1e-12)
    assert law.state_size == 0
    assert out.state_dot.shape == (0,)


def test_force_tracking_law_replaces_normal_stiffness_by_force_integral(paper_arm, rng):
    """``M_m e_ddot + D_m e_dot + K_m T e = (f_d - f) + K_I N z`` and ``z_dot = f_d - f``."""
    M_m, D_m, K_m = _spd(rng), _spd(rng), _spd(rng)
    f_d, normal = rng.normal(size=2), rng.normal(size=2)
    n = normal / np.linalg.norm(normal)
    law = ForceTrackingImpedanceController(
        paper_arm, M_m, D_m, K_m, f_d=f_d, K_I=3.0, normal=normal
    )
    ref = _reference(rng)
    r, r_dot, f, z = (rng.normal(size=2) for _ in range(4))
    out = law.law(ref, r, r_dot, f, z)
    e, de = ref.p - r, ref.v - r_dot
    Nn = np.outer(n, n)
    lhs_acc = ref.a - out.u0  # e_ddot for r_ddot = u_0
    residual = M_m @ lhs_acc + D_m @ de + K_m @ (np.eye(2) - Nn) @ e - (f_d - f) - 3.0 * Nn @ z
    np.testing.assert_allclose(residual, 0.0, atol=1e-12)
    np.testing.assert_allclose(out.state_dot, f_d - f, rtol=0, atol=0)
    np.testing.assert_allclose(law.initial_state(e, de), 0.0)


@pytest.mark.parametrize("kind", ["classical", "force-tracking"])
def test_laws_broadcast_over_a_run(paper_arm, rng, kind):
    """One vectorised call over N samples equals N single calls."""
    args = {"f_d": [1.0, 2.0]}
    if kind == "classical":
        law = ClassicalImpedanceController(paper_arm, **args)
    else:
        law = ForceTrackingImpedanceController(paper_arm, **args, normal=[1.0, -1.0])
    lead = (7,)
    ref = _reference(rng, lead)
    r, r_dot, f = (rng.normal(size=(*lead, 2)) for _ in range(3))
    states = rng.normal(size=(*lead, law.state_size))
    batch = law.law(ref, r, r_dot, f, states)
    for k in range(lead[0]):
        one = law.law(
            TrajectoryPoint(ref.p[k], ref.v[k], ref.a[k]), r[k], r_dot[k], f[k], states[k]
        )
        for name in ("u0", "c_hat", "A_hat", "B_hat", "state_dot"):
            np.testing.assert_allclose(getattr(batch, name)[k], getattr(one, name), atol=1e-14)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"K_I": 0.0}, "K_I"),
        ({"K_I": float("nan")}, "K_I"),
        ({"normal": [0.0, 0.0]}, "nonzero"),
        ({"normal": [1.0, 0.0, 0.0]}, "normal"),
        ({"M_m": [[1.0, 2.0], [2.0, 1.0]]}, "M_m"),
        ({"K_m": -1.0}, "K_m"),
    ],
)
def test_bad_baseline_gains_are_rejected(paper_arm: RobotModel, kwargs, match):
    args = {"f_d": [1.0, 1.0], "normal": [1.0, -1.0], **kwargs}
    with pytest.raises(GainsError, match=match):
        ForceTrackingImpedanceController(paper_arm, **args)
