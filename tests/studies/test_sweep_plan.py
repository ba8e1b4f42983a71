"""A sweep's runs: impedance.studies.sweeps.plan (plan_sweep, SweepPlan, run_id)."""

from __future__ import annotations

import math

import pytest

from impedance import ScenarioError
from impedance.scenario import load_scenario
from impedance.studies.sweeps import SEEDED_KEYS, plan_sweep, run_id
from impedance.studies.sweeps.runs import record_path


def test_plan_order_ids_and_what_the_seed_controls(base):
    plan = plan_sweep(base, {"disturbance.kind": ["none", "band_limited"]}, seeds=2)
    assert [(t.point["disturbance.kind"], t.seed) for t in plan.tasks] == [
        ("none", 0),
        ("none", 1),
        ("band_limited", 0),
        ("band_limited", 1),
    ]
    for task in plan.tasks:
        assert task.scenario["sensor"]["seed"] == task.seed
        expected = task.seed if task.point["disturbance.kind"] == "band_limited" else 0
        assert task.scenario["disturbance"]["seed"] == expected
        assert task.run_id == run_id(task.scenario)
    assert len({t.run_id for t in plan.tasks}) == 4
    again = plan_sweep(base, {"disturbance.kind": ["none", "band_limited"]}, seeds=2)
    assert [t.run_id for t in again.tasks] == [t.run_id for t in plan.tasks]
    # values are canonical: 1 and 1.0 are the same run, and the base scenario is in the id
    one = plan_sweep(base, {"mismatch.mass_scale": [1]}).tasks[0]
    assert one.point == {"mismatch.mass_scale": 1.0}
    assert one.run_id == plan_sweep(base, {"mismatch.mass_scale": [1.0]}).tasks[0].run_id
    longer = load_scenario("paper").with_overrides({"simulation.horizon": 0.6})
    assert plan_sweep(longer, {"mismatch.mass_scale": [1]}).tasks[0].run_id != one.run_id


def test_the_first_key_varies_slowest(base):
    plan = plan_sweep(base, {"mismatch.mass_scale": [1.0, 2.0], "gains.Q_a": [1.0, 2.0, 3.0]})
    assert [(t.point["mismatch.mass_scale"], t.point["gains.Q_a"]) for t in plan.tasks] == [
        (m, q) for m in (1.0, 2.0) for q in (1.0, 2.0, 3.0)
    ]
    assert all(t.seed is None for t in plan.tasks)
    assert plan.describe() == "6 runs (grid 2 x 3, no seeds)"


def test_seeds_alone_are_a_sweep(base):
    plan = plan_sweep(base, {}, seeds=3)
    assert [t.seed for t in plan.tasks] == [0, 1, 2]
    assert [t.point for t in plan.tasks] == [{}, {}, {}]
    assert plan.describe() == "3 runs (no grid, seeds 0-2)"
    assert SEEDED_KEYS == ("sensor.seed", "disturbance.seed")


def test_each_task_holds_its_full_scenario_and_source(base):
    plan = plan_sweep(base, {"gains.Q_a": [2.0]})
    (task,) = plan.tasks
    assert task.scenario == base.with_overrides({"gains.Q_a": 2.0}).data
    assert task.source == str(base.source)
    assert plan.scenario is base
    assert plan.grid == {"gains.Q_a": (2.0,)}
    assert plan.describe() == "1 run (grid 1, no seeds)"


def test_pending_skips_the_runs_with_a_record(base, tmp_path):
    plan = plan_sweep(base, {"gains.Q_a": [1.0, 2.0, 3.0]})
    assert plan.pending(tmp_path) == list(plan.tasks)
    done = record_path(tmp_path, plan.tasks[1].run_id)
    done.parent.mkdir(parents=True)
    done.write_text("{}")
    assert plan.pending(tmp_path) == [plan.tasks[0], plan.tasks[2]]


@pytest.mark.parametrize(
    ("grid", "seeds", "match"),
    [
        ({}, None, "nothing to sweep"),
        ({"gains.Q_a": []}, None, "has no values"),
        ({"gains.Q_a": "1.0"}, None, "has no values"),
        ({"gains.Qa": [1.0]}, None, r"unknown key 'gains.Qa'; did you mean 'gains.Q_a'\?"),
        ({"nonsense.key": [1.0]}, None, "unknown key 'nonsense.key'"),
        ({"sensor.noise_std": [0.0, -1.0]}, None, r"grid point sensor.noise_std=-1.0: "),
        ({"sensor.seed": [1, 2]}, 2, "do not also put sensor.seed"),
        ({"mismatch.mass_scale": [1, 1.0]}, None, "describe the same run"),
        ({"gains.Q_a": [1.0]}, 0, "seeds must be an integer >= 1"),
        ({"gains.Q_a": [1.0]}, True, "seeds must be an integer >= 1"),
        ([("gains.Q_a", [1.0])], None, "grid must be a dict"),
    ],
)
def test_bad_plans_fail_before_any_work(base, grid, seeds, match):
    with pytest.raises(ScenarioError, match=match):
        plan_sweep(base, grid, seeds)


@pytest.mark.parametrize("value", [math.nan, math.inf])
def test_a_non_finite_grid_value_is_a_scenario_error_naming_the_point(base, value):
    with pytest.raises(ScenarioError, match=r"mismatch\.mass_scale: must be finite") as info:
        plan_sweep(base, {"mismatch.mass_scale": [1.0, value]})
    assert str(info.value).startswith("grid point mismatch.mass_scale=")
