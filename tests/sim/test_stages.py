"""The fixed-step holds' compiled arithmetic (impedance.sim.stages) against
NumPy, and the stiffness estimate on linear systems whose rate is known."""

from __future__ import annotations

import math

import numpy as np
import pytest

from impedance.sim.stages import axpy, rk4_step, stiffness_estimate, trapezoid


@pytest.fixture
def vectors():
    rng = np.random.default_rng(11)
    return [rng.normal(size=6) for _ in range(5)]


def test_the_updates_are_numpys(vectors):
    """Each update is NumPy's arithmetic, to the bit (the same operations in
    the same order), in a new array, and touches no input."""
    y, k1, k2, k3, k4 = vectors
    h = 1e-3
    inputs = [v.copy() for v in vectors]
    np.testing.assert_array_equal(axpy(y, h, k1), y + h * k1)
    np.testing.assert_array_equal(trapezoid(y, h / 2, k1, k2), y + h / 2 * (k1 + k2))
    np.testing.assert_array_equal(
        rk4_step(y, h, k1, k2, k3, k4), y + h / 6 * (k1 + k4 + 2.0 * (k2 + k3))
    )
    for before, after in zip(inputs, vectors, strict=True):
        np.testing.assert_array_equal(after, before)


@pytest.mark.parametrize("rate", [-50.0, -3.0, 200.0])
def test_the_estimate_is_h_lambda_on_a_linear_system(rate):
    """On y' = λ y (each axis) both methods' stage relations are exact, so the
    estimate is h |λ| to rounding: RK4's k3 - k2 = (h/2) λ (k2 - k1), and
    Heun's end derivative minus its predictor's, the same."""
    h, y = 1e-3, np.array([1.0, -2.0, 0.5])

    def f(x):
        return rate * x

    k1 = f(y)
    k2 = f(y + h / 2 * k1)
    k3 = f(y + h / 2 * k2)  # RK4's first three stages
    assert stiffness_estimate(k1, k2, k3, 2.0) == pytest.approx(h * abs(rate), rel=1e-9)
    k2 = f(y + h * k1)
    k3 = f(y + h / 2 * (k1 + k2))  # Heun: predictor, then the end state
    assert stiffness_estimate(k1, k2, k3, 2.0) == pytest.approx(h * abs(rate), rel=1e-9)


def test_the_estimate_without_spread_or_with_nan():
    k = np.ones(4)
    assert stiffness_estimate(k, k, k, 2.0) == 0.0
    bad = k.copy()
    bad[2] = math.nan
    assert math.isnan(stiffness_estimate(k, k + 1.0, bad, 2.0))
    bad[2] = math.inf
    assert math.isnan(stiffness_estimate(k, k + 1.0, bad, 2.0))
