"""Robustness parameters: model mismatch and the sampled-data sensor (impedance.sensor)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from impedance import InvalidInputError, RobotModel, ScenarioError
from impedance.controller import AdaptiveImpedanceController
from impedance.environment import LinearContact, NoDisturbance
from impedance.gains import AdaptiveGains
from impedance.mismatch import perturbed_model
from impedance.result import FIELDS
from impedance.scenario import load_scenario
from impedance.sensor import Reading, SensorModel
from impedance.simulate import Problem, SimulationOptions, simulate
from impedance.trajectory import CosineTrajectory

K_SUM = 550.0  # K_m + K_e [N/m] of the paper's scenario with the classical law


def _by_hand(data: dict) -> Problem:
    """The scenario's Problem built without the robustness machinery: the
    nominal URDF model for plant and controller (no perturbed_model), no sensor."""
    arm = RobotModel.paper_arm()

    def trajectory(spec):
        return CosineTrajectory(
            offset=spec["offset"],
            amplitude=spec["amplitude"],
            omega=spec["omega"],
            phase=spec["phase"],
        )

    return Problem(
        plant=arm,
        controller=AdaptiveImpedanceController(arm, AdaptiveGains.create(2, **data["gains"])),
        desired=trajectory(data["desired"]),
        contact=LinearContact(
            data["environment"]["stiffness"], trajectory(data["environment"]["rest"])
        ),
        f_d=np.array(data["force"]["desired"]),
        disturbance=NoDisturbance(2),
        options=SimulationOptions(**data["simulation"]),
        initial_offset=np.array(data["initial"]["offset"]),
        elbow=data["initial"]["elbow"],
        scenario=data,
    )


def _assert_identical(a, b) -> None:
    for name in FIELDS:
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)


@pytest.mark.parametrize(
    ("mode", "horizon"), [("continuous", 3.0), ("sampled", 0.4)], ids=["continuous", "sampled"]
)
def test_zero_mismatch_noise_and_delay_reproduce_the_paper_run_exactly(mode, horizon):
    """paper.toml states its [mismatch] (scales 1, no payload) and [sensor] (ideal)
    explicitly; the run through perturbed_model and SensorModel equals, bit for
    bit, the run of the same objects built without them."""
    scenario = load_scenario("paper").with_overrides(
        {"simulation.mode": mode, "simulation.horizon": horizon}
    )
    assert scenario["mismatch"] == {"mass_scale": 1.0, "inertia_scale": 1.0, "payload": 0.0}
    built = scenario.build()
    assert built.sensor is not None
    assert built.sensor.ideal
    machinery = simulate(built)
    plain = simulate(_by_hand(scenario.data))
    assert machinery.n_samples == round(horizon / scenario["simulation.sample_period"]) + 1
    _assert_identical(machinery, plain)


def test_mismatch_makes_the_controllers_model_differ_by_the_stated_factor(rng):
    """Scaling every link's mass and rotational inertia by s scales every spatial
    inertia, so the controller's M(q) and G(q) are s times the plant's; an
    unmodelled tip payload p adds p J^T J to the plant's M (J the tip's linear
    Jacobian, here the task Jacobian: the arm moves in the x-y plane)."""
    scale, payload = 1.7, 0.25
    problem = (
        load_scenario("paper")
        .with_overrides({"mismatch.mass_scale": scale, "mismatch.inertia_scale": scale})
        .build()
    )
    belief, plant = problem.controller.model, problem.plant
    with_payload = load_scenario("paper").with_overrides({"mismatch.payload": payload}).build()
    nominal = RobotModel.paper_arm()
    for q in rng.uniform(-2.5, 2.5, size=(5, 2)):
        dq = np.zeros(2)
        M_plant, M_belief = plant.terms(q, dq).M, belief.terms(q, dq).M
        np.testing.assert_allclose(M_plant, nominal.terms(q, dq).M, rtol=1e-14, atol=1e-15)
        np.testing.assert_allclose(M_belief, scale * M_plant, rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(
            belief.terms(q, dq).G, scale * plant.terms(q, dq).G, rtol=1e-12, atol=1e-14
        )
        J = nominal.jacobian(q)
        np.testing.assert_allclose(
            with_payload.plant.terms(q, dq).M,
            nominal.terms(q, dq).M + payload * J.T @ J,
            rtol=1e-12,
            atol=1e-14,
        )
        np.testing.assert_allclose(
            with_payload.controller.model.terms(q, dq).M, nominal.terms(q, dq).M, rtol=1e-14
        )
    # and the closed loop feels it
    short = {"simulation.horizon": 0.5}
    exact = simulate(load_scenario("paper").with_overrides(short))
    off = simulate(load_scenario("paper").with_overrides({**short, "mismatch.mass_scale": scale}))
    assert np.max(np.abs(exact.e - off.e)) > 1e-5


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("sensor.noise_std", 0.1),
        ("sensor.bias", [0.5, 0.0]),
        ("sensor.filter_cutoff", 50.0),
        ("sensor.delay_samples", 2),
    ],
)
def test_a_non_ideal_sensor_needs_the_sampled_mode(key, value):
    with pytest.raises(ScenarioError, match=r'simulation\.mode = "sampled"') as info:
        load_scenario("paper").with_overrides({key: value})
    assert key in str(info.value)
    sampled = load_scenario("paper").with_overrides({key: value, "simulation.mode": "sampled"})
    sensor = sampled.build().sensor
    assert not sensor.ideal
    continuous = load_scenario("paper").with_overrides({"simulation.horizon": 0.1}).build()
    with pytest.raises(InvalidInputError, match=r'simulation\.mode = "sampled"'):
        dataclasses.replace(continuous, sensor=sensor)  # a Problem built by hand


# --------------------------------------------------------------------------- the sensor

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
    q, dq, f = _signals(rng, 50)
    reading = _feed(SensorModel(2), q, dq, f)
    for got, sent in zip(reading, (q, dq, f), strict=True):
        np.testing.assert_array_equal(got, sent)


def test_noise_is_seeded_white_with_the_stated_std(rng):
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


def test_low_pass_filter_step_response_and_noise_variance(rng):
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
    np.testing.assert_allclose(out[1000:].var(axis=0), alpha / (2 - alpha), rtol=0.06)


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


# --------------------------------------------------------------------------- closed loop

SAMPLED = {"simulation.mode": "sampled", "controller.kind": "classical"}


def test_force_bias_enters_the_impedance_and_the_force_feedforward():
    """The controller sees ``f + b``. Its torque ``tau = ... - J^T (f + b)`` leaves
    ``-J^T b`` on the arm, so ``r_ddot = u_0 - M_r^-1 b``; and ``u_0`` balances
    ``f_d - f - b``. With ``M_m = I`` eq. (4) becomes
    ``e_ddot + D_m e_dot + K_m e = f_d - f - (I - M_r(q)^-1) b``. On a resting
    constraint and a resting ``r_d`` the arm settles (exactly, in the sampled
    loop too, since nothing moves) at
    ``(K_m + K_e) e_ss = f_d - K_e (r_e - r_d) - (I - M_r(q_ss)^-1) b``."""
    bias = np.array([1.0, -1.0])
    still = {"desired.amplitude": [0.0, 0.0], "environment.rest.amplitude": [0.0, 0.0]}
    base = load_scenario("paper").with_overrides({**SAMPLED, **still, "simulation.horizon": 2.0})
    clean = simulate(base)
    biased = simulate(base.with_overrides({"sensor.bias": bias.tolist()}))
    M_r = base.build().plant.operational_terms(biased.q[-1], np.zeros(2)).M_r
    target = np.array([5.0, 5.0]) - 150.0 * np.array([0.05, -0.05])
    np.testing.assert_allclose(clean.e[-1], target / K_SUM, rtol=0, atol=1e-8)
    expected = (target - (np.eye(2) - np.linalg.inv(M_r)) @ bias) / K_SUM
    np.testing.assert_allclose(biased.e[-1], expected, rtol=0, atol=1e-8)
    assert np.linalg.norm(biased.e[-1] - clean.e[-1]) > 5e-4  # the bias matters


def test_noise_in_the_loop_is_reproducible_by_seed():
    base = load_scenario("paper").with_overrides(
        {"simulation.mode": "sampled", "simulation.horizon": 0.25, "sensor.noise_std": 0.5}
    )
    a = simulate(base)
    b = simulate(base)
    c = simulate(base.with_overrides({"sensor.seed": 1}))
    _assert_identical(a, b)
    assert np.max(np.abs(a.e - c.e)) > 1e-7


def test_an_instant_filter_and_a_delay_change_the_run_as_stated():
    """A filter with ``alpha = 1`` (cutoff far above the rate) is a pass-through, to
    rounding; a delay of one sample changes the run."""
    base = load_scenario("paper").with_overrides({**SAMPLED, "simulation.horizon": 0.25})
    clean = simulate(base)
    instant = simulate(base.with_overrides({"sensor.filter_cutoff": 1e6}))
    np.testing.assert_allclose(instant.e, clean.e, rtol=0, atol=1e-12)
    delayed = simulate(base.with_overrides({"sensor.delay_samples": 1}))
    assert np.max(np.abs(delayed.e - clean.e)) > 1e-7


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"mass_scale": 0.0}, r"mass_scale: must be finite and > 0, got 0\.0"),
        ({"inertia_scale": math.nan}, "inertia_scale: must be finite"),
        ({"payload": -0.1}, r"payload: must be finite and >= 0 \[kg\]"),
        ({"mass_scale": True}, "mass_scale: expected a number"),
        ({"payload": "1"}, "payload: expected a number"),
    ],
)
def test_bad_perturbations_are_rejected(kwargs, match):
    with pytest.raises(InvalidInputError, match=match):
        perturbed_model(RobotModel.paper_arm(), **kwargs)
