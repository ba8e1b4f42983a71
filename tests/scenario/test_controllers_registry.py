"""The controllers a scenario can name: impedance.scenario.controllers (the
registry), and the scenario tables each one reads."""

from __future__ import annotations

import copy
import dataclasses
import tomllib

import numpy as np
import pytest

import impedance
from impedance.control.adaptive.controller import AdaptiveImpedanceController
from impedance.control.baselines.classical import ClassicalImpedanceController
from impedance.control.baselines.force_tracking import ForceTrackingImpedanceController
from impedance.control.controller import TaskSpaceController
from impedance.errors import InvalidInputError, ScenarioError
from impedance.resources import scenario_dir
from impedance.scenario import (
    CONTROLLERS,
    SCHEMA,
    ControllerEntry,
    controller_kinds,
    load_scenario,
    register,
)
from impedance.scenario import controllers as registry

KINDS = {
    "adaptive": AdaptiveImpedanceController,
    "classical": ClassicalImpedanceController,
    "force-tracking": ForceTrackingImpedanceController,
}


def _paper_dict() -> dict:
    return tomllib.loads((scenario_dir() / "paper.toml").read_text(encoding="utf-8"))


@pytest.fixture
def clean_registry():
    """The registry, restored in place after the test (the schema and the builder
    hold the same dict)."""
    saved = dict(CONTROLLERS)
    yield CONTROLLERS
    CONTROLLERS.clear()
    CONTROLLERS.update(saved)


def test_the_package_registers_its_three_controllers_and_two_ablations():
    assert controller_kinds(ablations=False) == ("adaptive", "classical", "force-tracking")
    assert controller_kinds() == (
        "adaptive",
        "classical",
        "force-tracking",
        "adaptive-frozen",
        "adaptive-c-only",
    )
    assert tuple(CONTROLLERS) == controller_kinds()
    for kind, entry in CONTROLLERS.items():
        assert isinstance(entry, ControllerEntry)
        assert entry.kind == kind
        assert entry.description.strip()
        assert callable(entry.build)


@pytest.mark.parametrize("kind", list(KINDS))
def test_every_registered_kind_builds_from_the_paper_scenario(kind):
    scenario = load_scenario("paper").with_overrides({"controller.kind": kind})
    problem = scenario.build()
    assert type(problem.controller) is KINDS[kind]
    assert isinstance(problem.controller, TaskSpaceController)
    assert problem.controller.name == kind
    # the entry's own builder gives the same controller from the same data and model
    direct = CONTROLLERS[kind].build(scenario.data, problem.controller.model)
    assert type(direct) is KINDS[kind]
    xc = direct.initial_state(np.array([0.01, -0.02]), np.zeros(2))
    np.testing.assert_array_equal(
        xc, problem.controller.initial_state(np.array([0.01, -0.02]), np.zeros(2))
    )
    # and it runs: the result names its controller
    result = impedance.simulate(scenario.with_overrides({"simulation.horizon": 0.05}))
    assert result.controller == kind


def test_every_table_an_entry_reads_is_in_the_schema():
    for entry in CONTROLLERS.values():
        assert entry.tables, entry.kind
        for dotted in entry.tables:
            node = SCHEMA
            for part in dotted.split("."):
                assert part in node, f"{entry.kind}: {dotted}"
                node = node[part]
            assert isinstance(node, dict), f"{entry.kind}: {dotted} is not a table"


def test_the_builders_read_the_tables_they_declare():
    """Each entry's tables are exactly the ones whose values change its controller:
    the adaptive law reads [gains], not [controller.impedance]; the baselines
    the reverse."""
    assert CONTROLLERS["adaptive"].tables == ("gains",)
    assert CONTROLLERS["classical"].tables == ("controller.impedance",)
    assert CONTROLLERS["force-tracking"].tables == (
        "controller.impedance",
        "controller.force_tracking",
    )
    base = load_scenario("paper")
    for kind, changed, unread in [
        ("adaptive", {"gains.A_hat0": 40.0}, {"controller.impedance.K_m": 300.0}),
        ("classical", {"controller.impedance.K_m": 300.0}, {"gains.A_hat0": 40.0}),
    ]:
        scenario = base.with_overrides({"controller.kind": kind, "simulation.horizon": 0.05})
        tau = impedance.simulate(scenario).tau
        read = impedance.simulate(scenario.with_overrides(changed)).tau
        ignored = impedance.simulate(scenario.with_overrides(unread)).tau
        assert np.max(np.abs(read - tau)) > 1e-6, kind
        np.testing.assert_array_equal(ignored, tau, err_msg=kind)


def test_register_refuses_a_duplicate_kind(clean_registry):
    entry = dataclasses.replace(CONTROLLERS["classical"], description="again")
    with pytest.raises(InvalidInputError, match="'classical' is already registered"):
        register(entry)
    assert clean_registry["classical"].description != "again"


@pytest.mark.parametrize(
    "thing",
    [
        "classical",
        None,
        ("pid", ("gains",), lambda data, model: None, "a tuple"),
        ClassicalImpedanceController,
    ],
    ids=["name", "none", "tuple", "class"],
)
def test_register_refuses_a_non_entry(clean_registry, thing):
    before = dict(clean_registry)
    with pytest.raises(InvalidInputError, match="register: expected a ControllerEntry"):
        register(thing)
    assert clean_registry == before


def _stiff(data, model):
    """A test controller: the classical law with K_m = 250 N/m."""
    return ClassicalImpedanceController(model, K_m=250.0, f_d=data["force"]["desired"])


STIFF = ControllerEntry("stiff", ("controller.impedance",), _stiff, "a test controller")


def test_register_adds_a_new_kind(clean_registry):
    """A registered kind is listed (compare's default list too) and built by its entry."""
    assert register(STIFF) is STIFF
    assert controller_kinds()[-1] == "stiff"
    assert registry.CONTROLLERS["stiff"] is STIFF
    scenario = load_scenario("paper")
    controller = clean_registry["stiff"].build(scenario.data, scenario.build().plant)
    assert isinstance(controller, ClassicalImpedanceController)
    np.testing.assert_array_equal(controller.K_m, 250.0 * np.eye(2))


def test_a_registered_kind_can_be_named_in_a_scenario(clean_registry):
    """The schema reads the registry when it checks controller.kind, not once at import."""
    with pytest.raises(ScenarioError, match=r"controller\.kind"):
        load_scenario("paper").with_overrides({"controller.kind": "stiff"})
    register(STIFF)
    scenario = load_scenario("paper").with_overrides({"controller.kind": "stiff"})
    controller = scenario.build().controller
    assert isinstance(controller, ClassicalImpedanceController)
    np.testing.assert_array_equal(controller.K_m, 250.0 * np.eye(2))


# ------------------------------------------------- the tables each controller reads


def _partial(kind: str, *, drop: tuple[str, ...]) -> dict:
    """The paper scenario for ``kind`` with the tables ``drop`` (dotted) removed."""
    data = _paper_dict()
    data["controller"]["kind"] = kind
    for dotted in drop:
        *parents, last = dotted.split(".")
        node = data
        for part in parents:
            node = node[part]
        del node[last]
    return data


def test_a_force_tracking_scenario_needs_no_gains_table():
    data = _partial("force-tracking", drop=("gains",))
    scenario = load_scenario(data)
    assert type(scenario.build().controller) is ForceTrackingImpedanceController
    assert "Q_a" not in scenario["gains"]  # nothing the controller reads is filled
    result = impedance.simulate(scenario.with_overrides({"simulation.horizon": 0.05}))
    assert result.controller == "force-tracking"


def test_a_classical_scenario_needs_neither_gains_nor_force_tracking():
    data = _partial("classical", drop=("gains", "controller.force_tracking"))
    scenario = load_scenario(data)
    assert type(scenario.build().controller) is ClassicalImpedanceController
    assert scenario.constraint_normal() is None


def test_an_adaptive_scenario_needs_the_gains_it_reads():
    with pytest.raises(ScenarioError, match=r"missing key 'gains\.Q_a'"):
        load_scenario(_partial("adaptive", drop=("gains.Q_a",)))
    with pytest.raises(ScenarioError, match=r"missing key 'gains\.Q_a'"):
        load_scenario(_partial("adaptive", drop=("gains",)))
    # but not the baselines' tables: [controller.force_tracking] has a required normal
    data = _partial("adaptive", drop=("controller.impedance", "controller.force_tracking"))
    assert type(load_scenario(data).build().controller) is AdaptiveImpedanceController


def test_a_force_tracking_scenario_needs_its_normal():
    with pytest.raises(ScenarioError, match=r"missing key 'controller\.force_tracking\.normal'"):
        load_scenario(_partial("force-tracking", drop=("controller.force_tracking.normal",)))


def test_switching_a_partial_scenario_to_a_controller_that_needs_more_fails():
    """A force-tracking scenario without [gains] cannot become adaptive by an
    override: the adaptive law's table is then required, and named."""
    scenario = load_scenario(_partial("force-tracking", drop=("gains",)))
    with pytest.raises(ScenarioError, match=r"missing key 'gains\.Q_a'"):
        scenario.with_overrides({"controller.kind": "adaptive"})


def test_keys_given_in_an_unread_table_are_still_checked():
    data = _partial("classical", drop=())
    data["gains"]["Q_a"] = "fast"
    with pytest.raises(ScenarioError, match=r"gains\.Q_a: expected a number"):
        load_scenario(data)
    data = copy.deepcopy(_partial("classical", drop=()))
    data["gains"]["Qa"] = 1.0
    with pytest.raises(ScenarioError, match=r"unknown key 'gains\.Qa'"):
        load_scenario(data)
