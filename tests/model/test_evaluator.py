"""The evaluators (impedance.model.evaluator) and RobotModel's use of them:
Pinocchio's rule (algorithms never change the model; each evaluator owns its
data), the checked public entry points over the unchecked internal ones, and
the inverse-kinematics residual. Array copies are in test_robot_errors.py."""

from __future__ import annotations

import pickle

import numpy as np
import pinocchio as pin
import pytest

from impedance.errors import InvalidInputError
from impedance.model import inverse_kinematics as ik
from impedance.model.evaluator import Evaluator
from impedance.model.mismatch import perturbed_model
from impedance.model.robot import RobotModel
from impedance.model.task import TaskSpace
from tests.support.arm_cases import panda, random_state
from tests.support.tolerance import evaluated


def _datas(obj, seen=None) -> list[pin.Data]:
    """Every pinocchio.Data reachable from ``obj``'s attributes (and slots)."""
    seen = set() if seen is None else seen
    if id(obj) in seen:
        return []
    seen.add(id(obj))
    if isinstance(obj, pin.Data):
        return [obj]
    values = list(getattr(obj, "__dict__", {}).values())
    for cls in type(obj).__mro__:
        values += [getattr(obj, s) for s in getattr(cls, "__slots__", ()) if hasattr(obj, s)]
    if isinstance(obj, list | tuple):
        values = list(obj)
    found = []
    for value in values:
        if isinstance(value, pin.Data | Evaluator | list | tuple):
            found += _datas(value, seen)
    return found


def _copies(robot: RobotModel) -> list[RobotModel]:
    return [
        robot,
        pickle.loads(pickle.dumps(robot)),
        RobotModel.from_spec(robot.spec),
        perturbed_model(robot),
        RobotModel(robot.pin_model, robot.frame, robot.task_axes, task=robot.task.kind),
    ]


@pytest.mark.parametrize("task", ["position", "pose"])
def test_each_robot_owns_one_data_and_shares_it_with_no_one(task):
    robots = _copies(panda(task))
    datas = [_datas(robot) for robot in robots]
    assert all(len(d) == 1 for d in datas), "one pinocchio.Data per robot, in its evaluator"
    assert all(d[0] is robot._evaluator._data for d, robot in zip(datas, robots, strict=True))
    assert len({id(d[0]) for d in datas}) == len(robots)
    # and its model is its own copy (the one it was built from is the caller's)
    assert len({id(robot.pin_model) for robot in robots}) == len(robots)


def test_no_public_member_hands_out_the_data(paper_arm):
    for name in dir(paper_arm):
        if name.startswith("_"):
            continue
        value = getattr(paper_arm, name)
        assert not isinstance(value, pin.Data | Evaluator), name


def test_two_evaluators_of_one_model_do_not_disturb_each_other(rng):
    """Evaluating one evaluator leaves another on the same model where it was:
    its data's frame placement is the one its own last call computed."""
    robot = panda("pose")
    model, fid = robot.pin_model, robot.pin_model.getFrameId(robot.frame)
    a, b = (Evaluator(model, fid, robot.task) for _ in range(2))
    assert a._data is not b._data
    (qa, dqa), (qb, dqb) = random_state(rng, robot), random_state(rng, robot)
    a.kinematics(qa, dqa)
    placement = a._data.oMf[fid].homogeneous.copy()
    b.kinematics(qb, dqb)
    b.terms(qb, dqb)
    b.aba(qb, dqb, dqb)
    np.testing.assert_array_equal(a._data.oMf[fid].homogeneous, placement)
    assert not np.allclose(b._data.oMf[fid].homogeneous, placement)


@pytest.mark.parametrize("task", ["position", "pose"])
def test_no_evaluator_changes_the_model(task, rng):
    robot = panda(task)
    model = robot.pin_model
    before = model.saveToString()
    ev = Evaluator(model, model.getFrameId(robot.frame), robot.task)
    q, dq = random_state(rng, robot)
    r, _, _, _, R = ev.kinematics(q, dq)
    ev.terms(q, dq)
    ev.kinematics_batch(np.array([q, q]), np.array([dq, dq]))
    for call in (ev.position, ev.jacobian, ev.position_and_jacobian, ev.frame_rotation):
        call(q)
    ev.task_error(q, r, R if robot.task.is_pose else None)
    ev.mass_matrix(q), ev.inverse_mass_matrix(q), ev.nonlinear_effects(q, dq)
    ev.rnea(q, dq, dq), ev.aba(q, dq, dq), ev.kinetic_energy(q, dq), ev.potential_energy(q)
    assert model.saveToString() == before


def test_checked_entry_points_are_the_unchecked_ones_after_the_checks(any_robot, rng):
    n = any_robot.nq
    q, dq, ddq, tau = (rng.uniform(-1.0, 1.0, n) for _ in range(4))
    f = rng.uniform(-1.0, 1.0, any_robot.task_dim)
    np.testing.assert_array_equal(
        any_robot.inverse_dynamics(q, dq, ddq), any_robot._rnea(q, dq, ddq)
    )
    np.testing.assert_array_equal(
        any_robot.forward_dynamics(q, dq, tau), any_robot._aba(q, dq, tau)
    )
    J = any_robot.jacobian(q)
    np.testing.assert_array_equal(
        any_robot.forward_dynamics(q, dq, tau, f), any_robot._aba(q, dq, tau + J.T @ f)
    )
    # rnea and aba are those checked entry points, under the names the notebooks use
    assert RobotModel.rnea is RobotModel.inverse_dynamics
    assert RobotModel.aba is RobotModel.forward_dynamics
    with pytest.raises(InvalidInputError, match=r"ddq \[rad/s\^2\]"):
        any_robot.rnea(q, dq, np.full(n, np.nan))
    with pytest.raises(InvalidInputError, match=r"tau \[N m\]"):
        any_robot.aba(q, dq, np.zeros(n + 1))


def test_inverse_dynamics_inverts_forward_dynamics(any_robot, rng):
    q, dq, tau = (rng.uniform(-1.0, 1.0, any_robot.nq) for _ in range(3))
    ddq = any_robot.forward_dynamics(q, dq, tau)
    back = any_robot.inverse_dynamics(q, dq, ddq)
    np.testing.assert_allclose(back, tau, rtol=0.0, atol=evaluated(np.abs(tau).max()))


@pytest.mark.parametrize("task", ["position", "pose"])
def test_task_error_is_zero_at_the_frame_and_grows_with_the_offset(task, rng):
    robot = panda(task)
    ev = robot._evaluator
    q, _ = random_state(rng, robot)
    r = robot.forward_kinematics(q)
    R = robot.frame_rotation(q) if task == "pose" else None
    err, J = ev.task_error(q, r, R)
    assert err.shape == (robot.task_rows,)
    np.testing.assert_allclose(err, 0.0, atol=1e-15)
    np.testing.assert_array_equal(J, robot.jacobian(q))
    offset = np.array([0.01, -0.02, 0.03])
    err, _ = ev.task_error(q, r + offset, R)
    np.testing.assert_allclose(err[:3], offset, rtol=0.0, atol=1e-15)
    if task == "pose":
        tilted = pin.exp3(np.array([0.0, 0.0, 0.1])) @ R
        np.testing.assert_allclose(ev.task_error(q, r, tilted)[0][3:], [0.0, 0.0, 0.1], atol=1e-14)


def test_ik_front_end_takes_the_robot_duck_typed(paper_arm):
    """The front end needs only the robot's public validators and an
    evaluator's kinematics: RobotModel.inverse_kinematics is that call."""
    r = paper_arm.forward_kinematics([0.4, 0.9])
    q = ik.inverse_kinematics(paper_arm, paper_arm._evaluator, r, +1)
    np.testing.assert_array_equal(q, paper_arm.inverse_kinematics(r))
    np.testing.assert_allclose(q, [0.4, 0.9], atol=1e-9)
    with pytest.raises(InvalidInputError, match="elbow must be"):
        ik.inverse_kinematics(paper_arm, paper_arm._evaluator, r, 0)


def test_one_joint_jacobian_keeps_its_column(one_link_urdf):
    """With one joint, Pinocchio's bindings return the frame Jacobian as a vector;
    the evaluator restores the (m, 1) shape."""
    robot = RobotModel.from_urdf(one_link_urdf, "tip", ("x",))
    ev = Evaluator(
        robot.pin_model, robot.pin_model.getFrameId("tip"), TaskSpace.create("position", ("x",), 1)
    )
    q = np.array([0.3])
    assert ev.jacobian(q).shape == (1, 1)
    np.testing.assert_allclose(ev.jacobian(q), [[-0.3 * np.sin(0.3)]], rtol=1e-14)
