"""Integration accuracy: the adaptation laws and the reference model as
integrated, against quadrature and closed forms, and the default tolerances
against a 100x tighter run.

The tight runs are module-scoped: the paper run at 100x tighter tolerances
(~3 s) and a 2 s run with an initial offset (so that the reference model's
state is not identically zero).
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
from scipy.integrate import cumulative_trapezoid

import impedance
from impedance.control.adaptive.gains import AdaptiveGains
from impedance.results.result import SimulationResult


@pytest.fixture(scope="module")
def tight_run(paper_scenario) -> SimulationResult:
    opts = paper_scenario.data["simulation"]
    return impedance.simulate(
        paper_scenario.with_overrides(
            {"simulation.rtol": opts["rtol"] / 100, "simulation.atol": opts["atol"] / 100}
        )
    )


@pytest.fixture(scope="module")
def offset_run(paper_scenario) -> SimulationResult:
    """2 s, starting 2 cm off the desired point, with a phase so that e_dot(0) != 0
    too, at 100x tighter tolerances (so that the checks below see the quadrature's
    error, not the solver's)."""
    opts = paper_scenario.data["simulation"]
    return impedance.simulate(
        paper_scenario.with_overrides(
            {
                "simulation.horizon": 2.0,
                "initial.offset": [0.02, -0.01],
                "desired.phase": 0.3,
                "simulation.rtol": opts["rtol"] / 100,
                "simulation.atol": opts["atol"] / 100,
            }
        )
    )


def test_the_paper_scenario_uses_the_paper_gains(paper_scenario):
    """The checks below take the gains from AdaptiveGains.paper(): they must be
    the scenario's."""
    built = paper_scenario.build().controller.gains
    paper = AdaptiveGains.paper()
    for name in ("Q_a", "Q_b", "Q_c", "A_m", "B_m", "P_1", "P_2", "A_hat0", "B_hat0", "c_hat0"):
        np.testing.assert_array_equal(getattr(built, name), getattr(paper, name), err_msg=name)


# ------------------------------------------- the adaptation laws, as integrated


def _cumtrapz(y: np.ndarray, t: np.ndarray) -> np.ndarray:
    return cumulative_trapezoid(y, t, axis=0, initial=0.0)


def _richardson(y: np.ndarray, t: np.ndarray) -> float:
    """Error estimate of the 1 ms cumulative trapezoid: (I_h - I_2h) / 3 (the
    trapezoid's error is ~c h^2), over the whole run."""
    return float(np.max(np.abs(_cumtrapz(y, t)[::2] - _cumtrapz(y[::2], t[::2]))) / 3.0)


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
@pytest.mark.parametrize("run_name", ["offset_run", "tight_run"])
def test_adaptation_laws_by_quadrature(request, run_name):
    """Recompute varpi from the result's e, de, e_m, de_m, then A_hat, B_hat, c_hat
    (eqs. 21-23, integral plus proportional part) by trapezoidal quadrature.

    The tolerance is the sum of the quadrature error (2x its Richardson estimate)
    and the solver's error on the integrated integrals (10x its local tolerance
    ``rtol |I| + atol``), times the gain's norm. Both runs use 100x tighter
    tolerances than the default: at the default ones the solver's global error on
    the 10 s integrals (~2e-7 on A_hat) exceeds the 1 ms trapezoid's (~7e-9).
    Dropping the proportional or the integral part, or a sign, changes the result
    by orders of magnitude more."""
    res = request.getfixturevalue(run_name)
    g = AdaptiveGains.paper()
    opts = res.stats
    t, e, de = res.t, res.e, res.de
    diag = res.diagnostics
    # e, de are r_d - r and its rate (eq. 6), r_d from the scenario's formula written out
    d = res.scenario["desired"]
    angle = d["omega"] * t[:, None] + d["phase"]
    r_d = np.asarray(d["offset"]) + np.asarray(d["amplitude"]) * np.cos(angle)
    dr_d = -np.asarray(d["amplitude"]) * d["omega"] * np.sin(angle)
    np.testing.assert_allclose(e, r_d - res.r, atol=1e-15)
    np.testing.assert_allclose(de, dr_d - res.dr, atol=1e-14)
    varpi = (e - diag["e_m"]) @ g.P_1 + (de - diag["de_m"]) @ g.P_2  # P_1^T xi + P_2^T xi_dot
    np.testing.assert_allclose(diag["varpi"], varpi, rtol=1e-12, atol=1e-15)
    assert np.max(np.abs(varpi)) > 1e-2  # the adaptation is really at work

    outer_de = varpi[:, :, None] * de[:, None, :]
    outer_e = varpi[:, :, None] * e[:, None, :]
    checks = [
        ("c_hat", varpi, g.Q_c, lambda i, p: g.c_hat0 - (i + p) @ g.Q_c.T, varpi),
        ("A_hat", outer_de, g.Q_a, lambda i, p: g.A_hat0 + g.Q_a @ (i + p), outer_de),
        ("B_hat", outer_e, g.Q_b, lambda i, p: g.B_hat0 + g.Q_b @ (i + p), outer_e),
    ]
    for name, integrand, Q, law, proportional in checks:
        integral = _cumtrapz(integrand, t)
        expected = law(integral, proportional)
        q_norm = np.linalg.norm(Q, np.inf)
        solver = 10.0 * (opts["rtol"] * np.max(np.abs(integral)) + opts["atol"])
        tol = q_norm * (2.0 * _richardson(integrand, t) + solver)
        actual = diag[name]
        assert np.max(np.abs(actual - expected)) <= tol, name
        # sensitivity: the proportional part alone is far above the tolerance
        assert q_norm * np.max(np.abs(proportional)) > 10 * tol, name


def test_reference_model_closed_form(offset_run):
    """e_m, de_m against x_m(t) = expm(M_x t) x_m(0) with M_x = [[0, I], [-B_m, -A_m]]
    (eq. 8), x_m(0) = (e(0), e_dot(0)) (SPEC-NOTES). The solver keeps the local
    error below rtol |x| + atol; 10x that bounds the global error of this
    exponentially stable linear subsystem."""
    res = offset_run
    e_m, de_m = res.diagnostics["e_m"], res.diagnostics["de_m"]
    g = AdaptiveGains.paper()
    np.testing.assert_array_equal(e_m[0], res.e[0])
    np.testing.assert_array_equal(de_m[0], res.de[0])
    np.testing.assert_allclose(res.e[0], [-0.02, 0.01], atol=1e-12)  # e = r_d - r, r = r_d + offset
    assert np.max(np.abs(res.de[0])) > 0.01  # e_dot(0) = r_dot_d(0) != 0 with the phase
    m = 2
    M_x = np.block([[np.zeros((m, m)), np.eye(m)], [-g.B_m, -g.A_m]])
    x0 = np.concatenate([res.e[0], res.de[0]])
    every = slice(None, None, 20)  # every 20th sample: 101 matrix exponentials
    X = np.array([scipy.linalg.expm(M_x * tk) @ x0 for tk in res.t[every]])
    tol = 10.0 * (res.stats["rtol"] * np.max(np.abs(X)) + res.stats["atol"])
    np.testing.assert_allclose(e_m[every], X[:, :m], rtol=0.0, atol=tol)
    np.testing.assert_allclose(de_m[every], X[:, m:], rtol=0.0, atol=tol)
    assert np.max(np.abs(X[:, m:])) > 1e3 * tol  # far from trivially satisfied
    assert np.max(np.abs(e_m[-1])) < 1e-6  # decayed (eigenvalues -10 +- 17.3 i)


def test_diagnostics_are_also_attributes(offset_run):
    """``result.A_hat`` reads ``result.diagnostics["A_hat"]`` (the same array)."""
    for name in ("u0", "e_m", "de_m", "varpi", "A_hat", "B_hat", "c_hat"):
        assert getattr(offset_run, name) is offset_run.diagnostics[name], name


# ------------------------------------------------------- integration accuracy


@pytest.mark.numerics  # case 3: two integrations at different tolerances
def test_default_tolerances_are_accurate_to_1e7_m(paper_run, tight_run):
    assert tight_run.stats["rtol"] == pytest.approx(paper_run.stats["rtol"] / 100)
    np.testing.assert_array_equal(tight_run.t, paper_run.t)
    assert np.max(np.abs(paper_run.r - tight_run.r)) < 1e-7
    assert np.max(np.abs(paper_run.r - tight_run.r)) > 0.0  # they are different runs
