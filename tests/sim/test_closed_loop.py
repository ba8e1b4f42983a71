"""The closed loop's right-hand sides: impedance.sim.closed_loop.ClosedLoop."""

from __future__ import annotations

import numpy as np
import pytest

from impedance.scenario import load_scenario
from impedance.sim import ClosedLoop, run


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
    assert loop.shared_kinematics == ("mismatch.mass_scale" not in overrides)
    result = run(problem)
    h = 1e-6
    for k in rng.choice(len(result.t), 3, replace=False):
        xc = problem.controller.initial_state(result.e[k], result.de[k])
        y = np.concatenate([result.q[k], result.dq[k], xc + rng.uniform(-0.01, 0.01, xc.shape)])
        t = float(result.t[k])
        expected = np.column_stack(
            [(loop.rhs(t, y + h * u) - loop.rhs(t, y - h * u)) / (2 * h) for u in np.eye(len(y))]
        )
        scale = np.abs(expected).max()
        np.testing.assert_allclose(loop.jacobian(t, y), expected, rtol=0, atol=1e-6 * scale)
        # the dynamics rows are not trivial
        assert np.abs(expected[len(result.q[k]) :, :]).max() > 1.0


def test_rhs_is_the_plant_and_the_controller(paper_scenario):
    """rhs = [dq, ddq, dx_c]: its first block is the state's own velocity, its
    last the controller's state derivative at the true, measured state; and
    the rhs does not depend on anything it computed before (a trial point the
    solver rejects leaves no trace)."""
    problem = paper_scenario.build()
    loop = ClosedLoop(problem)
    y0 = problem.initial_state()
    n = loop.n
    y = y0.copy()
    y[n : 2 * n] = [0.3, -0.2]
    dy = loop.rhs(0.1, y)
    np.testing.assert_array_equal(dy[:n], y[n : 2 * n])
    q, dq, xc = loop.split(y)
    J, f = loop.contact(0.1, q, dq)
    out = problem.controller.compute(0.1, q, dq, f, problem.desired.evaluate(0.1), xc)
    np.testing.assert_allclose(dy[2 * n :], out.dstate, rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(
        dy[n : 2 * n], loop.plant_acceleration(0.1, q, dq, out.tau, J, f), rtol=1e-13, atol=1e-12
    )
    loop.rhs(0.7, y + 0.05)  # another trial point in between
    np.testing.assert_array_equal(loop.rhs(0.1, y), dy)


def test_an_error_at_a_trial_point_is_nan_and_recorded(paper_scenario, monkeypatch):
    """A package error inside the right-hand side (here a singular J) is not
    raised through the solver: the rhs returns NaN and keeps the first message."""
    from impedance.errors import SingularConfigurationError

    problem = paper_scenario.build()
    loop = ClosedLoop(problem)
    y0 = problem.initial_state()

    def singular(*args, **kwargs):
        raise SingularConfigurationError("J is singular")

    monkeypatch.setattr(loop, "_compute", singular)
    assert np.all(np.isnan(loop.rhs(0.25, y0)))
    loop.rhs(0.5, y0)
    assert loop.errors == ["at t = 0.25 s: J is singular"]
