"""Sampled-data mode: impedance.sim.sampled.run_sampled (a zero-order hold at the
control period, the controller's state by forward Euler) and the sensor in the
loop (impedance.environment.sensor, only modelled in this mode)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import impedance
from impedance.results.fields import FIELDS
from impedance.results.result import SimulationResult
from impedance.scenario import load_scenario
from impedance.sim import ClosedLoop
from impedance.sim.sampled import run_sampled

K_SUM = 550.0  # K_m + K_e [N/m] of the paper's scenario with the classical law
SAMPLED = {"simulation.mode": "sampled", "controller.kind": "classical"}


@pytest.fixture(scope="module")
def sampled_run(paper_scenario) -> SimulationResult:
    """The sampled-data paper run (~10 s)."""
    return impedance.simulate(paper_scenario.with_overrides({"simulation.mode": "sampled"}))


def _assert_identical(a: SimulationResult, b: SimulationResult) -> None:
    for name in FIELDS:
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    assert set(a.diagnostics) == set(b.diagnostics)
    for name in a.diagnostics:
        np.testing.assert_array_equal(a.diagnostics[name], b.diagnostics[name], err_msg=name)
    np.testing.assert_array_equal(a.controller_state, b.controller_state)


@pytest.mark.slow  # the 10 s sampled run
@pytest.mark.numerics  # case 3: two integrations of the loop
def test_sampled_mode_agrees_with_continuous(paper_run, sampled_run):
    """A 1 kHz zero-order hold against the continuous law: the hold's error is
    O(T |tau_dot|), well under 1e-4 m over the whole 10 s (measured 1.9e-5 m,
    the same with the fixed-step RK4 hold as with the adaptive one)."""
    assert sampled_run.stats["mode"] == "sampled"
    assert sampled_run.stats["control_period"] == 1e-3
    assert sampled_run.stats["hold"] == "rk4"
    assert sampled_run.stats["hold_steps"] == 1
    np.testing.assert_allclose(sampled_run.t, paper_run.t, atol=1e-12)
    diff = np.max(np.abs(sampled_run.r - paper_run.r))
    assert diff < 1e-4
    assert diff > 0.0  # it really is a different computation


@pytest.mark.slow  # the 10 s sampled run
@pytest.mark.numerics  # case 3: two integrations of the loop
def test_the_fixed_step_hold_is_as_accurate_as_the_adaptive_one(paper_scenario, sampled_run):
    """RK4 at h = T = 1 ms against RK45 at rtol 5e-8 on every hold, same control:
    RK4's global error is O(h^4) (h^4 = 1e-12 s^4, times the tip's ~1 m/s^4
    scale of its fourth derivative, over 10 s of a loop whose controller damps
    errors), the adaptive solver's ~rtol times the state: both far below the
    1.9e-5 m the hold itself causes. Measured 9e-13 m; required 1e-9 m (2e4
    times smaller than the sampled mode's own error). The adaptive hold runs
    the first 2 s, where the difference peaks (the same 8.7e-13 m as over 10 s)."""
    adaptive = impedance.simulate(
        paper_scenario.with_overrides(
            {"simulation.mode": "sampled", "simulation.hold": "adaptive", "simulation.horizon": 2.0}
        )
    )
    assert adaptive.stats["hold"] == "adaptive"
    assert adaptive.stats["method"] == "RK45"
    samples = len(adaptive.t)
    np.testing.assert_array_equal(adaptive.t, sampled_run.t[:samples])
    assert np.max(np.abs(sampled_run.r[:samples] - adaptive.r)) < 1e-9
    assert sampled_run.stats["nfev"] == 3 * 10_000  # the first stage is the control instant's


def test_an_ideal_sensor_reads_the_plant_exactly(paper_scenario):
    """With the ideal sensor the controller's readings at the record instants
    are the plant's state and contact force, bit for bit."""
    problem = paper_scenario.with_overrides(
        {"simulation.mode": "sampled", "simulation.horizon": 0.1}
    ).build()
    assert problem.sensor.ideal
    loop = ClosedLoop(problem)
    out = run_sampled(loop, problem.initial_state())
    assert out.failure is None
    np.testing.assert_allclose(out.t, problem.options.sample_times(), rtol=0, atol=1e-15)
    q, dq, _ = loop.split(out.Y)
    np.testing.assert_array_equal(out.measured.q, q)
    np.testing.assert_array_equal(out.measured.dq, dq)
    forces = np.array(
        [loop.contact(t, qk, dqk)[1] for t, qk, dqk in zip(out.t, q, dq, strict=True)]
    )
    np.testing.assert_array_equal(out.measured.f, forces)


def test_the_controller_state_takes_forward_euler_steps(paper_scenario):
    """Between control instants x_c advances by T * dx_c at the instant (the
    record stride is one control period here)."""
    problem = paper_scenario.with_overrides(
        {
            "simulation.mode": "sampled",
            "simulation.horizon": 0.02,
            "simulation.sample_period": 1e-3,
        }
    ).build()
    loop = ClosedLoop(problem)
    out = run_sampled(loop, problem.initial_state())
    q, dq, xc = loop.split(out.Y)
    T = problem.options.control_period
    for k in range(len(out.t) - 1):
        f = loop.contact(out.t[k], q[k], dq[k])[1]
        step = problem.controller.compute(
            out.t[k], q[k], dq[k], f, problem.desired.evaluate(out.t[k]), xc[k]
        )
        np.testing.assert_allclose(xc[k + 1], xc[k] + T * step.dstate, rtol=1e-15, atol=1e-15)


_SAMPLED_NAN_SCRIPT = """
import dataclasses, json
import numpy as np
from impedance.errors import SimulationError
from impedance.model.paper import paper_desired
from impedance.model.trajectory import TrajectoryPoint
from impedance.scenario import load_scenario
from impedance.sim import SimulationOptions, run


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
    run(problem, check_path=False)
    print(json.dumps({"raised": None}))
except SimulationError as exc:
    res = exc.result
    print(json.dumps({"raised": "SimulationError", "t_fail": exc.t_fail,
                      "t_last": float(res.t[-1]), "complete": res.complete,
                      "message": res.message}))
"""


@pytest.mark.slow  # sampled runs
def test_nan_mid_run_is_a_simulation_error_sampled(tmp_path):
    """The sampled-data mode with a NaN torque from t > 0.5 on. Run in a subprocess
    with a timeout (the run itself takes ~1 s): a solver that never returns must
    fail this test, not hang the suite. The controller first sees the NaN at the
    control instant after 0.5; the sample recorded there is still good."""
    script = tmp_path / "sampled_nan.py"
    script.write_text(_SAMPLED_NAN_SCRIPT, encoding="utf-8")
    try:
        proc = subprocess.run(
            [sys.executable, str(script)],
            capture_output=True,
            text=True,
            timeout=20,
            cwd=Path(__file__).resolve().parents[2],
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
    assert "non-finite" in out["message"]


# --------------------------------------------------------------------------- the sensor


@pytest.mark.slow  # sampled runs
def test_force_bias_enters_the_impedance_and_the_force_feedforward():
    """The controller sees ``f + b``. Its torque ``tau = ... - J^T (f + b)`` leaves
    ``-J^T b`` on the arm, so ``r_ddot = u_0 - M_r^-1 b``; and ``u_0`` balances
    ``f_d - f - b``. With ``M_m = I`` eq. (4) becomes
    ``e_ddot + D_m e_dot + K_m e = f_d - f - (I - M_r(q)^-1) b``. On a resting
    constraint and a resting ``r_d`` the arm settles (exactly, in the sampled
    loop too, since nothing moves) at
    ``(K_m + K_e) e_ss = f_d - K_e (r_e - r_d) - (I - M_r(q_ss)^-1) b``."""
    bias = np.array([1.0, -1.0])
    still = {"desired.amplitude": [0.0, 0.0], "environment.rest.amplitude": [0.0, 0.0]}
    base = load_scenario("paper").with_overrides({**SAMPLED, **still, "simulation.horizon": 2.0})
    assert base["controller.impedance.K_m"] + base["environment.stiffness"] == K_SUM
    clean = impedance.simulate(base)
    biased = impedance.simulate(base.with_overrides({"sensor.bias": bias.tolist()}))
    M_r = base.build().plant.operational_terms(biased.q[-1], np.zeros(2)).M_r
    target = np.array([5.0, 5.0]) - 150.0 * np.array([0.05, -0.05])
    np.testing.assert_allclose(clean.e[-1], target / K_SUM, rtol=0, atol=1e-8)
    expected = (target - (np.eye(2) - np.linalg.inv(M_r)) @ bias) / K_SUM
    np.testing.assert_allclose(biased.e[-1], expected, rtol=0, atol=1e-8)
    assert np.linalg.norm(biased.e[-1] - clean.e[-1]) > 5e-4  # the bias matters


def test_noise_in_the_loop_is_reproducible_by_seed():
    base = load_scenario("paper").with_overrides(
        {"simulation.mode": "sampled", "simulation.horizon": 0.25, "sensor.noise_std": 0.5}
    )
    a = impedance.simulate(base)
    b = impedance.simulate(base)
    c = impedance.simulate(base.with_overrides({"sensor.seed": 1}))
    _assert_identical(a, b)
    assert np.max(np.abs(a.e - c.e)) > 1e-7


def test_an_instant_filter_and_a_delay_change_the_run_as_stated():
    """A filter with ``alpha = 1`` (cutoff far above the rate) is a pass-through, to
    rounding; a delay of one sample changes the run."""
    base = load_scenario("paper").with_overrides({**SAMPLED, "simulation.horizon": 0.25})
    clean = impedance.simulate(base)
    instant = impedance.simulate(base.with_overrides({"sensor.filter_cutoff": 1e6}))
    np.testing.assert_allclose(instant.e, clean.e, rtol=0, atol=1e-12)
    delayed = impedance.simulate(base.with_overrides({"sensor.delay_samples": 1}))
    assert np.max(np.abs(delayed.e - clean.e)) > 1e-7


def test_the_result_is_computed_from_what_the_controller_measured():
    """With a biased sensor the recorded torque is the controller's, from its
    biased readings: recomputing it from the plant's true force differs."""
    base = load_scenario("paper").with_overrides(
        {**SAMPLED, "simulation.horizon": 0.1, "sensor.bias": [1.0, -1.0]}
    )
    problem = base.build()
    res = impedance.simulate(base)
    k = len(res.t) // 2
    xc = res.controller_state[k]
    ref = problem.desired.evaluate(res.t[k])
    seen = problem.controller.compute(
        res.t[k], res.q[k], res.dq[k], res.f[k] + [1.0, -1.0], ref, xc
    )
    true = problem.controller.compute(res.t[k], res.q[k], res.dq[k], res.f[k], ref, xc)
    np.testing.assert_allclose(res.tau[k], seen.tau, rtol=1e-12, atol=1e-12)
    assert np.max(np.abs(res.tau[k] - true.tau)) > 1e-3
