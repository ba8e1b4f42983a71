"""End to end against an independent implementation.

``benchmarks/plain_numpy.py`` re-implements the paper's Section 5 from the
textbook closed-form two-link dynamics, with the control law, the adaptation
laws (21)-(23), the reference model (8) and the contact (5) written out again
by hand, and no Pinocchio. At the same solver settings both integrate the same
ODE, so their samples must agree to round-off accumulated over the run, far
below the 1e-7 m integration tolerance; a sign, index or frame error anywhere
in the package would show up as a difference of millimetres.
"""

from __future__ import annotations

import numpy as np
import pytest

import impedance
from benchmarks import plain_numpy
from impedance.scenario import load_scenario
from tests.support.oracle_compare import assert_field_matches

SOLVER = {"simulation.method": "RK45", "simulation.rtol": 3e-6, "simulation.atol": 1e-9}
"""A one-step method: its step sequence is a smooth function of the state, so
round-off does not change it (LSODA's stiffness switching and finite-difference
Jacobians can, which would blur the comparison to the solver's tolerance)."""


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


@pytest.mark.parametrize(
    ("field", "tolerance"),
    [
        ("q", 1e-10),  # [rad]
        ("r", 1e-10),  # [m]
        ("f", 1e-8),  # [N] = K_e (150 N/m) x position round-off
        ("e", 1e-10),  # [m]
        ("tau", 1e-9),  # [N m]
        ("A_hat", 1e-10),  # [1/s]
        ("c_hat", 1e-10),  # [m/s^2]
    ],
)
def test_package_matches_plain_implementation(runs, field, tolerance):
    assert_field_matches(*runs, field, tolerance)


def test_plain_run_is_not_trivial(runs):
    """The comparison above means something only if the run moves and adapts."""
    _, plain = runs
    assert np.ptp(plain.r[:, 0]) > 0.15  # the tip sweeps +-0.1 m in x
    assert np.max(np.abs(plain.c_hat - plain.c_hat[0])) > 0.1  # c_hat adapts
