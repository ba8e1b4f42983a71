"""A closed-loop run through a singularity (sims/ur5_wrist_singularity.toml): the
UR5's tool moved along its own axis at a fixed orientation, its inverse
kinematics taking wrist_2 (q5) through 0 at 0.7 rad/s, where J loses rank.

* the reference: q5 changes sign once along its inverse kinematics, at speed,
  and the smallest singular value of J goes to 0 there (the crossing is
  transversal: at the path check's 50 ms points cond(J) stays far below the
  model's 1e6, so only the sign of det(J) shows it);
* with the damped inverse on (the scenario as shipped) the path check accepts
  it and the run completes, in continuous and sampled mode, through postures
  where the undamped law refuses J (cond(J) > 1e3), with every joint's torque
  within the UR5's effort limits and the tracking error within measured bounds;
* with it off the path check refuses the reference at the crossing time, and a
  run without the check stops just before it with a SingularRunError (a
  SimulationError that is also a SingularConfigurationError) naming the time,
  after asking torques over the effort limits.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

import impedance
from impedance.errors import SimulationError, SingularConfigurationError, SingularRunError
from impedance.sim.closed_loop import ClosedLoop
from impedance.sim.driver import PATH_CHECK_PERIOD
from impedance.sim.path_check import check_trajectory

NAME = "ur5_wrist_singularity"
UNDAMPED = {"controller.singularity.threshold": 0.0, "controller.singularity.max_damping": 0.0}
CROSSING = (1.20, 1.21)
"""[s]: where the reference's q5 goes through 0 (1.2055 s by the inverse kinematics)."""
POSITION_BOUND = 8e-3
"""[m]: the largest tool position error over the damped run (6.83 mm measured, at
1.30 s, just after the passage; 2.68 mm of it without the 1 kg payload)."""
ORIENTATION_BOUND = 8e-4
"""[rad]: the largest orientation error |e_R| over the damped run (0.63 mrad measured)."""
TORQUE_FRACTION = 0.25
"""The largest |tau_i| / effort_limit_i over the damped run (0.16 measured, shoulder_lift
at 24 N m of 150; the wrist joints below 0.04)."""
SAMPLED_HORIZON = 1.4
"""[s]: the sampled runs stop after the passage (the damping band ends at 1.31 s)."""


@pytest.fixture(scope="module")
def scenario():
    return impedance.load_scenario(NAME)


@pytest.fixture(scope="module")
def damped(scenario):
    """The scenario as shipped (damping on), continuous mode, 2.4 s (0.4 s to run)."""
    return impedance.simulate(scenario)


def _path(problem, times, conditioning=False):
    return check_trajectory(
        problem.plant,
        problem.desired,
        times,
        problem.elbow,
        **problem.ik_options(),
        conditioning=conditioning,
    )


def _crossing(t, q5):
    """The times [s] where ``q5`` changes sign, linearly interpolated."""
    k = np.flatnonzero(np.sign(q5[:-1]) != np.sign(q5[1:]))
    return t[k] - q5[k] * (t[k + 1] - t[k]) / (q5[k + 1] - q5[k])


def _effort_fraction(problem, tau):
    return np.abs(tau).max(axis=0) / problem.plant.effort_limit


def test_the_reference_takes_the_wrist_through_its_singularity_at_speed(scenario):
    """Inverse kinematics along r_d (1 ms steps across the crossing, 0.1 ms at it):
    q5 from -0.26 to +0.24 rad, through 0 once, at 0.5 to 1 rad/s; the smallest
    singular value of J from above the damping threshold to below 1e-4 there."""
    problem = scenario.build()
    coarse = np.arange(0.0, problem.options.horizon + 1e-9, 0.01)
    path = _path(problem, coarse)
    q5 = path[:, 4]
    (t_cross,) = _crossing(coarse, q5)
    assert CROSSING[0] < t_cross < CROSSING[1]
    assert q5[0] < -0.2
    assert q5[-1] > 0.2
    fine = np.arange(t_cross - 0.005, t_cross + 0.005, 1e-4)
    near = _path(problem, fine)
    rate = np.gradient(near[:, 4], fine)
    assert 0.5 < rate[len(fine) // 2] < 1.0  # [rad/s]
    sigma = [np.linalg.svd(problem.plant.jacobian(q), compute_uv=False)[-1] for q in near]
    assert min(sigma) < 1e-4
    assert abs(fine[int(np.argmin(sigma))] - t_cross) < 2e-4  # J loses rank where q5 = 0
    threshold = problem.controller.damping.threshold
    for q in (path[0], path[-1]):  # the run starts and ends outside the damping band
        assert np.linalg.svd(problem.plant.jacobian(q), compute_uv=False)[-1] > 2 * threshold
    # the other joints move little: this is the wrist's singularity, not the elbow's
    assert np.ptp(path[:, 1:4], axis=0).max() < 0.15


def test_the_path_check_accepts_the_crossing_only_with_damping(scenario):
    """Damped, the check returns the path; undamped, it refuses at the crossing
    (to its 1 ms resolution) by the sign of det(J): cond(J) at its 50 ms points
    stays far below the model's max_condition, which alone would let it pass."""
    damped, undamped = scenario.build(), scenario.with_overrides(UNDAMPED).build()
    times = np.arange(0.0, damped.options.horizon + 1e-9, PATH_CHECK_PERIOD)
    path = _path(damped, times, conditioning=not damped.controller.damping.enabled)
    assert len(path) == len(times)
    conditions = [damped.plant.condition_number(q) for q in path]
    assert max(conditions) < 1e-2 * damped.plant.max_condition
    with pytest.raises(SingularConfigurationError, match="crosses a singularity") as info:
        impedance.simulate(scenario.with_overrides(UNDAMPED))  # refused before running
    assert not isinstance(info.value, SimulationError)
    assert "det(J) changed sign" in str(info.value)
    t_msg = float(re.search(r"at t = ([0-9.e+-]+) s", str(info.value)).group(1))
    (t_cross,) = _crossing(times, path[:, 4])
    assert t_cross <= t_msg <= t_cross + 1e-3 + 1e-9
    with pytest.raises(SingularConfigurationError):  # the check itself, not only the driver
        _path(undamped, times, conditioning=True)


def test_only_an_undamped_law_stops_a_run_at_a_singularity(scenario):
    assert not ClosedLoop(scenario.build()).stops_at_singularity
    assert ClosedLoop(scenario.with_overrides(UNDAMPED).build()).stops_at_singularity


@pytest.mark.slow  # over 0.4 s
def test_the_damped_passage_completes_within_the_effort_limits(scenario, damped):
    """The arm follows q5 through 0 at speed, through postures whose cond(J) the
    undamped law refuses, at the damping's maximum; no joint torque reaches its
    limit, and the tracking error stays within the measured bounds."""
    problem = scenario.build()
    assert damped.complete, damped.message
    d = damped.diagnostics
    (t_cross,) = _crossing(damped.t, damped.q[:, 4])
    assert CROSSING[0] < t_cross < CROSSING[1]
    k = int(np.searchsorted(damped.t, t_cross))
    assert 0.5 < damped.dq[k, 4] < 1.0
    assert d["cond_J"].max() > 5 * problem.controller.max_condition  # 5600 measured
    assert d["damping"].max() > 0.99 * problem.controller.damping.max_damping
    fraction = _effort_fraction(problem, damped.tau)
    assert np.all(fraction < 1.0), fraction
    assert fraction.max() < TORQUE_FRACTION, fraction
    assert np.linalg.norm(damped.e, axis=1).max() < POSITION_BOUND
    assert np.linalg.norm(d["e_R"], axis=1).max() < ORIENTATION_BOUND
    band = d["damping"] > 0.0  # the error peaks in the band: the passage's cost
    e = np.linalg.norm(damped.e, axis=1)
    assert e[band].max() == e.max()
    assert e[-1] < 0.3 * e.max()  # and decays after it


@pytest.mark.slow  # over 0.4 s
def test_without_damping_the_run_stops_at_the_passage_naming_the_time(scenario):
    """No path check: the undamped law's own cond(J) limit stops the run just
    before q5 reaches 0, with an error of both kinds; by then it already asks
    torques over the effort limits (what the damped law avoids)."""
    undamped = scenario.with_overrides(UNDAMPED)
    problem = undamped.build()
    with pytest.raises(SingularRunError) as info:
        impedance.simulate(undamped, check_path=False)
    exc = info.value
    assert isinstance(exc, SimulationError)
    assert isinstance(exc, SingularConfigurationError)
    message = str(exc)
    t_stop = float(re.search(r"singularity at t = ([0-9.e+-]+) s", message).group(1))
    assert CROSSING[0] - 0.01 < t_stop < CROSSING[1]
    assert f"max_condition {problem.controller.max_condition:.3g}" in message
    assert "damp the inverse" in message
    res = exc.result
    assert not res.complete
    assert res.t[-1] <= t_stop < res.t[-1] + problem.options.sample_period
    commanded = res.diagnostics["tau_commanded"]  # the actuators saturate: what it asked
    assert _effort_fraction(problem, commanded).max() > 1.0
    assert _effort_fraction(problem, res.tau).max() == pytest.approx(1.0, abs=1e-12)


@pytest.mark.slow  # over 0.4 s
def test_the_one_piece_integration_passes_damped_and_stops_undamped(scenario):
    """A bilateral contact (a 1e-9 N/m spring: free space) is integrated in one
    solve_ivp call, the unilateral table piecewise between contact events: each
    has its terminal event on cond(J) only when the law is undamped."""
    spring = scenario.with_overrides(
        {
            "environment.kind": "linear_spring",
            "environment.stiffness": 1e-9,
            "simulation.horizon": SAMPLED_HORIZON,
        }
    )
    res = impedance.simulate(spring)
    assert res.complete, res.message
    assert "contact_events" not in res.stats  # the one-piece integration
    assert res.diagnostics["cond_J"].max() > 5 * spring.build().controller.max_condition
    with pytest.raises(SingularRunError, match=r"singularity at t = 1\.2"):
        impedance.simulate(spring.with_overrides(UNDAMPED), check_path=False)


@pytest.mark.slow  # sampled runs, 1 kHz
def test_sampled_mode_passes_damped_and_stops_undamped(scenario):
    """The sampled loop, to 1.4 s: damped, within the effort limits and the error
    bounds; undamped, the controller's step refuses at the control instant just
    before the crossing, the error naming it."""
    sampled = scenario.with_overrides(
        {"simulation.mode": "sampled", "simulation.horizon": SAMPLED_HORIZON}
    )
    problem = sampled.build()
    res = impedance.simulate(sampled)
    assert res.complete, res.message
    assert res.diagnostics["cond_J"].max() > 5 * problem.controller.max_condition
    assert _effort_fraction(problem, res.tau).max() < TORQUE_FRACTION
    assert np.linalg.norm(res.e, axis=1).max() < POSITION_BOUND
    with pytest.raises(SingularRunError) as info:
        impedance.simulate(sampled.with_overrides(UNDAMPED), check_path=False)
    message = str(info.value)
    t_stop = float(re.search(r"at t = ([0-9.e+-]+) s: the task Jacobian", message).group(1))
    assert CROSSING[0] - 0.01 < t_stop < CROSSING[1]
    assert "cond(J) = " in message
    assert "damp the inverse" in message
