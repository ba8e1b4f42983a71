"""The surface-following scenarios: panda_sphere_wipe and ur5_cylinder_polish
load, run and complete; on the sphere the tool axis stays within a measured
bound of -n in steady contact and returns to the nominal orientation out of
contact; the option is refused, naming its key, where it cannot apply."""

from __future__ import annotations

import math

import numpy as np
import pytest

from impedance import load_scenario, simulate
from impedance.errors import ScenarioError
from impedance.results.saturation import saturation_of
from tests.support.shared_runs import shared_run


def _angles(result, axis_name: str) -> np.ndarray:
    """The angle [deg] between a recorded tool axis and -n at every sample."""
    normal = result.contact_frame().normal
    axis = result.diagnostics[axis_name]
    return np.degrees(np.arccos(np.clip(-np.einsum("ij,ij->i", axis, normal), -1.0, 1.0)))


@pytest.fixture(scope="module")
def sphere_run():
    """The adaptive sphere wipe over its approach and first lap (4.5 s)."""
    return simulate(load_scenario("panda_sphere_wipe").with_overrides({"simulation.horizon": 4.5}))


@pytest.mark.slow  # a 4.5 s Panda run on the sphere (about 4 s)
def test_the_tool_follows_the_sphere_in_steady_contact(sphere_run):
    """Steady contact, from 0.5 s after the touch: the tool axis within 23 deg of
    -n (measured 7.65-21.28 deg, rms 15.9: the lag of the orientation impedance
    and the normal's filter, (D_R/K_R + tau) omega_n = 0.23 s, behind a normal
    turning at 1.07 rad/s, and the spin-up's turn). Its target, once the
    circling cruises (2.5 s on), within 7.5 deg (measured 0.01-6.50: the
    filter's lag tau omega_n = 1.8 deg, the friction the removal leaves at v_s
    = 0.03 m/s, and the 1 cm offset's normal speed; 0.02-4.55 unfiltered); in
    the spin-up the velocity turns from normal to tangent and the target errs
    by up to 15 deg (the gate removes friction only from a tangent velocity).
    Without following the tool stays vertical: 30 deg from -n at the 30 deg
    polar angle."""
    run = sphere_run
    assert run.complete
    assert len(run.contact_intervals) == 1
    steady = (run.t > run.contact_intervals[0, 0] + 0.5) & run.contact_state
    assert np.count_nonzero(steady) > 400
    assert np.max(_angles(run, "tool_axis")[steady]) < 23.0
    cruise = (run.t > 2.5) & run.contact_state
    assert np.max(_angles(run, "tool_axis_d")[cruise]) < 7.5
    metrics = run.metrics().contact
    assert metrics.tool_misalignment_rms < 17.0  # measured 15.5 deg (14.7 unfiltered)
    assert metrics.path_error_max < 0.011  # measured 8.3 mm


@pytest.mark.slow
def test_out_of_contact_the_target_is_the_nominal_one(sphere_run):
    """Before the touch the target's tool axis is the nominal one, straight down."""
    run = sphere_run
    before = run.t < run.contact_intervals[0, 0]
    assert np.allclose(run.diagnostics["tool_axis_d"][before], [0.0, 0.0, -1.0], atol=1e-15)


@pytest.mark.slow  # the whole UR5 run (about 2 s; shared with the effort limits' test)
def test_after_the_lift_off_the_target_returns_to_the_nominal_with_tau():
    """The cylinder's lift-off (7.591 s): the normal's filter (tau = 0.03 s)
    decays, and the target's tool axis returns to the nominal one (straight
    down) monotonically: 19 deg off at the first sample out of contact, still
    0.5-5 deg one tau after the last contact (measured 1.99 deg) and within
    1e-6 rad of it from 10 tau on (measured: nominal to round-off); unfiltered
    it is exactly nominal once f = 0."""
    run = shared_run("ur5_cylinder_polish", {"controller.kind": "adaptive"})  # the whole 10 s
    tau = run.scenario["orientation"]["normal_time_constant"]
    assert tau == 0.03
    end = run.contact_intervals[-1, 1]
    after = run.t > end
    axis = run.diagnostics["tool_axis_d"][after]
    angle = np.arccos(np.clip(-axis[:, 2], -1.0, 1.0))  # from straight down
    t = run.t[after] - end
    assert np.all(np.diff(angle[t < 10 * tau]) <= 0.0)
    one = angle[np.argmin(np.abs(t - tau))]
    assert 0.5 < np.degrees(one) < 5.0
    assert np.max(angle[t >= 10 * tau]) < 1e-6
    assert np.all(np.linalg.norm(run.f[after], axis=1) == 0.0)


@pytest.mark.slow
def test_without_following_the_tool_stays_vertical():
    run = simulate(
        load_scenario("panda_sphere_wipe").with_overrides(
            {"simulation.horizon": 2.5, "orientation.follow_surface": False}
        )
    )
    assert "tool_axis" not in run.diagnostics
    assert math.isnan(run.metrics().contact.tool_misalignment_rms)


@pytest.mark.slow  # a 2.5 s run per scenario and controller (about 1-2 s each)
@pytest.mark.parametrize("name", ["panda_sphere_wipe", "ur5_cylinder_polish"])
@pytest.mark.parametrize("kind", ["adaptive", "classical", "force-tracking"])
def test_the_scenarios_run_and_complete(name, kind):
    """2.5 s of each baseline's run; the adaptive law's whole run (the one the
    effort limits' test checks)."""
    if kind == "adaptive":
        run = shared_run(name, {"controller.kind": kind})
    else:
        run = simulate(
            load_scenario(name).with_overrides({"simulation.horizon": 2.5, "controller.kind": kind})
        )
    assert run.complete
    assert len(run.contact_intervals) >= 1
    assert "tool_axis" in run.diagnostics


def test_following_on_a_position_task_is_refused_naming_the_key():
    scenario = load_scenario("approach_press_slide")
    with pytest.raises(ScenarioError, match=r"orientation\.follow_surface"):
        scenario.with_overrides({"orientation.follow_surface": True}).problem()


@pytest.mark.parametrize("value", [0.0, -2.0, float("nan")])
def test_a_bad_force_scale_is_refused_naming_the_key(value):
    with pytest.raises(ScenarioError, match=r"orientation\.force_scale"):
        load_scenario("panda_sphere_wipe").with_overrides({"orientation.force_scale": value})


def test_a_circle_missing_a_key_is_refused_naming_it():
    data = load_scenario("panda_sphere_wipe").data
    desired = {k: v for k, v in data["desired"].items() if k != "start_direction"}
    with pytest.raises(ScenarioError, match=r"desired\.'?start_direction"):
        load_scenario({**data, "desired": desired}).problem()


@pytest.mark.slow  # a 3 s UR5 run in each mode (about 3 s)
def test_the_continuous_and_sampled_modes_follow_alike(tmp_path):
    """The two modes evaluate the same law, the normal's filter integrated with
    the plant (continuous) or by forward Euler at 1 kHz (sampled): on the
    cylinder, after the touch settles (2-3 s), the sampled mode's (zero-order
    hold) tool axis and target are within 0.3 deg of the continuous mode's
    (measured 0.049 and 0.097 deg; the hold's own difference, 0.005 mm in the
    tool's position), its filter state z within 0.2 N of theirs (measured
    0.070 N of 39 N: O(dt), Euler's and the hold's), and a saved run reloads
    with its axes, its 30 states and the same misalignment."""
    scenario = load_scenario("ur5_cylinder_polish").with_overrides({"simulation.horizon": 3.0})
    continuous = simulate(scenario)
    sampled = simulate(scenario.with_overrides({"simulation.mode": "sampled"}))
    late = continuous.t > 2.0
    for name in ("tool_axis", "tool_axis_d"):
        a, b = continuous.diagnostics[name], sampled.diagnostics[name]
        angle = np.degrees(np.arccos(np.clip(np.einsum("ij,ij->i", a, b), -1.0, 1.0)))
        assert np.max(angle[late]) < 0.3
    assert continuous.controller_state.shape[1] == sampled.controller_state.shape[1] == 27 + 3
    z_c, z_s = continuous.controller_state[late, -3:], sampled.controller_state[late, -3:]
    assert np.max(np.abs(z_c - z_s)) < 0.2
    loaded = type(sampled).load(sampled.save(tmp_path / "run"))
    np.testing.assert_array_equal(loaded.controller_state, sampled.controller_state)
    np.testing.assert_array_equal(loaded.diagnostics["tool_axis"], sampled.diagnostics["tool_axis"])
    assert (
        loaded.metrics().contact.tool_misalignment_rms
        == sampled.metrics().contact.tool_misalignment_rms
    )


# Measured peak |tau_commanded| / effort limit over the run (the worst joint;
# docs/contact.md, "The curved-surface scenarios"): the first versions of the
# scenarios asked 1.45-2.12 times a limit. The adaptive law's runs ask the most
# of each scenario (0.77 and 0.33, with the normal's filter; 0.80 and 0.35
# without); the baselines' are
# in the saturation table (benchmarks/saturation_peaks.json, checked against
# docs/real-arms.md by tests/results/test_saturation_table.py).
_PEAKS = {
    ("panda_sphere_wipe", "adaptive"): 0.77,
    ("ur5_cylinder_polish", "adaptive"): 0.33,
}


@pytest.mark.slow  # a whole run per scenario (about 2-4 s each)
@pytest.mark.parametrize(("name", "kind"), list(_PEAKS))
def test_the_scenarios_stay_within_the_effort_limits(name, kind):
    """The whole run, as shipped (actuators at the URDF's limits): nothing
    saturates and the peak ratio is within 10 % of its measurement (plus 0.02)
    and below 0.9 — the margin the scenarios' parameters were chosen for (a
    stiffer orientation impedance, K_R = 144, already brings the adaptive
    sphere wipe to 0.94)."""
    run = shared_run(name, {"controller.kind": kind})
    record = saturation_of(run)
    assert run.complete
    assert record is not None
    assert not record.saturated
    peak = max(p for p in record.peak if p is not None)
    assert peak < 0.9
    assert peak == pytest.approx(_PEAKS[name, kind], rel=0.1, abs=0.02)
