"""Whole runs on a unilateral surface: the bundled contact scenarios, the paper's
bilateral runs left as they were, a contact force that becomes non-finite, and
what the paper's adaptation does across contact and its loss."""

from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass

import numpy as np
import pytest

import impedance
from impedance.environment import KelvinVoigt, UnilateralPlane
from impedance.errors import SimulationError
from impedance.model.trajectory import CallableTrajectory
from impedance.scenario import load_scenario
from impedance.sim.driver import run
from tests.support.contact_cases import falling_problem

SHORT = {"simulation.horizon": 3.0}
"""The approach, the touch and the press (the slide starts at 3 s)."""


@pytest.fixture(scope="module")
def press():
    return load_scenario("approach_press_slide")


@pytest.fixture(scope="module")
def press_run(press):
    return impedance.simulate(press)


def test_the_paper_runs_record_no_contact_phases(paper_run):
    """The bilateral spring of eq. (5) has no events: same driver path as before
    (its numbers are checked against the independent implementation in
    tests/test_end_to_end.py and against format-1 files in tests/results)."""
    assert paper_run.contact_state is None
    assert paper_run.contact_intervals is None
    assert "contact_events" not in paper_run.stats
    assert paper_run.metrics().contact is None


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_approach_press_slide_touches_presses_and_leaves(press_run):
    r = press_run
    assert r.complete
    (start, end), *rest = r.contact_intervals
    assert not rest  # one contact: no bounce, one release
    assert 1.0 < start < 1.4 < 8.0 < end < 8.5  # before r_d touches (1.40 s); after it leaves
    n = np.array([0.0, 1.0])
    f_n = r.f @ n
    assert np.all(f_n >= 0.0)  # the table never pulls
    assert np.all(f_n[~r.contact_state] == 0.0)
    assert f_n[r.contact_state].min() >= 0.0
    assert f_n.max() > 100.0
    # friction opposes the slide (the tip moves +x from 3 s to 7 s) and obeys |f_t| <= mu f_n
    sliding = (r.t > 3.5) & (r.t < 6.5)
    assert np.all(r.f[sliding, 0] * r.dr[sliding, 0] < 0.0)
    assert np.all(np.abs(r.f[:, 0]) <= 0.3 * f_n + 1e-9)
    assert r.r[-1, 1] > 0.3  # off the table at the end


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_the_three_controllers_meet_the_table_differently(press):
    """Classical impedance settles where K_m e balances f_d - f; force tracking
    drives f_n to f_d and, with no stiffness along n, never leaves the table."""
    runs = {
        kind: impedance.simulate(press.with_overrides({"controller.kind": kind, **SHORT}))
        for kind in ("classical", "force-tracking")
    }
    classical = runs["classical"]
    # equilibrium along n: K_m (delta_d - delta) = K_e delta - f_d, delta_d = 0.02 m
    delta = (400.0 * 0.02 + 10.0) / (400.0 + 5000.0)
    assert classical.f[-1, 1] == pytest.approx(5000.0 * delta, rel=1e-4)
    assert classical.metrics().contact.steady_contact_force == pytest.approx(5000 * delta, rel=0.01)
    tracking = runs["force-tracking"]
    assert tracking.f[-1, 1] == pytest.approx(10.0, abs=0.1)
    assert tracking.contact_state[-1]


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_stiff_wall_bounces_are_counted():
    """The stiff-wall scenario: the classical controller loses contact after its
    first touch (3 bounces measured), the adaptive one never does."""
    scenario = load_scenario("stiff_wall_impact").with_overrides({"simulation.horizon": 1.0})
    losses = {}
    for kind in ("adaptive", "classical"):
        result = impedance.simulate(scenario.with_overrides({"controller.kind": kind}))
        losses[kind] = result.metrics().contact.contact_losses
    assert losses["adaptive"] == 0
    assert losses["classical"] >= 2


@dataclass(frozen=True)
class OverflowingLaw:
    """A normal law whose force overflows at the first touch: what a
    Hunt–Crossley stiffness and damping of 1e300 did before the scenario
    bounded them (impedance.bounds.MAX_MAGNITUDE); a user's own law still can."""

    stiffness: float = 2e4

    def force(self, delta, ddelta):
        return np.where(np.asarray(delta) > 0.0, np.inf, 0.0)

    def branch(self, delta, ddelta):
        return np.full(np.shape(delta), np.inf)

    def contact(self, delta, ddelta):
        return delta

    def as_dict(self):
        return {"kind": "overflowing", "stiffness": self.stiffness}


def _overflowing(scenario):
    """The scenario's problem with its plane's law replaced by :class:`OverflowingLaw`."""
    problem = scenario.build()
    plane = dataclasses.replace(problem.contact, law=OverflowingLaw())
    return dataclasses.replace(problem, contact=plane)


def test_a_non_finite_contact_force_stops_the_run_saying_when_and_why(press, tmp_path):
    """A normal law that overflows at the first touch: the run stops there,
    says so, and keeps the part before."""
    with pytest.raises(SimulationError) as caught:
        run(_overflowing(press.with_overrides(SHORT)))
    message = str(caught.value)
    when = re.search(r"at t = ([\d.]+) s the contact force became non-finite", message)
    assert when is not None, message
    assert "the contact law overflowed" in message  # why
    t_touch = float(when.group(1))
    assert 1.0 < t_touch < 1.4
    assert caught.value.t_fail <= t_touch
    partial = caught.value.result
    assert not partial.complete
    assert partial.message.startswith("at t = ")
    assert partial.t[-1] <= t_touch + 1e-6
    saved = partial.save(tmp_path / "partial")
    again = impedance.SimulationResult.load(saved)
    assert not again.complete
    assert "non-finite" in again.message


def test_a_contact_law_that_would_overflow_is_refused_by_the_scenario(press):
    """Stiffness and damping of 1e300 in a scenario: refused when loaded."""
    from impedance.errors import ScenarioError

    with pytest.raises(ScenarioError, match=r"environment\.stiffness: .*MAX_MAGNITUDE"):
        press.with_overrides(
            {"environment.law": "hunt_crossley", "environment.stiffness": 1e300, **SHORT}
        )


def test_a_failing_surface_trajectory_stops_the_run():
    """The surface's point from a user trajectory that refuses a time (it raises
    a package error): the run stops at that time, naming the contact model."""

    point = CallableTrajectory(
        lambda t: np.array([0.0, 0.05 if t < 2.0 else np.nan]),
        lambda t: np.zeros(2),
        lambda t: np.zeros(2),
    )
    surface = UnilateralPlane(point, np.array([0.0, 1.0]), KelvinVoigt(2e4))
    with pytest.raises(SimulationError, match=r"at t = 2(\.0*\d*)? s the contact model failed"):
        run(falling_problem(surface, horizon=2.5), check_path=False)


@pytest.mark.numerics  # case 3: two integrations (with and without the table)
def test_the_paper_law_does_not_see_the_contact(press):
    """With an ideal sensor the control law cancels the measured force (-Jᵀ f),
    so the closed loop is r̈ = u₀ in and out of contact: Â, B̂, ĉ are the same
    with the table as without it (table moved 1 m down), to the integration
    tolerance (measured 1.4e-7 m/s² on ĉ over 10 s; bound 1e-5)."""
    with_table = impedance.simulate(press.with_overrides(SHORT))
    without = impedance.simulate(
        press.with_overrides({**SHORT, "environment.rest.offset": [0.0, -1.0]})
    )
    assert len(with_table.contact_intervals) == 1
    assert len(without.contact_intervals) == 0
    assert with_table.f[:, 1].max() > 100.0
    for name in ("A_hat", "B_hat", "c_hat"):
        np.testing.assert_allclose(
            with_table.diagnostics[name], without.diagnostics[name], rtol=0.0, atol=1e-5
        )


def test_freezing_out_of_contact_holds_the_integrals_until_the_touch(press):
    """controller.adaptation.out_of_contact = "freeze": until the first touch
    (|f| = 0 < 0.5 N) the integrals of (21)-(23) do not move; in contact they do."""
    result = impedance.simulate(
        press.with_overrides({**SHORT, "controller.adaptation.out_of_contact": "freeze"})
    )
    touch = result.contact_intervals[0, 0]
    integrals = result.controller_state[:, 4:]  # after e_m, de_m (layout: 2m entries)
    before = result.t < touch
    np.testing.assert_array_equal(integrals[before], 0.0)
    assert np.abs(integrals[-1]).max() > 1e-4
    assert result.controller_parameters["adaptation"]["out_of_contact"] == "freeze"


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_the_sampled_mode_stops_on_a_non_finite_force_too(press):
    sampled = press.with_overrides({"simulation.mode": "sampled", **SHORT})
    with pytest.raises(SimulationError, match="the contact force became non-finite") as caught:
        run(_overflowing(sampled))
    assert not caught.value.result.complete
    assert 1.0 < caught.value.t_fail < 1.4
