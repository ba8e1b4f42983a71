"""Classical impedance control, eq. (4)
(impedance.control.baselines.classical), against closed forms.

With the exact model the control law gives ``ddr = u_0`` (docs/paper-reading.md),
so the error obeys the target impedance exactly, and with the paper's contact
(eq. 5, ``K_e = 150 I``) and ``r_e - r_d = (0.05, -0.05) m`` constant, the
steady state has a closed form derived in the test.
"""

from __future__ import annotations

import numpy as np
import pytest

from impedance.control.baselines.classical import (
    ClassicalImpedanceController,
    ImpedanceLawOutput,
)
from impedance.errors import GainsError
from impedance.scenario import load_scenario, simulate
from tests.support.adaptive_cases import normal_reference, random_spd

K_E = 150.0  # [N/m], the paper's K_e = 150 I
DELTA = np.array([0.05, -0.05])  # r_e - r_d [m], constant (docs/paper-reading.md)
M_M, D_M, K_M = 1.0, 20.0, 400.0  # the scenarios' [controller.impedance]
F_D_PAPER = np.array([5.0, 5.0])  # [N]


@pytest.fixture(scope="module")
def classical_paper():
    return simulate(load_scenario("paper").with_overrides({"controller.kind": "classical"}))


def test_classical_steady_state_error_matches_eqs_4_and_5(classical_paper):
    """Eq. (4) with ``e = r_d - r`` is ``M_m dde + D_m de + K_m e = f_d - f``
    (the law realises it exactly: ``u_0 = ddr_d + M_m^-1 (D_m de + K_m e - (f_d - f))``
    and ``ddr = u_0``). Eq. (5) gives ``f = K_e (r_e - r) = K_e (r_e - r_d) + K_e e``, so

        M_m dde + D_m de + (K_m + K_e) e = f_d - K_e (r_e - r_d) =: b,

    constant here. Hence ``e_ss = (K_m + K_e)^-1 b = ((5, 5) - 150 (0.05, -0.05)) / 550
    = (-2.5, 12.5) / 550 m``: neither the desired position nor the desired force.
    With scalar gains each axis is ``e'' + 20 e' + 550 e = b / 1``, and since the
    arm starts on ``r_d`` at rest (``e(0) = 0``, ``de(0) = dr_d(0) = 0``)::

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


# --------------------------------------------------------------------------- the law


def test_classical_law_is_eq_4_solved_for_the_acceleration(paper_arm, rng):
    """``u_0 = ddr_d + M_m^-1 (D_m de + K_m e - (f_d - f))``, with full matrices."""
    M_m, D_m, K_m = random_spd(rng, 2, 2.0), random_spd(rng, 2, 2.0), random_spd(rng, 2, 2.0)
    f_d = rng.normal(size=2)
    law = ClassicalImpedanceController(paper_arm, M_m, D_m, K_m, f_d=f_d)
    ref = normal_reference(rng)
    r, dr, f = rng.normal(size=2), rng.normal(size=2), rng.normal(size=2)
    out = law.law(ref, r, dr, f, law.initial_state(np.zeros(2), np.zeros(2)))
    e, de = ref.p - r, ref.v - dr
    expected = ref.a + np.linalg.solve(M_m, D_m @ de + K_m @ e - (f_d - f))
    np.testing.assert_allclose(out.u0, expected, rtol=1e-12, atol=1e-12)
    # which is eq. (4) for the commanded acceleration ddr = u_0:
    residual = M_m @ (ref.a - out.u0) + D_m @ de + K_m @ e - (f_d - f)
    np.testing.assert_allclose(residual, 0.0, atol=1e-12)
    assert law.state_size == 0
    assert out.dstate.shape == (0,)


def test_classical_run_records_u0_and_c(classical_paper):
    """A classical run records its law's u0 and c, and none of the adaptive
    diagnostics (no varpi, no A_hat: its impedance is constant); it has no state."""
    result = classical_paper
    assert result.controller == "classical"
    assert list(result.diagnostics) == ["u0", "c"]
    for name in ("varpi", "A_hat", "B_hat", "c_hat", "e_m"):
        assert name not in result.diagnostics
        with pytest.raises(AttributeError, match=name):
            getattr(result, name)
    assert result.controller_state.shape == (len(result.t), 0)
    # c = M_m^-1 (f_d - f) with M_m = 1 kg and f_d = (5, 5) N, at every sample.
    np.testing.assert_allclose(result.c, (F_D_PAPER - result.f) / M_M, rtol=0, atol=1e-12)
    assert result.diagnostics.spec("c").unit == "m/s^2"


def test_classical_law_output(paper_arm, rng):
    """ImpedanceLawOutput(u0, e, de, c, dstate): c is M_m^-1 (f_d - f), and
    u0 = ddr_d + A de + B e - c with A = M_m^-1 D_m, B = M_m^-1 K_m."""
    assert ImpedanceLawOutput._fields == ("u0", "e", "de", "c", "dstate")
    M_m, D_m, K_m = random_spd(rng, 2, 2.0), random_spd(rng, 2, 2.0), random_spd(rng, 2, 2.0)
    f_d = rng.normal(size=2)
    law = ClassicalImpedanceController(paper_arm, M_m, D_m, K_m, f_d=f_d)
    ref = normal_reference(rng)
    r, dr, f = rng.normal(size=2), rng.normal(size=2), rng.normal(size=2)
    out = law.law(ref, r, dr, f, np.zeros(0))
    assert isinstance(out, ImpedanceLawOutput)
    np.testing.assert_allclose(out.c, np.linalg.solve(M_m, f_d - f), rtol=1e-12, atol=1e-12)
    A, B = np.linalg.solve(M_m, D_m), np.linalg.solve(M_m, K_m)
    expected = ref.a + A @ out.de + B @ out.e - out.c
    np.testing.assert_allclose(out.u0, expected, rtol=1e-12, atol=1e-12)


def test_classical_parameters(paper_arm):
    law = ClassicalImpedanceController(paper_arm, 2.0, [10.0, 30.0], 400.0, f_d=[1.0, 2.0])
    assert law.parameters() == {
        "M_m": [[2.0, 0.0], [0.0, 2.0]],
        "D_m": [[10.0, 0.0], [0.0, 30.0]],
        "K_m": [[400.0, 0.0], [0.0, 400.0]],
        "f_d": [1.0, 2.0],
    }


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"M_m": [[1.0, 2.0], [2.0, 1.0]]}, "M_m"),
        ({"M_m": [[1.0, 0.5], [0.0, 1.0]]}, "M_m .* must be symmetric"),
        ({"D_m": -20.0}, "D_m"),
        ({"K_m": -1.0}, "K_m"),
        ({"K_m": None}, "K_m"),
        ({"D_m": "x"}, "D_m"),
        ({"M_m": True}, "M_m"),
        ({"f_d": [1.0, 2.0, 3.0]}, "f_d"),
        ({"f_d": [1.0, np.nan]}, "f_d"),
        ({"f_d": None}, "f_d"),
    ],
)
def test_bad_classical_gains_are_rejected(paper_arm, kwargs, match):
    args = {"f_d": [1.0, 1.0], **kwargs}
    with pytest.raises(GainsError, match=match):
        ClassicalImpedanceController(paper_arm, **args)
