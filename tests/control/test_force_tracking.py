"""Force-tracking impedance control (impedance.control.baselines.force_tracking),
against closed forms and against the classical law it extends.

With the exact model ``ddr = u_0``, so along the constraint normal the error
obeys ``M_m e_n'' + D_m e_n' = (f_d - f)_n + K_I z_n`` with ``z' = f_d - f``,
and along the tangent the position impedance of eq. (4) stays. With the
paper's contact (eq. 5, ``K_e = 150 I``) and ``r_e - r_d = (0.05, -0.05) m``
constant, the steady states have the closed forms derived in each test.
"""

from __future__ import annotations

import numpy as np
import pytest

from impedance.control.baselines.classical import ClassicalImpedanceController
from impedance.control.baselines.force_tracking import (
    ForceTrackingImpedanceController,
    ForceTrackingLawOutput,
)
from impedance.errors import GainsError
from impedance.scenario import load_scenario, simulate
from tests.support.adaptive_cases import normal_reference, random_spd

K_E = 150.0  # [N/m], the paper's K_e = 150 I
DELTA = np.array([0.05, -0.05])  # r_e - r_d [m], constant (docs/paper-reading.md)
M_M, D_M, K_M = 1.0, 20.0, 400.0  # the scenarios' [controller.impedance]
K_I = 5.0  # [1/s], the scenarios' controller.force_tracking.K_I
N = np.array([1.0, -1.0]) / np.sqrt(2.0)  # constraint normal, sign of f (eq. 5)
T = np.array([1.0, 1.0]) / np.sqrt(2.0)  # its tangent
F_D_PAPER = np.array([5.0, 5.0])  # [N]
F_D_NORMAL = 10.0 * N  # [N], compare_normal_force.toml


def _run(name: str, kind: str):
    return simulate(load_scenario(name).with_overrides({"controller.kind": kind}))


@pytest.fixture(scope="module")
def classical_normal():
    return _run("compare_normal_force", "classical")


@pytest.fixture(scope="module")
def tracking_paper():
    return _run("paper", "force-tracking")


@pytest.fixture(scope="module")
def tracking_normal():
    return _run("compare_normal_force", "force-tracking")


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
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
    normal = load_scenario("compare_normal_force").constraint_normal()
    np.testing.assert_allclose(normal, N, rtol=0, atol=1e-15)
    tracking = tracking_normal.metrics(normal=normal)
    classical = classical_normal.metrics(normal=normal)
    assert tracking.window == (5.0, 10.0)
    assert tracking.normal_force_error_max_window < 0.01 * target
    assert classical.normal_force_error_max_window > 0.01 * target
    expected = (target - K_E * float(DELTA @ N)) * K_M / (K_M + K_E)
    assert classical.normal_force_error_max_window == pytest.approx(abs(expected), rel=1e-5)
    # the normal force itself, from the samples
    late = tracking_normal.t >= 5.0
    np.testing.assert_allclose(tracking_normal.f[late] @ N, target, rtol=0.0, atol=1e-3 * target)


@pytest.mark.parametrize(
    ("fixture", "f_d"),
    [("tracking_paper", F_D_PAPER), ("tracking_normal", F_D_NORMAL)],
)
@pytest.mark.slow  # over 0.4 s: left out of make test-fast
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


# --------------------------------------------------------------------------- the law


def test_force_tracking_law_replaces_normal_stiffness_by_force_integral(paper_arm, rng):
    """``M_m dde + D_m de + K_m T e = (f_d - f) + K_I N z`` and ``dz = f_d - f``."""
    M_m, D_m, K_m = random_spd(rng, 2, 2.0), random_spd(rng, 2, 2.0), random_spd(rng, 2, 2.0)
    f_d, normal = rng.normal(size=2), rng.normal(size=2)
    n = normal / np.linalg.norm(normal)
    law = ForceTrackingImpedanceController(
        paper_arm, M_m, D_m, K_m, f_d=f_d, K_I=3.0, normal=normal
    )
    ref = normal_reference(rng)
    r, dr, f, z = (rng.normal(size=2) for _ in range(4))
    out = law.law(ref, r, dr, f, z)
    e, de = ref.p - r, ref.v - dr
    Nn = np.outer(n, n)
    lhs_acc = ref.a - out.u0  # dde for ddr = u_0
    residual = M_m @ lhs_acc + D_m @ de + K_m @ (np.eye(2) - Nn) @ e - (f_d - f) - 3.0 * Nn @ z
    np.testing.assert_allclose(residual, 0.0, atol=1e-12)
    np.testing.assert_allclose(out.dstate, f_d - f, rtol=0, atol=0)
    np.testing.assert_allclose(law.initial_state(e, de), 0.0)


def test_force_tracking_applies_f_d_only_in_contact(paper_arm, rng):
    """Where the measured ``‖f‖`` is at most ``contact_force`` the law is the
    classical impedance with all of ``K_m`` and no ``f_d`` (``M_m dde + D_m de +
    K_m e = -f``) and ``z`` is held (``dz = 0``); above it the force-tracking law,
    bit for bit. Rows of a batch are decided one by one."""
    M_m, D_m, K_m = random_spd(rng, 2, 2.0), random_spd(rng, 2, 2.0), random_spd(rng, 2, 2.0)
    f_d, normal = rng.normal(size=2), rng.normal(size=2)
    gated = ForceTrackingImpedanceController(
        paper_arm, M_m, D_m, K_m, f_d=f_d, K_I=3.0, normal=normal, contact_force=0.5
    )
    free = ClassicalImpedanceController(paper_arm, M_m, D_m, K_m, f_d=np.zeros(2))
    ref = normal_reference(rng, (3,))
    r, dr, z = (rng.normal(size=(3, 2)) for _ in range(3))
    f = np.array([[0.0, 0.0], [0.3, -0.3], [2.0, 1.0]])  # off, off (0.42 N), on
    out = gated.law(ref, r, dr, f, z)
    expected_free = free.law(ref, r, dr, f, z[:, :0])
    np.testing.assert_allclose(out.u0[:2], expected_free.u0[:2], rtol=1e-13, atol=1e-13)
    np.testing.assert_array_equal(out.dstate[:2], 0.0)
    np.testing.assert_array_equal(out.z, z)
    ungated = ForceTrackingImpedanceController(
        paper_arm, M_m, D_m, K_m, f_d=f_d, K_I=3.0, normal=normal
    ).law(ref, r, dr, f, z)
    np.testing.assert_array_equal(out.u0[2], ungated.u0[2])
    np.testing.assert_array_equal(out.dstate[2], f_d - f[2])
    # the default threshold is 0 N: only an exactly zero force is out of contact
    assert np.all(ungated.dstate[1] == f_d - f[1])
    np.testing.assert_array_equal(ungated.dstate[0], 0.0)
    np.testing.assert_allclose(ungated.u0[0], expected_free.u0[0], rtol=1e-13, atol=1e-13)


def test_force_tracking_run_records_u0_c_and_z(tracking_paper):
    """A force-tracking run records u0, c and its state z (no adaptive diagnostics);
    z is the integral of f_d - f (against the trapezoidal rule of the samples) and
    c = M_m^-1 ((f_d - f) + K_I N z) at every sample."""
    result = tracking_paper
    assert result.controller == "force-tracking"
    assert list(result.diagnostics) == ["u0", "c", "z"]
    assert "varpi" not in result.diagnostics
    np.testing.assert_array_equal(result.z, result.controller_state)
    force_error = F_D_PAPER - result.f
    dt = np.diff(result.t)[:, None]
    steps = 0.5 * dt * (force_error[1:] + force_error[:-1])
    integral = np.vstack([np.zeros(2), np.cumsum(steps, axis=0)])
    # The trapezoidal rule errs by dt^2/12 |d^2(f_d - f)/dt^2| per unit time: summed
    # over the run, with the second derivative estimated from the samples, times 2
    # (the estimate's own error), plus 1e-6 N s for the integrator's tolerance on z.
    h = dt[0, 0]
    curvature = np.abs(np.diff(force_error, 2, axis=0)) / h**2
    bound = h**2 / 12.0 * np.sum(curvature * h, axis=0)  # ~3e-4 N s; observed 1.3e-4
    assert np.all(np.abs(result.z - integral) <= 2.0 * bound + 1e-6)
    assert np.max(np.abs(result.z)) > 0.1  # the integral is far from trivial
    expected_c = (force_error + K_I * result.z @ np.outer(N, N)) / M_M
    np.testing.assert_allclose(result.c, expected_c, rtol=0, atol=1e-9)


def test_force_tracking_law_output(paper_arm, rng):
    assert ForceTrackingLawOutput._fields == ("u0", "e", "de", "c", "z", "dstate")
    law = ForceTrackingImpedanceController(paper_arm, f_d=[1.0, 2.0], K_I=3.0, normal=[0.0, 2.0])
    np.testing.assert_array_equal(law.normal, [0.0, 1.0])  # normalised
    ref = normal_reference(rng)
    r, dr, f, z = (rng.normal(size=2) for _ in range(4))
    out = law.law(ref, r, dr, f, z)
    assert isinstance(out, ForceTrackingLawOutput)
    np.testing.assert_array_equal(out.z, z)
    # M_m = 1: c = (f_d - f) + K_I N z, N = n n^T picks the y component.
    np.testing.assert_allclose(out.c, [1.0 - f[0], 2.0 - f[1] + 3.0 * z[1]], rtol=1e-14)
    # the classical part: A = 20 I, B = 400 T (no stiffness along n = y)
    expected = ref.a + 20.0 * out.de + 400.0 * np.array([out.e[0], 0.0]) - out.c
    np.testing.assert_allclose(out.u0, expected, rtol=1e-12, atol=1e-12)


def test_force_tracking_parameters(paper_arm):
    law = ForceTrackingImpedanceController(paper_arm, f_d=[1.0, 2.0], K_I=3.0, normal=[3.0, 4.0])
    params = law.parameters()
    assert params["K_I"] == 3.0
    np.testing.assert_allclose(params["normal"], [0.6, 0.8], rtol=1e-15)
    assert params["f_d"] == [1.0, 2.0]
    assert params["contact_force"] == 0.0


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"K_I": 0.0}, "K_I"),
        ({"K_I": float("nan")}, "K_I"),
        ({"K_I": True}, r"K_I: expected a number \[1/s\], got True"),
        ({"K_I": "x"}, r"K_I: expected a number \[1/s\], got 'x'"),
        ({"K_I": None}, "K_I: expected a number"),
        ({"K_I": -1.0}, r"K_I: must be finite and > 0 \[1/s\], got -1\.0"),
        ({"normal": [0.0, 0.0]}, "nonzero"),
        ({"normal": [1.0, 0.0, 0.0]}, "normal"),
        ({"normal": "up"}, "normal"),
        ({"normal": None}, "normal"),
        ({"M_m": [[1.0, 2.0], [2.0, 1.0]]}, "M_m"),
        ({"K_m": -1.0}, "K_m"),
        ({"contact_force": -0.1}, r"contact_force: must be finite and >= 0 \[N\]"),
        ({"contact_force": float("inf")}, "contact_force"),
    ],
)
def test_bad_baseline_gains_are_rejected(paper_arm, kwargs, match):
    args = {"f_d": [1.0, 1.0], "normal": [1.0, -1.0], **kwargs}
    with pytest.raises(GainsError, match=match):
        ForceTrackingImpedanceController(paper_arm, **args)


def test_the_contact_threshold_is_a_scenario_key():
    """``controller.force_tracking.contact_force`` reaches the controller (a
    noisy sensor needs a threshold above its noise); a negative one is refused
    naming the key."""
    from impedance import load_scenario
    from impedance.errors import ScenarioError

    base = load_scenario("panda_approach_press_slide").with_overrides(
        {"controller.kind": "force-tracking"}
    )
    assert base.problem.controller.contact_force == 0.0
    raised = base.with_overrides({"controller.force_tracking.contact_force": 2.0})
    assert raised.problem.controller.contact_force == 2.0
    with pytest.raises(ScenarioError, match=r"controller\.force_tracking\.contact_force"):
        base.with_overrides({"controller.force_tracking.contact_force": -1.0})
