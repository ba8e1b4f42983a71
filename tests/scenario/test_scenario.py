"""Scenarios: impedance.scenario.scenario (load_scenario, Scenario, overrides,
list_scenarios, parse_value)."""

from __future__ import annotations

import copy
import dataclasses
import re
from pathlib import Path

import numpy as np
import pytest

import impedance
from impedance.errors import InvalidInputError, ScenarioError
from impedance.resources import PAPER_URDF, scenario_dir, urdf_dir
from impedance.scenario import Scenario, list_scenarios, load_scenario, parse_value

PAPER_TOML = scenario_dir() / "paper.toml"


def _paper_toml_text() -> str:
    return PAPER_TOML.read_text(encoding="utf-8")


@pytest.fixture(scope="module")
def paper_scenario() -> Scenario:
    return load_scenario("paper")


# ------------------------------------------------------------ loading


def test_a_name_a_path_and_a_dict_give_the_same_scenario(paper_scenario):
    by_path = load_scenario(PAPER_TOML)
    by_text = load_scenario(str(PAPER_TOML))
    by_dict = load_scenario(paper_scenario.data)
    assert by_path.data == by_text.data == by_dict.data == paper_scenario.data
    assert paper_scenario.source == PAPER_TOML.resolve()
    assert by_dict.source is None
    assert paper_scenario.name == "paper"


def test_list_scenarios_lists_the_bundled_files():
    bundled = list_scenarios()
    assert {"paper", "paper_as_printed", "paper_disturbed", "compare_normal_force"} <= set(bundled)
    assert list(bundled) == sorted(bundled)
    for name, path in bundled.items():
        assert path.suffix == ".toml"
        assert load_scenario(name).name == name  # each file's name is its stem


def test_unknown_key_in_toml_file_names_nearest(tmp_path):
    text = _paper_toml_text()
    assert "\nhorizon = 10.0" in text
    path = tmp_path / "typo.toml"
    path.write_text(text.replace("\nhorizon = 10.0", "\nhorizn = 10.0"), encoding="utf-8")
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    message = str(info.value)
    assert str(path) in message
    assert "simulation.horizn" in message
    assert "did you mean 'horizon'" in message


def test_bad_toml_syntax(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text(_paper_toml_text() + "\n[gains\n", encoding="utf-8")
    with pytest.raises(ScenarioError, match="not valid TOML"):
        load_scenario(path)


def test_unknown_bundled_scenario_names_nearest():
    with pytest.raises(ScenarioError, match="did you mean 'paper'") as info:
        load_scenario("papr")
    assert "available: " in str(info.value)


def test_a_missing_file_is_named(tmp_path):
    path = tmp_path / "nowhere.toml"
    with pytest.raises(ScenarioError, match=re.escape(f"scenario file not found: {path}")):
        load_scenario(path)


def test_a_folder_is_not_a_scenario_file(tmp_path):
    with pytest.raises(ScenarioError, match="is a folder; a scenario is a TOML file"):
        load_scenario(tmp_path)


def test_a_binary_file_is_not_a_text_toml_file(tmp_path):
    """A result.npz (a zip archive) given as a scenario: ScenarioError saying it is
    not a text (UTF-8) file and what a scenario is, not a UnicodeDecodeError."""
    result = impedance.simulate(load_scenario("paper").with_overrides({"simulation.horizon": 0.05}))
    folder = result.save(tmp_path / "run")
    npz = folder / "result.npz"
    assert npz.read_bytes()[:2] == b"PK"  # really the binary archive
    with pytest.raises(ScenarioError) as info:
        load_scenario(npz)
    message = str(info.value)
    assert str(npz) in message
    assert "not a text file" in message
    assert "TOML" in message
    assert info.value.__cause__ is None
    assert info.value.__suppress_context__


def test_a_latin1_file_is_not_a_text_toml_file(tmp_path):
    path = tmp_path / "latin1.toml"
    path.write_bytes(_paper_toml_text().replace("Huang", "Hu\u00e4ng").encode("latin-1"))
    with pytest.raises(ScenarioError, match="not a text file"):
        load_scenario(path)


@pytest.mark.parametrize("thing", [3, None, 2.5, ["paper"], b"paper"])
def test_a_non_path_object_is_refused(thing):
    with pytest.raises(ScenarioError, match="expected a scenario name, a TOML file path or a dict"):
        load_scenario(thing)


def test_an_unreadable_file_is_named(tmp_path, monkeypatch):
    path = tmp_path / "locked.toml"
    path.write_text(_paper_toml_text(), encoding="utf-8")

    def refuse(self, *args, **kwargs):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(Path, "read_text", refuse)
    with pytest.raises(ScenarioError, match=r"cannot read the scenario file .*Permission denied"):
        load_scenario(path)


def test_a_relative_urdf_resolves_against_the_scenario_file(tmp_path, monkeypatch):
    """robot.urdf: a bundled name, else a path relative to the scenario's file
    (not to the working directory)."""
    folder = tmp_path / "robots"
    folder.mkdir()
    (folder / "arm.urdf").write_text((urdf_dir() / PAPER_URDF).read_text(), encoding="utf-8")
    text = _paper_toml_text()
    assert f'urdf = "{PAPER_URDF}"' in text
    path = tmp_path / "custom.toml"
    path.write_text(text.replace(f'urdf = "{PAPER_URDF}"', 'urdf = "robots/arm.urdf"'))
    monkeypatch.chdir(folder)  # a path relative to the working directory would miss
    scenario = load_scenario(path)
    assert scenario.urdf_path() == (folder / "arm.urdf").resolve()
    assert scenario.build().plant.nq == 2
    assert load_scenario(PAPER_TOML).urdf_path() == urdf_dir() / PAPER_URDF
    # from a dict (no file) the relative path is not found
    with pytest.raises(ScenarioError, match=r"arm\.urdf"):
        load_scenario(scenario.data)


# ------------------------------------------------------------ overrides


@pytest.mark.parametrize(
    ("key", "hint"),
    [
        ("simulation.horizn", "simulation.horizon"),
        ("gains.Qa", "gains.Q_a"),
        ("gain.Q_a", "gains"),
    ],
)
def test_unknown_key_in_overrides_names_nearest(paper_scenario, key, hint):
    with pytest.raises(ScenarioError, match=re.escape(f"unknown key '{key}'")) as info:
        paper_scenario.with_overrides({key: 2.0})
    assert f"did you mean '{hint}'" in str(info.value)


def test_overrides_make_a_new_validated_scenario(paper_scenario):
    changed = paper_scenario.with_overrides({"gains.Q_a": 2, "simulation.horizon": 1.0})
    assert changed["gains.Q_a"] == 2.0
    assert isinstance(changed["gains.Q_a"], float)  # validated, not stored as given
    assert changed["simulation.horizon"] == 1.0
    assert paper_scenario["gains.Q_a"] == 1.5  # the original is unchanged
    assert changed.source == paper_scenario.source
    assert changed.data["gains"] is not paper_scenario.data["gains"]


def test_getitem_reads_dotted_keys_and_tables(paper_scenario):
    assert paper_scenario["environment.rest.offset"] == [0.05, 0.3]
    assert paper_scenario["mismatch"] == {"mass_scale": 1.0, "inertia_scale": 1.0, "payload": 0.0}
    with pytest.raises(KeyError):
        paper_scenario["simulation.nothing"]


def test_loading_builds_every_object_now(paper_scenario):
    """A value an object rejects fails at loading, naming the scenario, not mid-run."""
    with pytest.raises(InvalidInputError, match="scenario 'paper'") as info:
        paper_scenario.with_overrides({"environment.stiffness": [[150.0, 300.0], [300.0, 150.0]]})
    assert "K_e" in str(info.value)
    assert str(paper_scenario.source) in str(info.value)


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("sensor.noise_std", 0.1),
        ("sensor.bias", [0.5, 0.0]),
        ("sensor.filter_cutoff", 50.0),
        ("sensor.delay_samples", 2),
    ],
)
def test_a_non_ideal_sensor_needs_the_sampled_mode(paper_scenario, key, value):
    with pytest.raises(ScenarioError, match=r'simulation\.mode = "sampled"') as info:
        paper_scenario.with_overrides({key: value})
    assert key in str(info.value)
    sampled = paper_scenario.with_overrides({key: value, "simulation.mode": "sampled"})
    sensor = sampled.build().sensor
    assert not sensor.ideal
    assert sensor.imperfections()
    assert key in sensor.imperfections()[0]
    continuous = paper_scenario.with_overrides({"simulation.horizon": 0.1}).build()
    with pytest.raises(InvalidInputError, match=r'simulation\.mode = "sampled"'):
        dataclasses.replace(continuous, sensor=sensor)  # a Problem built by hand


def test_a_one_axis_scenario_gets_zero_default_vectors_and_runs(paper_scenario, one_link_urdf):
    """Task vectors whose default is zero (initial.offset, sensor.bias) take the
    task's dimension; a one-joint arm (m = n = 1) runs the paper's gains."""
    data = copy.deepcopy(paper_scenario.data)
    data["robot"].update(urdf=str(one_link_urdf), task_axes=["y"])
    data["desired"].update(offset=[0.1], amplitude=[0.05])
    data["environment"]["rest"].update(offset=[0.08], amplitude=[0.05])
    data["force"]["desired"] = [1.0]
    data["gains"]["c_hat0"] = 0.0
    data["controller"]["force_tracking"]["normal"] = [1.0]
    del data["initial"]["offset"], data["sensor"]["bias"]
    data["simulation"]["horizon"] = 1.0
    scenario = Scenario.from_dict(data)
    assert scenario["initial.offset"] == [0.0]
    assert scenario["sensor.bias"] == [0.0]
    result = impedance.simulate(scenario)
    assert result.complete
    assert result.r.shape == (len(result.t), 1)
    assert np.max(np.abs(result.e)) < 1e-3  # starts on the path, stays near it


def test_task_vectors_must_have_one_number_per_axis(paper_scenario):
    with pytest.raises(ScenarioError, match=r"sensor\.bias: expected 2 numbers \(one per task"):
        paper_scenario.with_overrides({"sensor.bias": [0.0, 0.0, 0.0]})


def test_constraint_normal(paper_scenario):
    """The force-tracking normal as an array, or None when the scenario has none."""
    normal = paper_scenario.constraint_normal()
    np.testing.assert_array_equal(normal, paper_scenario["controller.force_tracking.normal"])
    assert isinstance(normal, np.ndarray)
    np.testing.assert_allclose(normal, np.array([1.0, -1.0]) / np.sqrt(2.0), rtol=1e-15)
    data = copy.deepcopy(paper_scenario.data)
    del data["controller"]["force_tracking"]["normal"]
    assert Scenario.from_dict(data).constraint_normal() is None


# ------------------------------------------------------------ parse_value


@pytest.mark.parametrize(
    ("text", "value"),
    [
        ("2", 2),
        ("1.5", 1.5),
        ("[1, 2]", [1, 2]),
        ('"band_limited"', "band_limited"),
        ("band_limited", "band_limited"),
        ("true", True),
        ("[[1, 0], [0, 1]]", [[1, 0], [0, 1]]),
    ],
)
def test_parse_value_reads_like_toml(text, value):
    assert parse_value(text) == value
    assert type(parse_value(text)) is type(value)
