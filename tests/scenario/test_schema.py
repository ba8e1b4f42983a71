"""The scenario schema: impedance.scenario.schema (SCHEMA, validate): keys,
types, shapes, defaults and the tables only some controllers read."""

from __future__ import annotations

import copy
import re
import tomllib

import pytest

from impedance.errors import InvalidInputError, ScenarioError
from impedance.resources import scenario_dir
from impedance.scenario import SCHEMA, load_scenario
from impedance.scenario.schema import REQUIRED, Key, validate


def _paper_dict() -> dict:
    return tomllib.loads((scenario_dir() / "paper.toml").read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def paper_scenario():
    return load_scenario("paper")


def _keys(schema: dict, prefix: str = ""):
    for name, spec in schema.items():
        if isinstance(spec, dict):
            yield from _keys(spec, f"{prefix}{name}.")
        else:
            yield f"{prefix}{name}", spec


def test_every_key_is_documented():
    keys = dict(_keys(SCHEMA))
    assert len(keys) > 50
    for dotted, spec in keys.items():
        assert isinstance(spec, Key), dotted
        assert spec.doc.strip(), dotted
        assert callable(spec.check), dotted


def test_validate_fills_the_documented_defaults():
    """A file that leaves out a key with a default gets the default, a new dict."""
    data = _paper_dict()
    del data["simulation"]["rtol"], data["disturbance"], data["mismatch"]
    checked = validate(data)
    assert checked["simulation"]["rtol"] == SCHEMA["simulation"]["rtol"].default == 5e-8
    assert checked["disturbance"]["kind"] == "none"
    assert checked["mismatch"] == {"mass_scale": 1.0, "inertia_scale": 1.0, "payload": 0.0}
    assert "rtol" not in data["simulation"]  # the input is not modified
    # and nothing the caller holds is shared with the result
    checked["robot"]["gravity"][1] = 0.0
    assert SCHEMA["robot"]["gravity"].default[1] == -9.81


def test_a_missing_required_key_is_named_with_its_meaning():
    data = _paper_dict()
    del data["environment"]["stiffness"]
    with pytest.raises(ScenarioError, match=r"missing key 'environment\.stiffness' \(K_e"):
        validate(data)
    data = _paper_dict()
    del data["name"]
    assert SCHEMA["name"].default is REQUIRED
    with pytest.raises(ScenarioError, match="missing key 'name'"):
        validate(data)


@pytest.mark.parametrize(
    ("path", "typo", "hint"),
    [
        ((), "simulaton", "simulation"),
        (("simulation",), "horizn", "horizon"),
        (("gains",), "Qa", "Q_a"),
        (("environment", "rest"), "ofset", "offset"),
    ],
)
def test_unknown_key_in_dict_names_nearest(path, typo, hint):
    data = _paper_dict()
    node = data
    for part in path:
        node = node[part]
    node[typo] = 1.0
    dotted = ".".join([*path, typo])
    with pytest.raises(ScenarioError, match=re.escape(f"unknown key '{dotted}'")) as info:
        load_scenario(data)
    assert f"did you mean '{hint}'" in str(info.value)


def test_an_unknown_key_without_a_near_one_lists_the_valid_keys():
    data = _paper_dict()
    data["mismatch"]["zzzz"] = 1.0
    with pytest.raises(ScenarioError, match=r"unknown key 'mismatch\.zzzz'; valid keys: \["):
        validate(data)


@pytest.mark.parametrize(
    ("key", "value", "match"),
    [
        ("desired.offset", [0.0, 0.35, 0.0], r"desired\.offset: expected 2 numbers"),
        ("force.desired", [5.0], r"force\.desired: expected 2 numbers"),
        ("robot.gravity", [0.0, -9.81], r"robot\.gravity: expected 3 numbers"),
        ("simulation.horizon", "long", r"simulation\.horizon: expected a number"),
        ("simulation.horizon", -1.0, r"simulation\.horizon: must be finite"),
        ("simulation.mode", "sampeld", "did you mean 'sampled'"),
        ("simulation.method", "LSODAA", "did you mean 'LSODA'"),
        ("simulation.rtol", float("nan"), r"simulation\.rtol: must be finite"),
        ("desired.offset", [], r"desired\.offset: expected a list of numbers"),
        ("desired.omega", True, r"desired\.omega: expected a number"),
        ("initial.elbow", 0, r"initial\.elbow"),
        ("sensor.delay_samples", 1.5, r"sensor\.delay_samples: expected an integer"),
        ("robot.task_axes", "xy", r"robot\.task_axes: expected a list of axis names"),
        ("controller.kind", "pid", r"controller\.kind"),
        ("simulation", 3.0, r"'simulation' is a table"),
    ],
)
def test_wrong_values_are_rejected(paper_scenario, key, value, match):
    with pytest.raises(ScenarioError, match=match):
        paper_scenario.with_overrides({key: value})


def test_a_table_given_as_a_value_is_rejected():
    data = _paper_dict()
    data["simulation"] = 10.0
    with pytest.raises(ScenarioError, match=r"simulation: expected a table, got 10\.0"):
        validate(data)


def test_gains_take_a_scalar_a_diagonal_or_a_matrix(paper_scenario):
    for value in (2.0, [2.0, 3.0], [[2.0, 0.5], [0.5, 3.0]]):
        assert paper_scenario.with_overrides({"gains.Q_a": value})["gains.Q_a"] == value
    with pytest.raises(ScenarioError, match=r"gains\.Q_a\[1\]: expected a list of numbers"):
        paper_scenario.with_overrides({"gains.Q_a": [[2.0, 0.5], 3.0]})


def test_p0_is_optional(paper_scenario):
    """gains.P_0 (eq. 11) defaults to None: completed from P_1, P_2 when building."""
    assert paper_scenario["gains"].get("P_0") is None
    data = copy.deepcopy(paper_scenario.data)
    data["gains"]["P_0"] = None
    assert validate(data)["gains"]["P_0"] is None


def test_every_scenario_error_is_an_invalid_input_error():
    assert issubclass(ScenarioError, InvalidInputError)
