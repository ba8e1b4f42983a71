"""What the controller measures in sampled mode: impedance.environment.sensor
(SensorModel, SensorState, Reading), fed by hand. The sensor in the closed
loop: tests/sim/test_sampled.py."""

from __future__ import annotations

import numpy as np
import pytest

from impedance.environment.sensor import Reading, SensorModel, SensorState
from impedance.errors import InvalidInputError, ScenarioError

PERIOD = 1e-3  # [s]


def _feed(sensor: SensorModel, q, dq, f, f0=None):
    """Readings of ``sensor`` fed the rows of q, dq, f (one per control sample)."""
    steps = len(q)
    noise = sensor.noise(steps)
    state = sensor.initial_state(q[0], dq[0], f[0] if f0 is None else f0)
    out = []
    for k in range(steps):
        reading, state = sensor.step(state, PERIOD, q[k], dq[k], f[k], noise[k])
        out.append(reading)
    return Reading(*(np.array(x) for x in zip(*out, strict=True)))


def _signals(rng, steps):
    return rng.normal(size=(steps, 2)), rng.normal(size=(steps, 2)), rng.normal(size=(steps, 2))


def test_ideal_sensor_passes_everything_through_exactly(rng):
    sensor = SensorModel(2)
    assert sensor.ideal
    assert sensor.imperfections() == []
    q, dq, f = _signals(rng, 50)
    reading = _feed(sensor, q, dq, f)
    for got, sent in zip(reading, (q, dq, f), strict=True):
        np.testing.assert_array_equal(got, sent)


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_noise_is_seeded_white_with_the_stated_std():
    sensor = SensorModel(2, noise_std=0.3, bias=[0.5, -1.0], seed=7)
    steps = 40_000
    f = np.tile([2.0, 3.0], (steps, 1))
    zeros = np.zeros((steps, 2))
    error = _feed(sensor, zeros, zeros, f).f - f - sensor.bias
    assert np.all(np.abs(error.mean(axis=0)) < 4 * 0.3 / np.sqrt(steps))
    np.testing.assert_allclose(error.std(axis=0), 0.3, rtol=0.03)
    lag1 = np.mean(error[1:] * error[:-1], axis=0) / error.var(axis=0)
    assert np.all(np.abs(lag1) < 4 / np.sqrt(steps))  # white
    np.testing.assert_array_equal(sensor.noise(100), sensor.noise(1000)[:100])
    np.testing.assert_array_equal(
        sensor.noise(100), SensorModel(2, noise_std=0.3, seed=7).noise(100)
    )
    assert not np.allclose(sensor.noise(100), SensorModel(2, noise_std=0.3, seed=8).noise(100))


def test_no_noise_draws_zeros():
    np.testing.assert_array_equal(SensorModel(3, seed=5).noise(4), np.zeros((4, 3)))


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_low_pass_filter_step_response_and_noise_variance():
    """One pole at exp(-2 pi f_c T): a unit step applied at k = 0 reads
    ``1 - exp(-2 pi f_c (k + 1) T)``; white noise of variance s^2 comes out with
    the AR(1) variance ``s^2 alpha / (2 - alpha)``, alpha = 1 - exp(-2 pi f_c T)."""
    cutoff, steps = 20.0, 300
    sensor = SensorModel(2, filter_cutoff=cutoff)
    zeros = np.zeros((steps, 2))
    step = np.ones((steps, 2))
    got = _feed(sensor, zeros, zeros, step, f0=np.zeros(2)).f
    k = np.arange(steps)[:, None]
    expected = 1.0 - np.exp(-2 * np.pi * cutoff * (k + 1) * PERIOD)
    np.testing.assert_allclose(got, np.broadcast_to(expected, got.shape), rtol=0, atol=1e-12)

    noisy = SensorModel(2, noise_std=1.0, filter_cutoff=cutoff, seed=3)
    n = 60_000
    out = _feed(noisy, np.zeros((n, 2)), np.zeros((n, 2)), np.zeros((n, 2))).f
    alpha = 1.0 - np.exp(-2 * np.pi * cutoff * PERIOD)
    assert noisy.filter_gain(PERIOD) == pytest.approx(alpha, rel=1e-15)
    np.testing.assert_allclose(out[1000:].var(axis=0), alpha / (2 - alpha), rtol=0.06)
    assert SensorModel(2).filter_gain(PERIOD) == 1.0  # no filter: pass-through


def test_delay_holds_whole_samples_of_q_dq_and_f(rng):
    d, steps = 3, 12
    q, dq, f = _signals(rng, steps)
    sensor = SensorModel(2, delay_samples=d, bias=[0.25, -0.5])
    reading = _feed(sensor, q, dq, f)
    np.testing.assert_array_equal(reading.q[d:], q[:-d])
    np.testing.assert_array_equal(reading.dq[d:], dq[:-d])
    np.testing.assert_allclose(reading.f[d:], f[:-d] + sensor.bias, rtol=0, atol=1e-15)
    # before t = 0 the arm rested at its initial state, the sensor settled on it
    np.testing.assert_array_equal(reading.q[:d], np.tile(q[0], (d, 1)))
    np.testing.assert_array_equal(reading.dq[:d], np.tile(dq[0], (d, 1)))
    np.testing.assert_allclose(reading.f[:d], np.tile(f[0] + sensor.bias, (d, 1)), atol=1e-15)


def test_step_is_a_pure_function_of_the_state(rng):
    """SensorModel.step never changes the state it is given: the same state and
    inputs give the same reading and next state (a solver may retry)."""
    sensor = SensorModel(2, filter_cutoff=30.0, delay_samples=2, noise_std=0.1, seed=1)
    q, dq, f = _signals(rng, 1)
    state = sensor.initial_state(q[0], dq[0], f[0])
    assert isinstance(state, SensorState)
    assert state.history.shape == (2, 2 + 2 + 2)
    copy = SensorState(state.filtered.copy(), state.history.copy())
    noise = sensor.noise(1)[0]
    first = sensor.step(state, PERIOD, q[0] + 1, dq[0], f[0] + 1, noise)
    np.testing.assert_array_equal(state.filtered, copy.filtered)
    np.testing.assert_array_equal(state.history, copy.history)
    again = sensor.step(state, PERIOD, q[0] + 1, dq[0], f[0] + 1, noise)
    for a, b in zip(first.reading, again.reading, strict=True):
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(first.state.history, again.state.history)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"noise_std": -0.1}, "noise_std"),
        ({"filter_cutoff": float("inf")}, "filter_cutoff"),
        ({"delay_samples": 1.5}, "delay_samples"),
        ({"seed": -1}, "seed"),
        ({"bias": [1.0, 2.0, 3.0]}, "bias"),
    ],
)
def test_bad_sensor_settings_are_rejected(kwargs, match):
    with pytest.raises(InvalidInputError, match=match):
        SensorModel(2, **kwargs)


def test_imperfections_name_the_scenario_keys():
    sensor = SensorModel(2, noise_std=0.1, bias=[0.5, 0.0], filter_cutoff=50.0, delay_samples=2)
    assert sensor.imperfections() == [
        "sensor.noise_std = 0.1 N",
        "sensor.bias = [0.5, 0.0] N",
        "sensor.filter_cutoff = 50 Hz",
        "sensor.delay_samples = 2",
    ]
    assert not sensor.ideal


def test_require_sampled_raises_the_given_error():
    noisy = SensorModel(2, noise_std=0.1)
    noisy.require_sampled("sampled")  # fine
    SensorModel(2).require_sampled("continuous")  # an ideal sensor: any mode
    with pytest.raises(InvalidInputError, match=r'set simulation\.mode = "sampled"') as info:
        noisy.require_sampled("continuous")
    assert type(info.value) is InvalidInputError
    with pytest.raises(ScenarioError, match=r"sensor\.noise_std = 0\.1 N"):
        noisy.require_sampled("continuous", error=ScenarioError)
