"""The baselines hold in free space on the arms' contact scenarios
(sims/panda_approach_press_slide.toml, sims/panda_stiff_wall_impact.toml,
sims/ur5_approach_press_slide.toml): before their first touch, classical impedance
and force tracking keep the tool within 1 cm of r_d, and they touch the table when
r_d reaches it, not before.

The scenarios' [controller.impedance] is M_m = 1 kg, D_m = 100 N s/m, K_m = 2500 N/m:
the classical law rests f_d / K_m = 4 mm below r_d (10 N / 2500 N/m) plus the
unmodelled payload's sag; the force-tracking law applies f_d only in contact
(impedance.control.baselines.force_tracking), so in free space only the sag is left.
With the former K_m = 100 N/m (D_m = 20 N s/m) both fell onto the table within
0.15 s (48 mm below r_d at the touch on the slide, 28 mm on the stiff table; the
classical law's free-space rest with the payload: 122 mm below r_d on the Panda).
Measured (this machine, LSODA at the scenarios' tolerances), max ||e|| from 0.3 s to
the first touch (the initial transient, a 0.02 s time constant, is over by then), and the
first touch (classical / force-tracking):

| scenario | classical [mm] | force-tracking [mm] | first touch [s] | r_d at the table [s] |
|---|---:|---:|---:|---:|
| panda_approach_press_slide | 4.92 | 1.20 | 1.352 / 1.394 | 1.404 |
| panda_stiff_wall_impact | 4.00 | 2e-6 (no payload) | 0.435 / 0.460 | 0.461 |
| ur5_approach_press_slide | 5.08 | 1.12 | 1.349 / 1.392 | 1.404 |
"""

from __future__ import annotations

import numpy as np
import pytest

import impedance
from tests.support.shared_runs import shared_run

TABLE_Z = 0.25  # [m], the three scenarios' table
TRANSIENT = 0.3  # [s], the initial transient left out
HOLD = 0.01  # [m], the free-space error bound

pytestmark = pytest.mark.slow  # the arms' runs

# scenario, horizon [s] past the first touch
CASES = [
    ("panda_approach_press_slide", 1.6),
    ("panda_stiff_wall_impact", 0.6),
    ("ur5_approach_press_slide", 1.6),
]


def _reaches_table(scenario: impedance.Scenario, horizon: float) -> float:
    """The first time [s] r_d is at or below the table (on a 1 ms grid)."""
    desired = scenario.build().desired
    for t in np.arange(0.0, horizon, 1e-3):
        if desired.evaluate(float(t)).p[2] <= TABLE_Z:
            return float(t)
    raise AssertionError("r_d never reaches the table")


@pytest.mark.parametrize("kind", ["classical", "force-tracking"])
@pytest.mark.parametrize(("name", "horizon"), CASES)
def test_the_baselines_hold_r_d_in_free_space(name, horizon, kind):
    overrides = {"controller.kind": kind, "simulation.horizon": horizon}
    scenario = impedance.load_scenario(name).with_overrides(overrides)
    result = shared_run(name, overrides)  # the classical impact is test_readability.py's too
    assert result.complete
    intervals = np.asarray(result.contact_intervals).reshape(-1, 2)
    assert len(intervals) >= 1
    first = intervals[0, 0]
    # it touches when r_d reaches the table (resting a few mm below r_d: a little early,
    # 0.01-0.05 s measured), not in a fall 0.1-0.15 s into the run
    reach = _reaches_table(scenario, horizon)
    assert reach - 0.1 < first < reach + 0.05
    free = (result.t >= TRANSIENT) & (result.t < first)
    assert np.count_nonzero(free) > 20  # over 0.1 s of free space after the transient
    assert not np.any(result.f[result.t < first])
    error = np.linalg.norm(result.e[free], axis=1)
    assert error.max() < HOLD
