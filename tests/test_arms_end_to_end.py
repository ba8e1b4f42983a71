"""The redundant-arm path end to end, against an independent implementation.

``benchmarks/plain_arms.py`` re-implements ``sims/panda_plane.toml`` with plain
NumPy and Pinocchio: the operational-space terms from explicit inverses
(``inv(J M⁻¹ Jᵀ)``, ``J̄``, ``N``), the adaptive law, the orientation impedance,
the posture task, the payload and the contact written out again by hand, its
own initial posture (pseudo-inverse Newton steps). At the same one-step solver
settings both integrate the same ODE, so their samples agree to round-off
accumulated over the run (measured: 5e-15 rad in q, 2e-11 N m in tau), far below
the 1e-7 integration tolerance: a frame, row, sign or ordering error anywhere in
the package's task spaces, torque map, posture or orientation would show up as
a difference of millimetres.
"""

from __future__ import annotations

import numpy as np
import pytest

import impedance
from benchmarks import plain_arms
from impedance.scenario import load_scenario
from tests.support.oracle_compare import assert_field_matches

SOLVER = {"simulation.method": "RK45", "simulation.rtol": 1e-6, "simulation.atol": 1e-9}


@pytest.fixture(scope="module")
def runs():
    package = impedance.simulate(load_scenario("panda_plane").with_overrides(SOLVER))
    plain = plain_arms.run(rtol=1e-6, atol=1e-9, method="RK45")
    return package, plain


def test_same_samples(runs):
    package, plain = runs
    assert package.complete
    np.testing.assert_array_equal(package.t, plain.t)


@pytest.mark.parametrize(
    ("field", "tolerance"),
    [
        ("q", 1e-10),  # [rad]
        ("r", 1e-10),  # [m]
        ("e", 1e-10),  # [m]
        ("f", 1e-7),  # [N] = K_e (3000 N/m) x position round-off
        ("tau", 1e-8),  # [N m]
        ("c_hat", 1e-8),  # [m/s^2]
    ],
)
def test_package_matches_plain_implementation(runs, field, tolerance):
    assert_field_matches(*runs, field, tolerance)


def test_plain_run_is_not_trivial(runs):
    """The comparison means something only if the run moves, presses and adapts."""
    _, plain = runs
    assert np.ptp(plain.r[:, 0]) > 0.09  # the 0.1 m circle
    assert np.abs(plain.f).max() > 10.0  # the 15 N on the plane
    assert np.max(np.abs(plain.c_hat - plain.c_hat[0])) > 0.5  # c_hat learns the payload
    assert np.ptp(plain.q[:, 0]) > 0.05  # the null space moves (joint 1)
