"""MuJoCo as the sampled mode's plant (impedance.sim.mujoco_plant): the same
dynamics as Pinocchio's on every robot, the paper's run reproduced, free
motion alike, a real MuJoCo plane against the package's Kelvin-Voigt law,
and the errors when MuJoCo is missing or cannot model the contact."""

from __future__ import annotations

import sys

import numpy as np
import pytest

import impedance
from impedance import RobotModel
from impedance.errors import OptionalDependencyError

mujoco = pytest.importorskip("mujoco")  # the extra impedance[mujoco]; `make install` has it

from impedance.model.mismatch import perturbed_model  # noqa: E402
from impedance.sim.mujoco_plant import mujoco_model, mujoco_terms  # noqa: E402

FINGERS = ["panda_finger_joint1", "panda_finger_joint2"]


def _robots():
    return {
        "paper arm": RobotModel.paper_arm(),
        "panda": RobotModel.from_example_robot_data(
            "panda", "panda_hand_tcp", locked_joints=FINGERS
        ),
        "ur5": RobotModel.from_example_robot_data("ur5", "tool0", ("x", "y", "z")),
    }


@pytest.fixture(scope="module")
def robots():
    return _robots()


@pytest.mark.numerics
@pytest.mark.parametrize("name", ["paper arm", "panda", "ur5"])
@pytest.mark.parametrize(
    "mismatch",
    [{}, {"payload": 1.0}, {"mass_scale": 1.3, "inertia_scale": 0.7, "payload": 0.5}],
    ids=["nominal", "payload", "scaled and payload"],
)
def test_mujoco_has_pinocchios_mass_matrix_and_bias_forces(robots, name, mismatch):
    """M (mj_fullM) and C dq + G (qfrc_bias) at 20 random states around the
    reference posture: equal to 1e-9 relative (measured 5e-15 on the paper's
    arm, 2e-15 on the Panda, 1e-15 on the UR5), for the nominal robot and for
    plants with a tip payload and scaled links (MuJoCo's bodies take the
    plant's inertias: what the Pinocchio plant simulates). Case 2 of
    tests/support/tolerance.py (one evaluation, two engines): 1e-9 is 4.5e6 eps,
    far above any CPU's rounding."""
    robot = perturbed_model(robots[name], **mismatch)
    mj = mujoco_model(robot)
    rng = np.random.default_rng(7)
    for _ in range(20):
        q = robot.reference_posture + rng.uniform(-0.8, 0.8, robot.nq)
        dq = rng.uniform(-2.0, 2.0, robot.nq)
        M, bias = mujoco_terms(mj, q, dq)
        terms = robot.terms(q, dq)
        expected = terms.C @ dq + terms.G
        assert np.abs(M - terms.M).max() <= 1e-9 * np.abs(terms.M).max()
        assert np.abs(bias - expected).max() <= 1e-9 * max(np.abs(expected).max(), 1.0)


@pytest.mark.numerics
@pytest.mark.parametrize("name", ["paper arm", "panda", "ur5"])
def test_free_motion_agrees(robots, name):
    """Released at rest from the reference posture (off by 0.3 rad per joint)
    under gravity and a constant torque, 0.5 s: MuJoCo's RK4 at 1 ms against
    the package's RK4 hold at 1 ms (the same method on the same equations):
    joint positions within 1e-9 rad (measured ~1e-13). Fixed steps on both
    sides, so no step sequence follows round-off: the engines' evaluations
    differ by rounding (case 2), grown over 500 steps, 1e4 times below the bound."""
    robot = robots[name]
    mj = mujoco_model(robot, timestep=1e-3)
    data = mujoco.MjData(mj.model)
    q = robot.reference_posture + 0.3
    dq = np.zeros(robot.nq)
    tau = np.full(robot.nq, 0.1)
    data.qpos[mj.qpos] = q
    data.qfrc_applied[mj.qpos] = tau
    h = 1e-3
    for _ in range(500):
        mujoco.mj_step(mj.model, data)
        a1 = robot.forward_dynamics(q, dq, tau)
        a2 = robot.forward_dynamics(q + h / 2 * dq, dq + h / 2 * a1, tau)
        a3 = robot.forward_dynamics(q + h / 2 * (dq + h / 2 * a1), dq + h / 2 * a2, tau)
        a4 = robot.forward_dynamics(q + h * (dq + h / 2 * a2), dq + h * a3, tau)
        q, dq = (
            q + h / 6 * (dq + 2 * (dq + h / 2 * a1) + 2 * (dq + h / 2 * a2) + (dq + h * a3)),
            dq + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4),
        )
    assert np.abs(q - robot.reference_posture - 0.3).max() > 1e-2  # it moved
    np.testing.assert_allclose(data.qpos[mj.qpos], q, rtol=0, atol=1e-9)


@pytest.mark.slow  # two engines' runs
@pytest.mark.numerics
@pytest.mark.parametrize(("steps", "horizon"), [(1, 2.0), (10, 1.0)])
def test_the_paper_run_on_mujoco_reproduces_the_pinocchio_run(paper_scenario, steps, horizon):
    """The paper's scenario, sampled at 1 kHz, 2 s (1 s at ten steps a sample:
    10 000 plant steps): MuJoCo stepping the plant at plant.timestep =
    1 ms / steps (RK4, the spring applied at every stage) against the package's
    hold of as many RK4 steps: tips within 1e-6 m (measured 1e-16 m), forces
    within 1e-6 N. Fixed steps on both sides: the engines differ by rounding
    (case 2), grown over the run, ten orders below the bound (since MuJoCo's
    bodies take the plant's inertias from Pinocchio, the paper arm's runs are
    equal to the bit on this machine; the Panda's differ by 1.7e-16 rad)."""
    scenario = paper_scenario.with_overrides(
        {
            "simulation.mode": "sampled",
            "simulation.horizon": horizon,
            "simulation.hold_steps": steps,
        }
    )
    pinocchio = impedance.simulate(scenario)
    on_mujoco = impedance.simulate(
        scenario.with_overrides({"plant.engine": "mujoco", "plant.timestep": 1e-3 / steps})
    )
    assert on_mujoco.stats["engine"] == "mujoco"
    assert on_mujoco.stats["physics_steps"] == steps
    assert np.abs(on_mujoco.r - pinocchio.r).max() < 1e-6
    assert np.abs(on_mujoco.f - pinocchio.f).max() < 1e-6


@pytest.mark.slow  # two engines' runs
@pytest.mark.numerics
def test_the_disturbed_paper_run_on_mujoco(paper_scenario):
    """The disturbance is applied at each stage too (as above: case 2, fixed steps)."""
    scenario = impedance.load_scenario("paper_disturbed").with_overrides(
        {"simulation.mode": "sampled", "simulation.horizon": 1.0}
    )
    pinocchio = impedance.simulate(scenario)
    on_mujoco = impedance.simulate(
        scenario.with_overrides({"plant.engine": "mujoco", "plant.timestep": 1e-3})
    )
    assert np.abs(on_mujoco.r - pinocchio.r).max() < 1e-6


@pytest.mark.slow  # two engines' runs
@pytest.mark.numerics
def test_a_mujoco_plane_is_the_packages_kelvin_voigt_plane():
    """stiff_wall_impact (50 000 N/m, 10 N s/m, frictionless) in sampled mode on
    both plants: MuJoCo's soft contact with solref = (-K_e Â, -D_e Â) and
    impedance 1e-4 against the package's Kelvin-Voigt law with located events.
    The contact force agrees to 0.1 % of its 49 N peak (measured 0.024 %, 12 mN:
    MuJoCo's ``imp a₀ / Â`` and ``imp (A/Â - 1)`` terms), the tip to 1e-6 m
    (measured 1.5e-7 m), the touch-down to a physics step (0.1 ms; MuJoCo sees
    the contact at its steps, the package locates it to rounding). The bounds
    are the two contact models' difference, far above either engine's
    integration accuracy (case 3 holds with room)."""
    scenario = impedance.load_scenario("stiff_wall_impact").with_overrides(
        {"simulation.mode": "sampled", "simulation.horizon": 1.5}
    )
    pinocchio = impedance.simulate(scenario)
    on_mujoco = impedance.simulate(scenario.with_overrides({"plant.engine": "mujoco"}))
    peak = np.abs(pinocchio.f).max()
    assert peak > 10.0
    assert np.abs(on_mujoco.f - pinocchio.f).max() < 1e-3 * peak
    assert np.abs(on_mujoco.r - pinocchio.r).max() < 1e-6
    assert on_mujoco.contact_intervals.shape == pinocchio.contact_intervals.shape
    assert abs(on_mujoco.contact_intervals[0, 0] - pinocchio.contact_intervals[0, 0]) <= 1e-4


@pytest.mark.parametrize(
    ("overrides", "match"),
    [
        ({"environment.law": "hunt_crossley"}, "Kelvin-Voigt"),
        ({"environment.friction.mu": 0.3}, "frictionless"),
        ({"environment.rest.amplitude": [0.0, 0.01], "environment.rest.omega": 1.0}, "fixed"),
    ],
)
def test_contacts_mujoco_does_not_model_alike_are_refused(overrides, match):
    scenario = impedance.load_scenario("stiff_wall_impact").with_overrides(
        {
            "simulation.mode": "sampled",
            "simulation.horizon": 0.01,
            "plant.engine": "mujoco",
            **overrides,
        }
    )
    with pytest.raises(impedance.InvalidInputError, match=match):
        impedance.simulate(scenario)


def test_the_mujoco_engine_needs_the_sampled_mode(paper_scenario):
    with pytest.raises(impedance.InvalidInputError, match=r'simulation\.mode = "sampled"'):
        paper_scenario.with_overrides({"plant.engine": "mujoco"})


def test_the_physics_step_must_divide_the_control_period(paper_scenario):
    with pytest.raises(impedance.InvalidInputError, match=r"plant\.timestep"):
        paper_scenario.with_overrides(
            {"simulation.mode": "sampled", "plant.engine": "mujoco", "plant.timestep": 3e-4}
        )


def test_without_mujoco_the_error_says_what_to_install(paper_scenario, monkeypatch):
    monkeypatch.setitem(sys.modules, "mujoco", None)  # import mujoco now raises ImportError
    scenario = paper_scenario.with_overrides(
        {"simulation.mode": "sampled", "simulation.horizon": 0.01, "plant.engine": "mujoco"}
    )
    with pytest.raises(OptionalDependencyError, match=r"pip install 'impedance\[mujoco\]'"):
        impedance.simulate(scenario)
