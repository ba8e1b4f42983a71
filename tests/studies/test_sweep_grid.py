"""A sweep's grid from the command line: impedance.studies.sweeps.grid.parse_grid."""

from __future__ import annotations

import pytest

from impedance import ScenarioError
from impedance.studies.sweeps import parse_grid


def test_parse_grid_splits_at_top_level_commas_and_parses_like_set():
    grid = parse_grid(
        [
            "mismatch.mass_scale=0.5, 1,2",
            "sensor.bias=[0, 0],[1.5, -1]",
            'disturbance.kind=none,"band_limited"',
        ]
    )
    assert grid == {
        "mismatch.mass_scale": [0.5, 1, 2],
        "sensor.bias": [[0, 0], [1.5, -1]],
        "disturbance.kind": ["none", "band_limited"],
    }


def test_commas_inside_quotes_and_tables_do_not_split():
    grid = parse_grid(['description="a, b",c', "gains.Q_a=[[1, 0], [0, 1]],2"])
    assert grid == {"description": ["a, b", "c"], "gains.Q_a": [[[1, 0], [0, 1]], 2]}


def test_one_value_and_an_empty_list():
    assert parse_grid(["gains.Q_a=1.5"]) == {"gains.Q_a": [1.5]}
    assert parse_grid([]) == {}


@pytest.mark.parametrize(
    ("items", "match"),
    [
        (["gains.Q_a"], "expects key=v1,v2"),
        (["=1,2"], "expects key=v1,v2"),
        (["gains.Q_a="], "has no values"),
        (["gains.Q_a=1,,2"], "empty value"),
        (["gains.Q_a=1", "gains.Q_a=2"], "given twice"),
    ],
)
def test_bad_grid_text(items, match):
    with pytest.raises(ScenarioError, match=match):
        parse_grid(items)


@pytest.mark.parametrize("value", ["nan", "inf", "-inf", "+inf"])
def test_non_finite_values_are_refused_naming_the_key(value):
    with pytest.raises(ScenarioError, match="values must be finite numbers") as info:
        parse_grid([f"mismatch.mass_scale=1.0,{value}"])
    assert "--grid mismatch.mass_scale" in str(info.value)
    assert value.lstrip("+-") in str(info.value)


def test_a_non_finite_value_in_the_second_key_names_that_key():
    with pytest.raises(ScenarioError, match=r"--grid gains\.Q_a: values must be finite"):
        parse_grid(["mismatch.mass_scale=1.0,2.0", "gains.Q_a=nan"])


@pytest.mark.parametrize("value", ["[nan, 0]", "[0, inf]", "[[1, 0], [0, nan]]"])
def test_non_finite_numbers_inside_a_value_are_refused_naming_the_key(value):
    with pytest.raises(ScenarioError, match=r"--grid sensor\.bias: values must be finite"):
        parse_grid([f"sensor.bias=[0, 0],{value}"])
