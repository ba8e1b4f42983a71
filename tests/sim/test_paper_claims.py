"""The paper's claims on its two simulations (Section 5, Figs. 2-7): the
position error decreases, the force error stays bounded, and the disturbed run
tracks as well as the undisturbed one. Runs: tests/sim/conftest.py."""

from __future__ import annotations

import numpy as np
import pytest

from impedance.model.paper import paper_constraint
from impedance.results.result import SimulationResult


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
    assert res.metrics().force_error_norm_max_run == pytest.approx(np.max(force_error), rel=1e-12)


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
