"""Simulate anything that describes a run: impedance.simulate
(impedance.scenario.run.simulate) against impedance.sim.run, which takes a
Problem only."""

from __future__ import annotations

import numpy as np
import pytest

import impedance
from impedance.errors import InvalidInputError, ScenarioError
from impedance.resources import scenario_dir
from impedance.scenario import load_scenario
from impedance.scenario import run as run_module

SHORT = {"simulation.horizon": 0.05}


@pytest.fixture(scope="module")
def short_scenario():
    return load_scenario("paper").with_overrides(SHORT)


@pytest.fixture(scope="module")
def reference(short_scenario):
    return impedance.sim.run(short_scenario.build())


def test_impedance_simulate_is_the_facade():
    assert impedance.simulate is run_module.simulate


def test_every_description_of_a_run_gives_the_same_run(short_scenario, reference, tmp_path):
    path = tmp_path / "short.toml"
    text = (scenario_dir() / "paper.toml").read_text(encoding="utf-8")
    assert "\nhorizon = 10.0" in text
    path.write_text(text.replace("\nhorizon = 10.0", "\nhorizon = 0.05"), encoding="utf-8")
    for thing in (short_scenario, short_scenario.build(), short_scenario.data, path, str(path)):
        result = impedance.simulate(thing)
        np.testing.assert_array_equal(result.q, reference.q, err_msg=type(thing).__name__)
        np.testing.assert_array_equal(result.tau, reference.tau, err_msg=type(thing).__name__)
        assert result.scenario["name"] == "paper"


def test_a_bundled_name_runs_the_bundled_scenario(monkeypatch):
    """By name: load_scenario("paper") then build; the run itself is stubbed
    (the full 10 s is not needed to see what was asked)."""
    seen = []
    monkeypatch.setattr(run_module, "run", lambda problem, check_path: seen.append(problem))
    impedance.simulate("paper_disturbed")
    assert seen[0].scenario["name"] == "paper_disturbed"
    assert seen[0].options.horizon == 10.0


@pytest.mark.parametrize("check_path", [True, False])
def test_check_path_is_passed_on(short_scenario, monkeypatch, check_path):
    seen = []
    monkeypatch.setattr(run_module, "run", lambda problem, check_path: seen.append(check_path))
    impedance.simulate(short_scenario, check_path=check_path)
    assert seen == [check_path]


@pytest.mark.parametrize("thing", [3, None, 2.5, ["paper"]], ids=["int", "none", "float", "list"])
def test_anything_else_is_refused_naming_what_is_accepted(thing):
    with pytest.raises(InvalidInputError) as info:
        impedance.simulate(thing)
    assert "expected a Problem, a Scenario, a scenario name, a TOML path or a dict" in str(
        info.value
    )
    assert type(thing).__name__ in str(info.value)


def test_a_bad_name_is_a_scenario_error():
    with pytest.raises(ScenarioError, match="did you mean 'paper'"):
        impedance.simulate("papr")
