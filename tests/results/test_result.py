"""SimulationResult: validation, read-only arrays, files, CSV, metrics."""

from __future__ import annotations

import dataclasses
import errno
import json
import math
import os
import pickle
from pathlib import Path

import numpy as np
import pytest
from result_factory import E0, F_D, K_E, e_norm, make_arrays, make_result

import impedance
from impedance.errors import InvalidInputError, OutputError
from impedance.result import FIELDS, Metrics, SimulationResult, metrics_table

ARRAY_NAMES = list(FIELDS)


def shortened(result: SimulationResult, k: int) -> SimulationResult:
    """The first ``k`` samples of ``result``, marked incomplete."""
    arrays = {name: arr[:k] for name, arr in result.arrays().items()}
    return dataclasses.replace(result, **arrays, complete=False, message="stopped at t_fail")


def listing(directory: Path) -> list[str]:
    return sorted(p.name for p in directory.iterdir())


# --------------------------------------------------------------------------- construction


def test_fields_cover_every_array_field_of_the_dataclass():
    names = [f.name for f in dataclasses.fields(SimulationResult)]
    assert names[: len(FIELDS)] == list(FIELDS)
    assert names[len(FIELDS) :] == ["scenario", "stats", "complete", "message"]
    assert FIELDS["tau"].unit == "N m"
    assert FIELDS["A_hat"].kind == "task_matrix"
    assert FIELDS["t"].kind == "time"
    assert FIELDS["q"].kind == "joint"


def test_shape_properties():
    res = make_result(n_samples=50, n=3, m=2)
    assert (res.n_samples, res.n_joints, res.task_dim) == (50, 3, 2)
    assert res.horizon == pytest.approx(10.0)
    assert res.task_axes == ("x", "y")
    assert res.A_hat.shape == (50, 2, 2)
    assert res.tau.shape == (50, 3)
    assert "synthetic" in repr(res)
    assert "N=50" in repr(res)


def test_name_is_the_scenarios_or_simulation():
    assert make_result(scenario={"name": "plain"}).name == "plain"
    for scenario in ({}, {"name": ""}):
        unnamed = make_result(scenario=scenario)
        assert unnamed.name == "simulation"
        assert "scenario='simulation'" in repr(unnamed)


def test_task_axes_default_to_numbers_without_scenario_names():
    res = make_result(scenario={"name": "plain"})
    assert res.task_axes == ("1", "2")


@pytest.mark.parametrize("name", ARRAY_NAMES)
def test_extra_dimension_is_rejected_naming_the_field(name):
    arrays = make_arrays(n_samples=20)
    bad = np.asarray(arrays[name])[..., None]
    with pytest.raises(InvalidInputError, match=rf"^{name} \(.*expected shape") as info:
        make_result(n_samples=20, **{name: bad})
    assert str(bad.shape) in str(info.value)


@pytest.mark.parametrize("name", [n for n in ARRAY_NAMES if n != "t"])
def test_wrong_number_of_samples_is_rejected_naming_the_field(name):
    arrays = make_arrays(n_samples=20)
    with pytest.raises(InvalidInputError, match=rf"^{name} \(.*expected shape"):
        make_result(n_samples=20, **{name: np.asarray(arrays[name])[:-1]})


def test_wrong_length_t_is_reported_against_q():
    with pytest.raises(InvalidInputError, match=r"^q \(joint position\): expected shape \(N, n\)"):
        make_result(n_samples=20, t=np.linspace(0, 1, 19))


@pytest.mark.parametrize(
    ("name", "bad_shape", "expected"),
    [
        ("tau", (20, 3), "(20, 2)"),
        ("A_hat", (20, 2), "(20, 2, 2)"),
        ("B_hat", (20, 2, 3), "(20, 2, 2)"),
        ("e", (20, 3), "(20, 2)"),
    ],
)
def test_message_gives_the_expected_numeric_shape(name, bad_shape, expected):
    with pytest.raises(InvalidInputError, match=rf"^{name} \(") as info:
        make_result(n_samples=20, **{name: np.zeros(bad_shape)})
    assert "expected shape" in str(info.value)
    assert expected in str(info.value)
    assert str(bad_shape) in str(info.value)


def test_empty_run_is_rejected():
    with pytest.raises(InvalidInputError, match=r"^t \(time\).*N >= 1"):
        SimulationResult(**{name: np.zeros((0,) * (1 if name == "t" else 2)) for name in FIELDS})


@pytest.mark.parametrize("name", ["t", "q", "tau", "f", "A_hat", "c_hat"])
@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_non_finite_values_are_rejected(name, value):
    arr = np.array(make_arrays(n_samples=20)[name], dtype=float)
    arr.reshape(-1)[7] = value
    with pytest.raises(InvalidInputError, match=rf"^{name} \(.*must be finite"):
        make_result(n_samples=20, **{name: arr})


@pytest.mark.parametrize(
    "bad",
    [
        np.full((20, 2), "a"),
        np.zeros((20, 2), dtype=complex),
        np.zeros((20, 2), dtype=bool),
        np.full((20, 2), None),
        [[0.0, 1.0], [2.0]],
    ],
    ids=["str", "complex", "bool", "object", "ragged"],
)
def test_non_real_arrays_are_rejected(bad):
    with pytest.raises(InvalidInputError, match=r"^dq \("):
        make_result(n_samples=20, dq=bad)


def test_integer_arrays_become_float():
    arrays = make_arrays(n_samples=20)
    res = make_result(n_samples=20, f_d=np.full((20, 2), 5, dtype=np.int64))
    assert res.f_d.dtype == np.float64
    np.testing.assert_array_equal(res.f_d, arrays["f_d"])


@pytest.mark.parametrize("k", [0, 5, 18])
def test_time_must_increase_strictly(k):
    t = np.linspace(0.0, 10.0, 20)
    t[k + 1] = t[k]
    with pytest.raises(
        InvalidInputError, match=rf"^t \(time\): must be strictly increasing; t\[{k}\]"
    ):
        make_result(n_samples=20, t=t)


def test_single_sample_result_is_allowed():
    res = shortened(make_result(n_samples=20), 1)
    assert res.n_samples == 1
    assert res.horizon == 0.0


def test_metadata_types_are_checked():
    with pytest.raises(InvalidInputError, match="complete"):
        make_result(complete="yes")
    with pytest.raises(InvalidInputError, match="message"):
        make_result(message=None)
    with pytest.raises(InvalidInputError, match="scenario: expected a dict"):
        make_result(scenario=["not", "a", "dict"])
    with pytest.raises(InvalidInputError, match="stats must be JSON-serialisable"):
        make_result(stats={"solver": object()})
    with pytest.raises(InvalidInputError, match="stats must be JSON-serialisable"):
        make_result(stats={"wall_time_s": float("nan")})


def test_metadata_is_json_normalised_and_copied():
    scenario = {"name": "s", "robot": {"task_axes": ("x", "y")}, "gain": np.float64(1.5)}
    stats = {"nfev": np.int64(12), "rtol": 1e-8, "q0": np.array([0.1, 0.2])}
    res = make_result(scenario=scenario, stats=stats)
    assert res.scenario == {"name": "s", "robot": {"task_axes": ["x", "y"]}, "gain": 1.5}
    assert res.stats == {"nfev": 12, "rtol": 1e-8, "q0": [0.1, 0.2]}
    assert type(res.stats["nfev"]) is int
    scenario["name"] = "changed"
    assert res.scenario["name"] == "s"


@pytest.mark.parametrize(
    "axes",
    [["x"], ["x", "x"], ["x", 2], "xy", ["x", "y z"], ["x", ""]],
    ids=["too-few", "duplicate", "not-str", "string", "space", "empty"],
)
def test_bad_task_axes_are_rejected(axes):
    with pytest.raises(InvalidInputError, match="task_axes"):
        make_result(scenario={"robot": {"task_axes": axes}})


# --------------------------------------------------------------------------- read-only


@pytest.mark.parametrize("name", ARRAY_NAMES)
def test_arrays_are_read_only(name):
    res = make_result(n_samples=20)
    arr = getattr(res, name)
    assert not arr.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        arr[0] = 1.0


def test_fields_cannot_be_reassigned():
    res = make_result(n_samples=20)
    with pytest.raises(dataclasses.FrozenInstanceError):
        res.q = np.zeros((20, 2))


def test_result_does_not_alias_the_callers_arrays():
    arrays = make_arrays(n_samples=20)
    q = np.array(arrays["q"])
    res = make_result(n_samples=20, q=q)
    q[:] = 99.0
    assert q.flags.writeable
    np.testing.assert_array_equal(res.q, arrays["q"])


def test_pickled_result_stays_read_only():
    res = make_result(n_samples=20)
    back = pickle.loads(pickle.dumps(res))
    np.testing.assert_array_equal(back.A_hat, res.A_hat)
    assert all(not arr.flags.writeable for arr in back.arrays().values())
    assert back.scenario == res.scenario


# --------------------------------------------------------------------------- sample


def test_sample_is_the_nearest_index():
    res = make_result(n_samples=11)  # t = 0, 1, ..., 10
    assert res.sample(0.0) == 0
    assert res.sample(3.4) == 3
    assert res.sample(3.6) == 4
    assert res.sample(3.5) == 3  # tie: the earlier sample
    assert res.sample(10.0) == 10
    assert res.sample(-5.0) == 0
    assert res.sample(50.0) == 10
    assert res.sample(np.float64(7.2)) == 7


@pytest.mark.parametrize("bad", [np.nan, np.inf, "3", None])
def test_sample_rejects_non_numbers(bad):
    res = make_result(n_samples=11)
    with pytest.raises(InvalidInputError, match="sample"):
        res.sample(bad)


# --------------------------------------------------------------------------- save / load


def assert_same(a: SimulationResult, b: SimulationResult) -> None:
    for name in FIELDS:
        x, y = getattr(a, name), getattr(b, name)
        assert x.dtype == y.dtype == np.float64, name
        np.testing.assert_array_equal(x, y, err_msg=name)
    assert a.scenario == b.scenario
    assert a.stats == b.stats
    assert a.complete == b.complete
    assert a.message == b.message


def test_save_load_round_trip(tmp_path):
    res = make_result(n_samples=57, n=3, m=2, seed=4)
    out = res.save(tmp_path / "deep" / "run")
    assert out == tmp_path / "deep" / "run"
    assert listing(out) == ["meta.json", "result.npz"]
    back = SimulationResult.load(out)
    assert_same(res, back)
    assert all(not arr.flags.writeable for arr in back.arrays().values())


def test_incomplete_result_round_trip(tmp_path):
    res = shortened(make_result(n_samples=40), 13)
    back = SimulationResult.load(res.save(tmp_path / "partial"))
    assert back.complete is False
    assert back.message == "stopped at t_fail"
    assert back.n_samples == 13
    assert_same(res, back)


def test_meta_json_content(tmp_path):
    res = make_result(n_samples=20)
    meta = json.loads((res.save(tmp_path / "run") / "meta.json").read_text(encoding="utf-8"))
    assert meta["format_version"] == "1"
    assert meta["package_version"] == impedance.__version__
    assert meta["scenario"] == res.scenario
    assert meta["stats"] == res.stats
    assert meta["complete"] is True
    assert meta["message"] == ""
    assert {k: v["unit"] for k, v in meta["fields"].items()} == {
        k: spec.unit for k, spec in FIELDS.items()
    }


def test_npz_holds_plain_float_arrays_loadable_without_pickle(tmp_path):
    res = make_result(n_samples=20)
    out = res.save(tmp_path / "run")
    with np.load(out / "result.npz", allow_pickle=False) as data:
        assert sorted(data.files) == sorted(FIELDS)
        for name in FIELDS:
            assert data[name].dtype == np.float64, name
            np.testing.assert_array_equal(data[name], getattr(res, name))


def test_save_refuses_to_overwrite(tmp_path):
    out = make_result(n_samples=20).save(tmp_path / "run")
    before = {name: (out / name).read_bytes() for name in listing(out)}
    with pytest.raises(OutputError, match=r"result\.npz already exists.*overwrite=True.*--force"):
        make_result(n_samples=30).save(out)
    assert {name: (out / name).read_bytes() for name in listing(out)} == before


def test_save_refuses_to_overwrite_a_lone_meta_json(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    (out / "meta.json").write_text("{}")
    with pytest.raises(OutputError, match=r"meta\.json already exists"):
        make_result(n_samples=20).save(out)
    assert listing(out) == ["meta.json"]


def test_save_overwrite_replaces_the_result(tmp_path):
    out = make_result(n_samples=20, seed=1).save(tmp_path / "run")
    new = make_result(n_samples=30, n=3, seed=2)
    new.save(out, overwrite=True)
    assert_same(new, SimulationResult.load(out))
    assert listing(out) == ["meta.json", "result.npz"]


def test_save_under_a_regular_file_is_an_output_error(tmp_path):
    afile = tmp_path / "afile"
    afile.write_text("not a folder")
    target = afile / "sub"
    with pytest.raises(OutputError, match="cannot create folder") as info:
        make_result(n_samples=20).save(target)
    assert str(target) in str(info.value)
    assert os.strerror(errno.ENOTDIR) in str(info.value)


def test_save_onto_a_regular_file_is_an_output_error(tmp_path):
    afile = tmp_path / "afile"
    afile.write_text("not a folder")
    with pytest.raises(OutputError, match=str(afile)):
        make_result(n_samples=20).save(afile)
    assert afile.read_text() == "not a folder"


def test_failed_npz_write_leaves_nothing(tmp_path, monkeypatch):
    def fail(fh, **arrays):
        fh.write(b"PK partial")
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(np, "savez_compressed", fail)
    out = tmp_path / "run"
    with pytest.raises(OutputError, match="No space left on device") as info:
        make_result(n_samples=20).save(out)
    assert str(out) in str(info.value)
    assert listing(out) == []


def test_failed_meta_write_leaves_nothing(tmp_path, monkeypatch):
    def fail(obj, fh, **kwargs):
        fh.write('{"format_version": "1", ')
        raise RuntimeError("disk on fire")

    monkeypatch.setattr(json, "dump", fail)
    out = tmp_path / "run"
    with pytest.raises(RuntimeError, match="disk on fire"):
        make_result(n_samples=20).save(out)
    assert listing(out) == []


def _fail_replacing(monkeypatch, name: str) -> None:
    """Make ``os.replace`` onto a file called ``name`` fail with EIO (others go through)."""
    real_replace = os.replace

    def replace(src, dst):
        if Path(dst).name == name:
            raise OSError(errno.EIO, os.strerror(errno.EIO), str(dst))
        real_replace(src, dst)

    monkeypatch.setattr(os, "replace", replace)


def test_failure_placing_meta_json_takes_the_new_npz_back(tmp_path, monkeypatch):
    _fail_replacing(monkeypatch, "meta.json")
    out = tmp_path / "run"
    with pytest.raises(OutputError, match=r"meta\.json"):
        make_result(n_samples=20).save(out)
    assert listing(out) == []


def test_failed_overwrite_at_the_last_step_leaves_no_stale_meta(tmp_path, monkeypatch):
    out = make_result(n_samples=20, seed=1).save(tmp_path / "run")
    _fail_replacing(monkeypatch, "meta.json")
    with pytest.raises(OutputError):
        make_result(n_samples=30, seed=2).save(out, overwrite=True)
    # the old meta.json must not vouch for a result.npz that is gone or new
    assert "meta.json" not in listing(out)
    assert [p for p in listing(out) if p.endswith(".tmp")] == []


def test_failed_overwrite_keeps_the_old_result(tmp_path, monkeypatch):
    old = make_result(n_samples=20, seed=1)
    out = old.save(tmp_path / "run")

    def fail(fh, **arrays):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(np, "savez_compressed", fail)
    with pytest.raises(OutputError):
        make_result(n_samples=30, seed=2).save(out, overwrite=True)
    monkeypatch.undo()
    assert listing(out) == ["meta.json", "result.npz"]
    assert_same(old, SimulationResult.load(out))


def test_load_missing_folder_or_files(tmp_path):
    with pytest.raises(OutputError, match="no such folder"):
        SimulationResult.load(tmp_path / "nothing")
    out = make_result(n_samples=20).save(tmp_path / "run")
    (out / "meta.json").unlink()
    with pytest.raises(OutputError, match=r"meta\.json is missing.*did not finish"):
        SimulationResult.load(out)
    out = make_result(n_samples=20).save(tmp_path / "run2")
    (out / "result.npz").unlink()
    with pytest.raises(OutputError, match=r"result\.npz is missing"):
        SimulationResult.load(out)


def _edit_meta(out: Path, **changes) -> None:
    meta = json.loads((out / "meta.json").read_text())
    meta.update(changes)
    (out / "meta.json").write_text(json.dumps(meta))


def test_load_rejects_bad_meta(tmp_path):
    out = make_result(n_samples=20).save(tmp_path / "run")
    (out / "meta.json").write_text("{not json")
    with pytest.raises(InvalidInputError, match="not valid JSON"):
        SimulationResult.load(out)
    (out / "meta.json").write_text("[1, 2]")
    with pytest.raises(InvalidInputError, match="expected a JSON object"):
        SimulationResult.load(out)

    out = make_result(n_samples=20).save(tmp_path / "run2")
    _edit_meta(out, format_version="2")
    with pytest.raises(InvalidInputError, match="unsupported format_version '2'"):
        SimulationResult.load(out)

    out = make_result(n_samples=20).save(tmp_path / "run3")
    meta = json.loads((out / "meta.json").read_text())
    del meta["stats"]
    (out / "meta.json").write_text(json.dumps(meta))
    with pytest.raises(InvalidInputError, match=r"missing key.*stats"):
        SimulationResult.load(out)


def test_load_rejects_bad_npz(tmp_path):
    res = make_result(n_samples=20)
    out = res.save(tmp_path / "run")
    arrays = res.arrays()

    del arrays["varpi"]
    np.savez_compressed(out / "result.npz", **arrays)
    with pytest.raises(InvalidInputError, match=r"missing array.*varpi"):
        SimulationResult.load(out)

    arrays = dict(res.arrays(), u0=np.zeros((20, 3)))
    np.savez_compressed(out / "result.npz", **arrays)
    with pytest.raises(InvalidInputError, match=r"u0 \(.*expected shape"):
        SimulationResult.load(out)

    arrays = dict(res.arrays(), u0=np.array([{"a": 1}] * 20, dtype=object))
    np.savez_compressed(out / "result.npz", **arrays)
    with pytest.raises(InvalidInputError, match="not a readable result archive"):
        SimulationResult.load(out)

    (out / "result.npz").write_bytes(b"garbage, not a zip file")
    with pytest.raises(InvalidInputError, match="not a readable result archive"):
        SimulationResult.load(out)


# --------------------------------------------------------------------------- CSV


def test_csv_header_rows_and_values(tmp_path):
    A = np.array(make_arrays(n_samples=25)["A_hat"])
    A[:, 0, 1] = np.linspace(-1.0, 1.0, 25)  # makes A not symmetric: order matters
    res = make_result(n_samples=25, n=3, A_hat=A)
    path = res.to_csv(tmp_path / "out" / "run.csv")
    assert path == tmp_path / "out" / "run.csv"
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    assert header[:8] == ["t", "q_1", "q_2", "q_3", "dq_1", "dq_2", "dq_3", "tau_1"]
    assert "r_x" in header
    assert "r_y" in header
    assert "f_dist_y" in header
    assert header[-2:] == ["u0_x", "u0_y"]
    assert [h for h in header if h.startswith("A_hat")] == [
        "A_hat_x_x",
        "A_hat_x_y",
        "A_hat_y_x",
        "A_hat_y_y",
    ]
    assert len(header) == 1 + 3 * 3 + 15 * 2 + 2 * 4  # t, 3 joint, 15 task, 2 matrix fields
    assert len(header) == len(set(header))
    assert len(lines) == 1 + 25
    table = np.loadtxt(path, delimiter=",", skiprows=1)
    assert table.shape == (25, len(header))
    col = {name: table[:, i] for i, name in enumerate(header)}
    np.testing.assert_array_equal(col["t"], res.t)
    np.testing.assert_array_equal(col["q_3"], res.q[:, 2])
    np.testing.assert_array_equal(col["r_y"], res.r[:, 1])
    np.testing.assert_array_equal(col["A_hat_x_y"], res.A_hat[:, 0, 1])
    np.testing.assert_array_equal(col["A_hat_y_x"], res.A_hat[:, 1, 0])
    np.testing.assert_array_equal(col["B_hat_y_y"], res.B_hat[:, 1, 1])
    assert listing(path.parent) == ["run.csv"]


def test_csv_numbers_task_axes_without_names(tmp_path):
    res = make_result(n_samples=5, scenario={"name": "plain"})
    header = res.to_csv(tmp_path / "run.csv").read_text().splitlines()[0].split(",")
    assert "r_1" in header
    assert "A_hat_1_2" in header
    assert "r_x" not in header


def test_csv_under_a_regular_file_is_an_output_error(tmp_path):
    afile = tmp_path / "afile"
    afile.write_text("x")
    with pytest.raises(OutputError, match="afile"):
        make_result(n_samples=5).to_csv(afile / "sub" / "run.csv")


def test_csv_write_failure_leaves_no_temporary_file(tmp_path, monkeypatch):
    def fail(*args, **kwargs):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(np, "savetxt", fail)
    with pytest.raises(OutputError, match="No space left"):
        make_result(n_samples=5).to_csv(tmp_path / "run.csv")
    assert listing(tmp_path) == []


# --------------------------------------------------------------------------- metrics


def test_metrics_against_analytic_values():
    res = make_result(n_samples=2001)  # dt = 5 ms; t = 5 s is a sample
    m = res.metrics()
    assert m.window == (5.0, 10.0)
    a, b = 5.0, 10.0
    assert m.position_error_max == pytest.approx(e_norm(a), rel=1e-12)
    rms = math.sqrt(2 * E0**2 * (math.exp(-2 * a) - math.exp(-2 * b)) / (2 * (b - a)))
    assert m.position_error_rms == pytest.approx(rms, rel=1e-4)
    assert m.position_error_peak == pytest.approx(E0 * math.sqrt(2), rel=1e-12)
    assert m.position_error_final == pytest.approx(e_norm(10.0), rel=1e-12)
    np.testing.assert_allclose(m.force_error_max, [K_E * E0 * math.exp(-a)] * 2, rtol=1e-9)
    assert m.force_error_bound == pytest.approx(K_E * E0 * math.sqrt(2), rel=1e-12)
    np.testing.assert_allclose(m.torque_peak, [1.0, 2.0], rtol=1e-12)
    assert m.settling_time == pytest.approx(math.log(E0 * math.sqrt(2) / 1e-3), rel=1e-5)
    assert m.settling_tolerance == 1e-3
    assert F_D == 5.0


def test_metrics_custom_window_and_tolerance():
    res = make_result(n_samples=2001)
    m = res.metrics((1.0, 2.0), settling_tolerance=1e-2)
    assert m.window == (1.0, 2.0)
    assert m.position_error_max == pytest.approx(e_norm(1.0), rel=1e-9)
    rms = math.sqrt(2 * E0**2 * (math.exp(-2.0) - math.exp(-4.0)) / 2.0)
    assert m.position_error_rms == pytest.approx(rms, rel=1e-4)
    np.testing.assert_allclose(m.force_error_max, [K_E * E0 * math.exp(-1.0)] * 2, rtol=1e-9)
    # whole-run metrics do not depend on the window
    assert m.position_error_peak == pytest.approx(E0 * math.sqrt(2), rel=1e-12)
    assert m.settling_time == pytest.approx(math.log(math.sqrt(2)), rel=1e-4)


def test_metrics_window_defaults_to_whole_run_when_short():
    res = shortened(make_result(n_samples=101), 31)  # t in [0, 3] s
    m = res.metrics()
    assert m.window == (0.0, 3.0)
    assert m.position_error_max == pytest.approx(E0 * math.sqrt(2), rel=1e-12)


def test_metrics_of_a_single_sample():
    m = shortened(make_result(n_samples=20), 1).metrics()
    assert m.position_error_rms == pytest.approx(E0 * math.sqrt(2), rel=1e-12)
    assert m.window == (0.0, 0.0)


@pytest.mark.parametrize(
    "window", [(3.0, 2.0), (np.nan, 2.0), (20.0, 30.0), (1.01, 1.02), (1.0,), "ab"]
)
def test_metrics_rejects_bad_windows(window):
    res = make_result(n_samples=11)
    with pytest.raises(InvalidInputError, match="window"):
        res.metrics(window)


@pytest.mark.parametrize("tol", [0.0, -1e-3, "1e-3"])
def test_metrics_rejects_bad_tolerance(tol):
    with pytest.raises(InvalidInputError, match="settling_tolerance"):
        make_result(n_samples=11).metrics(settling_tolerance=tol)


def test_settling_time_is_after_the_last_excursion():
    t = np.linspace(0.0, 10.0, 2001)
    e = np.zeros((t.size, 2))
    e[:, 0] = 2e-3 * np.exp(-(((t - 6.0) / 0.3) ** 2))  # ‖e‖ >= 1 mm around t = 6 s only
    m = make_result(n_samples=2001, e=e).metrics()
    assert m.settling_time == pytest.approx(6.0 + 0.3 * math.sqrt(math.log(2.0)), abs=1e-4)


def test_settling_time_never_and_always():
    never = make_result(n_samples=50, e=np.full((50, 2), 0.01)).metrics()
    assert math.isnan(never.settling_time)
    assert never.as_dict()["settling_time"] is None
    always = make_result(n_samples=50, e=np.full((50, 2), 1e-4)).metrics()
    assert always.settling_time == 0.0


def test_metrics_as_dict_is_json_friendly():
    m = make_result(n_samples=50, n=3).metrics()
    d = m.as_dict()
    text = json.dumps(d, allow_nan=False)
    assert json.loads(text) == d
    assert d["torque_peak"] == pytest.approx([1.0, 2.0, 3.0])
    assert isinstance(d["force_error_max"], list)
    assert len(d["force_error_max"]) == 2
    assert d["window"] == [5.0, 10.0]
    assert set(d) == {f.name for f in dataclasses.fields(Metrics)}
    assert all(isinstance(v, float | list) for v in d.values())


def test_metrics_arrays_are_read_only():
    m = make_result(n_samples=20).metrics()
    assert not m.torque_peak.flags.writeable
    assert not m.force_error_max.flags.writeable


# --------------------------------------------------------------------------- table


def test_metrics_table():
    ok = make_result(n_samples=2001).metrics()
    bad = make_result(n_samples=50, e=np.full((50, 2), 0.01)).metrics()
    table = metrics_table({"paper": ok, "no|settle": bad})
    lines = table.splitlines()
    assert len(lines) == 4
    assert not table.endswith("\n")
    cells = [line.strip("|").split(" | ") for line in lines]
    assert all(line.startswith("| ") and line.endswith(" |") for line in (lines[0], *lines[2:]))
    assert set(lines[1]) <= {"|", "-", ":"}
    n_cols = len(cells[0])
    assert lines[1].count("|") == n_cols + 1
    # escaped pipes do not count as cell separators
    assert all(line.replace("\\|", "").count("|") == n_cols + 1 for line in lines)
    header = cells[0]
    assert header[0].strip() == "run"
    assert any("[mm]" in h for h in header)
    assert any("[N]" in h for h in header)
    assert any("[N m]" in h for h in header)
    assert any("[s]" in h for h in header)
    row = dict(zip((h.strip() for h in header), (c.strip() for c in cells[2]), strict=True))
    assert row["run"] == "paper"
    assert row["‖e‖ peak [mm]"] == "14.14"  # 10 mm * sqrt(2)
    assert row["τ peak per joint [N m]"] == "1, 2"
    assert row["settling [s]"] == f"{math.log(10 * math.sqrt(2)):.4g}"
    assert lines[3].startswith("| no\\|settle |")
    assert "never" in lines[3]


def test_metrics_table_empty_and_bad_rows():
    assert len(metrics_table({}).splitlines()) == 2
    with pytest.raises(InvalidInputError, match="row 'x'"):
        metrics_table({"x": {"position_error_max": 1.0}})
