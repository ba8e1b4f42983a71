"""The fixed-step holds of the sampled mode (impedance.sim.hold): Heun's
method, its order, the end stage it hands to the next control instant, and
its stiffness guard; the RK4 hold's tests are with the sampled mode's
(tests/sim/test_sampled.py, tests/sim/test_step_loop.py)."""

from __future__ import annotations

import numpy as np
import pytest

import impedance
from impedance.sim.hold import HOLD_METHODS, PinocchioPlant

pytestmark = pytest.mark.slow  # four 2 s sampled runs and a stiff wall's

SAMPLED = {"simulation.mode": "sampled"}
HORIZON = 2.0
"""[s] of the paper's runs here: its transient, where every error below peaks (the
same maxima, the same order ratio as over the 10 s: measured 3.4e-7 m, 1.83e-5 m,
4.005), at a fifth of the cost."""
SHORT = {**SAMPLED, "simulation.horizon": HORIZON}


@pytest.fixture(scope="module")
def runs(paper_scenario):
    """The paper's sampled run with each hold (Heun at one and two steps per
    period), over the first HORIZON s."""
    sampled = paper_scenario.with_overrides(SHORT)
    out = {
        hold: impedance.simulate(sampled.with_overrides({"simulation.hold": hold}))
        for hold in HOLD_METHODS
    }
    out["heun/2"] = impedance.simulate(
        sampled.with_overrides({"simulation.hold": "heun", "simulation.hold_steps": 2})
    )
    return out


@pytest.mark.numerics  # case 3: the Heun hold against the adaptive solver's
def test_the_heun_hold_is_within_its_documented_accuracy(paper_run, runs):
    """Heun against the adaptive hold on the paper's run: a second-order error,
    measured 3.4e-7 m, required 1e-6 m; against the continuous mode no worse
    than the 1.9e-5 m the hold itself causes (measured 1.83e-5 m against the
    continuous run's first HORIZON s). Two derivatives per step, the first
    stage being the control instant's."""
    heun, adaptive = runs["heun"], runs["adaptive"]
    assert heun.stats["hold"] == "heun"
    assert heun.stats["hold_steps"] == 1
    assert np.max(np.abs(heun.r - adaptive.r)) < 1e-6
    samples = len(heun.t)
    np.testing.assert_array_equal(heun.t, paper_run.t[:samples])
    assert np.max(np.abs(heun.r - paper_run.r[:samples])) < 1.9e-5
    assert heun.stats["nfev"] == 2 * round(HORIZON / 1e-3)
    assert heun.stats["refined_holds"] == 0  # the paper's h |λ| stays under HEUN_LIMIT


@pytest.mark.numerics  # case 3: the Heun hold against the RK4 hold's run
def test_the_heun_hold_converges_at_second_order(runs):
    """Halving the step divides Heun's error against RK4 (whose own is 1e-12 m)
    by 2^2 = 4: measured 4.0; required between 3 and 5.3 (a first- or
    third-order method would give 2 or 8)."""
    reference = runs["rk4"].r
    one = np.max(np.abs(runs["heun"].r - reference))
    two = np.max(np.abs(runs["heun/2"].r - reference))
    assert 3.0 < one / two < 5.3


def test_the_end_stage_serves_the_next_control_instant(paper_scenario, runs, monkeypatch):
    """Heun's last derivative of a hold is taken with the controller's
    kinematics, which the next instant then uses (the hold's PlantSample)
    instead of computing them again: a run that recomputes them is the same run
    (to the rounding of t_k + T against (k + 1) T in the contact's rest point,
    1e-12 m)."""
    advance = PinocchioPlant.advance

    def without_sample(self, *args, **kwargs):
        hold = advance(self, *args, **kwargs)
        assert hold.sample is not None
        assert hold.sample.kinematics is not None
        return hold._replace(sample=None)

    monkeypatch.setattr(PinocchioPlant, "advance", without_sample)
    again = impedance.simulate(paper_scenario.with_overrides({**SHORT, "simulation.hold": "heun"}))
    np.testing.assert_allclose(again.q, runs["heun"].q, rtol=0, atol=1e-12)
    np.testing.assert_allclose(again.f, runs["heun"].f, rtol=0, atol=1e-9)


@pytest.mark.numerics  # case 3: the Heun hold against the adaptive solver's
def test_the_heun_hold_divides_its_step_on_a_stiff_wall():
    """stiff_wall_impact (50 000 N/m): the impacts push Heun's h |λ| over
    HEUN_LIMIT, so it divides those holds (measured 101) and hands the contact
    switches to the event-locating solver; the run stays within 1e-6 m and
    0.05 N of the adaptive hold's (measured 3e-7 m, 15 mN of 50 N)."""
    scenario = impedance.load_scenario("stiff_wall_impact").with_overrides(SAMPLED)
    heun = impedance.simulate(scenario.with_overrides({"simulation.hold": "heun"}))
    adaptive = impedance.simulate(scenario.with_overrides({"simulation.hold": "adaptive"}))
    assert heun.stats["refined_holds"] > 10
    assert 0 < heun.stats["located_holds"] <= 20
    np.testing.assert_array_equal(heun.contact_state, adaptive.contact_state)
    assert np.max(np.abs(heun.r - adaptive.r)) < 1e-6
    assert np.max(np.abs(heun.f - adaptive.f)) < 0.05
