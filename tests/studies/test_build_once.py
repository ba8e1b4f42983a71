"""A scenario's Problem is built once from loading to result: for one run
(``simulate``), each run of a comparison and each run of a sweep (in this
process). Counted by wrapping :class:`Problem`'s construction."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from impedance.scenario import Scenario, load_scenario, simulate
from impedance.sim.problem import Problem
from impedance.studies.comparison import compare
from impedance.studies.sweeps import plan_sweep, sweep
from impedance.studies.sweeps.runs import execute

SHORT = {"simulation.horizon": 0.05, "simulation.sample_period": 0.01}


@pytest.fixture
def built(monkeypatch) -> list[Problem]:
    """Every Problem constructed while the test runs, in order."""
    made: list[Problem] = []
    original = Problem.__post_init__

    def counted(self: Problem) -> None:
        original(self)
        made.append(self)

    monkeypatch.setattr(Problem, "__post_init__", counted)
    return made


def test_a_run_builds_its_problem_once(built):
    scenario = load_scenario({**load_scenario("paper").data, "simulation": {"horizon": 0.05}})
    assert len(built) == 2  # the paper scenario, then the dict made from it
    simulate(scenario)
    assert len(built) == 2  # simulate ran the Problem the scenario validated
    assert scenario.problem is built[-1]
    short = scenario.with_overrides({"simulation.horizon": 0.02})
    assert len(built) == 3  # an override builds its own, once
    simulate(short)
    assert len(built) == 3


def test_a_scenario_made_from_its_data_builds_on_first_use_and_keeps_it(built):
    base = load_scenario("paper").with_overrides(SHORT)
    count = len(built)
    direct = Scenario(base.data, base.source)
    assert len(built) == count
    assert direct.problem is direct.problem
    assert len(built) == count + 1
    fresh = direct.build()  # build() still makes a new one
    assert fresh is not direct.problem
    assert len(built) == count + 2


def test_a_pickled_scenario_is_its_data():
    base = load_scenario("paper").with_overrides(SHORT)
    copy = pickle.loads(pickle.dumps(base))
    assert copy.data == base.data
    assert copy.source == base.source
    assert "_problem" not in copy.__dict__  # rebuilt where it is used


def test_running_the_kept_problem_twice_gives_the_same_run():
    """The kept Problem is not changed by a run (case 1 of the tolerance rule:
    the same arithmetic in one process, bit for bit), continuous and sampled."""
    base = load_scenario("paper").with_overrides(SHORT)
    sampled = base.with_overrides({"simulation.mode": "sampled", "sensor.noise_std": 0.01})
    for scenario in (base, sampled):
        first, second = simulate(scenario), simulate(scenario)
        np.testing.assert_array_equal(first.q, second.q)
        np.testing.assert_array_equal(first.f, second.f)


def test_a_comparison_builds_each_run_once(built):
    base = load_scenario("paper").with_overrides(SHORT)
    count = len(built)
    comparison = compare(base, ["adaptive", "classical"], formats=())
    assert set(comparison.results) == {"adaptive", "classical"}
    assert len(built) - count == 2  # one per controller


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_a_sweep_builds_each_run_once(built, tmp_path):
    base = load_scenario("paper").with_overrides(SHORT)
    count = len(built)
    result = sweep(base, {"gains.Q_a": [1.0, 2.0]}, tmp_path / "out", formats=())
    assert [row["complete"] for row in result.rows] == [True, True]
    assert len(built) - count == 2  # planned (validated) once each, and run from that


def test_a_task_sent_to_a_worker_is_built_there_once(built):
    """A worker process gets the task pickled: the scenario's data, whose
    Problem the worker builds once (not validated a second time)."""
    plan = plan_sweep(load_scenario("paper").with_overrides(SHORT), {"gains.Q_a": [1.0]})
    sent = pickle.loads(pickle.dumps(plan.tasks[0]))
    assert sent == plan.tasks[0]
    assert sent.prepared is not None
    count = len(built)
    assert execute(sent).row["complete"]
    assert len(built) - count == 1
