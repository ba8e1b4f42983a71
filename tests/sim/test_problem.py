"""Everything one run needs: impedance.sim.problem.Problem (its checks, defaults
and initial state)."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
import pytest

from impedance import RobotModel
from impedance.control.baselines.classical import ClassicalImpedanceController
from impedance.environment.disturbance import BandLimitedDisturbance, NoDisturbance
from impedance.environment.sensor import SensorModel
from impedance.errors import InvalidInputError
from impedance.sim import Problem, run
from impedance.sim.options import SimulationOptions

PARTS = ("plant", "controller", "desired", "contact", "f_d")


@pytest.fixture(scope="module")
def base(paper_scenario) -> Problem:
    return paper_scenario.with_overrides({"simulation.horizon": 0.2}).build()


def _parts(problem: Problem) -> dict[str, Any]:
    return {k: getattr(problem, k) for k in PARTS}


def test_problem_checks_the_disturbance_dimension_and_defaults_to_none_of_the_tasks(base):
    parts = _parts(base)
    default = Problem(**parts)
    assert isinstance(default.disturbance, NoDisturbance)
    assert default.disturbance.force(0.5).shape == (default.plant.task_dim,)
    with pytest.raises(InvalidInputError, match="disturbance has dimension 3, the task has 2"):
        Problem(**parts, disturbance=BandLimitedDisturbance(dim=3))


def test_problem_defaults(base):
    """Default options, zero initial offset, elbow +1, a 'custom' scenario, no sensor."""
    default = Problem(**_parts(base))
    assert default.options == SimulationOptions()
    np.testing.assert_array_equal(default.initial_offset, np.zeros(2))
    assert default.elbow == 1
    assert default.scenario == {"name": "custom"}
    assert default.name == "custom"
    assert default.sensor is None


@pytest.mark.parametrize("name", ["plant", "controller", "desired", "contact", "options"])
@pytest.mark.parametrize("wrong", ["a string", 3.0, None])
def test_problem_refuses_wrong_types(base, name, wrong):
    """Each object is type-checked on construction (naming the field and the
    expected class), not when the run first calls it."""
    kwargs: dict[str, Any] = {**_parts(base), "options": base.options, name: wrong}
    with pytest.raises(InvalidInputError, match=rf"Problem\.{name}: expected a ") as info:
        Problem(**kwargs)
    assert type(wrong).__name__ in str(info.value)


@pytest.mark.parametrize(
    ("changes", "match"),
    [
        ({"disturbance": "none"}, r"Problem\.disturbance: expected a Disturbance"),
        ({"f_d": [5.0, 5.0, 5.0]}, "f_d"),
        ({"initial_offset": [0.0]}, "initial offset"),
        ({"elbow": 0}, r"elbow must be \+1 or -1"),
        ({"elbow": True}, r"elbow must be \+1 or -1"),
        ({"scenario": "paper"}, r"Problem\.scenario: expected a dict"),
        ({"sensor": SensorModel(3)}, "sensor must be a SensorModel of dimension 2"),
        ({"sensor": "ideal"}, "sensor must be a SensorModel of dimension 2"),
    ],
)
def test_problem_refuses_bad_values(base, changes, match):
    with pytest.raises(InvalidInputError, match=match):
        dataclasses.replace(base, **changes)


def test_the_controllers_model_must_match_the_plant(base, one_link_urdf):
    """A one-joint controller model (m = n = 1) for the two-joint plant."""
    one_link = RobotModel.from_urdf(one_link_urdf, "tip", ("y",))
    assert (one_link.nq, one_link.task_dim) == (1, 1)
    controller = ClassicalImpedanceController(one_link, f_d=[5.0])
    with pytest.raises(InvalidInputError, match="controller's robot model does not match"):
        dataclasses.replace(base, controller=controller)


def test_a_non_ideal_sensor_needs_the_sampled_mode(base):
    """Continuous mode has no sensor model: a Problem built by hand refuses a
    non-ideal sensor there, and takes it in sampled mode."""
    sensor = SensorModel(2, noise_std=0.1)
    assert base.options.mode == "continuous"
    with pytest.raises(InvalidInputError, match=r'simulation\.mode = "sampled"'):
        dataclasses.replace(base, sensor=sensor)
    sampled = dataclasses.replace(
        base, options=dataclasses.replace(base.options, mode="sampled"), sensor=sensor
    )
    assert sampled.sensor is sensor
    assert dataclasses.replace(base, sensor=SensorModel(2)).sensor.ideal  # ideal: any mode


def test_initial_state_starts_at_rest_at_the_offset_point(base):
    """y(0) = [q0, 0, x_c(0)] with r(q0) = r_d(0) + offset."""
    offset = np.array([0.02, -0.01])
    problem = dataclasses.replace(base, initial_offset=offset)
    y0 = problem.initial_state()
    n = problem.plant.nq
    q0, dq0, xc0 = y0[:n], y0[n : 2 * n], y0[2 * n :]
    r_d0 = problem.desired.evaluate(0.0)
    np.testing.assert_allclose(
        problem.plant.forward_kinematics(q0), r_d0.p + offset, rtol=0, atol=1e-12
    )
    np.testing.assert_array_equal(dq0, np.zeros(n))
    r0 = problem.plant.forward_kinematics(q0)
    np.testing.assert_array_equal(xc0, problem.controller.initial_state(r_d0.p - r0, r_d0.v))
    # the other elbow is the other inverse-kinematics solution: same point, other q
    flipped = dataclasses.replace(problem, elbow=-1).initial_state()
    np.testing.assert_allclose(
        problem.plant.forward_kinematics(flipped[:n]), r_d0.p + offset, rtol=0, atol=1e-12
    )
    assert np.sign(flipped[n - 1]) == -np.sign(q0[n - 1])


class _WrappedContact:
    """A user contact model that satisfies the Contact protocol only (no ``rest``
    attribute): eq. (5) through a LinearContact it hides."""

    unilateral = False

    def __init__(self, inner) -> None:
        self._inner = inner
        self.dim = inner.dim

    def force(self, t, r, dr, touching=None):
        return self._inner.force(t, r, dr, touching)

    def gap(self, t, r, dr):
        return self._inner.gap(t, r, dr)

    def rest_position(self, t):
        return self._inner.rest_position(t)

    def as_dict(self):
        return {**self._inner.as_dict(), "kind": "wrapped"}


def test_any_contact_model_of_the_protocol_runs(base):
    """The simulator reads a contact only through the Contact protocol: a
    wrapped LinearContact gives the run of the LinearContact itself."""
    wrapped = dataclasses.replace(base, contact=_WrappedContact(base.contact))
    a, b = run(base), run(wrapped)
    for name in ("q", "r", "f", "r_e", "tau"):
        np.testing.assert_array_equal(getattr(b, name), getattr(a, name), err_msg=name)
    assert b.environment["kind"] == "wrapped"
