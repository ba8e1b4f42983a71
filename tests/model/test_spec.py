"""How a robot was loaded (impedance.model.spec.RobotSpec), RobotModel.spec,
RobotModel.from_spec, and locked joints.

A spec must load the same robot again: every round trip below is checked with
``same_robot`` (equal Pinocchio models, frame and task axes) or with values
the two models compute, not only by comparing the specs.
"""

from __future__ import annotations

import json
import pickle

import numpy as np
import pytest

from impedance.errors import InvalidInputError, ModelLoadError
from impedance.model.mismatch import perturbed_model
from impedance.model.paper import PAPER_GRAVITY
from impedance.model.robot import RobotModel
from impedance.model.spec import SOURCES, RobotSpec
from impedance.resources import PAPER_URDF, urdf_dir

PANDA_FRAME = "panda_hand_tcp"
PANDA_AXES = ("x", "y", "z")


@pytest.fixture(scope="module")
def panda() -> RobotModel:
    """example-robot-data's Franka panda: 7 arm joints and 2 finger joints (n = 9)."""
    return RobotModel.from_example_robot_data("panda", PANDA_FRAME, PANDA_AXES)


def _spec(**changes) -> RobotSpec:
    values = {
        "source": "urdf",
        "name": PAPER_URDF,
        "frame": "tip",
        "task_axes": ("x", "y"),
        "gravity": PAPER_GRAVITY,
        "locked_joints": (),
        "joint_names": ("joint1", "joint2"),
    }
    return RobotSpec(**{**values, **changes})


# ------------------------------------------------------------------- RobotSpec
def test_paper_arm_spec(paper_arm):
    spec = paper_arm.spec
    assert spec == _spec()
    assert spec.n_joints == paper_arm.nq == 2
    # A bundled URDF is recorded by file name, so the spec is the same on any machine.
    assert spec.name == PAPER_URDF


def test_pendulum_spec(pendulum):
    spec = pendulum.spec
    assert spec.source == "example_robot_data"
    assert spec.name == "double_pendulum_simple"
    assert (spec.frame, spec.task_axes) == ("link3", ("y", "z"))
    assert spec.gravity == tuple(pendulum.gravity.tolist())
    assert spec.joint_names == pendulum.joint_names
    assert spec.locked_joints == ()


@pytest.mark.parametrize(
    "spec",
    [
        _spec(),
        _spec(source="example_robot_data", name="panda", locked_joints=("panda_joint4",)),
        _spec(source="model", name="built in Python", joint_names=()),
    ],
    ids=["urdf", "example_robot_data", "model"],
)
def test_as_dict_from_dict_round_trip(spec):
    data = spec.as_dict()
    # JSON-friendly: through a JSON text and back it is the same spec.
    text = json.dumps(data)
    assert RobotSpec.from_dict(json.loads(text)) == spec
    assert RobotSpec.from_dict(data) == spec
    # Lists in the dict, tuples in the spec (hashable, immutable).
    assert isinstance(data["task_axes"], list)
    assert isinstance(RobotSpec.from_dict(data).task_axes, tuple)
    assert hash(RobotSpec.from_dict(data)) == hash(spec)
    assert set(data) == {
        "source",
        "name",
        "frame",
        "task_axes",
        "gravity",
        "locked_joints",
        "joint_names",
        "task",
    }


def test_from_dict_fills_the_optional_fields():
    data = _spec().as_dict()
    del data["locked_joints"], data["joint_names"]
    spec = RobotSpec.from_dict(data)
    assert spec.locked_joints == spec.joint_names == ()


def test_gravity_becomes_a_tuple_of_floats():
    spec = _spec(gravity=np.array([0, -9, 0]))
    assert spec.gravity == (0.0, -9.0, 0.0)
    assert all(type(g) is float for g in spec.gravity)


@pytest.mark.parametrize(
    ("changes", "match"),
    [
        ({"source": "file"}, "robot source: must be one of"),
        ({"source": "urdf_file"}, "did you mean 'urdf'"),
        ({"name": 3}, "robot name: expected a string"),
        ({"frame": None}, "robot frame: expected a string"),
        ({"task_axes": "xy"}, "robot task_axes: expected a list of names"),
        ({"task_axes": ("x", 1)}, "robot task_axes"),
        ({"locked_joints": "joint2"}, "robot locked_joints"),
        ({"joint_names": (None,)}, "robot joint_names"),
        ({"gravity": (0.0, -9.81)}, r"robot gravity \[m/s\^2\]: expected shape \(3,\)"),
        ({"gravity": (0.0, float("nan"), 0.0)}, "robot gravity .* must be finite"),
        ({"gravity": "down"}, "robot gravity"),
    ],
)
def test_spec_validation(changes, match):
    with pytest.raises(InvalidInputError, match=match):
        _spec(**changes)


def test_from_dict_validation():
    with pytest.raises(InvalidInputError, match="robot: expected a table"):
        RobotSpec.from_dict(["urdf", PAPER_URDF])
    data = _spec().as_dict()
    del data["frame"], data["gravity"]
    with pytest.raises(InvalidInputError, match="robot: missing frame, gravity"):
        RobotSpec.from_dict(data)
    with pytest.raises(InvalidInputError, match=r"robot: unknown key\(s\) colour, mass"):
        RobotSpec.from_dict({**_spec().as_dict(), "mass": 1.0, "colour": "red"})
    with pytest.raises(InvalidInputError, match="robot source"):
        RobotSpec.from_dict({**_spec().as_dict(), "source": "?"})


def test_sources():
    assert SOURCES == ("urdf", "example_robot_data", "model")


# ------------------------------------------------------------------ from_spec
def _same_values(a: RobotModel, b: RobotModel, rng) -> None:
    """``a`` and ``b`` compute the same tip kinematics and dynamics."""
    for _ in range(3):
        q, dq = rng.uniform(-1.0, 1.0, a.nq), rng.uniform(-1.0, 1.0, a.nq)
        np.testing.assert_array_equal(a.forward_kinematics(q), b.forward_kinematics(q))
        np.testing.assert_array_equal(a.inverse_dynamics(q, dq, dq), b.inverse_dynamics(q, dq, dq))


def test_from_spec_loads_a_bundled_urdf_again(paper_arm, rng):
    again = RobotModel.from_spec(paper_arm.spec)
    assert again.same_robot(paper_arm)
    assert again.spec == paper_arm.spec
    _same_values(again, paper_arm, rng)


def test_from_spec_loads_a_urdf_by_absolute_path(one_link_urdf, rng):
    robot = RobotModel.from_urdf(one_link_urdf, "tip", ("y",), (0.0, -9.81, 0.0))
    spec = robot.spec
    assert spec.name == str(one_link_urdf.resolve())  # not bundled: the absolute path
    assert spec.joint_names == ("joint1",)
    again = RobotModel.from_spec(spec)
    assert again.same_robot(robot)
    _same_values(again, robot, rng)
    # Through JSON, as a saved result stores it.
    assert RobotModel.from_spec(
        RobotSpec.from_dict(json.loads(json.dumps(spec.as_dict())))
    ).same_robot(robot)


def test_from_spec_loads_an_example_robot_again(pendulum, rng):
    again = RobotModel.from_spec(pendulum.spec)
    assert again.same_robot(pendulum)
    assert again.spec == pendulum.spec
    _same_values(again, pendulum, rng)


def test_from_spec_keeps_the_recorded_gravity_and_axes(paper_arm):
    spec = _spec(gravity=(0.0, 0.0, -9.81), task_axes=("y", "x"))
    robot = RobotModel.from_spec(spec)
    np.testing.assert_array_equal(robot.gravity, [0.0, 0.0, -9.81])
    assert robot.task_axes == ("y", "x")
    assert not robot.same_robot(paper_arm)
    # Keyword arguments reach the loader.
    assert RobotModel.from_spec(paper_arm.spec, max_condition=10.0).max_condition == 10.0


def test_from_spec_refuses_a_model_built_in_python(paper_arm):
    built = RobotModel(paper_arm.pin_model, "tip", name="my arm")
    spec = built.spec
    assert spec.source == "model"
    assert spec.name == "my arm"
    assert spec.joint_names == ("joint1", "joint2")
    with pytest.raises(ModelLoadError, match="'my arm' was built from a Pinocchio model"):
        RobotModel.from_spec(spec)


def test_from_spec_refuses_a_robot_whose_joints_changed():
    spec = _spec(joint_names=("shoulder", "elbow"))
    with pytest.raises(ModelLoadError, match="description changed") as info:
        RobotModel.from_spec(spec)
    assert "['joint1', 'joint2']" in str(info.value)
    assert "['shoulder', 'elbow']" in str(info.value)
    # A spec without joint names is not checked.
    assert RobotModel.from_spec(_spec(joint_names=())).nq == 2


def test_from_spec_needs_a_spec(paper_arm):
    with pytest.raises(InvalidInputError, match="expected a RobotSpec, got dict"):
        RobotModel.from_spec(paper_arm.spec.as_dict())


def test_from_spec_of_a_missing_file():
    with pytest.raises(ModelLoadError, match="not found"):
        RobotModel.from_spec(_spec(name="/no/such/robot.urdf"))
    with pytest.raises(ModelLoadError, match="no_such_robot"):
        RobotModel.from_spec(_spec(source="example_robot_data", name="no_such_robot"))


def test_spec_survives_pickling_and_perturbation(paper_arm, pendulum):
    for robot in (paper_arm, pendulum):
        assert pickle.loads(pickle.dumps(robot)).spec == robot.spec
        # A perturbed copy is the same robot's kinematics and geometry: same spec.
        heavier = perturbed_model(robot, mass_scale=1.5, payload=0.1)
        assert heavier.spec == robot.spec
        assert not heavier.same_robot(robot)


# --------------------------------------------------------------- locked joints
@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_locking_a_panda_joint(panda, rng):
    """panda_joint4 is held at the robot's reference posture q0: the reduced
    robot has n = 8, and its tip is where the full robot's is with joint 4 at q0."""
    locked = RobotModel.from_example_robot_data(
        "panda", PANDA_FRAME, PANDA_AXES, locked_joints=["panda_joint4"]
    )
    assert panda.nq == 9
    assert locked.nq == 8
    assert "panda_joint4" in panda.joint_names
    assert "panda_joint4" not in locked.joint_names
    assert locked.joint_names == tuple(j for j in panda.joint_names if j != "panda_joint4")
    assert locked.spec.locked_joints == ("panda_joint4",)
    assert locked.spec.n_joints == 8
    import example_robot_data

    q0 = np.asarray(example_robot_data.load("panda").q0)
    index = panda.joint_names.index("panda_joint4")
    assert abs(q0[index]) > 1.0  # a bent elbow: locking at zero would be visibly different
    for _ in range(3):
        q = rng.uniform(-1.0, 1.0, 8)
        full = np.insert(q, index, q0[index])
        np.testing.assert_allclose(
            locked.forward_kinematics(q), panda.forward_kinematics(full), rtol=0, atol=1e-14
        )
        at_zero = np.insert(q, index, 0.0)
        assert (
            np.max(np.abs(panda.forward_kinematics(at_zero) - locked.forward_kinematics(q))) > 0.01
        )
    # And the spec loads the reduced robot again.
    again = RobotModel.from_spec(locked.spec)
    assert again.nq == 8
    assert again.same_robot(locked)
    assert again.spec == locked.spec


def test_locking_a_urdf_joint_holds_it_at_zero(rng):
    """joint2 of the paper's arm locked at its neutral position 0: one 0.6 m link
    (one joint, so one task axis)."""
    path = urdf_dir() / PAPER_URDF
    locked = RobotModel.from_urdf(path, "tip", ("y",), locked_joints=("joint2",))
    assert locked.nq == 1
    assert locked.joint_names == ("joint1",)
    assert locked.spec == _spec(
        task_axes=("y",),
        gravity=tuple(locked.gravity.tolist()),
        locked_joints=("joint2",),
        joint_names=("joint1",),
    )
    for q1 in rng.uniform(-np.pi, np.pi, 3):
        np.testing.assert_allclose(
            locked.forward_kinematics([q1]), [0.6 * np.sin(q1)], rtol=0, atol=1e-15
        )
    assert RobotModel.from_spec(locked.spec).same_robot(locked)


def test_unknown_locked_joint_is_named():
    with pytest.raises(ModelLoadError, match="'elbow_of_the_panda'") as info:
        RobotModel.from_example_robot_data(
            "panda", PANDA_FRAME, PANDA_AXES, locked_joints=["panda_joint4", "elbow_of_the_panda"]
        )
    message = str(info.value)
    assert "panda_joint4'" not in message.split("not among")[0]  # only the unknown one
    assert "panda_joint7" in message  # ... and the joints there are
    with pytest.raises(ModelLoadError, match="'joint3'"):
        RobotModel.from_urdf(urdf_dir() / PAPER_URDF, "tip", locked_joints=["joint3"])


@pytest.mark.parametrize("bad", ["joint2", [2], [None]])
def test_locked_joints_must_be_a_list_of_names(bad):
    with pytest.raises(InvalidInputError, match="locked_joints: expected a list of joint names"):
        RobotModel.from_urdf(urdf_dir() / PAPER_URDF, "tip", locked_joints=bad)
