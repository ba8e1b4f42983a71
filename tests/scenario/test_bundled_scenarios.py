"""Every bundled scenario writes every parameter it uses (nothing left to a
default), and each loads and builds."""

from __future__ import annotations

import tomllib

import pytest

from impedance.resources import scenario_dir
from impedance.scenario import list_scenarios, load_scenario
from tests.support.scenario_keys import missing_keys, schema_keys, unused_keys

BUNDLED = sorted(list_scenarios())


@pytest.mark.parametrize("name", BUNDLED)
def test_every_parameter_is_explicit(name):
    """A scenario file is the record of a run: every key the run reads is in it
    (tests/scenario_keys.py says which keys belong to variants it does not use)."""
    data = tomllib.loads((scenario_dir() / f"{name}.toml").read_text(encoding="utf-8"))
    problem = load_scenario(name).build()
    assert missing_keys(data, problem.plant.nq, problem.controller.model.task_rows) == []


def test_the_rule_can_fail():
    """A key removed from a file is reported; a key of an unused variant is not."""
    data = tomllib.loads((scenario_dir() / "paper.toml").read_text(encoding="utf-8"))
    del data["gains"]["Q_c"]
    assert missing_keys(data, 2, 2) == ["gains.Q_c"]
    unused = unused_keys(data, 2, 2)
    assert "environment.normal" in unused  # the paper's spring has no plane
    assert "posture.stiffness" in unused  # a square task has no null space
    assert "environment.stiffness" not in unused
    assert set(unused) < set(schema_keys())
