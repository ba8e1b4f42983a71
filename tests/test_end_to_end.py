"""End to end against an independent implementation.

``benchmarks/plain_numpy.py`` re-implements the paper's Section 5 from the
textbook closed-form two-link dynamics, with the control law, the adaptation
laws (21)-(23), the reference model (8) and the contact (5) written out again
by hand, and no Pinocchio. At the same solver settings both integrate the same
ODE, in different arithmetic: their samples agree to the integrator's accuracy
(tests/support/tolerance.py, case 3: ``10 (rtol · scale + atol)``, 3e-5 rad in
``q``; measured here 1e-15 rad, but a step accepted on one CPU and rejected on
another moves them by a local error bound). A sign, index or frame error
anywhere in the package shows up as millimetres, and a 0.1 % change of the
contact stiffness is caught (``test_a_planted_error_is_caught``).
"""

from __future__ import annotations

import numpy as np
import pytest

import impedance
from benchmarks import plain_numpy
from impedance.scenario import load_scenario
from tests.support.oracle_compare import assert_field_matches

pytestmark = [pytest.mark.numerics, pytest.mark.slow]  # another implementation; 10 s runs
RTOL, ATOL = 3e-6, 1e-9
SOLVER = {"simulation.method": "RK45", "simulation.rtol": RTOL, "simulation.atol": ATOL}
"""A one-step method (LSODA's stiffness switching and finite-difference Jacobians
would add their own round-off dependence)."""
FIELDS = ("q", "r", "f", "e", "tau", "A_hat", "c_hat")


@pytest.fixture(scope="module")
def runs():
    package = impedance.simulate(load_scenario("paper").with_overrides(SOLVER))
    opts = package.stats
    assert opts["method"] == "RK45"
    plain = plain_numpy.run(
        horizon=package.scenario["simulation"]["horizon"],
        dt=package.scenario["simulation"]["sample_period"],
        rtol=opts["rtol"],
        atol=opts["atol"],
        method=opts["method"],
    )
    return package, plain


def test_same_samples(runs):
    package, plain = runs
    assert package.complete
    assert package.t[-1] == 10.0
    np.testing.assert_array_equal(package.t, plain.t)


@pytest.mark.parametrize("field", FIELDS)
def test_package_matches_plain_implementation(runs, field):
    assert_field_matches(*runs, field, RTOL, ATOL)


def test_a_planted_error_is_caught(runs, monkeypatch):
    """The tolerance means something: the plain run with its contact stiffness
    K_E 0.1 % off (150.15 N/m), over the first 2 s, fails the comparison of the
    force (measured 33 tolerances) and the torque (29)."""
    package, _ = runs
    monkeypatch.setattr(plain_numpy, "K_E", plain_numpy.K_E * 1.001)
    planted = plain_numpy.run(
        horizon=2.0, dt=package.scenario["simulation"]["sample_period"], rtol=RTOL, atol=ATOL
    )
    samples = len(planted.t)
    np.testing.assert_array_equal(package.t[:samples], planted.t)
    for field in ("f", "tau"):
        with pytest.raises(AssertionError, match="max difference"):
            assert_field_matches(package, planted, field, RTOL, ATOL, samples=samples)
    # the unplanted fields of that prefix still agree: the prefix is comparable
    assert_field_matches(package, planted, "q", RTOL, ATOL, samples=samples)


def test_plain_run_is_not_trivial(runs):
    """The comparison above means something only if the run moves and adapts."""
    _, plain = runs
    assert np.ptp(plain.r[:, 0]) > 0.15  # the tip sweeps +-0.1 m in x
    assert np.max(np.abs(plain.c_hat - plain.c_hat[0])) > 0.1  # c_hat adapts
