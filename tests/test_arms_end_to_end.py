"""The redundant-arm path end to end, against an independent implementation.

``benchmarks/plain_arms.py`` re-implements ``sims/panda_plane.toml`` with plain
NumPy and Pinocchio: the operational-space terms from explicit inverses
(``inv(J M⁻¹ Jᵀ)``, ``J̄``, ``N``), the adaptive law, the orientation impedance,
the posture task, the payload and the contact written out again by hand, its
own initial posture (pseudo-inverse Newton steps). At the same one-step solver
settings both integrate the same ODE, in different arithmetic: their samples
agree to the integrator's accuracy (tests/support/tolerance.py, case 3:
``10 (rtol · scale + atol)``, 1e-5 rad in q; measured here 5e-15 rad, but a step
accepted on one CPU and rejected on another moves them by a local error bound).
A frame, row, sign or ordering error anywhere in the package's task spaces,
torque map, posture or orientation shows up as millimetres, and a 0.1 % change
of the payload is caught (``test_a_planted_error_is_caught``).

The runs cover the first 4 s of the scenario's 12 s: one turn of the circle,
the press on the plane and the payload's adaptation (what
``test_plain_run_is_not_trivial`` checks); the rest repeats the turn.
"""

from __future__ import annotations

import numpy as np
import pytest

import impedance
from benchmarks import plain_arms
from impedance.scenario import load_scenario
from tests.support.oracle_compare import assert_field_matches

pytestmark = [pytest.mark.numerics, pytest.mark.slow]  # another implementation; ~15 s

RTOL, ATOL = 1e-6, 1e-9
HORIZON = 4.0  # [s]: one turn of the circle (period 4 s)
SOLVER = {
    "simulation.method": "RK45",
    "simulation.rtol": RTOL,
    "simulation.atol": ATOL,
    "simulation.horizon": HORIZON,
}
FIELDS = ("q", "r", "e", "f", "tau", "c_hat")


@pytest.fixture(scope="module")
def runs():
    package = impedance.simulate(load_scenario("panda_plane").with_overrides(SOLVER))
    plain = plain_arms.run(horizon=HORIZON, rtol=RTOL, atol=ATOL, method="RK45")
    return package, plain


def test_same_samples(runs):
    package, plain = runs
    assert package.complete
    np.testing.assert_array_equal(package.t, plain.t)


@pytest.mark.parametrize("field", FIELDS)
def test_package_matches_plain_implementation(runs, field):
    assert_field_matches(*runs, field, RTOL, ATOL)


def test_a_planted_error_is_caught(runs, monkeypatch):
    """The tolerance means something: the plain run with a payload 0.1 % heavier
    (1.001 kg), over the first 0.25 s, fails the comparison of the force
    (measured 28 tolerances), the torque (18) and c_hat (99)."""
    package, _ = runs
    monkeypatch.setattr(plain_arms, "PAYLOAD", plain_arms.PAYLOAD * 1.001)
    planted = plain_arms.run(horizon=0.25, rtol=RTOL, atol=ATOL, method="RK45")
    samples = len(planted.t)
    np.testing.assert_array_equal(package.t[:samples], planted.t)
    for field in ("f", "tau", "c_hat"):
        with pytest.raises(AssertionError, match="max difference"):
            assert_field_matches(package, planted, field, RTOL, ATOL, samples=samples)


def test_plain_run_is_not_trivial(runs):
    """The comparison means something only if the run moves, presses and adapts."""
    _, plain = runs
    assert np.ptp(plain.r[:, 0]) > 0.09  # the 0.1 m circle
    assert np.abs(plain.f).max() > 10.0  # the 15 N on the plane
    assert np.max(np.abs(plain.c_hat - plain.c_hat[0])) > 0.5  # c_hat learns the payload
    assert np.ptp(plain.q[:, 0]) > 0.05  # the null space moves (joint 1)
