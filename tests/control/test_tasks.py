"""The task strategies (impedance/control/tasks/): which one a controller
chooses for its task, once, and what each records and stores.

* a square position task (the paper's arm) gets a SquareTask, a redundant one
  (the Panda's, the UR5's position) a RedundantTask, a pose a PoseTask around
  the square map (the UR5, n = 6) or the redundant one (the Panda, n = 7);
* the paper's undamped task records no diagnostic and no parameter (its stored
  results keep their fields); damping on adds ``cond_J`` and ``damping``; a
  redundant task stores its posture, a pose its orientation;
* a damped square task outside the damping band is the undamped one, bit for bit;
* the choice refuses a pose without an orientation impedance.
"""

from __future__ import annotations

import numpy as np
import pytest

from impedance import RobotModel
from impedance.control.adaptive.controller import AdaptiveImpedanceController
from impedance.control.adaptive.gains import AdaptiveGains
from impedance.control.baselines.classical import ClassicalImpedanceController
from impedance.control.operational import SingularityDamping
from impedance.control.orientation import OrientationImpedance
from impedance.control.posture import PostureTask
from impedance.control.tasks import (
    PoseTask,
    RedundantTask,
    SquareTask,
    TaskOptions,
    choose_task,
    task_options,
)
from impedance.errors import InvalidInputError
from impedance.model.trajectory import TrajectoryPoint
from tests.support.arm_cases import ROBOTS, UR5_HOME, random_state

ARMS = {"paper": RobotModel.paper_arm, **ROBOTS}
CHOSEN = {
    "paper": (SquareTask, None),
    "panda-position": (RedundantTask, None),
    "ur5-position": (RedundantTask, None),
    "ur5-pose": (PoseTask, SquareTask),
    "panda-pose": (PoseTask, RedundantTask),
}
"""The strategy each arm's task gets, and for a pose the map of its six rows."""


def _controller(robot, damping=None):
    rest = UR5_HOME if robot.name == "ur5" else robot.reference_posture
    orientation = None
    if robot.task.is_pose:
        orientation = OrientationImpedance(robot.frame_rotation(rest), 300.0, 40.0)
    return ClassicalImpedanceController(
        robot,
        M_m=1.0, D_m=20.0, K_m=100.0, f_d=np.zeros(robot.task_dim),
        posture=PostureTask.create(robot, rest=rest), orientation=orientation, damping=damping,
    )  # fmt: skip


@pytest.mark.parametrize("arm", list(CHOSEN))
def test_each_task_gets_its_strategy(arm):
    robot = ARMS[arm]()
    kind, rows = CHOSEN[arm]
    strategy = _controller(robot)._task
    assert type(strategy) is kind
    if rows is not None:
        assert type(strategy._rows) is rows
    names = {"paper": ()}.get(arm, ("cond_J", "damping", "e_R")[: 3 if rows else 2])
    assert strategy.names == names


@pytest.mark.parametrize("arm", list(CHOSEN))
def test_what_each_strategy_records_and_stores(arm):
    robot = ARMS[arm]()
    kind, rows = CHOSEN[arm]
    for damping in (None, SingularityDamping(0.05, 0.1)):
        controller = _controller(robot, damping)
        params = controller.task_parameters()
        task_names = set(controller.diagnostic_specs) - set(controller.DIAGNOSTICS)
        expected = set()
        if kind is RedundantTask or rows is RedundantTask:
            expected.add("posture")
        if kind is PoseTask:
            expected.add("orientation")
        if damping is not None:
            expected.add("singularity")
        assert set(params) == expected
        if arm == "paper" and damping is None:  # the paper's results keep their fields
            assert task_names == set()
        else:
            assert task_names == {"cond_J", "damping"} | ({"e_R"} if kind is PoseTask else set())


def test_the_papers_task_records_nothing():
    paper = AdaptiveImpedanceController(RobotModel.paper_arm(), AdaptiveGains.paper())
    assert type(paper._task) is SquareTask
    assert paper.task_parameters() == {}
    assert set(paper.diagnostic_specs) == set(paper.DIAGNOSTICS)
    q = np.array([[0.3, 1.2], [0.5, 1.0]])
    assert paper.task_diagnostics(paper.kinematics_batch(q, np.zeros_like(q))) == {}


@pytest.mark.parametrize("arm", ["paper", "ur5-pose"])
def test_a_damped_square_task_outside_the_band_is_the_undamped_one(rng, arm):
    """σ_min(J) >= 0.1 > ε = 0.05 at these states: λ² = 0, the same arithmetic."""
    robot = ARMS[arm]()
    damped, exact = _controller(robot, SingularityDamping(0.05, 0.1)), _controller(robot)
    for _ in range(4):
        q, dq = random_state(rng, robot)
        r, dr = robot.kinematics(q, dq)[:2]
        reference = (r + 0.01, dr, np.zeros_like(r))
        f = rng.normal(size=robot.task_dim)
        a = damped.compute(0.0, q, dq, f, reference, np.zeros(0))
        b = exact.compute(0.0, q, dq, f, reference, np.zeros(0))
        np.testing.assert_array_equal(a.tau, b.tau)


def test_the_choice_is_made_from_the_options():
    robot = ARMS["ur5-pose"]()
    options = task_options(robot, None, OrientationImpedance(np.eye(3), 1.0, 1.0), None)
    assert isinstance(options, TaskOptions)
    assert options.damping == SingularityDamping()  # off by default
    assert np.array_equal(options.posture.rest, robot.reference_posture)
    assert type(choose_task(robot, options)) is PoseTask
    with pytest.raises(InvalidInputError, match="pose task needs an orientation impedance"):
        task_options(robot, None, None, None)
    with pytest.raises(InvalidInputError, match="pose task needs an orientation impedance"):
        choose_task(robot, options._replace(orientation=None))
    with pytest.raises(InvalidInputError, match="damping must be a SingularityDamping"):
        task_options(robot, None, options.orientation, 0.1)


@pytest.mark.parametrize("damping", [None, SingularityDamping(0.05, 0.1)])
def test_the_square_tasks_run_and_states_are_its_samples(rng, damping):
    """The paper's task over a run (compute_batch: one compiled call for the
    run) and for k states at one plant state (compute_states: one LU for the
    k rows) is compute's arithmetic, sample by sample: equal bit for bit (case 1)."""
    paper_arm = RobotModel.paper_arm()
    controller = AdaptiveImpedanceController(paper_arm, AdaptiveGains.paper(), damping=damping)
    q = np.array([random_state(rng, paper_arm)[0] for _ in range(5)])
    dq = rng.uniform(-1.0, 1.0, q.shape)
    f = rng.normal(size=(5, 2))
    r = np.array([paper_arm.forward_kinematics(x) for x in q])
    reference = TrajectoryPoint(r + 0.01, np.zeros_like(r), np.zeros_like(r))
    states = rng.normal(scale=0.01, size=(5, controller.state_size))
    tau, _ = controller.compute_batch(q, dq, f, reference, states)
    for k in range(5):
        point = TrajectoryPoint(*(a[k] for a in reference))
        out = controller.compute(0.0, q[k], dq[k], f[k], point, states[k])
        np.testing.assert_array_equal(tau[k], out.tau)
    point = TrajectoryPoint(*(a[0] for a in reference))
    kinematics = paper_arm.kinematics(q[0], dq[0])
    rows, _ = controller.compute_states(q[0], dq[0], f[0], point, states, kinematics)
    for k in range(5):
        out = controller.compute(0.0, q[0], dq[0], f[0], point, states[k])
        np.testing.assert_array_equal(rows[k], out.tau)
