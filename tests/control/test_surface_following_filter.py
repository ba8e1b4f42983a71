"""The followed normal's first-order filter (``orientation.normal_time_constant``,
impedance.control.surface_following): three controller states after the law's.

* a constant force's step: ``z`` reaches ``1 - 1/e`` of ``f_c`` at ``t = τ``
  (integrated), and :meth:`step` is forward Euler of it, bit for bit;
* out of contact ``z`` decays with ``τ`` and the target returns to ``R_0``
  along the stateless target of the decaying force;
* the layout: 3 more states only with the filter on a following pose task,
  saved and reloaded with a run, the recomputed torque and diagnostics those
  of the loop's single-sample path (from the stored ``z``, not from ``f``);
* ``τ = 0`` is the stateless target, bit for bit;
* bad values refused naming the key (API, scenario, CLI; nothing written).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pinocchio as pin
import pytest
from scipy.integrate import solve_ivp

from impedance import load_scenario, simulate
from impedance.cli import main
from impedance.errors import GainsError, InvalidInputError, ScenarioError
from impedance.results.result import SimulationResult
from tests.support.tolerance import evaluated, integrated

TAU = 0.03
"""The scenarios' time constant [s]."""
RTOL, ATOL = 1e-10, 1e-12
"""The tests' own integrations of ``z``."""


def _cylinder(**overrides):
    return load_scenario("ur5_cylinder_polish").with_overrides(
        {"orientation.normal_time_constant": TAU, **overrides}
    )


@pytest.fixture(scope="module")
def problem():
    """The UR5 polishing the cylinder, the adaptive law with the filter (τ = 0.03 s)."""
    return _cylinder().problem


def _at_rest(problem):
    """``(q, dq = 0, reference, law state)`` at the start: the tip at rest, so
    ``f_c = f`` (nothing is taken as friction)."""
    y0 = problem.initial_state()
    n = problem.plant.nq
    controller = problem.controller
    return (
        y0[:n],
        np.zeros(n),
        problem.desired.evaluate(0.0),
        y0[2 * n : 2 * n + controller.law_state_size],
    )


def _z_rhs(problem, f):
    """``dz/dt`` from the controller's ``compute`` (its last three dstate entries)."""
    controller = problem.controller
    q, dq, reference, x_law = _at_rest(problem)

    def rhs(t, z):
        out = controller.compute(t, q, dq, f, reference, np.concatenate((x_law, z)))
        return out.dstate[controller.law_state_size :]

    return rhs


def _angle(R_a, R_b) -> float:
    return float(np.linalg.norm(pin.log3(R_a @ R_b.T)))


def test_a_step_reaches_63_percent_in_one_time_constant(problem):
    """A constant force from z = 0: ``z(τ) = (1 - e⁻¹) f``, ``z(3τ) = (1 - e⁻³) f``,
    to the integrator's accuracy."""
    f = np.array([3.0, -2.0, 25.0])
    run = solve_ivp(_z_rhs(problem, f), (0.0, 3 * TAU), np.zeros(3), t_eval=[TAU, 3 * TAU],
                    rtol=RTOL, atol=ATOL)  # fmt: skip
    for z, k in zip(run.y.T, (1.0, 3.0), strict=True):
        assert np.max(np.abs(z - (1.0 - math.exp(-k)) * f)) <= integrated(f, RTOL, ATOL)


def test_a_step_is_forward_euler_of_the_filter(problem):
    """:meth:`step` at 1 kHz: ``z_k+1 = z_k + dt (f - z_k) / τ``, bit for bit
    (the same arithmetic), 63 % of the step near ``k = τ / dt``."""
    controller = problem.controller
    q, dq, reference, _ = _at_rest(problem)
    f, dt = np.array([3.0, -2.0, 25.0]), 1e-3
    state = controller.reset((q, dq, f), reference)
    k = controller.law_state_size
    z = np.zeros(3)
    assert np.array_equal(state.x[k:], z)
    for _ in range(30):
        state = controller.step(state, (q, dq, f), reference, dt).state
        z = z + dt * ((f - z) / TAU)
        assert np.array_equal(state.x[k:], z)
    assert abs(z[2] / f[2] - (1.0 - math.exp(-1.0))) < 0.01  # (1 - 1/30)^30: 1 - 0.638


def test_out_of_contact_the_target_returns_to_the_nominal_with_tau(problem):
    """``f = 0``: ``z`` decays as ``e^{-t/τ}`` along its direction, the target is
    the stateless one of that decaying force (the blend of ``‖z‖``), 15 deg from
    ``R_0`` at ``t = 0`` and within 1e-9 rad of it after 8 τ."""
    follow = problem.controller.orientation.follow
    R_0 = problem.controller.orientation.target
    normal = np.array([math.sin(0.3), 0.0, math.cos(0.3)])
    z0 = 12.0 * normal
    times = [0.0, TAU, 2 * TAU, 8 * TAU]
    run = solve_ivp(_z_rhs(problem, np.zeros(3)), (0.0, times[-1]), z0, t_eval=times,
                    rtol=RTOL, atol=ATOL)  # fmt: skip
    angles = []
    for t, z in zip(times, run.y.T, strict=True):
        expected = math.exp(-t / TAU) * z0
        assert np.max(np.abs(z - expected)) <= integrated(z0, RTOL, ATOL)
        target = problem.controller.orientation.target_at(None, None, z)
        stateless = follow.target(R_0, expected, np.zeros(3))
        assert _angle(target, stateless) < 1e-8
        angles.append(_angle(target, R_0))
    assert math.degrees(angles[0]) > 15.0
    assert angles[0] > angles[1] > angles[2] > angles[3]
    assert angles[3] < 1e-9


@pytest.mark.parametrize("kind", ["adaptive", "classical", "force-tracking"])
def test_the_state_grows_by_three_only_with_the_filter(kind):
    """law states + 3 with follow_surface and τ > 0; + 0 with τ = 0 or without following."""
    sizes = {}
    for follow, tau in ((True, TAU), (True, 0.0), (False, TAU)):
        problem = _cylinder(
            **{
                "controller.kind": kind,
                "orientation.follow_surface": follow,
                "orientation.normal_time_constant": tau,
            }
        ).problem
        controller = problem.controller
        sizes[follow, tau] = controller.state_size - controller.law_state_size
        assert controller.state_size == controller.task_state_size + controller.law_state_size
        assert problem.initial_state().shape == (2 * 6 + controller.state_size,)
    assert sizes == {(True, TAU): 3, (True, 0.0): 0, (False, TAU): 0}


@pytest.fixture(scope="module")
def touch(problem):
    """The UR5 over its touch of the cylinder (1.178 s) and 0.2 s of contact."""
    return simulate(_cylinder(**{"simulation.horizon": 1.4}))


@pytest.mark.slow  # a 1.4 s UR5 run (about 1 s)
def test_a_saved_run_reloads_with_the_filter_states(touch, tmp_path):
    run = touch
    assert run.controller_state.shape[1] == 27 + 3
    assert np.any(np.linalg.norm(run.controller_state[:, -3:], axis=1) > 8.0)  # in contact
    loaded = SimulationResult.load(run.save(tmp_path / "run"))
    assert np.array_equal(loaded.controller_state, run.controller_state)
    for name in ("tool_axis", "tool_axis_d", "e_R"):
        assert np.array_equal(loaded.diagnostics[name], run.diagnostics[name])
    assert (
        loaded.controller_parameters["orientation"]["follow_surface"]["normal_time_constant"] == TAU
    )


@pytest.mark.slow  # the 1.4 s UR5 run
def test_the_recomputed_outputs_are_the_loops(problem, touch):
    """At samples about the touch, the run's recomputed torque, ``e_R`` and
    ``tool_axis_d`` are what the loop's single-sample path gives from the stored
    state (``compute``; the target from ``z``), and not the stateless target of ``f``."""
    run, controller = touch, problem.controller
    orientation = controller.orientation
    samples = np.flatnonzero((run.t > 1.15) & (run.t < 1.3))
    stateless_gap = 0.0
    for k in samples:
        t, q, dq, x = run.t[k], run.q[k], run.dq[k], run.controller_state[k]
        out = controller.compute(t, q, dq, run.f[k], problem.desired.evaluate(t), x)
        assert np.max(np.abs(out.tau - run.tau[k])) <= evaluated(np.max(np.abs(out.tau)), 1e4)
        R, J = controller.model.frame_rotation(q), controller.model.jacobian(q)
        _, e_R = orientation.acceleration(R, J[3:] @ dq, z=x[-3:])
        assert np.max(np.abs(e_R - run.diagnostics["e_R"][k])) <= evaluated(1.0)
        target = orientation.target_at(None, None, x[-3:])
        assert np.array_equal(
            target @ orientation.follow.tool_axis, run.diagnostics["tool_axis_d"][k]
        )
        stateless = orientation.target_at(run.f[k], run.dr[k])
        stateless_gap = max(stateless_gap, _angle(target, stateless))
    assert math.degrees(stateless_gap) > 1.0  # the filter shows: z is not f


@pytest.mark.slow  # two 1.3 s UR5 runs
def test_tau_zero_is_the_stateless_target_bit_for_bit():
    """τ = 0 written, and the key absent (the default): the same run, array for
    array, with the law's states only."""
    data = load_scenario("ur5_cylinder_polish").data
    orientation = {k: v for k, v in data["orientation"].items() if k != "normal_time_constant"}
    horizon = {**data["simulation"], "horizon": 1.3}
    absent = simulate(load_scenario({**data, "orientation": orientation, "simulation": horizon}))
    zero = simulate(
        _cylinder(**{"orientation.normal_time_constant": 0.0, "simulation.horizon": 1.3})
    )
    assert absent.controller_state.shape[1] == 27
    for name in ("t", "q", "dq", "tau", "f", "controller_state"):
        assert np.array_equal(getattr(absent, name), getattr(zero, name)), name
    for name in ("tool_axis_d", "e_R"):
        assert np.array_equal(absent.diagnostics[name], zero.diagnostics[name]), name
    assert "normal_time_constant" not in zero.controller_parameters["orientation"]["follow_surface"]


# ----------------------------------------------------------------- bad input

KEY = r"orientation\.normal_time_constant"


@pytest.mark.parametrize("value", [-0.01, float("nan"), "fast", float("inf")])
def test_a_bad_time_constant_is_refused_naming_the_key(value):
    with pytest.raises(ScenarioError, match=KEY):
        _ = _cylinder(**{"orientation.normal_time_constant": value}).problem


def test_a_time_constant_below_the_control_period_is_refused_in_sampled_mode():
    sampled = {"simulation.mode": "sampled", "simulation.control_period": 0.001}
    with pytest.raises(ScenarioError, match=KEY + r".*simulation\.control_period"):
        _ = _cylinder(**sampled, **{"orientation.normal_time_constant": 0.0005}).problem
    taken = _cylinder(**sampled, **{"orientation.normal_time_constant": 0.001}).problem  # dt = τ
    assert taken.controller.task_state_size == 3
    continuous = _cylinder(**{"orientation.normal_time_constant": 0.0005}).problem  # no period
    assert continuous.controller.task_state_size == 3


def test_a_time_constant_on_a_position_task_is_refused_naming_the_key():
    scenario = load_scenario("approach_press_slide")
    with pytest.raises(ScenarioError, match=KEY):
        _ = scenario.with_overrides({"orientation.normal_time_constant": TAU}).problem


def test_the_api_refuses_a_period_longer_than_tau(problem):
    """:meth:`step` and a sampled :class:`Problem` refuse ``dt > τ``, naming the key."""
    controller = problem.controller
    q, dq, reference, _ = _at_rest(problem)
    state = controller.reset((q, dq, np.zeros(3)), reference)
    controller.step(state, (q, dq, np.zeros(3)), reference, TAU)  # dt = τ: taken
    with pytest.raises(GainsError, match=KEY):
        controller.step(state, (q, dq, np.zeros(3)), reference, 2 * TAU)
    options = dataclasses.replace(
        problem.options, mode="sampled", control_period=0.05, sample_period=0.05
    )
    with pytest.raises(InvalidInputError, match=KEY):
        dataclasses.replace(problem, options=options)


@pytest.mark.parametrize(
    ("item", "match"),
    [
        ("orientation.normal_time_constant=-1", KEY + r".*>= 0"),
        ("orientation.normal_time_constant=nan", KEY + r".*finite"),
        ("orientation.normal_time_constant=slow", KEY + r".*number"),
    ],
)
def test_the_cli_refuses_a_bad_time_constant_writing_nothing(tmp_path, capsys, item, match):
    out = tmp_path / "never"
    assert main(["run", "ur5_cylinder_polish", "--out", str(out), "--set", item]) == 2
    err = capsys.readouterr().err
    assert err.startswith("impedance run: error: "), err
    assert err.count("\n") == 1, err
    assert __import__("re").search(match, err), err
    assert not out.exists()
    assert not any(tmp_path.iterdir())


def test_the_cli_refuses_a_time_constant_below_the_period_writing_nothing(tmp_path, capsys):
    out = tmp_path / "never"
    argv = ["run", "ur5_cylinder_polish", "--out", str(out), "--set", "simulation.mode=sampled",
            "--set", "orientation.normal_time_constant=0.0002"]  # fmt: skip
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert __import__("re").search(KEY, err), err
    assert not any(tmp_path.iterdir())
