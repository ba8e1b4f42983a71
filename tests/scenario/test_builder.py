"""From scenario data to the objects of a run: impedance.scenario.builder
(build_problem), the mismatch and sensor wiring, and the objects' own checks
surfacing at loading."""

from __future__ import annotations

import copy

import numpy as np
import pytest

import impedance
from impedance import RobotModel
from impedance.control.adaptive.controller import AdaptiveImpedanceController
from impedance.control.adaptive.gains import AdaptiveGains
from impedance.environment.contact import LinearContact
from impedance.environment.disturbance import (
    BandLimitedDisturbance,
    NoDisturbance,
    RotatingDisturbance,
)
from impedance.errors import GainsError, InvalidInputError, ScenarioError
from impedance.model.trajectory import CosineTrajectory
from impedance.results.fields import FIELDS
from impedance.scenario import build_problem, load_scenario
from impedance.sim import Problem, SimulationOptions


@pytest.fixture(scope="module")
def paper_scenario():
    return load_scenario("paper")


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
    assert set(a.diagnostics) == set(b.diagnostics)
    for name in a.diagnostics:
        np.testing.assert_array_equal(a.diagnostics[name], b.diagnostics[name], err_msg=name)
    np.testing.assert_array_equal(a.controller_state, b.controller_state)


@pytest.mark.parametrize(
    ("mode", "horizon"), [("continuous", 3.0), ("sampled", 0.4)], ids=["continuous", "sampled"]
)
@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_zero_mismatch_noise_and_delay_reproduce_the_paper_run_exactly(
    paper_scenario, mode, horizon
):
    """paper.toml states its [mismatch] (scales 1, no payload) and [sensor] (ideal)
    explicitly; the run through perturbed_model and SensorModel equals, bit for
    bit, the run of the same objects built without them."""
    scenario = paper_scenario.with_overrides(
        {"simulation.mode": mode, "simulation.horizon": horizon}
    )
    assert scenario["mismatch"] == {"mass_scale": 1.0, "inertia_scale": 1.0, "payload": 0.0}
    built = scenario.build()
    assert built.sensor is not None
    assert built.sensor.ideal
    machinery = impedance.sim.run(built)
    plain = impedance.sim.run(_by_hand(scenario.data))
    assert machinery.n_samples == round(horizon / scenario["simulation.sample_period"]) + 1
    _assert_identical(machinery, plain)


def test_build_problem_is_what_scenario_build_gives(paper_scenario):
    """build_problem(data, source) replaces Problem.from_scenario; Scenario.build
    is it with the scenario's own data and source."""
    a = build_problem(paper_scenario.data, paper_scenario.source)
    b = paper_scenario.build()
    assert a.plant.same_robot(b.plant)
    assert a.controller.model.same_robot(b.controller.model)
    assert type(a.controller) is type(b.controller) is AdaptiveImpedanceController
    assert a.options == b.options == SimulationOptions(**paper_scenario["simulation"])
    np.testing.assert_array_equal(a.f_d, [5.0, 5.0])
    assert a.scenario == paper_scenario.data
    assert a.scenario is not paper_scenario.data  # a copy: the problem owns it
    np.testing.assert_array_equal(a.contact.stiffness, 150.0 * np.eye(2))
    np.testing.assert_array_equal(
        a.desired.evaluate(0.3).p, impedance.paper_desired().evaluate(0.3).p
    )
    np.testing.assert_array_equal(
        a.contact.rest_position(0.3), impedance.paper_constraint().evaluate(0.3).p
    )


def test_the_mismatch_makes_the_controllers_model_differ_by_the_stated_factor(paper_scenario, rng):
    """The builder gives the controller the [mismatch] scales and the plant the
    payload. Scaling every link's mass and rotational inertia by s scales every
    spatial inertia, so the controller's M(q) and G(q) are s times the plant's; an
    unmodelled tip payload p adds p J^T J to the plant's M (J the tip's linear
    Jacobian, here the task Jacobian: the arm moves in the x-y plane)."""
    scale, payload = 1.7, 0.25
    problem = paper_scenario.with_overrides(
        {"mismatch.mass_scale": scale, "mismatch.inertia_scale": scale}
    ).build()
    belief, plant = problem.controller.model, problem.plant
    with_payload = paper_scenario.with_overrides({"mismatch.payload": payload}).build()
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
    exact = impedance.simulate(paper_scenario.with_overrides(short))
    off = impedance.simulate(paper_scenario.with_overrides({**short, "mismatch.mass_scale": scale}))
    assert np.max(np.abs(exact.e - off.e)) > 1e-5


@pytest.mark.parametrize(
    ("overrides", "kind"),
    [
        ({}, NoDisturbance),
        ({"disturbance.kind": "rotating"}, RotatingDisturbance),
        ({"disturbance.kind": "band_limited", "disturbance.seed": 3}, BandLimitedDisturbance),
    ],
)
def test_the_disturbance_table_builds_its_kind(paper_scenario, overrides, kind):
    problem = paper_scenario.with_overrides(overrides).build()
    assert isinstance(problem.disturbance, kind)
    assert problem.disturbance.dim == 2
    if kind is RotatingDisturbance:
        np.testing.assert_allclose(problem.disturbance.force(0.0), [0.25, 0.0], atol=1e-15)
    if kind is BandLimitedDisturbance:
        forces = problem.disturbance.force(np.linspace(0.0, 5.0, 2001))
        assert np.max(np.linalg.norm(forces, axis=1)) <= 0.25 * (1 + 1e-12)
        assert np.max(np.abs(forces)) > 0.0


def test_a_rotating_disturbance_needs_a_planar_task(paper_scenario, one_link_urdf):
    data = copy.deepcopy(paper_scenario.data)
    data["robot"].update(urdf=str(one_link_urdf), task_axes=["y"])
    for table in (data["desired"], data["environment"]["rest"]):
        table.update(offset=[0.1], amplitude=[0.05])
    data["force"]["desired"] = [1.0]
    data["gains"]["c_hat0"] = 0.0
    data["controller"]["force_tracking"]["normal"] = [1.0]
    data["initial"]["offset"] = data["sensor"]["bias"] = [0.0]
    data["disturbance"]["kind"] = "rotating"
    with pytest.raises(ScenarioError, match=r"disturbance\.kind 'rotating' needs a planar task"):
        load_scenario(data)


@pytest.mark.parametrize(
    ("key", "value", "names"),
    [
        ("gains.Q_a", -1.5, ["Q_a"]),
        ("gains.Q_c", [[1.0, 2.0], [2.0, 1.0]], ["Q_c"]),
        ("gains.A_m", [[20.0, 30.0], [30.0, 20.0]], ["A_m"]),
        ("gains.B_m", 0.0, ["B_m"]),
        ("gains.P_2", 0.05, ["P_1", "P_2", "recovered Q"]),
    ],
)
def test_non_pd_gains_are_rejected(paper_scenario, key, value, names):
    with pytest.raises(InvalidInputError) as info:
        paper_scenario.with_overrides({key: value})
    assert isinstance(info.value, ScenarioError | GainsError)
    for name in names:
        assert name in str(info.value)
    if isinstance(info.value, ScenarioError):
        assert isinstance(info.value.__cause__, GainsError)


def test_an_objects_error_keeps_its_class_with_the_scenario_named(paper_scenario):
    """Bad values that an object rejects keep their class (GainsError) and name the
    scenario and its file."""
    with pytest.raises(GainsError) as info:
        paper_scenario.with_overrides({"gains.B_m": 0.0})
    assert str(info.value).startswith(f"scenario 'paper' ({paper_scenario.source}): ")
