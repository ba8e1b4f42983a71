"""The Panda on a unilateral surface, end to end (sims/panda_approach_press_slide.toml,
sims/panda_stiff_wall_impact.toml): contact made and lost on a spatial, redundant arm
with a pose task, friction while sliding, and the impact on a stiff table.

Measured (this machine, LSODA at the scenarios' tolerances) and bounded here with room
for the solver and the machine: approaching, pressing and sliding, the adaptive law's
tool touches the table at t = 1.374 s (the septic move reaches the surface there), is in
contact once until 7.89 s (while r_d leaves), presses 20.9-21.3 mm with 104-106 N at
rest and slides with f_n 100-103 N and |f_t| / f_n 0.263-0.300 (mu = 0.3 with the
regularising speed), tracking r_d within 0.89 mm over 5-10 s; its joints keep 0.57 rad
from their limits. On the stiff table the adaptive law touches at 0.460 s and never
loses contact (f_n settles at 50 N, the 1 mm at 50 000 N/m), where classical impedance,
which arrives 4 mm ahead of r_d (its free-space rest f_d / K_m with K_m = 2500 N/m),
bounces once (with the former K_m = 100 N/m it fell 10 cm onto the table at 0.11 s and
bounced 4 times).
"""

from __future__ import annotations

import numpy as np
import pytest

import impedance
from impedance import RobotModel

TABLE_Z = 0.25  # [m], both scenarios

pytestmark = pytest.mark.slow  # the Panda's contact runs


@pytest.fixture(scope="module")
def slide():
    return impedance.simulate("panda_approach_press_slide")


@pytest.fixture(scope="module")
def stiff():
    scenario = impedance.load_scenario("panda_stiff_wall_impact").with_overrides(
        {"simulation.horizon": 1.5}
    )
    return {
        kind: impedance.simulate(scenario.with_overrides({"controller.kind": kind}))
        for kind in ("adaptive", "classical")
    }


def test_the_panda_touches_the_table_once_and_leaves_it(slide):
    assert slide.complete
    intervals = np.asarray(slide.contact_intervals)
    assert intervals.shape == (1, 2)
    start, end = intervals[0]
    assert start == pytest.approx(1.374, abs=5e-3)  # the approach reaches z = 0.25 m here
    assert 7.5 < end < 8.5  # lifted off during the leave move
    # out of contact, no force; at the end the tool is back 5 cm above the table
    outside = (slide.t < start - 1e-3) | (slide.t > end + 1e-3)
    assert not np.any(slide.f[outside])
    assert slide.r[-1, 2] == pytest.approx(TABLE_Z + 0.05, abs=1e-3)


def test_the_panda_presses_and_slides_against_friction(slide):
    press = (slide.t > 2.5) & (slide.t < 3.0)
    depth = TABLE_Z - slide.r[press, 2]
    assert depth.min() > 0.019  # 2 cm into the table (20.9-21.3 mm measured)
    assert depth.max() < 0.023
    sliding = (slide.t > 3.5) & (slide.t < 6.5)
    f_n = slide.f[sliding, 2]
    f_t = slide.f[sliding, :2]
    assert f_n.min() > 95.0  # 100-103 N measured: 5000 N/m over about 2 cm
    ratio = np.linalg.norm(f_t, axis=1) / f_n
    assert ratio.max() <= 0.3 + 1e-9  # never above mu f_n
    assert ratio.min() > 0.25  # sliding at speeds well above v_eps = 5 mm/s: near mu
    # friction opposes the tool's tangential velocity at every sample
    assert np.all(np.sum(f_t * slide.dr[sliding, :2], axis=1) <= 0.0)


def test_the_adaptive_panda_tracks_on_and_off_the_table(slide):
    late = slide.t >= 5.0
    assert np.linalg.norm(slide.e[late], axis=1).max() < 1.5e-3  # 0.89 mm measured
    robot = RobotModel.from_spec(slide.robot)
    margin = np.minimum(slide.q - robot.lower_limits, robot.upper_limits - slide.q)
    assert margin.min() > 0.3  # [rad], 0.57 measured


def test_the_stiff_table_bounces_the_classical_panda_not_the_adaptive_one(stiff):
    adaptive, classical = stiff["adaptive"], stiff["classical"]
    assert adaptive.complete
    assert classical.complete
    a, c = adaptive.metrics().contact, classical.metrics().contact
    assert a.first_contact == pytest.approx(0.460, abs=5e-3)
    assert a.contact_losses == 0
    assert a.steady_contact_force == pytest.approx(50.0, rel=0.02)
    # it holds f_d / K_m = 4 mm below r_d in free space (K_m = 2500 N/m), so it touches
    # 26 ms before r_d does (0.435 s), at the approach speed, and bounces once
    assert c.first_contact == pytest.approx(0.435, abs=5e-3)
    assert c.contact_losses >= 1  # 1 measured (0.455-0.458 s)
