"""Regularised Coulomb friction (impedance.environment.friction): it opposes the
slip, stays below μ f_n and goes to zero smoothly at zero slip."""

from __future__ import annotations

import numpy as np
import pytest

from impedance.environment.friction import RegularisedCoulomb
from impedance.errors import InvalidInputError

FRICTION = RegularisedCoulomb(mu=0.3, speed=5e-3)


@pytest.mark.parametrize("dim", [2, 3])
def test_opposes_the_tangential_velocity(rng, dim):
    v = rng.normal(scale=0.05, size=(500, dim))
    f_n = rng.uniform(0.0, 200.0, 500)
    f = FRICTION.force(f_n, v)
    assert f.shape == v.shape
    dot = np.sum(f * v, axis=1)
    assert np.all(dot <= 0.0)
    # antiparallel: f = -alpha v with alpha >= 0, the same for every component
    alpha = -dot / np.sum(v * v, axis=1)
    np.testing.assert_allclose(f, -alpha[:, None] * v, rtol=1e-12, atol=1e-12)


def test_bounded_by_mu_f_n_and_tends_to_it(rng):
    v = rng.normal(scale=0.05, size=(500, 2))
    f_n = rng.uniform(0.0, 200.0, 500)
    magnitude = np.linalg.norm(FRICTION.force(f_n, v), axis=1)
    assert np.all(magnitude <= FRICTION.mu * f_n)
    # far above the regularising speed it is Coulomb's mu f_n (to (v_eps / v)^2 / 2)
    fast = np.array([[2.0, 0.0]])
    ratio = np.linalg.norm(FRICTION.force(100.0, fast)) / (FRICTION.mu * 100.0)
    assert ratio == pytest.approx(1.0, abs=0.5 * (FRICTION.speed / 2.0) ** 2 * 1.01)


def test_smooth_to_zero_at_zero_slip():
    """f_t(0) = 0, and near it f_t is the viscous -(mu f_n / v_eps) v (the
    derivative at zero slip, checked by central differences along each axis)."""
    f_n = 80.0
    zero = FRICTION.force(f_n, np.zeros(2))
    np.testing.assert_array_equal(zero, 0.0)
    slope = -FRICTION.mu * f_n / FRICTION.speed
    h = 1e-7
    for axis in range(2):
        v = np.zeros(2)
        v[axis] = h
        derivative = (FRICTION.force(f_n, v) - FRICTION.force(f_n, -v)) / (2 * h)
        expected = np.zeros(2)
        expected[axis] = slope
        np.testing.assert_allclose(derivative, expected, rtol=1e-6, atol=1e-9)
    # and it is continuous: |f_t| <= (mu f_n / v_eps) |v| for every slip
    for speed in (1e-9, 1e-6, 1e-3):
        v = np.array([speed, -speed])
        assert np.linalg.norm(FRICTION.force(f_n, v)) <= -slope * np.linalg.norm(v)


def test_no_normal_force_no_friction(rng):
    v = rng.normal(size=(10, 2))
    np.testing.assert_array_equal(FRICTION.force(np.zeros(10), v), 0.0)


@pytest.mark.parametrize(
    ("kwargs", "key"),
    [
        ({"mu": -0.1}, r"environment\.friction\.mu"),
        ({"mu": 0.3, "speed": 0.0}, r"environment\.friction\.speed"),
        ({"mu": 0.3, "speed": -1e-3}, r"environment\.friction\.speed"),
        ({"mu": float("inf")}, r"environment\.friction\.mu"),
    ],
)
def test_bad_parameters_name_the_key(kwargs, key):
    with pytest.raises(InvalidInputError, match=key):
        RegularisedCoulomb(**kwargs)


def test_description():
    assert FRICTION.as_dict() == {"kind": "regularised_coulomb", "mu": 0.3, "speed": 5e-3}
