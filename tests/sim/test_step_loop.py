"""The discrete-time API in a loop: a user's own loop around the package's
plant reproduces the continuous simulation; the sampled simulation and
ControlLoop run the same step; the torque limits hold at every sample; the
fixed-step hold keeps the contact events."""

from __future__ import annotations

import numpy as np
import pytest

import impedance
from impedance import ControlLoop, ForceSensor, Measurement
from impedance.control.controller import TaskSpaceController
from impedance.model.orientation import rotation_from_rpy
from impedance.sim import ClosedLoop
from impedance.sim.hold import PinocchioPlant
from impedance.sim.sampled import run_sampled


def _user_loop(scenario, period: float, horizon: float) -> np.ndarray:
    """The loop a user writes around a plant the package does not own, here
    the package's own RobotModel through its public (checked) methods: the
    controller's step every ``period`` [s], the plant by classical RK4 over
    each hold. The tip [m] every 1 ms."""
    problem = scenario.build()
    plant, contact, controller, desired = (
        problem.plant,
        problem.contact,
        problem.controller,
        problem.desired,
    )

    def acceleration(t, q, dq, tau):
        f = contact.force(t, plant.forward_kinematics(q), plant.jacobian(q) @ dq)
        return plant.forward_dynamics(q, dq, tau, f)

    y0 = problem.initial_state()
    q, dq = y0[:2], y0[2:4]
    state = controller.reset(
        Measurement(q, dq, contact.force(0.0, plant.forward_kinematics(q))), desired
    )
    stride = round(1e-3 / period)
    tips = [plant.forward_kinematics(q)]
    h = period
    for k in range(round(horizon / period)):
        t = k * period
        f = contact.force(t, plant.forward_kinematics(q))
        command = controller.step(state, Measurement(q, dq, f), desired.evaluate(t), period)
        state, tau = command.state, command.tau
        a1 = acceleration(t, q, dq, tau)
        v2, a2 = dq + h / 2 * a1, acceleration(t + h / 2, q + h / 2 * dq, dq + h / 2 * a1, tau)
        v3, a3 = dq + h / 2 * a2, acceleration(t + h / 2, q + h / 2 * v2, dq + h / 2 * a2, tau)
        v4, a4 = dq + h * a3, acceleration(t + h, q + h * v3, dq + h * a3, tau)
        q = q + h / 6 * (dq + 2 * v2 + 2 * v3 + v4)
        dq = dq + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4)
        if (k + 1) % stride == 0:
            tips.append(plant.forward_kinematics(q))
    return np.array(tips)


@pytest.mark.numerics  # case 3: other integrations of the loop
@pytest.mark.slow
def test_a_user_loop_of_steps_reproduces_the_continuous_simulation():
    """step is the law with a zero-order hold and a forward-Euler state: its
    error against the continuous law is first order in the period. At 20 kHz
    the user's loop is within 1e-6 m of impedance.simulate over the paper's
    first 0.1 s, its transient (measured 4.3e-7 m, the same over 0.25 s and
    0.5 s; 7.7e-7 m over 1 s), and halving the period halves the error
    (measured ratio 2.000: first order, as forward Euler and a hold are)."""
    horizon = 0.1
    scenario = impedance.load_scenario("paper").with_overrides(
        {"simulation.horizon": horizon, "simulation.sample_period": 1e-3}
    )
    continuous = impedance.simulate(scenario)
    fine = np.max(np.abs(_user_loop(scenario, 5e-5, horizon) - continuous.r))
    coarse = np.max(np.abs(_user_loop(scenario, 1e-4, horizon) - continuous.r))
    assert fine < 1e-6
    assert 1.8 < coarse / fine < 2.2


def test_the_sampled_simulation_and_control_loop_run_the_same_step(paper_scenario):
    """A ControlLoop driving the package's plant hold (PinocchioPlant.advance,
    what run_sampled advances) gives the sampled simulation's states bit for
    bit: the same step, the same hold."""
    scenario = paper_scenario.with_overrides(
        {"simulation.mode": "sampled", "simulation.horizon": 0.2, "simulation.sample_period": 1e-3}
    )
    problem = scenario.build()
    loop = ClosedLoop(problem)
    y0 = problem.initial_state()
    sampled = run_sampled(loop, y0)
    plant = PinocchioPlant(ClosedLoop(problem))
    control = ControlLoop(problem.controller, problem.desired, 1e-3)
    y = y0[:4].copy()
    states = [y0]
    for k in range(200):
        t = k * 1e-3
        f = plant.measure(t, y)
        tau = control(t, y[:2], y[2:], f)
        if k == 0:  # the loop's own reset gives the simulation's initial state
            np.testing.assert_array_equal(control.command.law.e_m, y0[4:6])
        y = plant.advance(t, y, tau, 1e-3, False).y
        states.append(np.concatenate((y, control.state.x)))
    np.testing.assert_array_equal(sampled.Y, np.array(states))


@pytest.mark.parametrize(("hold", "atol"), [("rk4", 0.0), ("heun", 1e-12)])
def test_the_sampled_simulation_steps_on_what_the_sensor_read(paper_scenario, hold, atol):
    """With a sensor that delays q, dq by two samples and adds force noise, a
    ControlLoop fed the sensor's readings (the controller computes its own
    kinematics from them) and driving the package's hold gives the sampled
    simulation's states: the simulation hands the controller the plant's
    kinematics only when the reading is the plant's state. RK4 bit for bit;
    Heun, whose holds hand over the end state's kinematics and force, to the
    rounding of t_k + T against (k + 1) T in the contact's rest point."""
    scenario = paper_scenario.with_overrides(
        {
            "simulation.mode": "sampled",
            "simulation.hold": hold,
            "simulation.horizon": 0.2,
            "simulation.sample_period": 1e-3,
            "sensor.delay_samples": 2,
            "sensor.noise_std": 0.05,
            "sensor.seed": 4,
        }
    )
    problem = scenario.build()
    y0 = problem.initial_state()
    sampled = run_sampled(ClosedLoop(problem), y0)
    plant = PinocchioPlant(ClosedLoop(problem))
    control = ControlLoop(problem.controller, problem.desired, 1e-3)
    sensor = problem.sensor
    noise = sensor.noise(201)
    y = y0[:4].copy()
    sensed = sensor.initial_state(y[:2], y[2:], plant.measure(0.0, y))
    states = [y0]
    for k in range(200):
        t = k * 1e-3
        reading, sensed = sensor.step(sensed, 1e-3, y[:2], y[2:], plant.measure(t, y), noise[k])
        tau = control(t, reading.q, reading.dq, reading.f)
        y = plant.advance(t, y, tau, 1e-3, False).y
        states.append(np.concatenate((y, control.state.x)))
    np.testing.assert_allclose(sampled.Y, np.array(states), rtol=0, atol=atol)


def test_the_sampled_simulation_calls_step(paper_scenario, monkeypatch):
    """One _step per control instant: change it and the simulation changes with it."""
    scenario = paper_scenario.with_overrides(
        {"simulation.mode": "sampled", "simulation.horizon": 0.05}
    )
    calls = []
    original = TaskSpaceController._step

    def spy(self, state, *args, **kwargs):
        calls.append(state.t)
        command = original(self, state, *args, **kwargs)
        return command._replace(tau=command.tau + 0.1)

    before = impedance.simulate(scenario)
    monkeypatch.setattr(TaskSpaceController, "_step", spy)
    after = impedance.simulate(scenario)
    assert len(calls) == 51  # t = 0, 1 ms, ..., 50 ms
    assert np.max(np.abs(after.q - before.q)) > 1e-6


@pytest.mark.slow  # a sampled run into the limits
def test_the_limits_hold_at_every_sample_of_a_run_that_hits_them(paper_scenario):
    """The paper's torques reach 5.6 N m and change at up to ~20 N m/s; limits
    of 3 N m and 5 N m/s act on both. Every 1 ms sample's applied torque obeys
    both, the law's own is recorded beside it, and the run records where a
    limit acted."""
    scenario = paper_scenario.with_overrides(
        {
            "simulation.mode": "sampled",
            "simulation.horizon": 4.0,
            "simulation.sample_period": 1e-3,
            "limits.controller_torque": 3.0,
            "limits.torque_rate": [5.0, 5.0],
        }
    )
    result = impedance.simulate(scenario)
    tau = result.tau
    assert np.all(np.abs(tau) <= 3.0 + 1e-12)
    assert np.all(np.abs(np.diff(tau, axis=0)) <= 5.0 * 1e-3 + 1e-12)
    requested = result.diagnostics["tau_requested"]
    assert np.abs(requested).max() > 3.0  # the run hits the saturation
    limited = result.diagnostics["limited"].astype(bool)
    assert limited.any()
    np.testing.assert_array_equal(tau[~limited], requested[~limited])
    assert result.diagnostics.spec("tau_requested").unit == "N m"
    assert result.controller_parameters["limits"] == {
        "torque": [3.0, 3.0],
        "torque_rate": [5.0, 5.0],
    }


def test_limits_need_the_sampled_mode(paper_scenario):
    with pytest.raises(impedance.ScenarioError, match=r"limits.controller_torque is set.*sampled"):
        paper_scenario.with_overrides({"limits.controller_torque": 3.0})


@pytest.mark.numerics  # case 2: the force through the sensor's rotation and back, then integrated
def test_a_controller_with_a_wrist_sensor_runs_the_same(paper_scenario):
    """The sampled simulation hands a controller with a ForceSensor what that
    sensor reads (its frame, the tool's force on the environment); the step
    converts it back: the run is the run without the sensor, to rounding."""
    scenario = paper_scenario.with_overrides(
        {"simulation.mode": "sampled", "simulation.horizon": 0.5}
    )
    problem = scenario.build()
    free = problem.controller
    sensor = ForceSensor(rotation_from_rpy([0.4, 0.1, -0.7], "mount"))
    with_sensor = impedance.AdaptiveImpedanceController(free.model, free.gains, force_sensor=sensor)
    import dataclasses

    plain = impedance.simulate(problem)
    sensed = impedance.simulate(dataclasses.replace(problem, controller=with_sensor))
    np.testing.assert_allclose(sensed.q, plain.q, rtol=0, atol=1e-12)


@pytest.mark.slow  # two 3 s contact runs
@pytest.mark.numerics  # case 3: other integrations of the loop
def test_the_fixed_step_hold_keeps_the_contact_events():
    """approach_press_slide in sampled mode, its waypoints faster (touch at
    0.96 s, a 0.375 s slide, off at 2.63 s, 3 s in all): the RK4 hold hands the
    holds where the contact may switch to the event-locating solver, and divides
    its step through the stiff slide (the friction's regularisation, 6000 N s/m
    on the tip, makes h |λ| ~ 2 at 1 ms) or, where that would take more than
    MAX_FIXED_STEPS steps, hands the hold to the error-controlled solver
    (measured 6 located, 1 014 divided, 149 handed over). The contact intervals
    agree with the all-adaptive hold's to 1e-7 s (measured 4.5e-9 s: the
    adaptive solver's own tolerance), the tip to 1e-7 m (measured 8.3e-9 m), the
    force to 5 mN (measured 0.2 mN of 197 N). The scenario's own timing (a 4 s
    slide, 10 s) gives the same picture at five times the cost (measured 1.2e-8
    s, 2.1e-8 m, 0.6 mN; 1 900 divided, 1 820 handed over)."""
    scenario = impedance.load_scenario("approach_press_slide").with_overrides(
        {
            "simulation.mode": "sampled",
            "simulation.horizon": 3.0,
            "desired.times": [0.375, 1.5, 1.875, 2.25, 2.4375, 2.8125],
        }
    )
    fixed = impedance.simulate(scenario)
    adaptive = impedance.simulate(scenario.with_overrides({"simulation.hold": "adaptive"}))
    assert fixed.contact_intervals.shape == adaptive.contact_intervals.shape == (1, 2)
    np.testing.assert_allclose(fixed.contact_intervals, adaptive.contact_intervals, atol=1e-7)
    assert np.max(np.abs(fixed.r - adaptive.r)) < 1e-7
    assert np.max(np.abs(fixed.f - adaptive.f)) < 5e-3
    assert 0 < fixed.stats["located_holds"] <= 10
    assert fixed.stats["refined_holds"] > 500  # the slide and the press
    assert fixed.stats["stiff_holds"] > 75
    assert adaptive.stats["stiff_holds"] == 0
    np.testing.assert_array_equal(fixed.contact_state, adaptive.contact_state)
