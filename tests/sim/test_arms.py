"""The real-arm scenarios end to end (sims/panda_plane.toml, sims/ur5_plane.toml):
tracking, joint limits at every sample, what the results record, and a run that
leaves a joint limit.

The tracking figures are measured (the README quotes them) and bounded here
with room for the solver's tolerance and the machine: the Panda's tool stays
within 0.63 mm of the circle after the first lap (bound 1 mm) and 0.37 mm over
the last lap (bound 0.5 mm), where classical impedance with the same target
impedance settles 23.5 mm off (the unmodelled 1 kg payload; bound > 10 mm);
its joints keep 0.51 rad or more from their URDF limits (bound 0.3 rad).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import impedance
from impedance import RobotModel
from impedance.errors import SimulationError
from impedance.sim import Problem, run
from tests.support.shared_runs import shared_run

FIRST_LAP = 4.0  # [s]


@pytest.fixture(scope="module")
def panda():
    return shared_run("panda_plane")  # test_saturation_table.py's too


@pytest.fixture(scope="module")
def ur5():
    return impedance.simulate("ur5_plane")


def _error_after(result, t0):
    return np.linalg.norm(result.e[result.t >= t0], axis=1).max()


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_panda_tracks_the_circle_after_the_first_lap(panda):
    assert panda.complete
    assert panda.t[-1] == pytest.approx(12.0)
    assert _error_after(panda, FIRST_LAP) < 1.0e-3
    assert _error_after(panda, 8.0) < 0.5e-3
    # the first lap is where the adaptation works: the error there is larger
    assert np.linalg.norm(panda.e, axis=1).max() > 2e-3
    # the tool presses on the plane with about the 15 N of 5 mm at 3000 N/m
    force = panda.f[panda.t >= FIRST_LAP] @ np.array(
        [0.0, -np.sin(np.radians(15)), np.cos(np.radians(15))]
    )
    assert force.min() > 12.0
    assert force.max() < 18.0


def test_panda_joints_within_their_limits_at_every_sample(panda):
    robot = RobotModel.from_spec(panda.robot)
    margin = np.minimum(panda.q - robot.lower_limits, robot.upper_limits - panda.q)
    assert margin.min() > 0.3  # [rad], 0.51 measured (joint 4)


def test_panda_records_the_torque_maps_diagnostics(panda):
    d = panda.diagnostics
    assert {"cond_J", "damping", "e_R"} <= set(d)
    assert d.spec("e_R").unit == "rad"
    assert d["e_R"].shape == (len(panda.t), 3)
    assert np.all(d["damping"] == 0.0)  # the path keeps far from singularities
    assert d["cond_J"].min() > 5.0
    assert d["cond_J"].max() < 15.0
    # the orientation holds within 2 deg once the first second is over (1.5 measured)
    assert np.degrees(np.linalg.norm(d["e_R"][panda.t >= 1.0], axis=1)).max() < 2.0
    assert set(panda.controller_parameters) >= {"Q_a", "A_m", "posture", "orientation"}
    assert np.all(np.asarray(panda.controller_parameters["posture"]["stiffness"]) == 10.0)
    assert "singularity" in panda.controller_parameters  # damping on in panda_plane
    assert panda.robot.task == "pose"
    assert panda.robot.name == "panda"


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_adaptation_is_what_removes_the_payloads_error(panda):
    classical = impedance.simulate(
        impedance.load_scenario("panda_plane").with_overrides({"controller.kind": "classical"})
    )
    assert _error_after(classical, FIRST_LAP) > 10.0 * _error_after(panda, FIRST_LAP)
    assert _error_after(classical, FIRST_LAP) > 10e-3


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_ur5_six_dimensional_task(ur5):
    assert ur5.complete
    assert _error_after(ur5, FIRST_LAP) < 1.0e-3  # 0.70 mm measured
    assert np.degrees(np.linalg.norm(ur5.diagnostics["e_R"][ur5.t >= 1.0], axis=1)).max() < 1.0
    robot = RobotModel.from_spec(ur5.robot)
    assert robot.task_rows == robot.nq == 6
    sigma = [np.linalg.svd(robot.jacobian(q), compute_uv=False)[-1] for q in ur5.q[::50]]
    assert min(sigma) > 0.2  # the wrist stays far from its singularity


def test_the_run_starts_where_the_posture_task_rests():
    """The initial posture reaches r_d(0) and R_d, with the null-space step toward
    the rest posture zero: (I - J⁺J)(q_rest - q) = 0 (the joint-space posture PD)."""
    problem = impedance.load_scenario("panda_plane").build()
    y0 = problem.initial_state()
    q = y0[: problem.plant.nq]
    ref = problem.desired.evaluate(0.0)
    np.testing.assert_allclose(problem.plant.forward_kinematics(q), ref.p, atol=1e-12)
    J = problem.plant.jacobian(q)
    null = (np.eye(7) - np.linalg.pinv(J) @ J) @ (problem.controller.posture.rest - q)
    np.testing.assert_allclose(null, 0.0, atol=1e-8)


@pytest.mark.slow  # the Panda's run
def test_results_reload_and_replay_on_the_same_robot(panda, tmp_path):
    folder = panda.save(tmp_path / "panda")
    again = impedance.SimulationResult.load(folder)
    assert again.robot == panda.robot
    np.testing.assert_array_equal(again.diagnostics["e_R"], panda.diagnostics["e_R"])
    robot = RobotModel.from_spec(again.robot)
    np.testing.assert_allclose(robot.forward_kinematics(again.q[-1]), again.r[-1], atol=1e-12)
    # the stored scenario runs again to the same samples (the same arithmetic: bit for bit)
    replay = impedance.simulate(impedance.load_scenario(again.scenario))
    np.testing.assert_array_equal(replay.q, again.q)


def test_a_run_that_leaves_a_joint_limit_fails_naming_the_joint():
    """The Panda with joint 1's limits narrowed to +-0.05 rad around its start: the
    circle turns joint 1 past them; the run stops at the last sample within the
    limits and says which joint left them, when and by how much."""
    problem = (
        impedance.load_scenario("panda_plane").with_overrides({"simulation.horizon": 2.0}).build()
    )
    q0 = problem.initial_state()[:7]
    model = pin.Model(problem.plant.pin_model)
    model.lowerPositionLimit[0], model.upperPositionLimit[0] = q0[0] - 0.05, q0[0] + 0.05
    plant = RobotModel(
        model, "panda_hand_tcp", ("x", "y", "z"), task="pose",
        reference_posture=np.clip(problem.plant.reference_posture, model.lowerPositionLimit,
                                  model.upperPositionLimit),
    )  # fmt: skip
    narrow = Problem(**{**problem.__dict__, "plant": plant})
    with pytest.raises(
        SimulationError, match=r"panda_joint1 = .* rad [<>] (lower|upper) limit"
    ) as info:
        run(narrow, check_path=False)
    partial = info.value.result
    assert not partial.complete
    assert 0.0 < partial.t[-1] < 2.0
    assert np.all(np.abs(partial.q[:, 0] - q0[0]) <= 0.05)
    assert "stiffen the posture task" in partial.message


def test_sampled_mode_on_the_panda():
    """A digital controller (1 kHz, zero-order hold) on the same scenario: the arm
    still tracks (its error over the first second within 6 mm, as continuous)."""
    result = impedance.simulate(
        impedance.load_scenario("panda_plane").with_overrides(
            {"simulation.mode": "sampled", "simulation.horizon": 1.0}
        )
    )
    assert result.complete
    assert np.linalg.norm(result.e, axis=1).max() < 6e-3
