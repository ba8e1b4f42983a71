"""Scenarios of a unilateral surface: the [environment] kinds, friction, the
waypoint trajectories and the adaptation option; the bundled contact
scenarios; bad values refused naming the key."""

from __future__ import annotations

import numpy as np
import pytest

from impedance.control.adaptive.controller import AdaptiveImpedanceController
from impedance.environment import HuntCrossley, KelvinVoigt, LinearContact, UnilateralPlane
from impedance.errors import InvalidInputError, ScenarioError
from impedance.model.waypoints import WaypointTrajectory
from impedance.scenario import load_scenario

CONTACT_SCENARIOS = ("approach_press_slide", "stiff_wall_impact")


@pytest.fixture(scope="module")
def press():
    return load_scenario("approach_press_slide")


def test_the_paper_scenarios_keep_the_bilateral_spring():
    for name in ("paper", "paper_disturbed", "compare_normal_force"):
        scenario = load_scenario(name)
        assert scenario["environment.kind"] == "linear_spring"
        assert isinstance(scenario.build().contact, LinearContact)


def test_approach_press_slide_builds_its_table(press):
    problem = press.build()
    table = problem.contact
    assert isinstance(table, UnilateralPlane)
    np.testing.assert_array_equal(table.normal, [0.0, 1.0])
    np.testing.assert_array_equal(table.rest_position(3.0), [0.0, 0.30])
    assert table.law == KelvinVoigt(5000.0, 50.0)
    assert (table.friction.mu, table.friction.speed) == (0.3, 0.005)
    assert isinstance(problem.desired, WaypointTrajectory)
    np.testing.assert_allclose(problem.desired.evaluate(0.0).p, [-0.1, 0.35])
    np.testing.assert_allclose(problem.desired.evaluate(2.5).p, [-0.1, 0.28])  # 2 cm in
    assert problem.options.horizon == 10.0
    stiff = load_scenario("stiff_wall_impact").build().contact
    assert stiff.law.stiffness >= 50_000.0


@pytest.mark.parametrize(
    ("overrides", "error", "key"),
    [
        ({"environment.normal": [0.0, 0.0]}, InvalidInputError, r"environment\.normal"),
        ({"environment.stiffness": -5000.0}, InvalidInputError, r"environment\.stiffness"),
        ({"environment.stiffness": [5000.0, 10.0]}, ScenarioError, r"environment\.stiffness"),
        ({"environment.damping": -1.0}, InvalidInputError, r"environment\.damping"),
        ({"environment.friction.mu": -0.3}, InvalidInputError, r"environment\.friction\.mu"),
        ({"environment.friction.speed": 0.0}, InvalidInputError, r"environment\.friction\.speed"),
        (
            {"environment.law": "hunt_crossley", "environment.exponent": 0.0},
            InvalidInputError,
            r"environment\.exponent",
        ),
        (
            {
                "environment.normal": {
                    "kind": "cosine",
                    "offset": [0.0, 1.0],
                    "amplitude": [0.2, 0.0],
                    "omega": 1.0,
                }
            },
            InvalidInputError,
            r"environment\.normal.*constant",
        ),
        ({"environment.law": "elastic"}, ScenarioError, r"environment\.law"),
        ({"environment.kind": "wall"}, ScenarioError, r"environment\.kind"),
        ({"controller.adaptation.out_of_contact": "sleep"}, InvalidInputError, "out_of_contact"),
        ({"controller.adaptation.leakage": -1.0}, InvalidInputError, r"adaptation\.leakage"),
        ({"desired.times": [0.5, 0.4, 1, 2, 3, 4]}, InvalidInputError, "strictly increasing"),
    ],
)
def test_bad_values_name_the_key(press, overrides, error, key):
    with pytest.raises(error, match=key):
        press.with_overrides(overrides)


def test_a_plane_needs_its_normal_and_waypoints_their_points(press):
    data = dict(press.data)
    data["environment"] = {k: v for k, v in data["environment"].items() if k != "normal"}
    with pytest.raises(ScenarioError, match=r"missing key 'environment\.normal'"):
        load_scenario(data)
    data = dict(press.data)
    data["desired"] = {"kind": "waypoints", "points": [[0.0, 0.35]]}
    with pytest.raises(ScenarioError, match=r"missing key desired\.'times'"):
        load_scenario(data)
    data["desired"] = {"kind": "cosine", "offset": [0.0, 0.35]}  # a cosine still needs its keys
    with pytest.raises(ScenarioError, match=r"missing key 'desired\.amplitude'"):
        load_scenario(data)


def test_hunt_crossley_and_a_moving_plane_from_a_scenario(press):
    scenario = press.with_overrides(
        {
            "environment.law": "hunt_crossley",
            "environment.stiffness": 1.5e6,
            "environment.exponent": 1.5,
            "environment.damping": 0.5,
            "environment.rest.amplitude": [0.0, 0.01],
            "environment.rest.omega": 2.0,
        }
    )
    table = scenario.build().contact
    assert table.law == HuntCrossley(1.5e6, 1.5, 0.5)
    np.testing.assert_allclose(table.rest_position(0.0), [0.0, 0.31])
    described = table.as_dict()
    assert described["law"]["kind"] == "hunt_crossley"
    assert described["rest"]["amplitude"] == [0.0, 0.01]


def test_the_adaptation_option_reaches_the_controller(press):
    frozen = press.with_overrides({"controller.adaptation.out_of_contact": "leak"}).build()
    assert isinstance(frozen.controller, AdaptiveImpedanceController)
    assert frozen.controller.parameters()["adaptation"]["out_of_contact"] == "leak"
    assert "adaptation" not in press.build().controller.parameters()  # default: the paper's
