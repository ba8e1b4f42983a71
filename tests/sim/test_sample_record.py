"""The sampled loop's one record from plant to controller (PlantSample), its
reference evaluated in a block (reference_block), and the holds' failure
reasons (HoldFailure, beside the message)."""

from __future__ import annotations

import numpy as np
import pytest

from impedance.model.trajectory import TrajectoryPoint
from impedance.sim import ClosedLoop
from impedance.sim import sampled as sampled_module
from impedance.sim.hold import PinocchioPlant
from impedance.sim.hold_result import Hold, HoldFailure
from impedance.sim.sampled import reference_block, run_sampled

SHORT = {"simulation.mode": "sampled", "simulation.horizon": 0.3, "simulation.sample_period": 1e-3}


class _Shifted:
    """The paper's reference whose vectorised evaluation is one ulp off at ``t[k]``."""

    def __init__(self, desired, k: int) -> None:
        self.desired, self.k, self.dim = desired, k, desired.dim

    def evaluate(self, t):
        point = self.desired.evaluate(t)
        if isinstance(t, float):
            return point
        p = point.p.copy()
        p[self.k] = np.nextafter(p[self.k], np.inf)
        return TrajectoryPoint(p, point.v, point.a)


class _Scalar:
    """A reference that refuses an array of times."""

    def __init__(self, desired) -> None:
        self.desired, self.dim = desired, desired.dim

    def evaluate(self, t):
        if not isinstance(t, float):
            raise TypeError("one time at a time")
        return self.desired.evaluate(t)


def test_the_reference_block_is_the_per_instant_evaluation(paper_scenario):
    """Where reference_block returns rows they are, at every control instant,
    what the trajectory gives for that instant alone (bit for bit: the run's
    controller sees the same reference either way); a block off by one ulp at a
    checked instant, or a trajectory that refuses arrays, gives None."""
    desired = paper_scenario.build().desired
    times = np.arange(2001) * 1e-3
    block = reference_block(desired, times)
    if block is not None:  # None where NumPy's cosine is not the C library's
        for k, t in enumerate(times.tolist()):
            point = desired.evaluate(t)
            for row, value in zip(block, point, strict=True):
                np.testing.assert_array_equal(row[k], value)
    assert reference_block(_Shifted(desired, 64), times) is None
    assert reference_block(_Shifted(desired, 2000), times) is None  # the last is checked
    assert reference_block(_Scalar(desired), times) is None


@pytest.mark.parametrize("hold", ["rk4", "heun"])
def test_a_run_on_the_block_is_the_run_per_instant(paper_scenario, monkeypatch, hold):
    """The same run, bit for bit, with the reference evaluated per instant."""
    problem = paper_scenario.with_overrides({**SHORT, "simulation.hold": hold}).build()
    blocked = run_sampled(ClosedLoop(problem), problem.initial_state())
    monkeypatch.setattr(sampled_module, "reference_block", lambda desired, times: None)
    per_instant = run_sampled(ClosedLoop(problem), problem.initial_state())
    np.testing.assert_array_equal(blocked.Y, per_instant.Y)
    np.testing.assert_array_equal(blocked.measured.f, per_instant.measured.f)


def test_the_instant_hands_its_sample_to_the_hold(paper_scenario):
    """With plant and controller different robots (a mass mismatch) the control
    instant's PlantSample (Jacobian, force) is the RK4 hold's first stage: three
    plant derivatives a hold, not four; and the run is the one that evaluates
    that first stage again (the same arithmetic: bit for bit)."""
    scenario = paper_scenario.with_overrides({**SHORT, "mismatch.mass_scale": 1.1})
    problem = scenario.build()
    loop = ClosedLoop(problem)
    assert not loop.shared_kinematics
    out = run_sampled(loop, problem.initial_state())
    assert out.stats["nfev"] == 3 * 300

    class Again(PinocchioPlant):
        def advance(self, t, y, tau, T, touching, start=None):
            return super().advance(t, y, tau, T, touching, None)

    again = run_sampled(ClosedLoop(problem), problem.initial_state(), Again(ClosedLoop(problem)))
    assert again.stats["nfev"] == 4 * 300
    np.testing.assert_array_equal(out.Y, again.Y)


def test_a_failing_hold_says_why_beside_its_message(paper_scenario):
    """A NaN torque: the hold fails with the reason NON_FINITE and the user's
    message, and hands on no sample."""
    problem = paper_scenario.with_overrides(SHORT).build()
    plant = PinocchioPlant(ClosedLoop(problem))
    y = problem.initial_state()[:4]
    hold = plant.advance(0.0, y, np.full(2, np.nan), 1e-3, False)
    assert hold.reason is HoldFailure.NON_FINITE
    assert hold.failure == "non-finite state"
    assert hold.sample is None
    good = plant.advance(0.0, y, np.zeros(2), 1e-3, False)
    assert good.failure is None
    assert good.reason is None
    assert Hold(y, False, [], 1, "engine message").reason is None  # another engine's
