"""The ``[limits]`` table: ``torque`` the plant's actuators ("model", "none" or
numbers), ``on_saturation``, the controller's own ``controller_torque`` and
``torque_rate``; bad values are errors naming the key; old files still load."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import impedance
from impedance.errors import InvalidInputError, ScenarioError
from impedance.resources import PAPER_URDF, urdf_dir
from impedance.scenario import load_scenario
from impedance.sim.actuators import Actuators


@pytest.fixture(scope="module")
def paper():
    return load_scenario("paper")


def _without_limits_table(tmp_path, text: str):
    """A copy of the paper's file without its ``[limits]`` table (an old file's)."""
    start = text.index("[limits]")
    end = text.index("\n[", start + 1)
    path = tmp_path / "old.toml"
    path.write_text(text[:start] + text[end + 1 :])
    return load_scenario(path)


def test_the_default_is_the_robots_own_limits(paper, tmp_path):
    problem = _without_limits_table(tmp_path, paper.source.read_text()).build()
    assert problem.actuators.source == "model"
    np.testing.assert_array_equal(problem.actuators.effort, [1000.0, 1000.0])
    assert problem.actuators.on_saturation == "warn"


def test_an_old_files_limits_table_loads(paper, tmp_path):
    """The table before the actuators: ``torque = 0.0`` and ``torque_rate = 0.0``."""
    text = paper.source.read_text()
    start = text.index("[limits]")
    end = text.index("\n[", start + 1)
    old = "[limits]\ntorque = 0.0\ntorque_rate = 0.0\n"
    path = tmp_path / "old.toml"
    path.write_text(text[:start] + old + text[end:])
    problem = load_scenario(path).build()
    assert problem.actuators.effort is None
    assert problem.controller.limits is None


@pytest.mark.parametrize(
    ("value", "effort", "source"),
    [
        ("none", None, "none"),
        (0.0, None, "scenario"),  # the old files' "0 = no limit"
        (5.0, [5.0, 5.0], "scenario"),
        ([5.0, 0.0], [5.0, math.inf], "scenario"),  # 0: that joint unlimited
    ],
)
def test_explicit_limits_override_the_model(paper, value, effort, source):
    actuators = paper.with_overrides({"limits.torque": value}).build().actuators
    assert actuators.source == source
    if effort is None:
        assert actuators.effort is None
    else:
        np.testing.assert_array_equal(actuators.effort, effort)


@pytest.mark.parametrize(
    ("override", "error", "match"),
    [
        ({"limits.torque": -1.0}, ScenarioError, r"limits\.torque: expected a finite number >= 0"),
        ({"limits.torque": math.nan}, ScenarioError, r"limits\.torque: expected a finite number"),
        ({"limits.torque": [1.0, -2.0]}, ScenarioError, r"limits\.torque\[1\]: expected a finite"),
        (
            {"limits.torque": [1.0, 2.0, 3.0]},
            ScenarioError,
            r"limits\.torque: 3 limits .* 2 joints",
        ),
        ({"limits.torque": "urdf"}, ScenarioError, r'limits\.torque: expected "model", "none"'),
        ({"limits.on_saturation": "stop"}, ScenarioError, r"limits\.on_saturation"),
        ({"limits.controller_torque": 2.0}, ScenarioError, r"limits\.controller_torque is set"),
    ],
)
def test_bad_limits_are_refused_naming_the_key(paper, override, error, match):
    with pytest.raises(error, match=match):
        paper.with_overrides(override).build()


def test_actuators_refuse_bad_limits_naming_the_key():
    for effort in ([1.0, -1.0], [1.0, math.nan], [[1.0]]):
        with pytest.raises(InvalidInputError, match=r"limits\.torque \[N m\]"):
            Actuators(np.array(effort))
    with pytest.raises(InvalidInputError, match=r"limits\.on_saturation"):
        Actuators(None, "ignore")
    with pytest.raises(InvalidInputError, match=r"3 limits for a robot of 2 joints"):
        Actuators(np.ones(3)).check(2)


def test_model_limits_on_a_urdf_without_them_warn_and_saturate_nothing(paper, tmp_path):
    text = (urdf_dir() / PAPER_URDF).read_text().replace('effort="1000"', 'effort="0"')
    urdf = tmp_path / "free.urdf"
    urdf.write_text(text)
    with pytest.warns(UserWarning, match=r'limits\.torque = "model": the robot .* declares no'):
        scenario = paper.with_overrides({"robot.urdf": str(urdf)})  # checked by building it
    with pytest.warns(UserWarning, match=r"declares no effort limits"):
        problem = scenario.build()
    assert problem.actuators.effort is None
    for value, effort in (("none", None), (5.0, [5.0, 5.0])):  # said: no warning
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            built = scenario.with_overrides({"limits.torque": value}).build().actuators.effort
        assert effort is None if built is None else built.tolist() == effort


@pytest.mark.slow  # two sampled 1 s runs
def test_an_old_files_torque_limit_is_now_the_actuators_with_the_same_run(paper):
    """``limits.torque = 3`` in sampled mode was the controller's clip; the plant's
    saturation at the same 3 N m gives the same states, bit for bit."""
    base = {"simulation.mode": "sampled", "simulation.horizon": 1.0}
    plant = impedance.simulate(paper.with_overrides({**base, "limits.torque": 3.0}))
    controller = impedance.simulate(
        paper.with_overrides({**base, "limits.torque": "none", "limits.controller_torque": 3.0})
    )
    np.testing.assert_array_equal(plant.q, controller.q)
    np.testing.assert_array_equal(plant.tau, controller.tau)
    assert plant.stats["saturation"]["fraction"][0] > 0.0
