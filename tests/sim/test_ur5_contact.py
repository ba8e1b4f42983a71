"""The UR5 on a unilateral table, end to end (sims/ur5_approach_press_slide.toml):
approach, touch, press, slide against friction and leave on a non-redundant arm
(m = n = 6) with a pose task, under the three controllers.

Measured (this machine, LSODA at the scenario's tolerances; `impedance compare
ur5_approach_press_slide`): the adaptive law touches at 1.366 s, lifts off at 7.890 s,
presses 21.1-21.5 mm (f_n 100.7-103.8 N while sliding, |f_t| / f_n 0.264-0.300) and
tracks r_d within 0.51 mm over 5-10 s. Classical impedance (K_m = 2500 N/m) touches at
1.349 s, settles between r_d and f_d (8.33 mm, 41.7 N) and lifts off at 7.905 s, resting
5.1 mm below r_d at the end (f_d / K_m = 4 mm and the unmodelled payload's sag).
Force tracking touches at 1.392 s and holds f_n at f_d = 10 N (9.996-10.002 N while
sliding) to the end: its normal axis is force-controlled and does not follow r_d off
the table.
"""

from __future__ import annotations

import numpy as np
import pytest

import impedance
from impedance import RobotModel

TABLE_Z = 0.25  # [m]
MU = 0.3  # the table's Coulomb coefficient
F_D = 10.0  # [N], the scenario's f_d along the normal +z

pytestmark = pytest.mark.slow  # three 10 s runs of the UR5


@pytest.fixture(scope="module")
def runs():
    scenario = impedance.load_scenario("ur5_approach_press_slide")
    return {
        kind: impedance.simulate(scenario.with_overrides({"controller.kind": kind}))
        for kind in ("adaptive", "classical", "force-tracking")
    }


def test_the_ur5_completes_under_every_controller_and_touches_once(runs):
    for kind, result in runs.items():
        assert result.complete, kind
        intervals = np.asarray(result.contact_intervals).reshape(-1, 2)
        assert intervals.shape == (1, 2), kind  # one touch, no bounce
        start, end = intervals[0]
        assert 1.3 < start < 1.42, kind  # the approach reaches z = 0.25 m at 1.404 s
        outside = (result.t < start - 1e-3) | (result.t > end + 1e-3)
        assert not np.any(result.f[outside]), kind


@pytest.mark.parametrize("kind", ["adaptive", "classical"])
def test_the_ur5_leaves_the_table_with_r_d(runs, kind):
    result = runs[kind]
    (_, end), *_ = np.asarray(result.contact_intervals).reshape(-1, 2)
    assert 7.5 < end < 8.5  # lifted off during the leave move (7.89 and 7.90 s measured)
    assert np.all(result.f[result.t > end + 1e-3] == 0.0)
    # back above the table at the end: r_d is 5 cm above it, the classical law 4 mm lower
    assert result.r[-1, 2] > TABLE_Z + 0.04
    assert np.linalg.norm(result.e[-1]) < 6e-3  # 0.02 (adaptive) and 5.1 mm measured


def test_the_force_tracking_ur5_holds_f_d_on_the_table(runs):
    """Its normal axis tracks the force, not r_d: it stays on the table when r_d leaves.
    The leave move disturbs the force (D_m acts on the normal velocity error too:
    2.7-16.5 N over 7.5-8.5 s measured), which settles back to f_d."""
    result = runs["force-tracking"]
    (_, end), *_ = np.asarray(result.contact_intervals).reshape(-1, 2)
    assert end == pytest.approx(result.t[-1])
    steady = ((result.t > 3.0) & (result.t < 7.5)) | (result.t > 9.5)  # 9.996-10.002 N
    np.testing.assert_allclose(result.f[steady, 2], F_D, rtol=0.0, atol=0.01 * F_D)
    assert TABLE_Z - result.r[-1, 2] == pytest.approx(F_D / 5000.0, rel=0.05)  # 2 mm at K_e


def test_the_ur5_slides_against_friction(runs):
    for kind, result in runs.items():
        sliding = (result.t > 3.5) & (result.t < 6.5)
        f_n, f_t = result.f[sliding, 2], result.f[sliding, :2]
        assert f_n.min() > 0.9 * F_D, kind
        ratio = np.linalg.norm(f_t, axis=1) / f_n
        assert ratio.max() <= MU + 1e-9, kind  # never above mu f_n
        assert ratio.max() > 0.95 * MU, kind  # at full slide speed: near mu
        # friction opposes the tool's tangential velocity at every sample
        assert np.all(np.sum(f_t * result.dr[sliding, :2], axis=1) <= 0.0), kind


def test_the_adaptive_ur5_tracks_on_and_off_the_table(runs):
    result = runs["adaptive"]
    press = (result.t > 2.5) & (result.t < 3.0)
    depth = TABLE_Z - result.r[press, 2]
    assert depth.min() > 0.019  # 2 cm into the table (21.1-21.5 mm measured)
    assert depth.max() < 0.023
    late = result.t >= 5.0
    assert np.linalg.norm(result.e[late], axis=1).max() < 1.0e-3  # 0.51 mm measured
    robot = RobotModel.from_spec(result.robot)
    margin = np.minimum(result.q - robot.lower_limits, robot.upper_limits - result.q)
    assert margin.min() > 0.3  # [rad] from the joint limits
