"""A result on disk (impedance.results.storage): the folder layout of format 2,
round trips, atomic writes, and what loading refuses (damaged files, unknown
format versions). Reading format 1 is in test_migration.py."""

from __future__ import annotations

import errno
import json
import os
import shutil
import subprocess
import sys
import zipfile
import zlib
from pathlib import Path

import numpy as np
import pytest

import impedance
from impedance.errors import InvalidInputError, OutputError, OutputExistsError
from impedance.io import TEMP_SUFFIX
from impedance.results import FIELDS, FORMAT_VERSION, SimulationResult, check_save_target, storage
from impedance.results.storage import READABLE_VERSIONS
from tests.support.result_factory import DIAGNOSTIC_SPECS, make_result, truncated

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures" / "format1"


def listing(directory: Path) -> list[str]:
    return sorted(p.name for p in directory.iterdir())


def assert_same(a: SimulationResult, b: SimulationResult) -> None:
    """Every array bit-equal (float64) and every piece of metadata equal."""
    for name in (*FIELDS, "controller_state"):
        x, y = getattr(a, name), getattr(b, name)
        assert x.dtype == y.dtype == np.float64, name
        np.testing.assert_array_equal(x, y, err_msg=name)
    assert list(a.diagnostics) == list(b.diagnostics)
    assert a.diagnostics.specs == b.diagnostics.specs
    for name in a.diagnostics:
        x, y = a.diagnostics[name], b.diagnostics[name]
        assert x.dtype == y.dtype == np.float64, name
        np.testing.assert_array_equal(x, y, err_msg=name)
    assert a.controller == b.controller
    assert a.controller_parameters == b.controller_parameters
    assert a.robot == b.robot
    assert a.environment == b.environment
    assert a.scenario == b.scenario
    assert a.stats == b.stats
    assert a.complete == b.complete
    assert a.message == b.message


# --------------------------------------------------------------------------- round trips


def test_format_versions():
    assert FORMAT_VERSION == "2"
    assert READABLE_VERSIONS == ("1", "2")


@pytest.mark.parametrize("controller", list(DIAGNOSTIC_SPECS))
def test_save_load_round_trip(tmp_path, controller):
    res = make_result(n_samples=57, n=3, m=2, seed=4, controller=controller)
    out = res.save(tmp_path / "deep" / "run")
    assert out == tmp_path / "deep" / "run"
    assert listing(out) == ["meta.json", "result.npz"]
    back = SimulationResult.load(out)
    assert_same(res, back)
    assert all(not arr.flags.writeable for arr in back.arrays().values())
    assert all(not arr.flags.writeable for arr in back.diagnostics.values())
    assert not back.controller_state.flags.writeable


def test_round_trip_without_a_robot_or_diagnostics(tmp_path):
    res = make_result(n_samples=20, robot=None, diagnostics={}, controller_state=None)
    back = SimulationResult.load(res.save(tmp_path / "run"))
    assert back.robot is None
    assert len(back.diagnostics) == 0
    assert back.controller_state.shape == (20, 0)
    assert_same(res, back)


def test_incomplete_result_round_trip(tmp_path):
    res = truncated(make_result(n_samples=40), 13)
    back = SimulationResult.load(res.save(tmp_path / "partial"))
    assert back.complete is False
    assert back.message == "stopped at t_fail"
    assert back.n_samples == 13
    assert_same(res, back)


def test_meta_json_content(tmp_path):
    res = make_result(n_samples=20)
    meta = json.loads((res.save(tmp_path / "run") / "meta.json").read_text(encoding="utf-8"))
    assert meta["format_version"] == "2"
    assert meta["package_version"] == impedance.__version__
    assert meta["scenario"] == res.scenario
    assert meta["stats"] == res.stats
    assert meta["environment"] == res.environment
    assert meta["robot"] == res.robot.as_dict()
    assert meta["complete"] is True
    assert meta["message"] == ""
    assert (meta["n_samples"], meta["n_joints"], meta["task_dim"]) == (20, 2, 2)
    assert {k: v["unit"] for k, v in meta["fields"].items()} == {
        k: spec.unit for k, spec in FIELDS.items()
    }
    controller = meta["controller"]
    assert controller["kind"] == "adaptive"
    assert controller["parameters"] == res.controller_parameters
    assert controller["parameters"]["A_m"] == 20.0
    assert controller["state_size"] == res.controller_state.shape[1] == 14
    assert controller["diagnostics"] == {
        name: spec.as_dict() for name, spec in DIAGNOSTIC_SPECS["adaptive"].items()
    }


def test_npz_holds_plain_float_arrays_loadable_without_pickle(tmp_path):
    res = make_result(n_samples=20)
    out = res.save(tmp_path / "run")
    diagnostics = [f"diagnostics.{name}" for name in res.diagnostics]
    with np.load(out / "result.npz", allow_pickle=False) as data:
        assert sorted(data.files) == sorted([*FIELDS, "controller_state", *diagnostics])
        for name in FIELDS:
            assert data[name].dtype == np.float64, name
            np.testing.assert_array_equal(data[name], getattr(res, name))
        for name in res.diagnostics:
            np.testing.assert_array_equal(data[f"diagnostics.{name}"], res.diagnostics[name])
        np.testing.assert_array_equal(data["controller_state"], res.controller_state)


# --------------------------------------------------------------------------- writing safely


def test_check_save_target(tmp_path):
    target = check_save_target(tmp_path / "a" / "b")
    assert target == tmp_path / "a" / "b"
    assert target.is_dir()
    make_result(n_samples=5).save(target, overwrite=True)
    with pytest.raises(OutputError, match="already holds a result"):
        check_save_target(target)
    assert check_save_target(target, overwrite=True) == target


def test_save_refuses_to_overwrite(tmp_path):
    out = make_result(n_samples=20).save(tmp_path / "run")
    before = {name: (out / name).read_bytes() for name in listing(out)}
    with pytest.raises(OutputExistsError, match=r"result\.npz exists; pass overwrite=True") as info:
        make_result(n_samples=30).save(out)
    # the command line names its own flag (impedance.cli), from the same error
    assert info.value.message("--force").endswith("exists; pass --force to replace it")
    assert "overwrite=True" not in info.value.message("--force")
    assert {name: (out / name).read_bytes() for name in listing(out)} == before


def test_save_refuses_to_overwrite_a_lone_meta_json(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    (out / "meta.json").write_text("{}")
    with pytest.raises(OutputExistsError, match=r"meta\.json exists"):
        make_result(n_samples=20).save(out)
    assert listing(out) == ["meta.json"]


def test_save_overwrite_replaces_the_result(tmp_path):
    out = make_result(n_samples=20, seed=1).save(tmp_path / "run")
    new = make_result(n_samples=30, n=3, seed=2, controller="force-tracking")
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
        fh.write('{"format_version": "2", ')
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


# --------------------------------------------------------------------------- loading refuses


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
    (out / "meta.json").write_bytes(b'{"a": "\xff"}')
    with pytest.raises(InvalidInputError, match="not valid JSON"):
        SimulationResult.load(out)
    (out / "meta.json").write_text("[1, 2]")
    with pytest.raises(InvalidInputError, match="expected a JSON object"):
        SimulationResult.load(out)

    out = make_result(n_samples=20).save(tmp_path / "run3")
    meta = json.loads((out / "meta.json").read_text())
    del meta["stats"]
    (out / "meta.json").write_text(json.dumps(meta))
    with pytest.raises(InvalidInputError, match=r"run3: missing stats"):
        SimulationResult.load(out)


@pytest.mark.parametrize("version", ["3", "0", 2, None, "2.0"])
def test_unknown_format_version_is_refused_naming_the_readable_ones(tmp_path, version):
    out = make_result(n_samples=20).save(tmp_path / "run")
    _edit_meta(out, format_version=version)
    with pytest.raises(InvalidInputError) as info:
        SimulationResult.load(out)
    text = str(info.value)
    assert f"unsupported format_version {version!r}" in text
    assert "reads formats 1, 2" in text
    assert str(out / "meta.json") in text


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"controller": "adaptive"}, "controller.diagnostics must be a table"),
        ({"controller": {"kind": "adaptive"}}, "controller.diagnostics must be a table"),
        (
            {"controller": {"kind": "x", "diagnostics": {"u0": {"unit": "m"}}}},
            "bad spec of diagnostic 'u0'",
        ),
        (
            {
                "controller": {
                    "kind": "x",
                    "diagnostics": {"zz": {"unit": "", "label": "", "kind": "task"}},
                }
            },
            "missing the array of diagnostic 'zz'",
        ),
        ({"robot": {"urdf": "planar_2link.urdf"}}, "robot: missing source"),
        ({"robot": "planar_2link.urdf"}, "robot: expected a table"),
    ],
    ids=["not-table", "no-diagnostics", "bad-spec", "no-array", "old-robot-table", "robot-str"],
)
def test_load_rejects_bad_controller_or_robot_metadata(tmp_path, change, match):
    out = make_result(n_samples=20).save(tmp_path / "run")
    _edit_meta(out, **change)
    with pytest.raises(InvalidInputError, match=match):
        SimulationResult.load(out)


def test_load_rejects_bad_npz(tmp_path):
    res = make_result(n_samples=20)
    out = res.save(tmp_path / "run")
    stored = {
        **res.arrays(),
        "controller_state": res.controller_state,
        **{f"diagnostics.{name}": arr for name, arr in res.diagnostics.items()},
    }

    arrays = {k: v for k, v in stored.items() if k != "diagnostics.varpi"}
    np.savez_compressed(out / "result.npz", **arrays)
    with pytest.raises(InvalidInputError, match=r"missing the array of diagnostic 'varpi'"):
        SimulationResult.load(out)

    arrays = {k: v for k, v in stored.items() if k not in ("dq", "controller_state")}
    np.savez_compressed(out / "result.npz", **arrays)
    with pytest.raises(InvalidInputError, match=r"missing dq, controller_state"):
        SimulationResult.load(out)

    arrays = dict(stored, **{"diagnostics.u0": np.zeros((20, 3))})
    np.savez_compressed(out / "result.npz", **arrays)
    with pytest.raises(InvalidInputError, match=r"diagnostics\['u0'\] \(.*expected shape"):
        SimulationResult.load(out)

    arrays = dict(stored, q=np.zeros((20, 3)))
    np.savez_compressed(out / "result.npz", **arrays)
    with pytest.raises(InvalidInputError, match=r"dq \(.*expected shape"):
        SimulationResult.load(out)

    arrays = dict(stored, **{"diagnostics.u0": np.array([{"a": 1}] * 20, dtype=object)})
    np.savez_compressed(out / "result.npz", **arrays)
    with pytest.raises(InvalidInputError, match="not a readable result archive"):
        SimulationResult.load(out)

    (out / "result.npz").write_bytes(b"garbage, not a zip file")
    with pytest.raises(InvalidInputError, match=r"not a result archive \(not a zip file\)"):
        SimulationResult.load(out)


def _corrupt_member(npz: Path, member: str, where: str) -> None:
    """Flip 16 bytes inside the compressed data of ``member`` (not the zip
    directory): at its ``"start"`` (the deflate block header: zlib fails) or
    in its ``"middle"`` (it inflates, to bytes whose CRC does not match)."""
    with zipfile.ZipFile(npz) as archive:
        info = archive.getinfo(member)
    assert info.compress_type == zipfile.ZIP_DEFLATED
    data = bytearray(npz.read_bytes())
    offset = info.header_offset
    assert data[offset : offset + 4] == b"PK\x03\x04"  # the member's local header
    name_len = int.from_bytes(data[offset + 26 : offset + 28], "little")
    extra_len = int.from_bytes(data[offset + 28 : offset + 30], "little")
    start = offset + 30 + name_len + extra_len
    assert info.compress_size > 64
    first = start if where == "start" else start + info.compress_size // 2
    for k in range(first, first + 16):
        data[k] ^= 0xFF
    npz.write_bytes(bytes(data))


@pytest.mark.parametrize(
    ("where", "underlying"), [("start", zlib.error), ("middle", zipfile.BadZipFile)]
)
@pytest.mark.parametrize("member", ["q.npy", "diagnostics.A_hat.npy"])
def test_corrupt_compressed_member_is_a_short_invalid_input_error(
    tmp_path, member, where, underlying
):
    folder = make_result(n_samples=400).save(tmp_path / "run")
    copy = tmp_path / "copy"
    shutil.copytree(folder, copy)
    _corrupt_member(copy / "result.npz", member, where)
    with zipfile.ZipFile(copy / "result.npz") as archive:  # the directory is intact...
        assert member in archive.namelist()
        with pytest.raises(underlying):  # ...the member's data is not
            archive.read(member)
    with pytest.raises(InvalidInputError) as info:
        SimulationResult.load(copy)
    text = str(info.value)
    assert str(copy / "result.npz") in text
    assert "not a readable result archive" in text
    assert "damaged" in text
    # Short: the path, the reason and the advice, not the raw bytes (path + 400).
    assert len(text) < len(str(copy / "result.npz")) + 400, text
    # No zlib/zip traceback chained under it.
    assert info.value.__cause__ is None
    assert info.value.__suppress_context__ is True
    # The original is untouched.
    SimulationResult.load(folder)


def test_read_folder_gives_format_2(tmp_path):
    res = make_result(n_samples=20, controller="classical")
    arrays, meta = storage.read_folder(res.save(tmp_path / "run"))
    assert meta["format_version"] == "2"
    assert set(arrays) == {*FIELDS, "controller_state", "diagnostics.u0", "diagnostics.c"}


def test_a_save_removes_the_temporary_files_of_a_killed_save(tmp_path):
    """A process killed while saving leaves `.result.npz.<pid>.<hex>.tmp`; the
    next save into the folder, with overwrite or not, removes it."""
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    out = tmp_path / "run"
    out.mkdir()
    stale = out / f".result.npz.{proc.pid}.89abcdef{TEMP_SUFFIX}"
    stale.write_bytes(b"half an archive")
    make_result(n_samples=20).save(out)
    assert listing(out) == ["meta.json", "result.npz"]
    stale.write_bytes(b"half an archive")
    make_result(n_samples=20).save(out, overwrite=True)
    assert listing(out) == ["meta.json", "result.npz"]
