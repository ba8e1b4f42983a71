"""Is the desired trajectory feasible? impedance.sim.path_check.check_trajectory,
and the check run before every simulation (impedance.sim.run)."""

from __future__ import annotations

import re

import numpy as np
import pytest
from scipy.optimize import brentq

import impedance
from impedance import RobotModel
from impedance.control.adaptive.controller import AdaptiveImpedanceController
from impedance.errors import SingularConfigurationError, WorkspaceError
from impedance.model.trajectory import CosineTrajectory
from impedance.sim import Problem, check_trajectory, run
from impedance.sim import continuous as continuous_module
from impedance.sim import hold as hold_module

LINK = 0.3
"""Link length of the paper's arm [m] (SPEC-NOTES): the reach is 2 * LINK = 0.6 m."""
REACH = 2 * LINK

CHECK_RESOLUTION = 1e-3
"""The path check samples the desired trajectory every 50 ms and refines the first
bad time by bisection to 1 ms (impedance.sim.run's docstring)."""


def _no_solver(*args, **kwargs):
    raise AssertionError("the solver was started: the path check should have failed first")


@pytest.fixture
def no_solver(monkeypatch):
    """Both drivers' integrators fail the test if called: the continuous mode's
    solve_ivp and the sampled mode's hold (fixed-step or adaptive)."""
    monkeypatch.setattr(continuous_module, "solve_ivp", _no_solver)
    monkeypatch.setattr(hold_module.PinocchioPlant, "advance", _no_solver)


def test_the_solver_guard_works(paper_scenario, no_solver):
    """The guard below really stops a run that gets past the path check."""
    with pytest.raises(AssertionError, match="the solver was started"):
        impedance.simulate(paper_scenario.with_overrides({"simulation.horizon": 0.1}))


def test_leaving_the_workspace_is_found_before_simulating(paper_scenario, no_solver):
    """desired.offset = (0, 0.6): |r_d|^2 = 0.02 c^2 - 0.12 c + 0.36 with c = cos 2t,
    above REACH^2 = 0.36 exactly when c < 0: first at t* = pi/4. The path check
    reports the first time past t*, to CHECK_RESOLUTION."""
    scenario = paper_scenario.with_overrides({"desired.offset": [0.0, 0.6]})
    t_star = np.pi / 4
    c = np.cos(2.0 * np.array([t_star - 1e-3, t_star + 1e-3]))
    radius = np.hypot(-0.1 * c, 0.6 - 0.1 * c)  # |r_d| just before and just after t*
    assert radius[0] < REACH < radius[1]  # the crossing, independently
    # the arm's reach is the spec's 2 x 0.3 m (stretched out along x at q = 0)
    stretched = RobotModel.paper_arm().forward_kinematics([0.0, 0.0])
    np.testing.assert_allclose(stretched, [REACH, 0.0], atol=1e-12)
    with pytest.raises(WorkspaceError, match="leaves the workspace") as info:
        impedance.simulate(scenario)
    t_msg = float(re.search(r"at t = ([0-9.e+-]+) s", str(info.value)).group(1))
    assert t_star <= t_msg <= t_star + CHECK_RESOLUTION + 1e-9


def test_start_outside_the_workspace(paper_scenario, no_solver):
    """desired.offset = (0, 0.7): |r_d(0)| = |(-0.1, 0.6)| = 0.608 > 0.6 already at t = 0."""
    assert np.hypot(-0.1, 0.6) > REACH
    with pytest.raises(WorkspaceError, match=r"at t = 0 s"):
        impedance.simulate(paper_scenario.with_overrides({"desired.offset": [0.0, 0.7]}))


def test_the_sampled_mode_is_checked_too(paper_scenario, no_solver):
    scenario = paper_scenario.with_overrides(
        {"desired.offset": [0.0, 0.7], "simulation.mode": "sampled"}
    )
    with pytest.raises(WorkspaceError, match=r"at t = 0 s"):
        impedance.simulate(scenario)


def test_the_path_check_reaches_the_horizon(paper_scenario, no_solver):
    """desired.offset = (0, 0.6) leaves the workspace at t* = pi/4 = 0.785 s: a
    0.79 s run must be refused before simulating, like a 0.8 s one."""
    assert np.pi / 4 < 0.79
    with pytest.raises(WorkspaceError, match="leaves the workspace"):
        impedance.simulate(
            paper_scenario.with_overrides({"desired.offset": [0.0, 0.6], "simulation.horizon": 0.8})
        )
    with pytest.raises(WorkspaceError, match="leaves the workspace"):
        impedance.simulate(
            paper_scenario.with_overrides(
                {"desired.offset": [0.0, 0.6], "simulation.horizon": 0.79}
            )
        )


def _analytic_condition(radius: float) -> float:
    """cond(J) of a two-link arm with links LINK at tip distance ``radius`` (elbow up):
    cos q2 = (radius^2 - 2 LINK^2) / (2 LINK^2); cond does not depend on q1."""
    q2 = np.arccos((radius**2 - 2 * LINK**2) / (2 * LINK**2))
    J = LINK * np.array([[-np.sin(q2), -np.sin(q2)], [1.0 + np.cos(q2), np.cos(q2)]])
    s = np.linalg.svd(J, compute_uv=False)
    return s[0] / s[-1]


MAX_COND = 4.0
FOLDING = CosineTrajectory(offset=[0.0, 0.2], amplitude=[0.0, 0.15], omega=2.0)
"""r_d = (0, 0.2 + 0.15 cos 2t) passes within 5 cm of the base (the folded arm,
cond(J) ~ 6 there)."""


def _crossing_time() -> float:
    """The first time cond(J) along FOLDING exceeds MAX_COND, from the analytic Jacobian."""

    def excess(t):
        return _analytic_condition(FOLDING.evaluate(t).p[1]) - MAX_COND

    assert excess(0.0) < 0 < excess(np.pi / 2)
    return brentq(excess, 0.0, np.pi / 2, xtol=1e-12)


def test_crossing_a_singularity_is_found_before_simulating(paper_scenario, no_solver):
    """With a plant that accepts cond(J) <= 4 the path check finds the crossing
    at the first grid time past t*."""
    t_star = _crossing_time()
    base = paper_scenario.with_overrides({"simulation.horizon": 2.0}).build()
    plant = RobotModel.paper_arm(max_condition=MAX_COND)
    controller = AdaptiveImpedanceController(RobotModel.paper_arm(), base.controller.gains)
    problem = Problem(
        plant=plant,
        controller=controller,
        desired=FOLDING,
        contact=base.contact,
        f_d=base.f_d,
        options=base.options,
    )
    with pytest.raises(SingularConfigurationError, match="crosses a singularity") as info:
        run(problem)
    t_msg = float(re.search(r"at t = ([0-9.e+-]+) s", str(info.value)).group(1))
    assert t_star <= t_msg <= t_star + CHECK_RESOLUTION + 1e-9


def test_check_trajectory_returns_the_joint_path():
    """On a feasible path: one IK solution per time, continuous, on the path."""
    arm = RobotModel.paper_arm()
    times = np.linspace(0.0, 2.0, 41)
    path = check_trajectory(arm, impedance.paper_desired(), times)
    assert path.shape == (41, 2)
    tips = np.array([arm.forward_kinematics(q) for q in path])
    np.testing.assert_allclose(tips, impedance.paper_desired().evaluate(times).p, atol=1e-10)
    assert np.all(path[:, 1] > 0)  # elbow +1 throughout: the sign of the last joint
    assert np.max(np.abs(np.diff(path, axis=0))) < 0.2  # continuation: no branch jumps


def test_check_trajectory_bisects_to_the_resolution():
    """A coarse grid (0.5 s) still locates the crossing to the requested resolution."""
    t_star = _crossing_time()
    plant = RobotModel.paper_arm(max_condition=MAX_COND)
    with pytest.raises(SingularConfigurationError) as info:
        check_trajectory(plant, FOLDING, np.arange(0.0, 2.0, 0.5), resolution=1e-4)
    t_msg = float(re.search(r"at t = ([0-9.e+-]+) s", str(info.value)).group(1))
    assert t_star <= t_msg <= t_star + 1e-4 + 1e-9
