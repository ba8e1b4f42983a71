"""Continuous mode: impedance.sim.continuous.run_continuous (the controller inside
the ODE right-hand side, one solve_ivp call over the horizon)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from impedance.sim import ClosedLoop
from impedance.sim.continuous import run_continuous
from impedance.sim.options import IMPLICIT_METHODS


@pytest.fixture(scope="module")
def short_problem(paper_scenario):
    return paper_scenario.with_overrides({"simulation.horizon": 0.3}).build()


def _with_method(problem, method):
    return dataclasses.replace(problem, options=dataclasses.replace(problem.options, method=method))


def test_the_integration_is_sampled_on_the_result_grid(short_problem):
    loop = ClosedLoop(short_problem)
    y0 = short_problem.initial_state()
    out = run_continuous(loop, y0)
    assert out.failure is None
    assert out.measured is None  # the controller measured the true state
    np.testing.assert_array_equal(out.t, short_problem.options.sample_times())
    assert out.Y.shape == (len(out.t), len(y0))
    np.testing.assert_array_equal(out.Y[0], y0)  # the known initial state, exactly
    assert out.stats["mode"] == "continuous"
    assert out.stats["status"] == 0
    assert (out.stats["rtol"], out.stats["atol"]) == (5e-8, 1e-10)


@pytest.mark.parametrize("method", ["LSODA", "BDF", "RK45"])
def test_the_implicit_methods_get_the_loops_jacobian(short_problem, monkeypatch, method):
    """LSODA, BDF and Radau receive ClosedLoop.jacobian (else they would
    difference the right-hand side themselves); explicit methods none."""
    problem = _with_method(short_problem, method)
    loop = ClosedLoop(problem)
    calls = []
    real = loop.jacobian
    monkeypatch.setattr(loop, "jacobian", lambda t, y: calls.append(t) or real(t, y))
    out = run_continuous(loop, problem.initial_state())
    assert out.failure is None
    assert out.stats["method"] == method
    if method in IMPLICIT_METHODS:
        assert out.stats["njev"] == len(calls)
        if method == "BDF":  # LSODA may stay non-stiff on a short run and never ask
            assert calls
    else:
        assert calls == []
        assert out.stats["njev"] == 0


@pytest.mark.numerics  # case 3: two integrators
def test_methods_agree_to_the_tolerances(short_problem):
    """An explicit and an implicit method integrate the same ODE: at the default
    tolerances their tip paths agree far below a millimetre."""
    loop_a = ClosedLoop(_with_method(short_problem, "RK45"))
    loop_b = ClosedLoop(_with_method(short_problem, "Radau"))
    y0 = short_problem.initial_state()
    a, b = run_continuous(loop_a, y0), run_continuous(loop_b, y0)
    n = loop_a.n
    assert np.max(np.abs(a.Y[:, :n] - b.Y[:, :n])) < 1e-6
    assert np.max(np.abs(a.Y[:, :n] - b.Y[:, :n])) > 0.0  # two computations


def test_a_singularity_stops_the_integration(paper_scenario):
    """The terminal event on cond(J) ends the run with a failure naming the time
    and the undamped law's own limit, the controller's max_condition (A_hat(0) =
    -50 I drives the arm stretched out)."""
    problem = paper_scenario.with_overrides(
        {"gains.A_hat0": -50.0, "simulation.horizon": 3.0}
    ).build()
    out = run_continuous(ClosedLoop(problem), problem.initial_state())
    assert out.stats["status"] == 1
    assert out.failure.startswith("the arm reached a singularity at t = ")
    assert f"max_condition {problem.controller.max_condition:.3g}" in out.failure
    assert 0.5 < out.t[-1] < 3.0
