"""Each parameter stored once in meta.json (impedance.results.references): the
controller's parameters and the contact point into the scenario, and are
computed back on loading."""

from __future__ import annotations

import json

import pytest

from impedance.results import SimulationResult
from impedance.results.references import MARK, from_references, to_references
from impedance.scenario import load_scenario, simulate

SHORT = {"simulation.horizon": 0.02, "simulation.sample_period": 0.01}


@pytest.fixture(scope="module")
def paper_run():
    return simulate(load_scenario("paper").with_overrides(SHORT))


def _meta(result, folder) -> dict:
    return json.loads((result.save(folder) / "meta.json").read_text(encoding="utf-8"))


def test_a_gain_and_the_stiffness_are_stored_once(paper_run, tmp_path):
    meta = _meta(paper_run, tmp_path / "run")
    assert meta["scenario"]["gains"]["Q_a"] == 1.5
    reference = {MARK: "gains.Q_a", "shape": [2, 2]}
    assert meta["controller"]["parameters"]["Q_a"] == reference
    assert meta["scenario"]["environment"]["stiffness"] == 150.0
    assert meta["environment"]["stiffness"][MARK] == "environment.stiffness"
    text = json.dumps(meta["controller"]) + json.dumps(meta["environment"])
    assert "1.5" not in text
    assert "150.0" not in text
    # a value no key holds (P_0, completed from P_1 and P_2) is stored as it is
    assert meta["controller"]["parameters"]["P_0"] == [[2649.0, 0.0], [0.0, 2649.0]]


def test_loading_computes_the_recorded_matrices(paper_run, tmp_path):
    back = SimulationResult.load(paper_run.save(tmp_path / "run"))
    assert back.controller_parameters == paper_run.controller_parameters
    assert back.controller_parameters["Q_a"] == [[1.5, 0.0], [0.0, 1.5]]
    assert back.environment == paper_run.environment
    assert back.environment["stiffness"] == [[150.0, 0.0], [0.0, 150.0]]


@pytest.mark.parametrize("kind", ["classical", "force-tracking"])
def test_every_controller_and_a_plane_round_trip(kind, tmp_path):
    scenario = load_scenario("approach_press_slide").with_overrides(
        {**SHORT, "controller.kind": kind}
    )
    run = simulate(scenario)
    meta = _meta(run, tmp_path / kind)
    assert meta["controller"]["parameters"]["M_m"][MARK] == "controller.impedance.M_m"
    assert meta["controller"]["parameters"]["f_d"][MARK] == "force.desired"
    assert meta["environment"]["law"]["stiffness"][MARK] == "environment.stiffness"
    back = SimulationResult.load(tmp_path / kind)
    assert back.controller_parameters == run.controller_parameters
    assert back.environment == run.environment


def test_a_folder_written_without_references_loads_unchanged(paper_run, tmp_path):
    """Format 2 as written before: the full parameters in meta.json."""
    out = paper_run.save(tmp_path / "old")
    meta = json.loads((out / "meta.json").read_text(encoding="utf-8"))
    meta["controller"]["parameters"] = paper_run.controller_parameters
    meta["environment"] = paper_run.environment
    (out / "meta.json").write_text(json.dumps(meta), encoding="utf-8")
    back = SimulationResult.load(out)
    assert back.controller_parameters == paper_run.controller_parameters
    assert back.environment == paper_run.environment


@pytest.mark.parametrize(
    ("recorded", "written", "shape"),
    [
        ([[2.0, 0.0], [0.0, 2.0]], 2.0, [2, 2]),  # s I
        ([[2.0, 0.0], [0.0, 3.0]], [2.0, 3.0], [2, 2]),  # diag
        ([[2.0, 1.0], [1.0, 3.0]], [[2.0, 1.0], [1.0, 3.0]], [2, 2]),  # the matrix
        ([4.0, 4.0, 4.0], 4.0, [3]),  # one per axis
        ([4.0, 5.0], [4.0, 5.0], [2]),
        (5.0, 5.0, None),  # as written
    ],
)
def test_a_value_the_scenario_reproduces_becomes_a_reference(recorded, written, shape):
    scenario = {"gains": {"K": written}}
    stored = to_references({"K": recorded}, scenario)
    assert stored["K"][MARK] == "gains.K"
    assert stored["K"].get("shape") == shape
    assert from_references(stored, scenario) == {"K": recorded}


@pytest.mark.parametrize(
    ("recorded", "written"),
    [
        ([[2.0, 0.0], [0.0, 2.5]], 2.0),  # not s I
        ([[2.0, 0.5], [0.0, 2.0]], [2.0, 2.0]),  # not diagonal
        ([4.0, 4.5], 4.0),
        ("adapt", "adapt"),  # not a number: a label, left as it is
    ],
)
def test_a_value_the_scenario_does_not_reproduce_is_stored_as_is(recorded, written):
    scenario = {"gains": {"K": written}}
    assert to_references({"K": recorded}, scenario) == {"K": recorded}


def test_the_same_path_under_the_root_wins_and_a_missing_key_stays():
    scenario = {"environment": {"damping": 2.0}, "posture": {"damping": 2.0}}
    stored = to_references({"damping": 2.0}, scenario, "environment")
    assert stored["damping"][MARK] == "environment.damping"
    dangling = {"damping": {MARK: "environment.nothing"}}
    assert from_references(dangling, scenario) == dangling
