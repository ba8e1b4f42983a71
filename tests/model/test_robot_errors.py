"""RobotModel (impedance.model.robot): bad input gets the package's own
exceptions, with messages that help; the evaluator neither modifies its
Pinocchio model nor hands out shared buffers.

Singular configurations are in test_terms.py, inverse kinematics in
test_inverse_kinematics.py, the robot's spec and locked joints in test_spec.py."""

from __future__ import annotations

import copy
import pickle
import re

import numpy as np
import pinocchio as pin
import pytest

from impedance.errors import (
    ImpedanceError,
    InvalidInputError,
    ModelLoadError,
    SingularConfigurationError,
    UnknownFrameError,
    WorkspaceError,
)
from impedance.model.mismatch import perturbed_model
from impedance.model.robot import RobotModel
from impedance.resources import PAPER_URDF, urdf_dir
from tests.support.arm_cases import panda, random_state

PAPER_URDF_TEXT = (urdf_dir() / PAPER_URDF).read_text()


# ------------------------------------------------------------------- loading
def test_missing_urdf(tmp_path):
    missing = tmp_path / "no_such_robot.urdf"
    with pytest.raises(ModelLoadError, match="not found") as info:
        RobotModel.from_urdf(missing, "tip")
    assert str(missing) in str(info.value)
    with pytest.raises(ModelLoadError):
        RobotModel.from_urdf(tmp_path, "tip")  # a folder is not a URDF file


@pytest.mark.parametrize(
    "text",
    [
        "<robot name='broken'><link name='a'>",  # unclosed elements
        "<?xml version='1.0'?><html><body/></html>",  # XML, but no <robot>
        "",  # empty file
        "this is not XML at all <<<",
    ],
    ids=["unclosed", "no-robot-element", "empty", "not-xml"],
)
def test_malformed_urdf(tmp_path, text):
    path = tmp_path / "bad.urdf"
    path.write_text(text)
    with pytest.raises(ModelLoadError) as info:
        RobotModel.from_urdf(path, "tip")
    assert str(path) in str(info.value)


def test_unknown_example_robot():
    with pytest.raises(ModelLoadError, match="no_such_robot"):
        RobotModel.from_example_robot_data("no_such_robot", "tip", ("x", "y"))


def test_unknown_frame_lists_the_frames(paper_arm):
    with pytest.raises(UnknownFrameError) as info:
        RobotModel.from_urdf(urdf_dir() / PAPER_URDF, "hand")
    message = str(info.value)
    assert "'hand'" in message
    frames = [f.name for f in paper_arm.pin_model.frames]
    assert "tip" in frames
    for name in frames:
        assert name in message
    # Also a ModelLoadError and a KeyError, whose str() is not re-quoted.
    assert isinstance(info.value, ModelLoadError)
    assert isinstance(info.value, KeyError)
    assert not message.startswith(('"', "'"))


@pytest.mark.parametrize(
    "axes",
    [("x", "x"), ("w",), (), ("x", "y", "z"), ("x", "Y"), "xx"],
    ids=["repeated", "unknown", "empty", "too-many", "upper-case", "repeated-string"],
)
def test_invalid_task_axes(axes):
    with pytest.raises(InvalidInputError, match="task_axes"):
        RobotModel.from_urdf(urdf_dir() / PAPER_URDF, "tip", axes)


def test_valid_task_axes_subsets():
    # One axis (m < n) is allowed; so is a string of distinct axis names.
    one = RobotModel.from_urdf(urdf_dir() / PAPER_URDF, "tip", ("y",))
    assert one.task_dim == 1
    assert one.jacobian([0.1, 0.2]).shape == (1, 2)
    assert RobotModel.from_urdf(urdf_dir() / PAPER_URDF, "tip", "yx").task_axes == ("y", "x")


def test_continuous_joint_is_rejected(tmp_path):
    text = PAPER_URDF_TEXT.replace(
        '<joint name="joint2" type="revolute">', '<joint name="joint2" type="continuous">'
    )
    assert text != PAPER_URDF_TEXT
    path = tmp_path / "continuous.urdf"
    path.write_text(text)
    with pytest.raises(ModelLoadError) as info:
        RobotModel.from_urdf(path, "tip")
    message = str(info.value)
    for word in ("joint2", "continuous", "revolute"):
        assert word in message
    assert "joint1" not in message  # only the offending joint is named


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"gravity": (0.0, -9.81)}, "gravity"),
        ({"gravity": (0.0, np.nan, 0.0)}, "gravity"),
        ({"max_condition": 0.5}, "max_condition"),
        ({"max_condition": "big"}, "max_condition"),
    ],
)
def test_invalid_constructor_options(kwargs, match):
    with pytest.raises(InvalidInputError, match=match):
        RobotModel.paper_arm(**kwargs)


# ---------------------------------------------------------------- evaluation
BAD_VECTORS = {
    "short": [0.1],
    "long": [0.1, 0.2, 0.3],
    "nan": [np.nan, 0.2],
    "inf": [0.1, np.inf],
    "matrix": [[0.1, 0.2]],
    "text": "ab",
    "none": None,
}
Q = np.array([0.3, 1.2])
Z = np.zeros(2)

EVALUATORS = {
    "terms(q)": lambda r, v: r.terms(v, Z),
    "terms(dq)": lambda r, v: r.terms(Q, v),
    "operational_terms(q)": lambda r, v: r.operational_terms(v, Z),
    "operational_terms(dq)": lambda r, v: r.operational_terms(Q, v),
    "forward_kinematics": lambda r, v: r.forward_kinematics(v),
    "jacobian": lambda r, v: r.jacobian(v),
    "inverse_dynamics(ddq)": lambda r, v: r.inverse_dynamics(Q, Z, v),
    "forward_dynamics(q)": lambda r, v: r.forward_dynamics(v, Z, Z),
    "forward_dynamics(tau)": lambda r, v: r.forward_dynamics(Q, Z, v),
    "forward_dynamics(f)": lambda r, v: r.forward_dynamics(Q, Z, Z, v),
    "kinetic_energy(dq)": lambda r, v: r.kinetic_energy(Q, v),
    "potential_energy": lambda r, v: r.potential_energy(v),
    "condition_number": lambda r, v: r.condition_number(v),
    "manipulability": lambda r, v: r.manipulability(v),
    "check_invertible": lambda r, v: r.check_invertible(v),
    "inverse_kinematics(r)": lambda r, v: r.inverse_kinematics(v),
    "inverse_kinematics(q_guess)": lambda r, v: r.inverse_kinematics([0.3, 0.3], q_guess=v),
}


OPTIONAL = {"forward_dynamics(f)", "inverse_kinematics(q_guess)"}  # None means "not given"
BAD_CALLS = [
    pytest.param(call, bad, id=f"{name}-{kind}")
    for name, call in EVALUATORS.items()
    for kind, bad in BAD_VECTORS.items()
    if not (bad is None and name in OPTIONAL)
]


@pytest.mark.parametrize(("call", "bad"), BAD_CALLS)
def test_bad_vectors_raise_invalid_input(paper_arm, call, bad):
    with pytest.raises(InvalidInputError) as info:
        call(paper_arm, bad)
    assert "planar_2link" in str(info.value)  # the message names the robot ...
    assert re.search(r"\[(rad|m|N m|N|rad/s|rad/s\^2)\]", str(info.value))  # ... and the unit


# ------------------------------------------------------- no hidden state
def _exercise(robot: RobotModel, rng) -> None:
    """Call every evaluator a few times."""
    for _ in range(3):
        q = np.array([rng.uniform(-np.pi, np.pi), rng.uniform(0.3, 2.8)])
        dq = rng.uniform(-2, 2, 2)
        robot.terms(q, dq)
        robot.operational_terms(q, dq)
        robot.forward_kinematics(q)
        robot.jacobian(q)
        robot.kinematics(q, dq)
        robot.inverse_dynamics(q, dq, dq)
        robot.forward_dynamics(q, dq, dq, [1.0, -1.0])
        robot.kinetic_energy(q, dq)
        robot.potential_energy(q)
        robot.condition_number(q)
        robot.manipulability(q)
        robot.check_invertible(q)
        robot.inverse_kinematics(robot.forward_kinematics(q))


def test_evaluation_does_not_modify_the_model(rng):
    robot = RobotModel.paper_arm()
    before = pickle.dumps(robot.pin_model)
    text_before = robot.pin_model.saveToString()
    gravity = robot.gravity
    _exercise(robot, rng)
    assert pickle.dumps(robot.pin_model) == before
    assert robot.pin_model.saveToString() == text_before
    assert robot.pin_model == pickle.loads(before)
    np.testing.assert_array_equal(robot.gravity, gravity)


def test_constructor_copies_the_model():
    raw = pin.buildModelFromUrdf(str(urdf_dir() / PAPER_URDF))
    before = raw.saveToString()
    robot = RobotModel(raw, "tip", gravity=(0.0, -9.81, 0.0))
    assert raw.saveToString() == before  # gravity was set on the copy only
    np.testing.assert_array_equal(raw.gravity.linear, [0.0, 0.0, -9.81])
    assert robot.pin_model is not raw
    # The gravity property is a copy too.
    g = robot.gravity
    g[:] = 0.0
    np.testing.assert_array_equal(robot.gravity, [0.0, -9.81, 0.0])


def test_pickle_round_trip(paper_arm, rng):
    clone = pickle.loads(pickle.dumps(paper_arm))
    assert clone is not paper_arm
    assert clone.gravity.tolist() == paper_arm.gravity.tolist()
    assert (clone.frame, clone.task_axes, clone.max_condition, clone.name) == (
        paper_arm.frame,
        paper_arm.task_axes,
        paper_arm.max_condition,
        paper_arm.name,
    )
    q, dq = rng.uniform(-1, 1, 2), rng.uniform(-1, 1, 2)
    a, b = paper_arm.terms(q, dq), clone.terms(q, dq)
    for field in ("M", "C", "G", "J", "dJ", "r", "dr"):
        np.testing.assert_array_equal(getattr(a, field), getattr(b, field))
    # The clone remembers how it was loaded, so a result can load it again.
    assert clone.spec == paper_arm.spec


def _arrays(obj) -> dict[str, np.ndarray]:
    if isinstance(obj, tuple):
        return {str(i): v for i, v in enumerate(obj)}
    if isinstance(obj, np.ndarray):
        return {"": obj}
    return {k: getattr(obj, k) for k in obj.__slots__ if isinstance(getattr(obj, k), np.ndarray)}


RETURNING_ARRAYS = {
    "terms": lambda r, q, dq: r.terms(q, dq),
    "operational_terms": lambda r, q, dq: r.operational_terms(q, dq),
    "forward_kinematics": lambda r, q, dq: r.forward_kinematics(q),
    "jacobian": lambda r, q, dq: r.jacobian(q),
    "kinematics": lambda r, q, dq: r.kinematics(q, dq),
    "inverse_dynamics": lambda r, q, dq: r.inverse_dynamics(q, dq, dq),
    "forward_dynamics": lambda r, q, dq: r.forward_dynamics(q, dq, dq, dq),
}


@pytest.mark.parametrize("call", RETURNING_ARRAYS.values(), ids=RETURNING_ARRAYS.keys())
def test_returned_arrays_are_copies(any_robot, call):
    qa, dqa = np.array([0.4, 1.0]), np.array([0.5, -0.7])
    qb, dqb = np.array([-1.3, 2.2]), np.array([-1.5, 0.9])
    first = _arrays(call(any_robot, qa, dqa))
    snapshot = copy.deepcopy(first)
    second = _arrays(call(any_robot, qb, dqb))  # overwrites Pinocchio's buffers
    assert any(not np.array_equal(first[k], second[k]) for k in first)
    for key, value in first.items():
        np.testing.assert_array_equal(value, snapshot[key], err_msg=key)
    # Writing into a result does not leak into the next one.
    for value in first.values():
        if value.flags.writeable:
            value[...] = 12345.0
    again = _arrays(call(any_robot, qb, dqb))
    for key, value in again.items():
        np.testing.assert_array_equal(value, second[key], err_msg=key)


def test_inputs_are_copied(paper_arm):
    q, dq = np.array([0.4, 1.0]), np.array([0.5, -0.7])
    terms = paper_arm.terms(q, dq)
    q[:] = 0.0
    dq[:] = 0.0
    np.testing.assert_array_equal(terms.q, [0.4, 1.0])
    np.testing.assert_array_equal(terms.dq, [0.5, -0.7])


def test_errors_share_the_base_class():
    for error in (
        InvalidInputError,
        ModelLoadError,
        SingularConfigurationError,
        UnknownFrameError,
        WorkspaceError,
    ):
        assert issubclass(error, ImpedanceError)
    assert issubclass(InvalidInputError, ValueError)


def test_same_robot_tells_equal_models_from_different_ones(paper_arm):
    """same_robot lets the simulator compute shared kinematics once: it must be
    true only when every value the two models compute is the same."""
    assert paper_arm.same_robot(RobotModel.paper_arm())
    assert paper_arm.same_robot(perturbed_model(paper_arm))  # the identity perturbation
    assert not paper_arm.same_robot(perturbed_model(paper_arm, mass_scale=1.1))
    assert not paper_arm.same_robot(perturbed_model(paper_arm, payload=0.01))
    assert not paper_arm.same_robot(RobotModel.paper_arm(gravity=(0.0, -9.0, 0.0)))
    assert not paper_arm.same_robot(
        RobotModel.from_urdf(urdf_dir() / PAPER_URDF, "link2", ("x", "y"), (0.0, -9.81, 0.0))
    )


def test_task_axes_in_any_order_select_those_rows(pendulum, rng):
    """Task axes that are not consecutive or not ascending take the frame
    Jacobian's rows by index, consecutive ones by a slice: both give the rows asked for."""
    swapped = RobotModel.from_example_robot_data("double_pendulum_simple", "link3", ("z", "y"))
    full = RobotModel.from_example_robot_data("double_pendulum_simple", "link3", ("x", "y"))
    for _ in range(5):
        q, dq = rng.uniform(-2.0, 2.0, 2), rng.uniform(-1.0, 1.0, 2)
        mine, theirs = swapped.kinematics(q, dq), pendulum.kinematics(q, dq)
        for got, want in zip(mine[:4], theirs[:4], strict=True):  # r, dr, J, drift
            np.testing.assert_array_equal(got, want[::-1])
        np.testing.assert_array_equal(mine[4], theirs[4])  # the frame's rotation
        np.testing.assert_array_equal(swapped.jacobian(q), pendulum.jacobian(q)[::-1])
        _, J = swapped.position_and_jacobian(q)
        np.testing.assert_array_equal(J, pendulum.jacobian(q)[::-1])
        np.testing.assert_array_equal(full.jacobian(q)[1], pendulum.jacobian(q)[0])  # y row


@pytest.mark.parametrize("task", ["pose", "position"])
def test_hot_path_results_survive_later_calls_on_the_same_data(task):
    """The unchecked calls the simulator keeps across other Pinocchio calls
    (the sampled mode's Heun hold hands a hold's last kinematics to the next
    control instant, after the controller's RNEA and the plant's next stages
    ran on the same data) return arrays that later calls do not overwrite:
    the Panda's pose task (whose r and R come out of a placement) and its
    position task, over kinematics, position_and_jacobian, _rnea and _aba."""
    robot = panda(task)
    rng = np.random.default_rng(8)
    qa, dqa = random_state(rng, robot)
    qb, dqb = random_state(rng, robot)
    first = {
        **{f"kinematics {i}": v for i, v in enumerate(robot.kinematics(qa, dqa))},
        **{f"position_and_jacobian {i}": v for i, v in enumerate(robot.position_and_jacobian(qa))},
        "rnea": robot._rnea(qa, dqa, dqa),
        "aba": robot._aba(qa, dqa, dqa),
    }
    snapshot = copy.deepcopy(first)
    robot.kinematics(qb, dqb)
    robot.position_and_jacobian(qb)
    robot._rnea(qb, dqb, dqb)
    robot._aba(qb, dqb, dqb)
    junk = [pin.SE3.Random() for _ in range(1000)]  # reuse freed memory, if any was freed
    assert len(junk) == 1000
    for key, value in first.items():
        np.testing.assert_array_equal(value, snapshot[key], err_msg=key)
