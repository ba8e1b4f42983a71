"""Closed-loop simulation: the adaptation laws and the reference model as
integrated, integration accuracy, the sampled-data mode, the paper's claims,
bad input, failures mid-run and the command line.

The expensive runs are module-scoped and shared: the full 10 s paper and
paper_disturbed runs (~1 s each), the paper run at 100x tighter tolerances
(~3 s), the sampled-data paper run (~10 s) and a 2 s run with an initial offset
(so the reference model state is not identically zero).
"""

from __future__ import annotations

import copy
import dataclasses
import re
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
from scipy.integrate import cumulative_trapezoid
from scipy.optimize import brentq

from impedance import RobotModel
from impedance.cli import main
from impedance.controller import AdaptiveImpedanceController
from impedance.environment import BandLimitedDisturbance, NoDisturbance
from impedance.errors import (
    GainsError,
    InvalidInputError,
    ScenarioError,
    SimulationError,
    SingularConfigurationError,
    WorkspaceError,
)
from impedance.gains import AdaptiveGains
from impedance.result import SimulationResult
from impedance.scenario import Scenario, list_scenarios, load_scenario
from impedance.simulate import ClosedLoop, Problem, SimulationOptions, simulate
from impedance.trajectory import (
    CallableTrajectory,
    CosineTrajectory,
    TrajectoryPoint,
    paper_constraint,
    paper_desired,
)

LINK = 0.3
"""Link length of the paper's arm [m] (SPEC-NOTES): the reach is 2 * LINK = 0.6 m."""
REACH = 2 * LINK
PAPER_TOML = Path(__file__).resolve().parents[1] / "sims" / "paper.toml"


def _paper_toml_text() -> str:
    return PAPER_TOML.read_text(encoding="utf-8")


# ------------------------------------------------------------------ runs


@pytest.fixture(scope="module")
def paper_scenario():
    return load_scenario("paper")


@pytest.fixture(scope="module")
def paper_run(paper_scenario) -> SimulationResult:
    return simulate(paper_scenario)


@pytest.fixture(scope="module")
def disturbed_run() -> SimulationResult:
    return simulate("paper_disturbed")


@pytest.fixture(scope="module")
def tight_run(paper_scenario) -> SimulationResult:
    opts = paper_scenario.data["simulation"]
    return simulate(
        paper_scenario.with_overrides(
            {"simulation.rtol": opts["rtol"] / 100, "simulation.atol": opts["atol"] / 100}
        )
    )


@pytest.fixture(scope="module")
def sampled_run(paper_scenario) -> SimulationResult:
    return simulate(paper_scenario.with_overrides({"simulation.mode": "sampled"}))


@pytest.fixture(scope="module")
def offset_run(paper_scenario) -> SimulationResult:
    """2 s, starting 2 cm off the desired point, with a phase so that e_dot(0) != 0
    too, at 100x tighter tolerances (so that the checks below see the quadrature's
    error, not the solver's)."""
    opts = paper_scenario.data["simulation"]
    return simulate(
        paper_scenario.with_overrides(
            {
                "simulation.horizon": 2.0,
                "initial.offset": [0.02, -0.01],
                "desired.phase": 0.3,
                "simulation.rtol": opts["rtol"] / 100,
                "simulation.atol": opts["atol"] / 100,
            }
        )
    )


# ------------------------------------------- the adaptation laws, as integrated


def _cumtrapz(y: np.ndarray, t: np.ndarray) -> np.ndarray:
    return cumulative_trapezoid(y, t, axis=0, initial=0.0)


def _richardson(y: np.ndarray, t: np.ndarray) -> float:
    """Error estimate of the 1 ms cumulative trapezoid: (I_h - I_2h) / 3 (the
    trapezoid's error is ~c h^2), over the whole run."""
    return float(np.max(np.abs(_cumtrapz(y, t)[::2] - _cumtrapz(y[::2], t[::2]))) / 3.0)


@pytest.mark.parametrize("run_name", ["offset_run", "tight_run"])
def test_adaptation_laws_by_quadrature(request, run_name):
    """Recompute varpi from the result's e, de, e_m, de_m, then A_hat, B_hat, c_hat
    (eqs. 21-23, integral plus proportional part) by trapezoidal quadrature.

    The tolerance is the sum of the quadrature error (2x its Richardson estimate)
    and the solver's error on the integrated integrals (10x its local tolerance
    ``rtol |I| + atol``), times the gain's norm. Both runs use 100x tighter
    tolerances than the default: at the default ones the solver's global error on
    the 10 s integrals (~2e-7 on A_hat) exceeds the 1 ms trapezoid's (~7e-9).
    Dropping the proportional or the integral part, or a sign, changes the result
    by orders of magnitude more."""
    res = request.getfixturevalue(run_name)
    g = AdaptiveGains.paper()
    opts = res.stats
    t, e, de = res.t, res.e, res.de
    # e, de are r_d - r and its rate (eq. 6), r_d from the scenario's formula written out
    d = res.scenario["desired"]
    angle = d["omega"] * t[:, None] + d["phase"]
    r_d = np.asarray(d["offset"]) + np.asarray(d["amplitude"]) * np.cos(angle)
    dr_d = -np.asarray(d["amplitude"]) * d["omega"] * np.sin(angle)
    np.testing.assert_allclose(e, r_d - res.r, atol=1e-15)
    np.testing.assert_allclose(de, dr_d - res.dr, atol=1e-14)
    varpi = (e - res.e_m) @ g.P_1 + (de - res.de_m) @ g.P_2  # P_1^T xi + P_2^T xi_dot
    np.testing.assert_allclose(res.varpi, varpi, rtol=1e-12, atol=1e-15)
    assert np.max(np.abs(varpi)) > 1e-2  # the adaptation is really at work

    outer_de = varpi[:, :, None] * de[:, None, :]
    outer_e = varpi[:, :, None] * e[:, None, :]
    checks = [
        ("c_hat", varpi, g.Q_c, lambda i, p: g.c_hat0 - (i + p) @ g.Q_c.T, varpi),
        ("A_hat", outer_de, g.Q_a, lambda i, p: g.A_hat0 + g.Q_a @ (i + p), outer_de),
        ("B_hat", outer_e, g.Q_b, lambda i, p: g.B_hat0 + g.Q_b @ (i + p), outer_e),
    ]
    for name, integrand, Q, law, proportional in checks:
        integral = _cumtrapz(integrand, t)
        expected = law(integral, proportional)
        q_norm = np.linalg.norm(Q, np.inf)
        solver = 10.0 * (opts["rtol"] * np.max(np.abs(integral)) + opts["atol"])
        tol = q_norm * (2.0 * _richardson(integrand, t) + solver)
        actual = getattr(res, name)
        assert np.max(np.abs(actual - expected)) <= tol, name
        # sensitivity: the proportional part alone is far above the tolerance
        assert q_norm * np.max(np.abs(proportional)) > 10 * tol, name


def test_reference_model_closed_form(offset_run):
    """e_m, de_m against x_m(t) = expm(M_x t) x_m(0) with M_x = [[0, I], [-B_m, -A_m]]
    (eq. 8), x_m(0) = (e(0), e_dot(0)) (SPEC-NOTES). The solver keeps the local
    error below rtol |x| + atol; 10x that bounds the global error of this
    exponentially stable linear subsystem."""
    res = offset_run
    g = AdaptiveGains.paper()
    np.testing.assert_array_equal(res.e_m[0], res.e[0])
    np.testing.assert_array_equal(res.de_m[0], res.de[0])
    np.testing.assert_allclose(res.e[0], [-0.02, 0.01], atol=1e-12)  # e = r_d - r, r = r_d + offset
    assert np.max(np.abs(res.de[0])) > 0.01  # e_dot(0) = r_dot_d(0) != 0 with the phase
    m = 2
    M_x = np.block([[np.zeros((m, m)), np.eye(m)], [-g.B_m, -g.A_m]])
    x0 = np.concatenate([res.e[0], res.de[0]])
    every = slice(None, None, 20)  # every 20th sample: 101 matrix exponentials
    X = np.array([scipy.linalg.expm(M_x * tk) @ x0 for tk in res.t[every]])
    tol = 10.0 * (res.stats["rtol"] * np.max(np.abs(X)) + res.stats["atol"])
    np.testing.assert_allclose(res.e_m[every], X[:, :m], rtol=0.0, atol=tol)
    np.testing.assert_allclose(res.de_m[every], X[:, m:], rtol=0.0, atol=tol)
    assert np.max(np.abs(X[:, m:])) > 1e3 * tol  # far from trivially satisfied
    assert np.max(np.abs(res.e_m[-1])) < 1e-6  # decayed (eigenvalues -10 +- 17.3 i)


# ------------------------------------------------------- integration accuracy


def test_default_tolerances_are_accurate_to_1e7_m(paper_run, tight_run):
    assert tight_run.stats["rtol"] == pytest.approx(paper_run.stats["rtol"] / 100)
    np.testing.assert_array_equal(tight_run.t, paper_run.t)
    assert np.max(np.abs(paper_run.r - tight_run.r)) < 1e-7


def test_sampled_mode_agrees_with_continuous(paper_run, sampled_run):
    """A 1 kHz zero-order hold against the continuous law: the hold's error is
    O(T |tau_dot|), well under 1e-4 m over the whole 10 s."""
    assert sampled_run.stats["mode"] == "sampled"
    assert sampled_run.stats["control_period"] == 1e-3
    np.testing.assert_allclose(sampled_run.t, paper_run.t, atol=1e-12)
    diff = np.max(np.abs(sampled_run.r - paper_run.r))
    assert diff < 1e-4
    assert diff > 0.0  # it really is a different computation


# ------------------------------------------------------------ the paper's claims


def _window(res: SimulationResult, t0: float, t1: float) -> np.ndarray:
    return (res.t >= t0) & (res.t <= t1)


@pytest.mark.parametrize("run_name", ["paper_run", "disturbed_run"])
def test_position_error_decreases(request, run_name):
    res = request.getfixturevalue(run_name)
    assert res.complete
    assert res.t[-1] == pytest.approx(10.0)
    e = np.linalg.norm(res.e, axis=1)
    assert np.max(e[_window(res, 9.0, 10.0)]) < np.max(e)
    assert np.mean(e[_window(res, 5.0, 7.5)]) > np.mean(e[_window(res, 7.5, 10.0)])
    assert e[-1] < np.max(e)


def _force_bound(res: SimulationResult) -> float:
    """By eq. (5), f_d - f = f_d - K_e (r_e - r) = f_d - K_e (r_e - r_d) - K_e e, so
    ||f_d - f|| <= ||f_d|| + ||K_e||_2 (max ||r_e - r_d|| + max ||e||)."""
    K_e = np.asarray(res.scenario["environment"]["stiffness"]) * np.eye(2)
    f_d = np.max(np.linalg.norm(res.f_d, axis=1))
    return f_d + np.linalg.norm(K_e, 2) * (
        np.max(np.linalg.norm(res.r_e - res.r_d, axis=1)) + np.max(np.linalg.norm(res.e, axis=1))
    )


@pytest.mark.parametrize("run_name", ["paper_run", "disturbed_run"])
def test_force_error_stays_bounded(request, run_name):
    res = request.getfixturevalue(run_name)
    # the recorded force is eq. (5) with the paper's constraint
    r_e = paper_constraint().evaluate(res.t).p
    np.testing.assert_allclose(res.r_e, r_e, atol=1e-15)
    np.testing.assert_allclose(res.f, 150.0 * (r_e - res.r), atol=1e-12)
    np.testing.assert_array_equal(res.f_d, np.broadcast_to([5.0, 5.0], res.f_d.shape))
    force_error = np.linalg.norm(res.f_d - res.f, axis=1)
    assert np.max(force_error) <= _force_bound(res)
    # bounded: no growth from the first half of the run to the second
    assert np.max(force_error[_window(res, 5.0, 10.0)]) <= np.max(force_error[_window(res, 0, 5)])
    assert res.metrics().force_error_bound == pytest.approx(np.max(force_error), rel=1e-12)


def test_disturbance_never_exceeds_its_bound(disturbed_run):
    f_dist = disturbed_run.f_dist
    t = disturbed_run.t
    np.testing.assert_allclose(f_dist, 0.25 * np.c_[np.cos(5 * t), np.sin(5 * t)], atol=1e-15)
    assert np.max(np.linalg.norm(f_dist, axis=1)) <= 0.25 * (1 + 1e-12)


def test_disturbed_tracking_holds(paper_run, disturbed_run):
    # the disturbance really reached the arm
    assert np.max(np.abs(disturbed_run.r - paper_run.r)) > 1e-5
    assert np.max(np.abs(paper_run.f_dist)) == 0.0
    e_u = np.linalg.norm(paper_run.e, axis=1)
    e_d = np.linalg.norm(disturbed_run.e, axis=1)
    assert e_d[-1] <= 1.5 * e_u[-1]
    last = _window(paper_run, 9.0, 10.0)
    assert np.max(e_d[last]) <= 1.5 * np.max(e_u[last])


def test_disturbed_force_error_bound_is_larger(paper_run, disturbed_run):
    fe_u = np.linalg.norm(paper_run.f_d - paper_run.f, axis=1)
    fe_d = np.linalg.norm(disturbed_run.f_d - disturbed_run.f, axis=1)
    # Over the whole run both peaks are the initial one (r(0) = r_d(0): f_d - f(0) =
    # (5, 5) - 150 (0.05, -0.05)), where the disturbance has not acted yet.
    assert np.max(fe_d) >= np.max(fe_u)
    np.testing.assert_allclose(fe_u[0], np.hypot(5 - 7.5, 5 + 7.5), rtol=1e-9)
    # After the transient, the disturbed bound is strictly larger.
    after = _window(paper_run, 1.0, 10.0)
    assert np.max(fe_d[after]) > np.max(fe_u[after])


# ------------------------------------------------------------ bad scenario input


def _paper_dict() -> dict:
    return tomllib.loads(_paper_toml_text())


@pytest.mark.parametrize(
    ("path", "typo", "hint"),
    [
        ((), "simulaton", "simulation"),
        (("simulation",), "horizn", "horizon"),
        (("gains",), "Qa", "Q_a"),
        (("environment", "rest"), "ofset", "offset"),
    ],
)
def test_unknown_key_in_dict_names_nearest(path, typo, hint):
    data = _paper_dict()
    node = data
    for part in path:
        node = node[part]
    node[typo] = 1.0
    dotted = ".".join([*path, typo])
    with pytest.raises(ScenarioError, match=re.escape(f"unknown key '{dotted}'")) as info:
        load_scenario(data)
    assert f"did you mean '{hint}'" in str(info.value)


def test_unknown_key_in_toml_file_names_nearest(tmp_path):
    text = _paper_toml_text()
    assert "\nhorizon = 10.0" in text
    path = tmp_path / "typo.toml"
    path.write_text(text.replace("\nhorizon = 10.0", "\nhorizn = 10.0"), encoding="utf-8")
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    message = str(info.value)
    assert str(path) in message
    assert "simulation.horizn" in message
    assert "did you mean 'horizon'" in message


def test_bad_toml_syntax(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text(_paper_toml_text() + "\n[gains\n", encoding="utf-8")
    with pytest.raises(ScenarioError, match="not valid TOML"):
        load_scenario(path)


@pytest.mark.parametrize(
    ("key", "hint"),
    [
        ("simulation.horizn", "simulation.horizon"),
        ("gains.Qa", "gains.Q_a"),
        ("gain.Q_a", "gains"),
    ],
)
def test_unknown_key_in_overrides_names_nearest(paper_scenario, key, hint):
    with pytest.raises(ScenarioError, match=re.escape(f"unknown key '{key}'")) as info:
        paper_scenario.with_overrides({key: 2.0})
    assert f"did you mean '{hint}'" in str(info.value)


def test_unknown_bundled_scenario_names_nearest():
    with pytest.raises(ScenarioError, match="did you mean 'paper'"):
        load_scenario("papr")


@pytest.mark.parametrize(
    ("key", "value", "match"),
    [
        ("desired.offset", [0.0, 0.35, 0.0], r"desired\.offset: expected 2 numbers"),
        ("force.desired", [5.0], r"force\.desired: expected 2 numbers"),
        ("robot.gravity", [0.0, -9.81], r"robot\.gravity: expected 3 numbers"),
        ("simulation.horizon", "long", r"simulation\.horizon: expected a number"),
        ("simulation.horizon", -1.0, r"simulation\.horizon: must be finite"),
        ("simulation.mode", "sampeld", "did you mean 'sampled'"),
        ("simulation.method", "LSODAA", "did you mean 'LSODA'"),
        ("environment.stiffness", [[150.0, 300.0], [300.0, 150.0]], "K_e"),
    ],
)
def test_wrong_values_are_rejected(paper_scenario, key, value, match):
    # ScenarioError for the file's own checks; a value an object rejects (K_e) may keep
    # its class: both are InvalidInputError.
    with pytest.raises(InvalidInputError, match=match):
        paper_scenario.with_overrides({key: value})


@pytest.mark.parametrize(
    ("key", "value", "names"),
    [
        ("gains.Q_a", -1.5, ["Q_a"]),
        ("gains.Q_c", [[1.0, 2.0], [2.0, 1.0]], ["Q_c"]),
        ("gains.A_m", [[20.0, 30.0], [30.0, 20.0]], ["A_m"]),
        ("gains.B_m", 0.0, ["B_m"]),
        ("gains.P_2", 0.05, ["P_1", "P_2", "recovered Q"]),
    ],
)
def test_non_pd_gains_are_rejected(paper_scenario, key, value, names):
    with pytest.raises(InvalidInputError) as info:
        paper_scenario.with_overrides({key: value})
    assert isinstance(info.value, ScenarioError | GainsError)
    for name in names:
        assert name in str(info.value)
    if isinstance(info.value, ScenarioError):
        assert isinstance(info.value.__cause__, GainsError)


# ------------------------------------------------- workspace and singularities


CHECK_RESOLUTION = 1e-3
"""The path check samples the desired trajectory every 50 ms and refines the first
bad time by bisection to 1 ms (simulate's docstring)."""


def _no_solver(*args, **kwargs):
    raise AssertionError("the solver was started: the path check should have failed first")


def _forbid_solver(monkeypatch) -> None:
    # sys.modules: the package re-exports the function `simulate` under the module's name
    monkeypatch.setattr(sys.modules["impedance.simulate"], "solve_ivp", _no_solver)


def test_leaving_the_workspace_is_found_before_simulating(paper_scenario, monkeypatch):
    """desired.offset = (0, 0.6): |r_d|^2 = 0.02 c^2 - 0.12 c + 0.36 with c = cos 2t,
    above REACH^2 = 0.36 exactly when c < 0: first at t* = pi/4. The path check
    reports the first time past t*, to CHECK_RESOLUTION."""
    _forbid_solver(monkeypatch)
    scenario = paper_scenario.with_overrides({"desired.offset": [0.0, 0.6]})
    t_star = np.pi / 4
    c = np.cos(2.0 * np.array([t_star - 1e-3, t_star + 1e-3]))
    radius = np.hypot(-0.1 * c, 0.6 - 0.1 * c)  # |r_d| just before and just after t*
    assert radius[0] < REACH < radius[1]  # the crossing, independently
    # the arm's reach is the spec's 2 x 0.3 m (stretched out along x at q = 0)
    stretched = RobotModel.paper_arm().forward_kinematics([0.0, 0.0])
    np.testing.assert_allclose(stretched, [REACH, 0.0], atol=1e-12)
    with pytest.raises(WorkspaceError, match="leaves the workspace") as info:
        simulate(scenario)
    t_msg = float(re.search(r"at t = ([0-9.e+-]+) s", str(info.value)).group(1))
    assert t_star <= t_msg <= t_star + CHECK_RESOLUTION + 1e-9


def test_start_outside_the_workspace(paper_scenario, monkeypatch):
    """desired.offset = (0, 0.7): |r_d(0)| = |(-0.1, 0.6)| = 0.608 > 0.6 already at t = 0."""
    _forbid_solver(monkeypatch)
    assert np.hypot(-0.1, 0.6) > REACH
    with pytest.raises(WorkspaceError, match=r"at t = 0 s"):
        simulate(paper_scenario.with_overrides({"desired.offset": [0.0, 0.7]}))


def _analytic_condition(radius: float) -> float:
    """cond(J) of a two-link arm with links LINK at tip distance ``radius`` (elbow up):
    cos q2 = (radius^2 - 2 LINK^2) / (2 LINK^2); cond does not depend on q1."""
    q2 = np.arccos((radius**2 - 2 * LINK**2) / (2 * LINK**2))
    J = LINK * np.array([[-np.sin(q2), -np.sin(q2)], [1.0 + np.cos(q2), np.cos(q2)]])
    s = np.linalg.svd(J, compute_uv=False)
    return s[0] / s[-1]


def test_crossing_a_singularity_is_found_before_simulating(paper_scenario, monkeypatch):
    """r_d = (0, 0.2 + 0.15 cos 2t) passes within 5 cm of the base (the folded arm,
    cond(J) ~ 6 there) with a plant that accepts cond(J) <= 4: the path check finds
    it at the first grid time past the crossing t*, computed here from the
    analytic Jacobian."""
    _forbid_solver(monkeypatch)
    max_cond = 4.0
    desired = CosineTrajectory(offset=[0.0, 0.2], amplitude=[0.0, 0.15], omega=2.0)

    def excess(t):
        return _analytic_condition(desired.evaluate(t).p[1]) - max_cond

    assert excess(0.0) < 0 < excess(np.pi / 2)
    t_star = brentq(excess, 0.0, np.pi / 2, xtol=1e-12)

    base = paper_scenario.with_overrides({"simulation.horizon": 2.0}).build()
    plant = RobotModel.paper_arm(max_condition=max_cond)
    controller = AdaptiveImpedanceController(RobotModel.paper_arm(), base.controller.gains)
    problem = Problem(
        plant=plant,
        controller=controller,
        desired=desired,
        contact=base.contact,
        f_d=base.f_d,
        options=base.options,
    )
    with pytest.raises(SingularConfigurationError, match="crosses a singularity") as info:
        simulate(problem)
    t_msg = float(re.search(r"at t = ([0-9.e+-]+) s", str(info.value)).group(1))
    assert t_star <= t_msg <= t_star + CHECK_RESOLUTION + 1e-9


def test_problem_checks_the_disturbance_dimension_and_defaults_to_none_of_the_tasks(
    paper_scenario,
):
    base = paper_scenario.build()
    parts = {k: getattr(base, k) for k in ("plant", "controller", "desired", "contact", "f_d")}
    default = Problem(**parts)
    assert isinstance(default.disturbance, NoDisturbance)
    assert default.disturbance.force(0.5).shape == (default.plant.task_dim,)
    with pytest.raises(InvalidInputError, match="disturbance has dimension 3, the task has 2"):
        Problem(**parts, disturbance=BandLimitedDisturbance(dim=3))


def test_a_one_axis_scenario_gets_zero_default_vectors_and_runs(paper_scenario, one_link_urdf):
    """Task vectors whose default is zero (initial.offset, sensor.bias) take the
    task's dimension; a one-joint arm (m = n = 1) runs the paper's gains."""
    data = copy.deepcopy(paper_scenario.data)
    data["robot"].update(urdf=str(one_link_urdf), task_axes=["y"])
    data["desired"].update(offset=[0.1], amplitude=[0.05])
    data["environment"]["rest"].update(offset=[0.08], amplitude=[0.05])
    data["force"]["desired"] = [1.0]
    data["gains"]["c_hat0"] = 0.0
    data["controller"]["force_tracking"]["normal"] = [1.0]
    del data["initial"]["offset"], data["sensor"]["bias"]
    data["simulation"]["horizon"] = 1.0
    scenario = Scenario.from_dict(data)
    assert scenario["initial.offset"] == [0.0]
    assert scenario["sensor.bias"] == [0.0]
    result = simulate(scenario)
    assert result.complete
    assert result.r.shape == (len(result.t), 1)
    assert np.max(np.abs(result.e)) < 1e-3  # starts on the path, stays near it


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


@pytest.fixture(scope="module")
def short_problem(paper_scenario) -> Problem:
    return paper_scenario.with_overrides({"simulation.horizon": 1.0}).build()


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
    assert res.t[-1] <= exc.t_fail + 1e-12
    assert res.t[-1] <= t_bad
    assert np.all(np.isfinite(res.tau))
    assert np.all(np.isfinite(res.q))
    return res


def test_nan_mid_run_is_a_simulation_error(short_problem):
    problem = dataclasses.replace(short_problem, desired=_NaNAfter(0.5))
    with pytest.raises(SimulationError) as info:
        simulate(problem, check_path=False)
    # the right-hand side is NaN for t > 0.5: the last good sample is at or before 0.5
    res = _assert_partial(info.value, 0.5, SOLVER_STEP)
    assert f"{info.value.t_fail:.6g}" in str(info.value)
    # up to the failure the run is the undisturbed one
    ok = simulate(short_problem, check_path=False)
    # the solver's last steps before the failure differ (rejected, shorter steps): the
    # runs agree to the integration accuracy of the default tolerances (1e-7 m, tested)
    np.testing.assert_allclose(res.r, ok.r[: len(res.t)], rtol=0.0, atol=1e-7)


_SAMPLED_NAN_SCRIPT = """
import json, sys
import numpy as np
import dataclasses
from impedance.errors import SimulationError
from impedance.scenario import load_scenario
from impedance.simulate import SimulationOptions, simulate
from impedance.trajectory import TrajectoryPoint, paper_desired


class _NaNAfter:
    dim = 2

    def __init__(self, t_nan):
        self.t_nan = t_nan

    def evaluate(self, t):
        point = paper_desired().evaluate(t)
        bad = np.asarray(t, dtype=float)[..., None] > self.t_nan
        return TrajectoryPoint(point.p, point.v, np.where(bad, np.nan, point.a))


problem = load_scenario("paper").build()
problem = dataclasses.replace(
    problem, desired=_NaNAfter(0.5), options=SimulationOptions(horizon=1.0, mode="sampled")
)
try:
    simulate(problem, check_path=False)
    print(json.dumps({{"raised": None}}))
except SimulationError as exc:
    res = exc.result
    print(json.dumps({{"raised": "SimulationError", "t_fail": exc.t_fail,
                      "t_last": float(res.t[-1]), "complete": res.complete,
                      "message": res.message}}))
"""


def test_nan_mid_run_is_a_simulation_error_sampled(tmp_path):
    """The sampled-data mode with a NaN torque from t > 0.5 on. Run in a subprocess
    with a timeout (the run itself takes ~1 s): a solver that never returns must
    fail this test, not hang the suite. The controller first sees the NaN at the
    control instant after 0.5; the sample recorded there is still good."""
    import json

    script = tmp_path / "sampled_nan.py"
    script.write_text(_SAMPLED_NAN_SCRIPT.replace("{{", "{").replace("}}", "}"), encoding="utf-8")
    try:
        proc = subprocess.run(
            [sys.executable, str(script)],
            capture_output=True,
            text=True,
            timeout=20,
            cwd=Path(__file__).resolve().parents[1],
        )
    except subprocess.TimeoutExpired:
        pytest.fail("sampled mode with a NaN torque did not return within 20 s (it hangs)")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    assert out["raised"] == "SimulationError"
    t_bad = 0.5 + 1e-3
    assert t_bad - 3e-3 <= out["t_fail"] <= t_bad + 1e-12
    assert out["t_last"] <= out["t_fail"] + 1e-12
    assert out["complete"] is False
    assert out["message"]


def test_callable_trajectory_nan_mid_run_is_a_simulation_error(short_problem):
    """The same failure through a CallableTrajectory (its acceleration NaN for t > 0.5):
    simulate promises a SimulationError with the partial result when the run cannot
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
        simulate(problem, check_path=False)
    _assert_partial(info.value, 0.5, SOLVER_STEP)


@pytest.fixture(scope="module")
def unstable_scenario(paper_scenario):
    """A_hat(0) = -50 I (only shape-checked: the paper's Theorem needs nothing of it):
    negative damping drives the arm into the stretched-out singularity at ~1.06 s."""
    return paper_scenario.with_overrides({"gains.A_hat0": -50.0, "simulation.horizon": 3.0})


def test_singularity_mid_run_is_a_simulation_error(unstable_scenario):
    with pytest.raises(SimulationError, match="singularity") as info:
        simulate(unstable_scenario)
    exc = info.value
    t_event = float(re.search(r"singularity at t = ([0-9.e+-]+) s", str(exc)).group(1))
    period = unstable_scenario["simulation.sample_period"]
    res = _assert_partial(exc, t_event, 3 * period)
    assert t_event - exc.t_fail < period + 1e-9  # the last good sample is the one before
    arm = RobotModel.paper_arm()
    cond = [arm.condition_number(q) for q in res.q[-5:]]
    assert np.all(np.diff(cond) > 0)  # heading into the singularity
    assert cond[-1] > 10 * arm.condition_number(res.q[0])


# ------------------------------------------------------------ command line


FIGURES = ("position", "force", "torque", "gains")


def _no_temp_files(folder: Path) -> bool:
    return not [p for p in folder.rglob("*") if p.name.startswith(".") or p.suffix == ".tmp"]


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "disturbed"
    code = main(["run", "paper_disturbed", "--out", str(out), "--set", "simulation.horizon=1.0"])
    return code, out


def test_cli_run_writes_everything(cli_run):
    code, out = cli_run
    assert code == 0
    figures = {f"{stem}.{ext}" for stem in FIGURES for ext in ("png", "svg")}
    expected = {"result.npz", "meta.json", "result.csv", *figures}
    assert expected <= {p.name for p in out.iterdir()}
    for name in expected:
        assert (out / name).stat().st_size > 0, name
    assert _no_temp_files(out)
    res = SimulationResult.load(out)
    assert res.complete
    assert res.t[-1] == pytest.approx(1.0)
    assert res.scenario["name"] == "paper_disturbed"
    assert res.scenario["simulation"]["horizon"] == 1.0
    assert np.max(np.linalg.norm(res.f_dist, axis=1)) == pytest.approx(0.25)
    rows = (out / "result.csv").read_text().splitlines()
    assert rows[0].split(",") == res.csv_columns()
    assert len(rows) == 1 + res.n_samples
    assert (out / "position.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert b"<svg" in (out / "position.svg").read_bytes()[:1000]


def test_cli_refuses_to_overwrite_without_force(cli_run, tmp_path, capsys):
    code, src = cli_run
    assert code == 0
    out = tmp_path / "copy"
    shutil.copytree(src, out)
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    capsys.readouterr()
    code = main(["run", "paper", "--out", str(out), "--set", "simulation.horizon=0.5"])
    err = capsys.readouterr().err
    assert code == 2
    assert "already holds a result" in err
    assert "--force" in err
    assert "Traceback" not in err
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before

    code = main(["run", "paper", "--out", str(out), "--set", "simulation.horizon=0.5", "--force"])
    assert code == 0
    res = SimulationResult.load(out)
    assert res.scenario["name"] == "paper"
    assert res.t[-1] == pytest.approx(0.5)
    csv_rows = (out / "result.csv").read_text().splitlines()
    assert len(csv_rows) == 1 + res.n_samples  # the CSV was replaced too
    assert _no_temp_files(out)


def test_cli_unwritable_output(tmp_path, capsys):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder")
    out = blocker / "result"
    code = main(["run", "paper", "--out", str(out), "--set", "simulation.horizon=0.05"])
    err = capsys.readouterr().err
    assert code == 2
    assert "error" in err
    assert str(blocker) in err
    assert "Traceback" not in err
    assert blocker.read_text() == "not a folder"
    assert [p.name for p in tmp_path.iterdir()] == ["a_file"]


def test_cli_saves_partial_result_of_a_failed_run(tmp_path, capsys):
    text = _paper_toml_text()
    assert "\nA_hat0 = 45.0" in text
    assert "\nhorizon = 10.0" in text
    text = text.replace("\nA_hat0 = 45.0", "\nA_hat0 = -50.0").replace(
        "\nhorizon = 10.0", "\nhorizon = 3.0"
    )
    toml = tmp_path / "unstable.toml"
    toml.write_text(text, encoding="utf-8")
    out = tmp_path / "out"
    code = main(["run", str(toml), "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2
    assert "Traceback" not in err
    assert "partial result (incomplete) written to" in err
    assert "singularity" in err
    t_fail = float(re.search(r"stopped after t = ([0-9.e+-]+) s", err).group(1))
    res = SimulationResult.load(out)
    assert res.complete is False
    assert res.message
    assert res.t[-1] <= t_fail + 1e-12
    assert res.t[-1] < 3.0
    assert _no_temp_files(out)
    # Running the same again into the same folder is refused, the partial result kept.
    before = (out / "meta.json").read_bytes()
    assert main(["run", str(toml), "--out", str(out)]) == 2
    assert "already holds a result" in capsys.readouterr().err
    assert (out / "meta.json").read_bytes() == before


def test_cli_list(capsys):
    assert main(["list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    names = [line.split()[0] for line in lines if line.strip()]
    assert names == sorted(list_scenarios())
    assert {"paper", "paper_as_printed", "paper_disturbed"} <= set(names)
    assert any("Figs. 5-7" in line for line in lines if line.startswith("paper_disturbed"))


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--set", "simulation.horizn=1.0"], "did you mean 'simulation.horizon'"),
        (["--set", "gains.Qa=2.0"], "did you mean 'gains.Q_a'"),
        (["--set", "simulation.horizon"], "--set expects key=value"),
        (["--set", "desired.offset=[0.0, 0.35, 0.0]"], "desired.offset: expected 2 numbers"),
    ],
)
def test_cli_bad_set(tmp_path, capsys, args, message):
    out = tmp_path / "never"
    code = main(["run", "paper", "--out", str(out), *args])
    err = capsys.readouterr().err
    assert code == 2
    assert message in err
    assert "Traceback" not in err
    assert not out.exists()  # nothing written


def test_cli_unknown_scenario(tmp_path, capsys):
    assert main(["run", "papr", "--out", str(tmp_path / "x")]) == 2
    assert "did you mean 'paper'" in capsys.readouterr().err


# ------------------------------------------------------------ the solver's Jacobian


@pytest.mark.parametrize(
    "overrides",
    [
        {},
        {"mismatch.mass_scale": 1.2, "mismatch.payload": 0.05, "disturbance.kind": "rotating"},
        {"controller.kind": "classical"},
        {"controller.kind": "force-tracking"},
    ],
    ids=["paper", "mismatch-disturbed", "classical", "force-tracking"],
)
def test_jacobian_matches_central_differences(rng, overrides):
    """ClosedLoop.jacobian (forward differences, the controller-state columns in
    one batched controller call) against central differences of ClosedLoop.rhs,
    column by column, at seeded states near a run. Forward differences with a
    1.5e-8 relative step err by ~1e-8 relative (step x curvature, rounding / step);
    the tolerance, 1e-6 of the largest entry, is far below any wrong column (a
    missing term or a misplaced block is of the order of the entries)."""
    problem = load_scenario("paper").with_overrides({"simulation.horizon": 1.0, **overrides})
    problem = problem.build()
    loop = ClosedLoop(problem)
    run = simulate(problem)
    h = 1e-6
    for k in rng.choice(len(run.t), 3, replace=False):
        xc = problem.controller.initial_state(run.e[k], run.de[k])
        y = np.concatenate([run.q[k], run.dq[k], xc + rng.uniform(-0.01, 0.01, xc.shape)])
        t = float(run.t[k])
        expected = np.column_stack(
            [(loop.rhs(t, y + h * u) - loop.rhs(t, y - h * u)) / (2 * h) for u in np.eye(len(y))]
        )
        scale = np.abs(expected).max()
        np.testing.assert_allclose(loop.jacobian(t, y), expected, rtol=0, atol=1e-6 * scale)
        assert np.abs(expected[len(run.q[k]) :, :]).max() > 1.0  # the dynamics rows are not trivial


def test_simulation_options_method():
    """``auto`` resolves by mode; a named method is used as given; others are refused."""
    assert SimulationOptions().solver() == "LSODA"
    assert SimulationOptions(mode="sampled").solver() == "RK45"
    assert SimulationOptions(method="DOP853", mode="sampled").solver() == "DOP853"
    with pytest.raises(InvalidInputError, match=r"simulation\.method must be one of"):
        SimulationOptions(method="Euler")
