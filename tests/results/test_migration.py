"""Format 1 (impedance 0.1.0, before the layered layout) still loads.

tests/fixtures/format1/ holds three result folders the old code wrote: the
paper scenario over 0.5 s with 10 ms samples, one per controller kind. Each
must load through :func:`impedance.results.storage.migrate` into the same run
a fresh simulation gives now, and save again as format 2.

Tolerance of the comparisons with the fresh run: the integrator's accuracy
(docs/testing.md, case 3: ``10 (rtol · scale + atol)`` with the scenario's
``rtol = 5e-8``, ``atol = 1e-10``, e.g. 1.5e-6 rad for ``q``). The fixtures were
recorded on another machine: they were bit-identical to a fresh run there, and
are 8e-12 from one here with NumPy's AVX2 kernels and numba's host CPU off, and
1.2e-9 on another x86-64 machine (LSODA's step sequence follows round-off).
A change of the model, the controller or the solver's tolerances moves the
signals by more than the tolerance (``test_a_changed_model_is_caught``).
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

import impedance
from impedance.errors import InvalidInputError
from impedance.results import FIELDS, SimulationResult
from impedance.results.storage import migrate, read_folder
from tests.support.tolerance import assert_integrated_close

# Case 3 of tests/support/tolerance.py: fixtures integrated on another machine.
pytestmark = pytest.mark.numerics

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures" / "format1"
KINDS = {"adaptive": "paper_adaptive", "classical": "paper_classical"}
KINDS["force-tracking"] = "paper_force_tracking"
ADAPTIVE = ("u0", "e_m", "de_m", "varpi", "A_hat", "B_hat", "c_hat")
RTOL, ATOL = 5e-8, 1e-10
"""The paper scenario's solver tolerances, with which the fixtures were made."""


def fixture_dir(kind: str) -> Path:
    return FIXTURES / KINDS[kind]


def old_meta(kind: str) -> dict:
    return json.loads((fixture_dir(kind) / "meta.json").read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def fresh() -> dict[str, SimulationResult]:
    """Today's run of each fixture's scenario."""
    runs = {}
    for kind in KINDS:
        scenario = impedance.load_scenario("paper").with_overrides(
            {"simulation.horizon": 0.5, "simulation.sample_period": 0.01, "controller.kind": kind}
        )
        runs[kind] = impedance.simulate(scenario)
    return runs


@pytest.fixture(scope="module")
def loaded() -> dict[str, SimulationResult]:
    return {kind: SimulationResult.load(fixture_dir(kind)) for kind in KINDS}


def test_the_fixtures_are_format_1():
    for kind in KINDS:
        meta = old_meta(kind)
        assert meta["format_version"] == "1", kind
        assert meta["scenario"]["controller"]["kind"] == kind
        with np.load(fixture_dir(kind) / "result.npz") as data:
            # format 1 stored the adaptive law's quantities for every controller
            assert set(ADAPTIVE) <= set(data.files), kind
            assert "controller_state" not in data.files


@pytest.mark.parametrize("kind", list(KINDS))
def test_format_1_loads_as_the_fresh_run(kind, loaded, fresh):
    old, new = loaded[kind], fresh[kind]
    assert old.controller == new.controller == kind
    assert (old.n_samples, old.n_joints, old.task_dim) == (51, 2, 2)
    assert old.t[-1] == pytest.approx(0.5)
    for name in FIELDS:
        assert_integrated_close(getattr(old, name), getattr(new, name), RTOL, ATOL, name=name)
    assert old.complete is True
    assert old.message == ""
    assert old.controller_state.shape == (51, 0)  # format 1 kept no controller state


@pytest.mark.parametrize(
    "change", [{"gains.Q_a": 1.6}, {"mismatch.mass_scale": 1.001}, {"simulation.rtol": 5e-6}]
)
def test_a_changed_model_is_caught(change, loaded):
    """The tolerance is tight enough to mean something: a 7 % change of ``Q_a``
    (over 0.5 s the gain with the least effect: 4.6 tolerances), 0.1 % of the
    link masses (108) or a 100 times looser solver (50) fails it."""
    scenario = impedance.load_scenario("paper").with_overrides(
        {"simulation.horizon": 0.5, "simulation.sample_period": 0.01, **change}
    )
    changed = impedance.simulate(scenario)
    caught = []
    for name in FIELDS:
        try:
            assert_integrated_close(
                getattr(loaded["adaptive"], name), getattr(changed, name), RTOL, ATOL, name=name
            )
        except AssertionError as exc:
            caught.append(str(exc))
    assert caught, f"{change}: no field differs by more than the tolerance"


@pytest.mark.parametrize("kind", list(KINDS))
def test_migrated_diagnostics(kind, loaded, fresh):
    old, new = loaded[kind], fresh[kind]
    expected = ADAPTIVE if kind == "adaptive" else ("u0", "c")
    assert tuple(old.diagnostics) == expected
    for name in expected:
        assert_integrated_close(old.diagnostics[name], new.diagnostics[name], RTOL, ATOL, name=name)
        spec, fresh_spec = old.diagnostics.spec(name), new.diagnostics.spec(name)
        assert (spec.unit, spec.kind) == (fresh_spec.unit, fresh_spec.kind), name
    if kind == "adaptive":
        # format 1 had no Lyapunov function V: the rest is the same
        assert "V" not in old.diagnostics
        assert old.diagnostics.specs == {k: v for k, v in new.diagnostics.specs.items() if k != "V"}
    else:
        # the baselines' zero varpi and constant A_hat, B_hat of format 1 are gone
        assert not {"varpi", "A_hat", "B_hat", "c_hat", "e_m"} & set(old.diagnostics)
        # c is format 1's c_hat, the baselines' offset
        with np.load(fixture_dir(kind) / "result.npz") as data:
            np.testing.assert_array_equal(old.diagnostics["c"], data["c_hat"])


@pytest.mark.parametrize("kind", list(KINDS))
def test_migrated_robot_comes_from_the_scenarios_robot_table(kind, loaded, fresh):
    old = loaded[kind]
    table = old_meta(kind)["scenario"]["robot"]
    assert old.robot is not None
    assert old.robot.source == "urdf"
    assert old.robot.name == table["urdf"] == "planar_2link.urdf"
    assert old.robot.frame == table["frame"]
    assert list(old.robot.task_axes) == table["task_axes"]
    assert list(old.robot.gravity) == table["gravity"]
    assert old.task_axes == ("x", "y")
    # Today's run records the same robot (and its joint names, which format 1 did not).
    new = fresh[kind].robot
    assert dataclasses.replace(old.robot, joint_names=new.joint_names) == new


@pytest.mark.parametrize("kind", list(KINDS))
def test_migrated_metadata(kind, loaded):
    old, meta = loaded[kind], old_meta(kind)
    assert old.stats["migrated_from_format"] == "1"
    assert {k: v for k, v in old.stats.items() if k != "migrated_from_format"} == meta["stats"]
    assert old.scenario == meta["scenario"]
    assert old.name == "paper"
    assert old.environment["kind"] == "linear_spring"
    assert old.environment["stiffness"] == [[150.0, 0.0], [0.0, 150.0]]
    assert old.environment["rest"]["amplitude"] == [-0.1, -0.1]


@pytest.mark.parametrize("kind", list(KINDS))
def test_migrated_result_saves_as_format_2(kind, loaded, tmp_path):
    old = loaded[kind]
    out = old.save(tmp_path / kind)
    meta = json.loads((out / "meta.json").read_text(encoding="utf-8"))
    assert meta["format_version"] == "2"
    assert meta["controller"]["kind"] == kind
    assert meta["stats"]["migrated_from_format"] == "1"
    back = SimulationResult.load(out)
    for name in (*FIELDS, "controller_state"):
        np.testing.assert_array_equal(getattr(back, name), getattr(old, name), err_msg=name)
    assert back.diagnostics.specs == old.diagnostics.specs
    for name in old.diagnostics:
        np.testing.assert_array_equal(back.diagnostics[name], old.diagnostics[name])
    for attr in (
        "controller",
        "controller_parameters",
        "robot",
        "environment",
        "scenario",
        "stats",
        "complete",
        "message",
    ):
        assert getattr(back, attr) == getattr(old, attr), attr


def test_loading_does_not_touch_the_fixture():
    before = {p.name: p.read_bytes() for p in fixture_dir("adaptive").iterdir()}
    SimulationResult.load(fixture_dir("adaptive"))
    assert {p.name: p.read_bytes() for p in fixture_dir("adaptive").iterdir()} == before


def test_read_folder_migrates():
    arrays, meta = read_folder(fixture_dir("classical"))
    assert meta["format_version"] == "2"
    assert meta["controller"]["kind"] == "classical"
    assert set(arrays) == {*FIELDS, "controller_state", "diagnostics.u0", "diagnostics.c"}


def test_migrate_refuses_an_incomplete_format_1_result():
    with np.load(fixture_dir("adaptive") / "result.npz") as data:
        arrays = {name: data[name] for name in data.files}
    meta = old_meta("adaptive")
    del arrays["varpi"]
    with pytest.raises(InvalidInputError, match=r"here: not a complete format-1 result.*varpi"):
        migrate(arrays, meta, where="here")
    arrays["varpi"] = np.zeros((51, 2))
    del meta["stats"]
    with pytest.raises(InvalidInputError, match=r"not a complete format-1 result.*stats"):
        migrate(arrays, meta)


def test_format_1_without_a_robot_table_has_no_robot(tmp_path):
    import shutil

    folder = tmp_path / "old"
    shutil.copytree(fixture_dir("adaptive"), folder)
    meta = old_meta("adaptive")
    del meta["scenario"]["robot"]
    (folder / "meta.json").write_text(json.dumps(meta), encoding="utf-8")
    res = SimulationResult.load(folder)
    assert res.robot is None
    assert res.task_axes == ("1", "2")
