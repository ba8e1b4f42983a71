"""Unmeasured disturbance forces (impedance.environment.disturbance): NoDisturbance,
RotatingDisturbance, BandLimitedDisturbance, the Disturbance protocol, and
validation errors that name the parameter."""

from __future__ import annotations

import numpy as np
import pytest

from impedance.environment.disturbance import (
    BandLimitedDisturbance,
    Disturbance,
    NoDisturbance,
    RotatingDisturbance,
)
from impedance.errors import InvalidInputError

EPS = np.finfo(float).eps


def test_rotating_disturbance_has_constant_norm(rng):
    dist = RotatingDisturbance(amplitude=0.25, omega=5.0)
    assert isinstance(dist, Disturbance)
    assert dist.bound == 0.25
    t = rng.uniform(0.0, 100.0, 10_000)
    f = dist.force(t)
    assert f.shape == (10_000, 2)
    # cos^2 + sin^2 = 1 to a couple of ulps: the norm is the amplitude to ~4 eps.
    np.testing.assert_allclose(np.linalg.norm(f, axis=1), 0.25, rtol=4 * EPS, atol=0.0)
    np.testing.assert_allclose(f, 0.25 * np.c_[np.cos(5 * t), np.sin(5 * t)], atol=1e-15)
    np.testing.assert_allclose(dist.force(0.3), 0.25 * np.array([np.cos(1.5), np.sin(1.5)]))


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"amplitude": -0.1}, r"disturbance\.amplitude: must be finite and >= 0 \[N\], got -0\.1"),
        ({"amplitude": np.nan}, r"disturbance\.amplitude: must be finite"),
        ({"amplitude": "big"}, r"disturbance\.amplitude: expected a number \[N\], got 'big'"),
        ({"amplitude": True}, r"disturbance\.amplitude: expected a number"),
        ({"omega": np.inf}, r"disturbance\.omega: must be finite \[rad/s\], got inf"),
        ({"omega": None}, r"disturbance\.omega: expected a number"),
    ],
)
def test_rotating_disturbance_rejects_bad_parameters(kwargs, match):
    with pytest.raises(InvalidInputError, match=match):
        RotatingDisturbance(**kwargs)


@pytest.mark.parametrize(("bound", "dim"), [(0.25, 2), (1.0, 3)])
def test_band_limited_disturbance_is_bounded(rng, bound, dim):
    dist = BandLimitedDisturbance(bound=bound, cutoff=2.0, seed=7, dim=dim)
    assert isinstance(dist, Disturbance)
    t = rng.uniform(0.0, 1e4, 100_000)
    norm = np.linalg.norm(dist.force(t), axis=1)
    # The bound holds by the triangle inequality; rounding can exceed it by ~ulps.
    assert np.max(norm) <= bound * (1.0 + 1e-12)
    # ... and it is not trivially small: the random force uses a good part of it.
    assert np.max(norm) > 0.3 * bound


def test_band_limited_disturbance_is_seeded():
    t = np.linspace(0.0, 50.0, 5001)
    a = BandLimitedDisturbance(seed=3).force(t)
    b = BandLimitedDisturbance(seed=3).force(t)
    c = BandLimitedDisturbance(seed=4).force(t)
    np.testing.assert_array_equal(a, b)
    assert np.max(np.abs(a - c)) > 0.01  # a different seed, a visibly different force
    # scalar evaluation: the same numbers (to rounding of t = 50 * 125 / 5000)
    np.testing.assert_allclose(BandLimitedDisturbance(seed=3).force(t[125]), a[125], atol=1e-16)
    assert BandLimitedDisturbance(seed=3).force(t[125]).shape == (2,)


@pytest.mark.parametrize("cutoff", [0.5, 2.0, 5.0])
def test_band_limited_disturbance_has_no_content_above_cutoff(cutoff):
    """Hann-windowed FFT of a long record: the window's sidelobes fall as 1/k^3 in
    amplitude, so the leakage of a tone 0.5 cutoff away (hundreds of bins) is far
    below 1e-6 of the energy; a frequency above the cutoff would put O(1/components)
    of the energy there."""
    dist = BandLimitedDisturbance(bound=0.25, cutoff=cutoff, seed=11, components=12)
    fs = 20.0 * cutoff
    n = 2**16
    t = np.arange(n) / fs
    f = dist.force(t) * np.hanning(n)[:, None]
    power = np.sum(np.abs(np.fft.rfft(f, axis=0)) ** 2, axis=1)
    freq = np.fft.rfftfreq(n, 1.0 / fs)
    total = power.sum()
    assert total > 0.0
    assert power[freq > 1.5 * cutoff].sum() < 1e-6 * total
    # and the content really is spread below the cutoff, not at DC only
    assert power[(freq > 0.05 * cutoff) & (freq <= cutoff)].sum() > 0.9 * total


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"bound": -1.0}, r"disturbance\.bound: must be finite and >= 0 \[N\]"),
        ({"bound": "0.25"}, r"disturbance\.bound: expected a number"),
        ({"cutoff": 0.0}, r"disturbance\.cutoff: must be finite and > 0 \[Hz\], got 0\.0"),
        ({"cutoff": np.inf}, r"disturbance\.cutoff: must be finite"),
        ({"components": 0}, r"disturbance\.components: expected an integer >= 1, got 0"),
        ({"components": 2.5}, r"disturbance\.components: expected an integer, got 2\.5"),
        ({"seed": -1}, r"disturbance\.seed: expected an integer >= 0"),
        ({"seed": 1.5}, r"disturbance\.seed: expected an integer"),
        ({"dim": 0}, r"disturbance dim: expected an integer >= 1"),
        ({"dim": True}, r"disturbance dim: expected an integer, got True"),
    ],
)
def test_band_limited_disturbance_rejects_bad_parameters(kwargs, match):
    with pytest.raises(InvalidInputError, match=match):
        BandLimitedDisturbance(**kwargs)


def test_no_disturbance_is_zero():
    dist = NoDisturbance(dim=3)
    assert isinstance(dist, Disturbance)
    assert dist.bound == 0.0
    np.testing.assert_array_equal(dist.force(1.0), np.zeros(3))
    np.testing.assert_array_equal(dist.force(np.linspace(0, 1, 7)), np.zeros((7, 3)))
    for t in (1.0, 1, np.float64(1.0), np.array(1.0)):  # a float takes a shortcut; same shape
        assert dist.force(t).shape == (3,), type(t)


@pytest.mark.parametrize(
    ("dim", "match"),
    [
        (0, r"disturbance dim: expected an integer >= 1, got 0"),
        (2.0, r"disturbance dim: expected an integer, got 2\.0"),
        ("2", r"disturbance dim: expected an integer, got '2'"),
        (True, r"disturbance dim: expected an integer, got True"),
    ],
)
def test_no_disturbance_rejects_a_bad_dimension(dim, match):
    with pytest.raises(InvalidInputError, match=match):
        NoDisturbance(dim=dim)


def test_no_disturbance_bound_cannot_contradict_its_force():
    """The Disturbance protocol promises ``bound >= ||f_tilde(t)||``; for a zero force
    a negative or NaN bound breaks it, so it must be refused (or not settable)."""
    for bound in (-1.0, np.nan):
        try:
            dist = NoDisturbance(dim=2, bound=bound)
        except (InvalidInputError, TypeError):
            continue
        assert dist.bound >= np.linalg.norm(dist.force(0.0)), bound
