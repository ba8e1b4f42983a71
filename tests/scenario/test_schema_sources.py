"""One source per scenario key: the tables a class owns are made from its
fields (impedance._params.param), so the schema's default, check and meaning
are the class's own; a default a class takes in another form (a gain matrix
from the scenario's scalar) is a constant of the class's module that the
schema references, and each is held here to what the class does without it."""

from __future__ import annotations

import dataclasses
import inspect

import numpy as np
import pytest

from impedance._params import Number, check_fields, param, params, scenario_table
from impedance.control.adaptive.free_space import OutOfContact
from impedance.control.baselines.classical import ClassicalImpedanceController
from impedance.control.baselines.force_tracking import ForceTrackingImpedanceController
from impedance.control.controller import TaskSpaceController
from impedance.control.operational import SingularityDamping
from impedance.control.orientation import OrientationImpedance
from impedance.control.posture import PostureTask
from impedance.control.surface_following import SurfaceFollowing
from impedance.environment.disturbance import BandLimitedDisturbance, RotatingDisturbance
from impedance.environment.friction import RegularisedCoulomb
from impedance.environment.normal_law import HuntCrossley, KelvinVoigt
from impedance.environment.sensor import SensorModel
from impedance.errors import GainsError, InvalidInputError, ScenarioError
from impedance.model.circle import CircleTrajectory
from impedance.model.mismatch import Mismatch, perturbed_model
from impedance.model.trajectory import CosineTrajectory
from impedance.scenario import SCHEMA, load_scenario
from impedance.scenario.builder import options
from impedance.scenario.schema import ZERO
from impedance.sim.options import SimulationOptions
from impedance.sim.problem import Problem

OWNED = [
    (SimulationOptions, "simulation", SCHEMA["simulation"]),
    (SimulationOptions, "plant", SCHEMA["plant"]),
    (OutOfContact, "controller.adaptation", SCHEMA["controller"]["adaptation"]),
    (RotatingDisturbance, "disturbance", SCHEMA["disturbance"]),
    (BandLimitedDisturbance, "disturbance", SCHEMA["disturbance"]),
    (SensorModel, "sensor", SCHEMA["sensor"]),
    (RegularisedCoulomb, "environment.friction", SCHEMA["environment"]["friction"]),
    (SingularityDamping, "controller.singularity", SCHEMA["controller"]["singularity"]),
    (SurfaceFollowing, "orientation", SCHEMA["orientation"]),
    (Mismatch, "mismatch", SCHEMA["mismatch"]),
]


@pytest.mark.parametrize(("cls", "table", "keys"), OWNED)
def test_an_owned_table_is_the_class_fields(cls, table, keys):
    """The class's keys, in field order, each with the field's default and meaning."""
    owned = scenario_table(cls, table)
    assert owned
    assert [key for key in keys if key in owned] == list(owned)
    defaults = {f.name: f.default for f in dataclasses.fields(cls)}
    by_key = {spec.key: name for name, spec in params(cls).items()}
    for key, spec in owned.items():
        assert keys[key].default == defaults[by_key[f"{table}.{key}"]], key
        assert keys[key].doc == spec.description, key


def test_the_tables_hold_only_the_owned_keys_and_the_written_ones():
    assert set(SCHEMA["disturbance"]) - {"kind"} == set(
        scenario_table(RotatingDisturbance, "disturbance")
    ) | set(scenario_table(BandLimitedDisturbance, "disturbance"))
    assert set(SCHEMA["sensor"]) - {"bias"} == set(scenario_table(SensorModel, "sensor"))
    assert list(SCHEMA["mismatch"]) == list(scenario_table(Mismatch, "mismatch"))
    assert set(SCHEMA["controller"]["singularity"]) - {"max_condition"} == set(
        scenario_table(SingularityDamping, "controller.singularity")
    )
    assert list(SCHEMA["sensor"])[:2] == ["noise_std", "bias"]  # in field order


def test_every_simulation_and_plant_field_has_a_key():
    fields = [f.name for f in dataclasses.fields(SimulationOptions)]
    assert list(params(SimulationOptions)) == fields
    assert len(SCHEMA["simulation"]) + len(SCHEMA["plant"]) == len(fields) == 12


@pytest.mark.parametrize(
    ("dotted", "value", "schema_message", "class_message"),
    [
        (
            "simulation.horizon",
            0.0,
            "simulation.horizon: must be finite and > 0, got 0.0",
            "simulation.horizon: must be finite and > 0 [s], got 0.0",
        ),
        (
            "plant.timestep",
            -1.0,
            "plant.timestep: must be finite and > 0, got -1.0",
            "plant.timestep: must be finite and > 0 [s], got -1.0",
        ),
        (
            "controller.adaptation.leakage",
            0.0,
            "controller.adaptation.leakage: must be finite and > 0, got 0.0",
            "controller.adaptation.leakage: must be finite and > 0 [1/s], got 0.0",
        ),
    ],
)
def test_the_schema_and_the_class_run_one_check(dotted, value, schema_message, class_message):
    """The scenario's message (a ScenarioError, as the schema always wrote it)
    and the class's (its own error, with the unit) come from the same check."""
    table, _, key = dotted.rpartition(".")
    node = SCHEMA
    for part in table.split("."):
        node = node[part]
    with pytest.raises(ScenarioError) as scenario_error:
        node[key].check(value, dotted)
    assert str(scenario_error.value) == schema_message
    cls = OutOfContact if table == "controller.adaptation" else SimulationOptions
    name = next(n for n, spec in params(cls).items() if spec.key == dotted)
    with pytest.raises(InvalidInputError) as class_error:
        cls(**{name: value})
    assert str(class_error.value) == class_message
    assert (cls is OutOfContact) == isinstance(class_error.value, GainsError)


def test_the_builder_takes_the_options_back_by_the_keys():
    scenario = load_scenario("paper").with_overrides(
        {"simulation.mode": "sampled", "plant.timestep": 5e-4, "simulation.hold": "heun"}
    )
    opts = options(scenario.data)
    assert (opts.mode, opts.physics_step, opts.hold) == ("sampled", 5e-4, "heun")
    assert opts == scenario.problem.options
    for name, spec in params(SimulationOptions).items():
        assert getattr(opts, name) == scenario[spec.key], spec.key


def test_a_bad_option_is_refused_when_the_scenario_is_read():
    """[controller.adaptation] now checks its range in the schema: a
    ScenarioError naming the key, before anything is built."""
    with pytest.raises(ScenarioError, match=r"controller\.adaptation\.force_threshold: .*>= 0"):
        load_scenario("paper").with_overrides({"controller.adaptation.force_threshold": -1.0})


def test_a_param_field_checks_converts_and_describes():
    @dataclasses.dataclass(frozen=True)
    class Spring:
        stiffness: float = param(2, Number(0.0), "K", unit="[N/m]", key="spring.stiffness")

        def __post_init__(self) -> None:
            check_fields(self)

    assert Spring().stiffness == 2.0
    assert isinstance(Spring().stiffness, float)
    spec = scenario_table(Spring, "spring")["stiffness"]
    assert spec.description == "K [N/m]"
    refused = r"spring\.stiffness: must be finite and >= 0 \[N/m\]"
    with pytest.raises(InvalidInputError, match=refused):
        Spring(-1.0)


def _argument_default(function, name):
    return inspect.signature(function).parameters[name].default


def _field_default(cls, name):
    return next(f.default for f in dataclasses.fields(cls) if f.name == name)


CONSTANTS = [  # (the schema's key, its class, what the class takes when not given it)
    ("posture.stiffness", PostureTask, _argument_default(PostureTask.create, "stiffness")),
    ("posture.damping", PostureTask, _argument_default(PostureTask.create, "damping")),
    *(
        (f"orientation.{name}", OrientationImpedance, _field_default(OrientationImpedance, name))
        for name in ("stiffness", "damping")
    ),
    (
        "orientation.follow_surface",
        OrientationImpedance,
        _field_default(OrientationImpedance, "follow") is not None,
    ),
    *(
        (f"controller.impedance.{name}", cls, _argument_default(cls.__init__, name))
        for cls in (ClassicalImpedanceController, ForceTrackingImpedanceController)
        for name in ("M_m", "D_m", "K_m")
    ),
    *(
        (f"controller.force_tracking.{name}", ForceTrackingImpedanceController, default)
        for name in ("K_I", "contact_force")
        for default in [_argument_default(ForceTrackingImpedanceController.__init__, name)]
    ),
    (
        "controller.singularity.max_condition",
        TaskSpaceController,
        _argument_default(TaskSpaceController.__init__, "max_condition"),
    ),
    ("initial.elbow", Problem, _field_default(Problem, "elbow")),
    # Written in the schema and in the class (not yet one source): held equal.
    *(
        (f"posture.{name}", PostureTask, _argument_default(PostureTask.create, name))
        for name in ("inertia_weighted", "compensate")
    ),
    ("environment.exponent", HuntCrossley, _field_default(HuntCrossley, "exponent")),
    *(
        ("environment.damping", law, _field_default(law, "damping"))
        for law in (KelvinVoigt, HuntCrossley)
    ),
    *(
        (f"{table}.{name}", CosineTrajectory, _field_default(CosineTrajectory, name))
        for table in ("desired", "environment.rest")
        for name in ("omega", "phase")
    ),
    *(
        (f"{table}.pitch", CircleTrajectory, _field_default(CircleTrajectory, "pitch"))
        for table in ("desired", "environment.rest")
    ),
]


def _schema_key(dotted):
    node = SCHEMA
    for part in dotted.split("."):
        node = node[part]
    return node


@pytest.mark.parametrize(
    ("dotted", "cls", "class_default"),
    CONSTANTS,
    ids=[f"{dotted}-{cls.__name__}" for dotted, cls, _ in CONSTANTS],
)
def test_a_schema_default_is_its_class_default(dotted, cls, class_default):
    """The keys whose class takes another form (a matrix from a scalar) or is
    not a param dataclass: the schema's default is what the class does when
    not given the value, in value and type (an int 1 is not a float 1.0)."""
    default = _schema_key(dotted).default
    assert default == class_default, (dotted, cls)
    assert type(default) is type(class_default), (dotted, cls)


def test_the_schema_default_offset_is_the_problem_default():
    """``initial.offset``: a zero of the task's size (ZERO, filled in when a
    scenario is read), which a Problem given none takes (None: zeros)."""
    assert _schema_key("initial.offset").default is ZERO
    assert _field_default(Problem, "initial_offset") is None
    scenario = load_scenario("paper")
    data = {key: value for key, value in scenario.data.items() if key != "initial"}
    built = load_scenario(data)
    assert built.data["initial"]["offset"] == [0.0, 0.0]
    np.testing.assert_array_equal(built.problem.initial_offset, np.zeros(2))
    assert built.problem.elbow == _field_default(Problem, "elbow")


def test_perturbed_model_defaults_are_no_mismatch():
    """perturbed_model's keyword defaults are Mismatch's fields (the identity)."""
    defaults = {name: _field_default(Mismatch, name) for name in params(Mismatch)}
    assert defaults == {"mass_scale": 1.0, "inertia_scale": 1.0, "payload": 0.0}
    for name, value in defaults.items():
        assert _argument_default(perturbed_model, name) == value, name
