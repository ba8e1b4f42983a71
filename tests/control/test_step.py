"""The discrete-time controller API (impedance.control.step, TaskSpaceController
.reset/.step, ControlLoop): the state it starts from, the step it takes, the
references it accepts, its safety checks, the torque limits and a wrist
sensor's convention."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

import impedance
from impedance import (
    ControlLoop,
    ForceSensor,
    InvalidInputError,
    Measurement,
    SingularConfigurationError,
    StepState,
    TorqueLimits,
    TrajectoryPoint,
)
from impedance.control.controller import DEFAULT_MAX_CONDITION
from impedance.control.operational import SingularityDamping
from impedance.model.orientation import rotation_from_rpy

DT = 1e-3


@pytest.fixture(scope="module")
def problem():
    return impedance.load_scenario("paper").build()


@pytest.fixture(scope="module")
def instant(problem):
    """A measurement and reference of the paper's run at t = 0.3 s (off the start)."""
    q = np.array([0.9, 1.6])
    dq = np.array([0.2, -0.1])
    r = problem.plant.forward_kinematics(q)
    f = problem.contact.force(0.3, r)
    return Measurement(q, dq, f), problem.desired.evaluate(0.3)


def test_reset_starts_from_the_measured_errors(problem, instant):
    """e(0) = r_d - r, de(0) = dr_d - dr from the controller's kinematics; the
    adaptive law's reference model starts on them, its integrals at zero."""
    measurement, reference = instant
    controller = problem.controller
    state = controller.reset(measurement, reference, t=0.3)
    terms = problem.plant.terms(measurement.q, measurement.dq)
    view = controller.view(state.x)
    np.testing.assert_allclose(view.e_m, reference.p - terms.r, rtol=0, atol=1e-15)
    np.testing.assert_allclose(view.de_m, reference.v - terms.dr, rtol=0, atol=1e-15)
    assert not np.any(state.x[8:])  # int varpi, int varpi de^T, int varpi e^T
    assert state.t == 0.3
    assert state.tau is None


def test_a_step_is_the_law_held_and_a_forward_euler_step(problem, instant):
    """tau is compute's at the instant; x advances by dt * dx_c; t by dt."""
    measurement, reference = instant
    controller = problem.controller
    state = controller.reset(measurement, reference, t=0.3)
    state = state._replace(x=state.x + 0.01)  # integrals away from zero
    command = controller.step(state, measurement, reference, DT)
    out = controller.compute(0.3, *measurement, reference, state.x)
    np.testing.assert_array_equal(command.tau, out.tau)
    np.testing.assert_array_equal(command.tau_requested, out.tau)
    np.testing.assert_array_equal(command.state.x, state.x + DT * out.dstate)
    np.testing.assert_array_equal(command.dstate, out.dstate)
    assert command.state.t == pytest.approx(0.3 + DT, abs=1e-15)
    np.testing.assert_array_equal(command.state.tau, command.tau)
    assert not command.limited.any()
    assert command.state.x is not state.x  # a new value: the old state is unchanged


def test_references_of_every_form_give_the_same_torque(problem, instant):
    """A TrajectoryPoint, a (p, v, a) tuple, objects with p, v, a or position,
    velocity, acceleration (lists too), and the trajectory itself."""
    measurement, reference = instant
    controller = problem.controller
    state = controller.reset(measurement, reference, t=0.3)
    forms = [
        reference,
        tuple(reference),
        SimpleNamespace(p=reference.p, v=reference.v, a=reference.a),
        SimpleNamespace(
            position=reference.p.tolist(),
            velocity=reference.v.tolist(),
            acceleration=reference.a.tolist(),
        ),
        problem.desired,  # evaluated at state.t
    ]
    torques = [controller.step(state, measurement, form, DT).tau for form in forms]
    for tau in torques[1:]:
        np.testing.assert_array_equal(tau, torques[0])


def test_a_measurement_may_be_a_tuple_or_any_object_with_q_dq_f(problem, instant):
    measurement, reference = instant
    controller = problem.controller
    state = controller.reset(measurement, reference, t=0.3)
    a = controller.step(state, tuple(measurement), reference, DT).tau
    b = controller.step(state, SimpleNamespace(**measurement._asdict()), reference, DT).tau
    np.testing.assert_array_equal(a, b)


# ------------------------------------------------------------------ safety
def _bad_inputs(measurement, reference):
    q, dq, f = measurement
    nan, inf = math.nan, math.inf
    return {
        "q too short": (Measurement(q[:1], dq, f), reference, "measurement.q"),
        "q NaN": (Measurement(np.array([nan, 1.0]), dq, f), reference, "measurement.q .*finite"),
        "dq inf": (Measurement(q, np.array([0.0, inf]), f), reference, "measurement.dq"),
        "dq a string": (Measurement(q, "ab", f), reference, "measurement.dq .*real numbers"),
        "f of 3": (Measurement(q, dq, np.ones(3)), reference, r"measurement.f .*shape \(2,\)"),
        "f NaN": (Measurement(q, dq, np.array([nan, 0.0])), reference, "measurement.f"),
        "not a measurement": (42, reference, "measurement: expected"),
        "reference p of 3": (
            measurement,
            TrajectoryPoint(np.ones(3), reference.v, reference.a),
            "reference.p",
        ),
        "reference a inf": (
            measurement,
            TrajectoryPoint(reference.p, reference.v, np.array([inf, 0.0])),
            "reference.a .*finite",
        ),
        "reference a number": (measurement, 3.0, "reference: expected"),
    }


@pytest.mark.parametrize(
    "case",
    [
        "q too short",
        "q NaN",
        "dq inf",
        "dq a string",
        "f of 3",
        "f NaN",
        "not a measurement",
        "reference p of 3",
        "reference a inf",
        "reference a number",
    ],
)
def test_step_refuses_bad_input_naming_it(problem, instant, case):
    measurement, reference = instant
    state = problem.controller.reset(*instant, t=0.3)
    bad_measurement, bad_reference, match = _bad_inputs(measurement, reference)[case]
    with pytest.raises(InvalidInputError, match=match):
        problem.controller.step(state, bad_measurement, bad_reference, DT)


@pytest.mark.parametrize(
    ("change", "match"),
    [
        (lambda s: s._replace(x=s.x[:3]), r"state.x .*shape \(14,\)"),
        (lambda s: s._replace(x=np.full(14, np.nan)), "state.x .*finite"),
        (lambda s: s._replace(t=math.nan), r"state.t \[s\]"),
        (lambda s: s._replace(tau=np.ones(3)), r"state.tau"),
        (lambda s: tuple(s), "state: expected the StepState"),
    ],
)
def test_step_refuses_a_bad_state(problem, instant, change, match):
    state = problem.controller.reset(*instant, t=0.3)
    with pytest.raises(InvalidInputError, match=match):
        problem.controller.step(change(state), *instant, DT)


@pytest.mark.parametrize("dt", [0.0, -1e-3, math.nan, math.inf, "1e-3", None])
def test_step_refuses_a_bad_period(problem, instant, dt):
    state = problem.controller.reset(*instant, t=0.3)
    with pytest.raises(InvalidInputError, match=r"dt \[s\]"):
        problem.controller.step(state, *instant, dt)


@pytest.mark.parametrize("q2", [0.0, 1e-4, 1e-3])
def test_a_near_singular_posture_raises_in_step_and_compute(problem, q2):
    """The stretched elbow: cond(J) = 1.9e16, 5e4 and 5e3 on the paper's arm
    (compute once returned 2e17 N m there); each is above the default 1e3."""
    controller = problem.controller
    q = np.array([0.5, q2])
    assert problem.plant.condition_number(q) > DEFAULT_MAX_CONDITION
    measurement = Measurement(q, np.zeros(2), np.zeros(2))
    reference = problem.desired.evaluate(0.0)
    state = controller.reset(measurement, reference)
    with pytest.raises(SingularConfigurationError, match=r"cond\(J\) = .* > max_condition 1e\+03"):
        controller.step(state, measurement, reference, DT)
    with pytest.raises(SingularConfigurationError, match=r"q = \[0.5, "):
        controller.compute(0.0, *measurement, reference, state.x)


def test_the_threshold_is_an_option_and_damping_replaces_it(problem):
    """At cond(J) = 50 (q2 = 0.1) a threshold of 10 raises; with damping on the
    stretched arm (q2 = 0) gets a finite, bounded torque instead of an error."""
    gains = problem.controller.gains
    arm = problem.controller.model
    strict = impedance.AdaptiveImpedanceController(arm, gains, max_condition=10.0)
    measurement = Measurement(np.array([0.5, 0.1]), np.zeros(2), np.zeros(2))
    reference = problem.desired.evaluate(0.0)
    state = strict.reset(measurement, reference)
    with pytest.raises(SingularConfigurationError, match="max_condition 10"):
        strict.step(state, measurement, reference, DT)
    damped = impedance.AdaptiveImpedanceController(
        arm, gains, damping=SingularityDamping(threshold=0.05, max_damping=1.0)
    )
    stretched = Measurement(np.array([0.5, 0.0]), np.zeros(2), np.zeros(2))
    command = damped.step(damped.reset(stretched, reference), stretched, reference, DT)
    assert np.isfinite(command.tau).all()
    assert np.abs(command.tau).max() < 100.0  # the undamped law: 2e17 N m


@pytest.mark.parametrize("value", [0.5, -2.0, "x", [1.0, 2.0, 3.0], math.nan])
def test_max_condition_is_checked(problem, value):
    with pytest.raises(InvalidInputError, match="max_condition"):
        impedance.AdaptiveImpedanceController(
            problem.controller.model, problem.controller.gains, max_condition=value
        )


# ------------------------------------------------------------------ limits
def test_the_limits_saturate_then_limit_the_rate():
    limits = TorqueLimits(2, torque=[1.0, math.inf], torque_rate=1000.0)
    tau, limited = limits.apply(np.array([3.0, -5.0]), np.array([0.5, 0.0]), 1e-3)
    np.testing.assert_array_equal(tau, [1.0, -1.0])  # rate: 0.5 + 1 -> 1.5, then clipped to 1
    np.testing.assert_array_equal(limited, [True, True])
    tau, limited = limits.apply(np.array([0.2, 0.1]), None, 1e-3)  # the first step: no rate limit
    np.testing.assert_array_equal(tau, [0.2, 0.1])
    assert not limited.any()


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"torque": 0.0}, r"limits.torque \[N m\]: must be > 0"),
        ({"torque": -1.0}, "must be > 0"),
        ({"torque": [1.0, 2.0, 3.0]}, "one per joint"),
        ({"torque_rate": math.nan}, r"limits.torque_rate \[N m/s\]"),
        ({"torque_rate": "fast"}, "expected a number"),
        ({"torque": [[1.0], [2.0, 3.0]]}, "expected a number"),
    ],
)
def test_bad_limits_are_refused(kwargs, match):
    with pytest.raises(InvalidInputError, match=match):
        TorqueLimits(2, **kwargs)


def test_step_applies_the_limits_and_records_them(problem, instant):
    measurement, reference = instant
    free = problem.controller
    limits = TorqueLimits(2, torque=0.5, torque_rate=100.0)
    capped = impedance.AdaptiveImpedanceController(free.model, free.gains, limits=limits)
    state = capped.reset(measurement, reference, t=0.3, tau=np.zeros(2))
    command = capped.step(state, measurement, reference, DT)
    unlimited = free.step(free.reset(measurement, reference, t=0.3), measurement, reference, DT)
    np.testing.assert_array_equal(command.tau_requested, unlimited.tau)
    assert np.all(np.abs(command.tau) <= 0.1 + 1e-15)  # 100 N m/s for 1 ms from zero
    assert command.limited.all()
    np.testing.assert_array_equal(command.state.tau, command.tau)


# ------------------------------------------------------------- force sensor
@pytest.mark.parametrize("measures", ["tool_on_environment", "environment_on_tool"])
def test_the_sensor_conversion_round_trips(measures):
    rng = np.random.default_rng(3)
    for _ in range(20):
        mount = rotation_from_rpy(rng.uniform(-3, 3, 3), "mount")
        R = rotation_from_rpy(rng.uniform(-3, 3, 3), "R")
        sensor = ForceSensor(mount, measures)
        f = rng.normal(size=3)
        reading = sensor.from_world(f, R)
        np.testing.assert_allclose(sensor.to_world(reading, R), f, rtol=0, atol=1e-14)
        wrench = np.concatenate((reading, rng.normal(size=3)))  # the torque is dropped
        np.testing.assert_allclose(sensor.to_world(wrench, R), f, rtol=0, atol=1e-14)


def test_a_wrist_sensor_reads_the_opposite_force_in_its_own_frame():
    """Aligned with the world, a sensor of the tool's force on the environment
    reads -f; turned by 90 degrees about z its x axis is the world's y."""
    f = np.array([1.0, 2.0, 3.0])
    np.testing.assert_array_equal(ForceSensor().from_world(f, np.eye(3)), -f)
    turned = rotation_from_rpy([0.0, 0.0, np.pi / 2], "R")
    np.testing.assert_allclose(
        ForceSensor(measures="environment_on_tool").from_world(f, turned),
        [2.0, -1.0, 3.0],
        atol=1e-15,
    )


def test_step_with_a_sensor_takes_the_sensor_reading(problem, instant):
    """The same step, given the wrist sensor's reading instead of the law's force."""
    measurement, reference = instant
    free = problem.controller
    mount = rotation_from_rpy([0.3, -0.2, 1.1], "mount")
    sensor = ForceSensor(mount)
    with_sensor = impedance.AdaptiveImpedanceController(free.model, free.gains, force_sensor=sensor)
    R = free.model.frame_rotation(measurement.q)
    world = np.array([*measurement.f, 0.0])
    reading = sensor.from_world(world, R)
    state = free.reset(measurement, reference, t=0.3)
    expected = free.step(state, measurement, reference, DT)
    got = with_sensor.step(state, measurement._replace(f=reading), reference, DT)
    np.testing.assert_allclose(got.tau, expected.tau, rtol=0, atol=1e-12)
    with pytest.raises(InvalidInputError, match=r"measurement\.f"):
        with_sensor.step(state, measurement._replace(f=np.ones(4)), reference, DT)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"rotation": np.ones((3, 3))}, "ForceSensor.rotation: not a rotation"),
        ({"rotation": np.eye(2)}, "ForceSensor.rotation"),
        ({"measures": "tool"}, "ForceSensor.measures"),
    ],
)
def test_bad_sensors_are_refused(kwargs, match):
    with pytest.raises(InvalidInputError, match=match):
        ForceSensor(**kwargs)


# --------------------------------------------------------------- ControlLoop
def test_the_loop_resets_on_its_first_call_then_steps(problem, instant):
    measurement, _ = instant
    controller = problem.controller
    loop = ControlLoop(controller, problem.desired, DT)
    tau = loop(0.3, *measurement)
    state = controller.reset(measurement, problem.desired, 0.3)
    expected = controller.step(state, measurement, problem.desired, DT)
    np.testing.assert_array_equal(tau, expected.tau)
    np.testing.assert_array_equal(loop.state.x, expected.state.x)
    tau = loop(0.301, *measurement)
    again = controller.step(expected.state._replace(t=0.301), measurement, problem.desired, DT)
    np.testing.assert_array_equal(tau, again.tau)
    assert isinstance(loop.command.state, StepState)
    with pytest.raises(InvalidInputError, match="does not follow"):
        loop(0.3, *measurement)
    loop.reset()
    np.testing.assert_array_equal(loop(0.3, *measurement), expected.tau)


@pytest.mark.parametrize(
    ("args", "match"),
    [
        ((42, None, 1e-3), "controller must be a TaskSpaceController"),
        (("controller", None, 0.0), r"period \[s\]"),
        (("controller", None, math.nan), r"period \[s\]"),
    ],
)
def test_a_bad_loop_is_refused(problem, args, match):
    controller, reference, period = args
    controller = problem.controller if controller == "controller" else controller
    with pytest.raises(InvalidInputError, match=match):
        ControlLoop(controller, reference or problem.desired, period)


@pytest.mark.parametrize(
    ("scenario", "kind"),
    [
        ("paper", "adaptive"),
        ("paper", "classical"),
        ("paper", "force-tracking"),
        ("panda_plane", "adaptive"),
        ("panda_plane", "classical"),
        ("ur5_plane", "force-tracking"),
    ],
)
def test_every_controller_steps_on_every_arm(scenario, kind):
    """reset and step on each controller kind and task (the Panda's pose task
    with its posture, the UR5's 6-D one): the step's torque is compute's at the
    instant and the state takes compute's forward-Euler step; a wrong-length q
    is refused by name."""
    problem = impedance.load_scenario(scenario).with_overrides({"controller.kind": kind}).build()
    controller = problem.controller
    q = problem.initial_state()[: problem.plant.nq] + 0.05
    dq = np.full_like(q, 0.1)
    r = problem.plant.forward_kinematics(q)
    f = problem.contact.force(0.2, r)
    reference = problem.desired.evaluate(0.2)
    state = controller.reset(Measurement(q, dq, f), reference, t=0.2)
    assert state.x.shape == (controller.state_size,)
    command = controller.step(state, (q, dq, f), problem.desired, DT)
    out = controller.compute(0.2, q, dq, f, reference, state.x)
    assert command.tau.shape == q.shape
    assert np.isfinite(command.tau).all()
    np.testing.assert_array_equal(command.tau, out.tau)
    np.testing.assert_array_equal(command.state.x, state.x + DT * out.dstate)
    with pytest.raises(InvalidInputError, match=r"measurement\.q"):
        controller.step(state, (q[:-1], dq, f), reference, DT)
