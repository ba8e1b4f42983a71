"""The fixed-step holds' compiled arithmetic (impedance.sim.stages) against
NumPy, and the stiffness estimate on linear systems whose rate is known."""

from __future__ import annotations

import math

import numpy as np
import pytest

from impedance.sim.stages import (
    axpy,
    rk4_step,
    stiffness_estimate,
    stiffness_estimate_end,
    trapezoid,
)


@pytest.fixture
def vectors():
    rng = np.random.default_rng(11)
    return [rng.normal(size=6) for _ in range(5)]


def test_the_updates_are_numpys(vectors):
    """Each update writes NumPy's arithmetic, to the bit (the same operations in
    the same order), into ``out`` and touches no input."""
    y, k1, k2, k3, k4 = vectors
    h = 1e-3
    inputs = [v.copy() for v in vectors]
    out = np.full_like(y, np.nan)
    axpy(y, h, k1, out)
    np.testing.assert_array_equal(out, y + h * k1)
    trapezoid(y, h / 2, k1, k2, out)
    np.testing.assert_array_equal(out, y + h / 2 * (k1 + k2))
    rk4_step(y, h, k1, k2, k3, k4, out)
    np.testing.assert_array_equal(out, y + h / 6 * (k1 + k4 + 2.0 * (k2 + k3)))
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


def test_the_estimate_from_halves_is_the_joined_ones(vectors):
    """Heun's last stage given as ``dq`` and ``ddq`` (not joined) gives the
    estimate of the joined vector to the bit, NaN included."""
    k1, k2, k3 = vectors[:3]
    for split in (0, 2, 3, 6):
        head, tail = k3[:split].copy(), k3[split:].copy()
        assert stiffness_estimate_end(k1, k2, head, tail, 2.0) == stiffness_estimate(
            k1, k2, k3, 2.0
        )
    tail = k3[3:].copy()
    tail[-1] = math.nan
    assert math.isnan(stiffness_estimate_end(k1, k2, k3[:3].copy(), tail, 2.0))
