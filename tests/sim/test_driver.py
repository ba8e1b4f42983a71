"""One closed-loop simulation of a Problem: impedance.sim.run (impedance.sim.driver),
its result's metadata, and failures mid-run (SimulationError with the partial
result)."""

from __future__ import annotations

import dataclasses
import re

import numpy as np
import pytest

import impedance
from impedance import RobotModel
from impedance.errors import InvalidInputError, SimulationError
from impedance.model.paper import paper_desired
from impedance.model.trajectory import CallableTrajectory, TrajectoryPoint
from impedance.results.result import SimulationResult
from impedance.sim import Problem, run
from impedance.sim import driver as driver_module


@pytest.fixture(scope="module")
def short_problem(paper_scenario) -> Problem:
    return paper_scenario.with_overrides({"simulation.horizon": 1.0}).build()


@pytest.fixture(scope="module")
def short_run(short_problem) -> SimulationResult:
    return run(short_problem)


@pytest.mark.parametrize(
    "thing", ["paper", {"name": "x"}, None, 3], ids=["name", "dict", "none", "number"]
)
def test_run_takes_a_problem_only_and_names_simulate(thing):
    with pytest.raises(InvalidInputError, match="expected a Problem") as info:
        run(thing)
    assert "impedance.simulate" in str(info.value)
    assert type(thing).__name__ in str(info.value)


def test_run_of_a_scenario_is_refused_too(paper_scenario):
    with pytest.raises(InvalidInputError, match=r"impedance\.simulate"):
        run(paper_scenario)


def test_the_result_describes_its_run(short_problem, short_run):
    res = short_run
    assert res.complete
    assert res.message == ""
    np.testing.assert_allclose(res.t, short_problem.options.sample_times(), rtol=0, atol=1e-15)
    assert res.controller == "adaptive"
    assert res.robot == short_problem.plant.spec
    assert res.task_axes == ("x", "y")
    assert res.environment == short_problem.contact.as_dict()
    assert res.scenario == short_problem.scenario
    assert res.name == "paper"
    assert set(res.diagnostics) == {"u0", "e_m", "de_m", "varpi", "A_hat", "B_hat", "c_hat", "V"}
    assert res.controller_state.shape[0] == res.n_samples
    assert res.stats["mode"] == "continuous"
    assert res.stats["method"] == "LSODA"
    assert res.stats["nfev"] > 0
    assert 0.0 < res.stats["wall_time_s"] < 60.0
    # the recorded state is the controller's: x_c(0) from the initial error and rate
    np.testing.assert_array_equal(
        res.controller_state[0], short_problem.initial_state()[2 * res.n_joints :]
    )


def test_the_recorded_lyapunov_function_is_of_the_recorded_errors(short_problem, short_run):
    """V = xᵀ P x with x = (e - e_m, de - de_m) from the run's own fields and
    diagnostics, P the gains' (eq. 11): rounding only (rel 1e-12)."""
    res = short_run
    xi = res.e - res.e_m
    dxi = res.de - res.de_m
    x = np.hstack([xi, dxi])
    P = short_problem.controller.gains.lyapunov().P
    np.testing.assert_allclose(res.V, np.einsum("ni,ij,nj->n", x, P, x), rtol=1e-12, atol=0)
    assert np.max(res.V) > 0.0


def test_e_and_de_are_the_desired_minus_the_actual(short_run):
    """Eq. (6): e = r_d - r, and r is the plant's forward kinematics of q."""
    res = short_run
    np.testing.assert_array_equal(res.e, res.r_d - res.r)
    np.testing.assert_array_equal(res.de, res.dr_d - res.dr)
    arm = RobotModel.paper_arm()
    tips = np.array([arm.forward_kinematics(q) for q in res.q[::20]])
    np.testing.assert_allclose(res.r[::20], tips, rtol=0, atol=1e-14)


def test_check_path_false_skips_the_path_check(short_problem, monkeypatch):
    calls = []
    real = driver_module.check_trajectory
    monkeypatch.setattr(
        driver_module, "check_trajectory", lambda *a, **k: calls.append(a) or real(*a, **k)
    )
    short = dataclasses.replace(
        short_problem, options=dataclasses.replace(short_problem.options, horizon=0.05)
    )
    run(short, check_path=False)
    assert calls == []
    run(short)
    assert len(calls) == 1
    times = calls[0][2]
    assert times[0] == 0.0
    assert times[-1] == pytest.approx(0.05)


# ------------------------------------------------------------ failures mid-run


class _NaNAfter:
    """The paper's desired trajectory whose acceleration turns NaN for t > t_nan
    (a plain Trajectory, so nothing checks it)."""

    dim = 2

    def __init__(self, t_nan: float) -> None:
        self.t_nan = t_nan
        self._d = paper_desired()

    def evaluate(self, t):
        point = self._d.evaluate(t)
        bad = np.asarray(t, dtype=float)[..., None] > self.t_nan
        return TrajectoryPoint(point.p, point.v, np.where(bad, np.nan, point.a))


SOLVER_STEP = 0.05
"""[s] A bound on one continuous-mode solver step on these runs (LSODA's average
about 12 ms on the paper run): a partial result ends at the last accepted step."""


def _assert_partial(exc: SimulationError, t_bad: float, lag: float) -> SimulationResult:
    """The partial result stops at most ``lag`` [s] before the first bad time."""
    assert exc.t_fail is not None
    assert t_bad - lag <= exc.t_fail <= t_bad
    res = exc.result
    assert isinstance(res, SimulationResult)
    assert res.complete is False
    assert res.message
    assert res.message in str(exc)
    assert res.t[-1] <= exc.t_fail + 1e-12
    assert res.t[-1] <= t_bad
    assert np.all(np.isfinite(res.tau))
    assert np.all(np.isfinite(res.q))
    return res


@pytest.mark.numerics  # case 3: the step sequences part before the failure
def test_nan_mid_run_is_a_simulation_error(short_problem, short_run):
    problem = dataclasses.replace(short_problem, desired=_NaNAfter(0.5))
    with pytest.raises(SimulationError) as info:
        run(problem, check_path=False)
    # the right-hand side is NaN for t > 0.5: the last good sample is at or before 0.5
    res = _assert_partial(info.value, 0.5, SOLVER_STEP)
    assert f"{info.value.t_fail:.6g}" in str(info.value)
    assert "simulation of 'paper' stopped after" in str(info.value)
    # up to the failure the run is the undisturbed one: the solver's last steps before
    # the failure differ (rejected, shorter steps), so the runs agree to the integration
    # accuracy of the default tolerances (1e-7 m, tests/sim/test_accuracy.py)
    np.testing.assert_allclose(res.r, short_run.r[: len(res.t)], rtol=0.0, atol=1e-7)


def test_callable_trajectory_nan_mid_run_is_a_simulation_error(short_problem):
    """The same failure through a CallableTrajectory (its acceleration NaN for t > 0.5):
    run promises a SimulationError with the partial result when the run cannot
    be completed, whatever inside the loop turns non-finite."""
    d = paper_desired()

    def acceleration(t):
        return d.evaluate(t).a if t <= 0.5 else np.full(2, np.nan)

    desired = CallableTrajectory(
        lambda t: d.evaluate(t).p,
        lambda t: d.evaluate(t).v,
        acceleration,
        check_times=(0.0, 0.2, 0.37),
    )
    problem = dataclasses.replace(short_problem, desired=desired)
    with pytest.raises(SimulationError) as info:
        run(problem, check_path=False)
    _assert_partial(info.value, 0.5, SOLVER_STEP)


@pytest.fixture(scope="module")
def unstable_scenario(paper_scenario):
    """A_hat(0) = -50 I (only shape-checked: the paper's Theorem needs nothing of it):
    negative damping drives the arm into the stretched-out singularity at ~1.06 s."""
    return paper_scenario.with_overrides({"gains.A_hat0": -50.0, "simulation.horizon": 3.0})


def test_singularity_mid_run_is_a_simulation_error(unstable_scenario):
    with pytest.raises(SimulationError, match="singularity") as info:
        impedance.simulate(unstable_scenario)
    exc = info.value
    t_event = float(re.search(r"singularity at t = ([0-9.e+-]+) s", str(exc)).group(1))
    period = unstable_scenario["simulation.sample_period"]
    res = _assert_partial(exc, t_event, 3 * period)
    assert t_event - exc.t_fail < period + 1e-9  # the last good sample is the one before
    arm = RobotModel.paper_arm()
    cond = [arm.condition_number(q) for q in res.q[-5:]]
    assert np.all(np.diff(cond) > 0)  # heading into the singularity
    assert cond[-1] > 10 * arm.condition_number(res.q[0])
    assert res.stats["status"] == 1  # solve_ivp's "a termination event occurred"
