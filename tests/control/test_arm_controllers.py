"""Every controller on the real arms (TaskSpaceController with posture,
orientation and damping): the Panda's position (m = 3) and pose (m = 6) tasks,
n = 7, and the UR5's pose task, m = n = 6.

* With an exact model and a measured force the closed loop is ``r̈ = u₀`` on
  every row: the law's ``u₀`` on the translation rows, the orientation
  impedance's ``K_R e_R - D_R ω`` on the angular rows, to 1e-8 m/s^2 (rad/s^2),
  whatever the posture task (stiff, with a random rest posture).
* The null space works: a different posture task changes the joint
  accelerations (the elbow moves) and not the tool's.
* The posture torque is its formula, and with the compensation the null-space
  motion is exactly the projected PD (``N M⁻¹ x₀``; ``N x₀`` inertia-weighted).
* compute_batch and compute_states equal compute, sample by sample.
* The torque map's diagnostics (cond(J), damping, e_R) and parameters.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from impedance.control.adaptive.controller import AdaptiveImpedanceController
from impedance.control.adaptive.gains import AdaptiveGains
from impedance.control.baselines.classical import ClassicalImpedanceController
from impedance.control.baselines.force_tracking import ForceTrackingImpedanceController
from impedance.control.operational import SingularityDamping, operational_terms
from impedance.control.orientation import OrientationImpedance
from impedance.control.posture import PostureTask
from impedance.errors import GainsError, InvalidInputError
from impedance.model.orientation import orientation_error
from impedance.model.trajectory import TrajectoryPoint
from tests.support.arm_cases import ROBOTS, UR5_HOME, random_state

ARMS = ["panda-position", "panda-pose", "ur5-pose"]
KINDS = ["adaptive", "classical", "force-tracking"]


def _rest(model):
    return UR5_HOME if model.name == "ur5" else model.reference_posture


def _controller(kind, model, posture=None, damping=None):
    m = model.task_dim
    options = {
        "posture": posture or PostureTask.create(model, rest=_rest(model)),
        "damping": damping,
    }
    if model.task.is_pose:
        target = model.frame_rotation(_rest(model))
        options["orientation"] = OrientationImpedance(target, [300.0, 400.0, 500.0], 40.0)
    if kind == "adaptive":
        gains = AdaptiveGains.create(
            m, Q_a=50.0, Q_b=50.0, Q_c=50.0, A_m=20.0, B_m=100.0, P_1=5.0, P_2=2.75,
            A_hat0=20.0, B_hat0=100.0, c_hat0=np.zeros(m),
        )  # fmt: skip
        return AdaptiveImpedanceController(model, gains, **options)
    impedance = {"M_m": 1.0, "D_m": 20.0, "K_m": 100.0, "f_d": np.ones(m)}
    if kind == "classical":
        return ClassicalImpedanceController(model, **impedance, **options)
    return ForceTrackingImpedanceController(model, **impedance, normal=np.eye(m)[-1], **options)


def _inputs(rng, model, controller):
    q, dq = random_state(rng, model)
    m = model.task_dim
    r = model.forward_kinematics(q)
    ref = TrajectoryPoint(r + rng.normal(scale=0.01, size=m), rng.normal(scale=0.1, size=m),
                          rng.normal(scale=0.5, size=m))  # fmt: skip
    f = rng.normal(scale=5.0, size=m)
    state = rng.normal(scale=0.01, size=controller.state_size)
    return q, dq, f, ref, state


def _task_acceleration(model, q, dq, tau, f):
    """r̈ (all task rows) of the exact plant under tau and the contact force f."""
    _, _, J, drift, _ = model.kinematics(q, dq)
    ddq = model.aba(q, dq, tau + J[: model.task_dim].T @ f)
    return J @ ddq + drift, ddq


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("arm", ARMS)
def test_closed_loop_is_the_commanded_acceleration(rng, arm, kind):
    model = ROBOTS[arm]()
    for _ in range(3):
        # a large and varying tau_0: stiff, a random rest posture, no compensation
        stiff = PostureTask.create(
            model, rest=_rest(model) + rng.uniform(-0.3, 0.3, model.nq), stiffness=300.0,
            damping=50.0, compensate=False,
        )  # fmt: skip
        controller = _controller(kind, model, posture=stiff)
        q, dq, f, ref, state = _inputs(rng, model, controller)
        out = controller.compute(0.0, q, dq, f, ref, state)
        ddr, _ = _task_acceleration(model, q, dq, out.tau, f)
        m_t = model.task_dim
        np.testing.assert_allclose(
            ddr[:m_t], out.law.u0, rtol=0, atol=1e-8 * max(1, np.abs(out.law.u0).max())
        )
        if model.task.is_pose:
            _, _, J, _, R = model.kinematics(q, dq)
            u_omega, e_R = controller.orientation.acceleration(R, J[3:] @ dq)
            assert np.linalg.norm(e_R) > 0.01  # the orientation rows do something
            np.testing.assert_allclose(
                ddr[3:], u_omega, rtol=0, atol=1e-8 * max(1, np.abs(u_omega).max())
            )


@pytest.mark.parametrize("arm", ["panda-position", "panda-pose"])
def test_the_null_space_moves_the_elbow_not_the_tool(rng, arm):
    model = ROBOTS[arm]()
    for _ in range(3):
        a = _controller("classical", model)
        rest = _rest(model) + rng.uniform(-0.5, 0.5, model.nq)
        b = _controller(
            "classical", model, posture=PostureTask.create(model, rest=rest, stiffness=50.0)
        )
        q, dq, f, ref, state = _inputs(rng, model, a)
        ddr_a, ddq_a = _task_acceleration(model, q, dq, a.compute(0, q, dq, f, ref, state).tau, f)
        ddr_b, ddq_b = _task_acceleration(model, q, dq, b.compute(0, q, dq, f, ref, state).tau, f)
        np.testing.assert_allclose(ddr_a, ddr_b, rtol=0, atol=1e-8 * max(1, np.abs(ddr_a).max()))
        assert np.abs(ddq_a - ddq_b).max() > 0.5  # [rad/s^2]: the joints' motion differs


@pytest.mark.parametrize("weighted", [False, True])
def test_posture_torque_and_the_null_space_motion_it_gives(rng, weighted):
    model = ROBOTS["panda-position"]()
    posture = PostureTask.create(model, stiffness=np.arange(1.0, 8.0), damping=2.0,
                                 inertia_weighted=weighted)  # fmt: skip
    controller = _controller("classical", model, posture=posture)
    for _ in range(3):
        q, dq, f, ref, state = _inputs(rng, model, controller)
        t = model.terms(q, dq)
        h = t.C @ dq + t.G
        x0 = np.arange(1.0, 8.0) * (posture.rest - q) - 2.0 * dq
        expected = (t.M @ x0 if weighted else x0) + h
        np.testing.assert_allclose(posture.torque(q, dq, t.M, h), expected, rtol=1e-12, atol=1e-12)
        out = controller.compute(0.0, q, dq, f, ref, state)
        ops = operational_terms(t.M, t.C, t.G, t.J, t.dJ, dq)
        ddq = model.aba(q, dq, out.tau + t.J.T @ f)
        null_motion = ddq - ops.J_bar @ (out.law.u0 - t.dJ @ dq)
        expected_null = ops.N @ (x0 if weighted else np.linalg.solve(t.M, x0))
        np.testing.assert_allclose(
            null_motion, expected_null, rtol=0, atol=1e-8 * np.abs(expected_null).max()
        )


@pytest.mark.parametrize("arm", ARMS)
def test_batch_and_states_equal_single_calls(rng, arm):
    model = ROBOTS[arm]()
    controller = _controller("adaptive", model, damping=SingularityDamping(0.05, 0.1))
    samples = [_inputs(rng, model, controller) for _ in range(4)]
    q, dq, f = (np.array([s[i] for s in samples]) for i in range(3))
    ref = TrajectoryPoint(*(np.array([s[3][k] for s in samples]) for k in range(3)))
    states = np.array([s[4] for s in samples])
    tau, _ = controller.compute_batch(q, dq, f, ref, states)
    for k, sample in enumerate(samples):
        out = controller.compute(0.0, *sample)
        np.testing.assert_allclose(tau[k], out.tau, rtol=1e-12, atol=1e-12)
    # several controller states at one plant state (the closed loop's Jacobian)
    q0, dq0, f0, ref0, _ = samples[0]
    tau_s, law_s = controller.compute_states(q0, dq0, f0, ref0, states, model.kinematics(q0, dq0))
    for k, state in enumerate(states):
        out = controller.compute(0.0, q0, dq0, f0, ref0, state)
        np.testing.assert_allclose(tau_s[k], out.tau, rtol=1e-11, atol=1e-11)
        np.testing.assert_allclose(law_s.dstate[k], out.dstate, rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("arm", ARMS)
def test_task_diagnostics(rng, arm):
    model = ROBOTS[arm]()
    controller = _controller("classical", model, damping=SingularityDamping(0.05, 0.1))
    names = {"cond_J", "damping"} | ({"e_R"} if model.task.is_pose else set())
    assert set(controller.diagnostic_specs) == {"u0", "c"} | names
    q = np.array([random_state(rng, model)[0] for _ in range(5)])
    kin = controller.kinematics_batch(q, np.zeros_like(q))
    got = controller.task_diagnostics(kin)
    assert set(got) == names
    for k in range(5):
        sigma = np.linalg.svd(kin.J[k], compute_uv=False)
        assert got["cond_J"][k] == pytest.approx(sigma[0] / sigma[-1], rel=1e-12)
        assert got["damping"][k] == 0.0  # non-singular postures
        if model.task.is_pose:
            np.testing.assert_allclose(
                got["e_R"][k],
                orientation_error(controller.orientation.target, kin.R[k]),
                atol=1e-15,
            )


def test_parameters_record_the_task_options():
    model = ROBOTS["panda-pose"]()
    controller = _controller("adaptive", model, damping=SingularityDamping(0.05, 0.1))
    params = controller.task_parameters()
    assert set(params) == {"posture", "orientation", "singularity"}
    assert json.loads(json.dumps(params)) == params
    assert params["orientation"]["stiffness"] == np.diag([300.0, 400.0, 500.0]).tolist()
    # a square undamped task records none (the paper's results are unchanged)
    from impedance import RobotModel

    paper = AdaptiveImpedanceController(RobotModel.paper_arm(), AdaptiveGains.paper())
    assert paper.task_parameters() == {}
    assert set(paper.diagnostic_specs) == set(paper.DIAGNOSTICS)


def test_bad_task_options():
    pose, position = ROBOTS["panda-pose"](), ROBOTS["panda-position"]()
    with pytest.raises(InvalidInputError, match="pose task needs an orientation impedance"):
        ClassicalImpedanceController(pose, f_d=np.zeros(3))
    R = pose.frame_rotation(pose.reference_posture)
    with pytest.raises(InvalidInputError, match="orientation given for a position task"):
        ClassicalImpedanceController(position, f_d=np.zeros(3),
                                     orientation=OrientationImpedance(R, 1.0, 1.0))  # fmt: skip
    with pytest.raises(InvalidInputError, match=r"posture rest.*n = 7 joints"):
        PostureTask.create(position, rest=np.zeros(6))
    with pytest.raises(InvalidInputError, match=r"outside the joint limits: panda_joint4"):
        PostureTask.create(position, rest=np.zeros(7))
    with pytest.raises(GainsError, match="posture stiffness"):
        PostureTask.create(position, stiffness=-1.0)
    with pytest.raises(GainsError, match="orientation damping"):
        OrientationImpedance(R, 100.0, [1.0, 0.0, 1.0])
    with pytest.raises(InvalidInputError, match="orientation target"):
        OrientationImpedance(2.0 * R, 100.0, 20.0)
