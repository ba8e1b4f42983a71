"""impedance.io: atomic file writes and JSON for metadata."""

from __future__ import annotations

import errno
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from impedance.errors import InvalidInputError, OutputError
from impedance.io import (
    TEMP_SUFFIX,
    atomic_write,
    atomic_write_text,
    json_copy,
    json_default,
    make_dir,
    os_reason,
    remove_stale_temps,
    write_json,
    write_temp,
)


def listing(directory: Path) -> list[str]:
    return sorted(p.name for p in directory.iterdir())


# --------------------------------------------------------------------------- atomic writes


def test_atomic_write_creates_parents_and_returns_the_path(tmp_path):
    target = tmp_path / "a" / "b" / "file.bin"
    assert atomic_write(target, lambda fh: fh.write(b"\x00\x01")) == target
    assert target.read_bytes() == b"\x00\x01"
    assert listing(target.parent) == ["file.bin"]


def test_atomic_write_replaces_and_readers_never_see_a_part(tmp_path):
    target = tmp_path / "file.txt"
    target.write_text("old")
    seen = []

    def write(fh):
        fh.write(b"new, ")
        seen.append(target.read_text())  # mid-write, the target is still the old file
        fh.write(b"complete")

    atomic_write(target, write)
    assert seen == ["old"]
    assert target.read_text() == "new, complete"
    assert listing(tmp_path) == ["file.txt"]


def test_failed_write_keeps_the_old_file_and_leaves_no_temporary(tmp_path):
    target = tmp_path / "file.txt"
    target.write_text("old")

    def write(fh):
        fh.write(b"partial")
        raise RuntimeError("disk on fire")

    with pytest.raises(RuntimeError, match="disk on fire"):  # not an OSError: propagates as is
        atomic_write(target, write)
    assert target.read_text() == "old"
    assert listing(tmp_path) == ["file.txt"]


def test_os_errors_become_output_errors_with_path_and_reason(tmp_path, monkeypatch):
    def write(fh):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    with pytest.raises(OutputError, match="No space left on device") as info:
        atomic_write(tmp_path / "x.bin", write)
    assert str(tmp_path / "x.bin") in str(info.value)
    assert listing(tmp_path) == []

    def replace(src, dst):
        raise OSError(errno.EIO, os.strerror(errno.EIO))

    monkeypatch.setattr(os, "replace", replace)
    with pytest.raises(OutputError, match=os.strerror(errno.EIO)):
        atomic_write(tmp_path / "y.bin", lambda fh: fh.write(b"y"))
    monkeypatch.undo()
    assert listing(tmp_path) == []  # the temporary file was removed


def test_atomic_write_into_a_file_is_an_output_error(tmp_path):
    afile = tmp_path / "afile"
    afile.write_text("x")
    with pytest.raises(OutputError, match="cannot create folder") as info:
        atomic_write(afile / "sub" / "x.bin", lambda fh: None)
    assert os.strerror(errno.ENOTDIR) in str(info.value)
    assert afile.read_text() == "x"


def test_atomic_write_text_is_utf8(tmp_path):
    path = atomic_write_text(tmp_path / "t.md", "‖e‖ τ\n")
    assert path.read_bytes() == "‖e‖ τ\n".encode()


def test_write_temp_is_hidden_beside_the_target(tmp_path):
    target = tmp_path / "result.npz"
    tmp = write_temp(target, lambda fh: fh.write(b"data"))
    assert tmp.parent == tmp_path
    assert re.fullmatch(rf"\.result\.npz\.{os.getpid()}\.[0-9a-f]{{8}}\{TEMP_SUFFIX}", tmp.name)
    assert tmp.read_bytes() == b"data"
    assert not target.exists()
    other = write_temp(target, lambda fh: None)
    assert other != tmp  # a fresh name each time


def test_write_temp_removes_its_file_on_failure(tmp_path):
    def write(fh):
        fh.write(b"x")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        write_temp(tmp_path / "t", write)
    assert listing(tmp_path) == []


def test_make_dir_and_os_reason(tmp_path):
    make_dir(tmp_path / "p" / "q")
    assert (tmp_path / "p" / "q").is_dir()
    make_dir(tmp_path / "p" / "q")  # exists: fine
    (tmp_path / "f").write_text("")
    with pytest.raises(OutputError, match=rf"cannot create folder {re.escape(str(tmp_path))}"):
        make_dir(tmp_path / "f" / "g")
    assert os_reason(OSError(errno.EACCES, "Permission denied")) == "Permission denied"
    assert os_reason(OSError("plain text")) == "plain text"


# --------------------------------------------------------------------------- JSON


def test_json_copy_normalises_and_copies():
    inner = {"t": (1, 2)}
    value = {
        "a": np.float64(1.5),
        "n": np.int64(3),
        "arr": np.array([[1.0, 2.0]]),
        "path": Path("/x/y"),
        "inner": inner,
    }
    copy = json_copy(value, "stats")
    assert copy == {"a": 1.5, "n": 3, "arr": [[1.0, 2.0]], "path": "/x/y", "inner": {"t": [1, 2]}}
    assert type(copy["n"]) is int
    inner["t"] = "changed"
    assert copy["inner"] == {"t": [1, 2]}


@pytest.mark.parametrize(
    ("value", "match"),
    [
        ([1, 2], "stats: expected a dict, got list"),
        ({"x": float("nan")}, "stats must be JSON-serialisable"),
        ({"x": float("inf")}, "stats must be JSON-serialisable"),
        ({"x": object()}, "stats must be JSON-serialisable"),
        ({"x": {1, 2}}, "stats must be JSON-serialisable"),
    ],
)
def test_json_copy_rejects(value, match):
    with pytest.raises(InvalidInputError, match=match):
        json_copy(value, "stats")


def test_json_default():
    assert json_default(np.float32(0.5)) == 0.5
    assert json_default(np.arange(3)) == [0, 1, 2]
    assert json_default(Path("a") / "b") == os.path.join("a", "b")
    with pytest.raises(TypeError, match="is not JSON-serialisable"):
        json_default(object())


def test_write_json(tmp_path):
    path = write_json(tmp_path / "d" / "meta.json", {"x": np.float64(0.25), "l": (1, 2)})
    assert path.read_text().endswith("\n")
    assert json.loads(path.read_text()) == {"x": 0.25, "l": [1, 2]}
    with pytest.raises(ValueError, match=r"(?i)float|finite|nan"):  # finite numbers only
        write_json(tmp_path / "bad.json", {"x": float("nan")})
    assert not (tmp_path / "bad.json").exists()


# ------------------------------------------------- stale temporary files


def _dead_pid() -> int:
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


def test_remove_stale_temps_takes_only_the_package_files_of_dead_processes(tmp_path):
    """Of write_temp's names (.<target>.<pid>.<8 hex>.tmp), those whose process
    is gone; never a live process's (a save in progress), this process's, or
    another name."""
    dead = _dead_pid()
    stale = [
        tmp_path / f".result.npz.{dead}.0a1b2c3d{TEMP_SUFFIX}",
        tmp_path / f"..x.{dead}.ffffffff.tmp",
    ]
    kept = [
        tmp_path / f".result.npz.{os.getpid()}.0a1b2c3d{TEMP_SUFFIX}",  # this process
        tmp_path / f".meta.json.{os.getppid()}.0a1b2c3d{TEMP_SUFFIX}",  # a live one
        tmp_path / f".result.npz.{dead}.0A1B2C3D{TEMP_SUFFIX}",  # not lower-case hex
        tmp_path / f".result.npz.{dead}.0a1b2c{TEMP_SUFFIX}",  # 6 hex digits
        tmp_path / f"result.npz.{dead}.0a1b2c3d{TEMP_SUFFIX}",  # not hidden
        tmp_path / f".result.npz.{dead}.0a1b2c3d.tmp.bak",
        tmp_path / "result.npz",
    ]
    for path in stale + kept:
        path.write_text("x")
    (tmp_path / f".dir.{dead}.0a1b2c3d{TEMP_SUFFIX}").mkdir()  # a folder: never removed
    assert sorted(remove_stale_temps(tmp_path)) == sorted(stale)
    assert all(p.exists() for p in kept)
    assert remove_stale_temps(tmp_path) == []
    assert remove_stale_temps(tmp_path / "missing") == []


def test_a_real_temp_name_matches_the_pattern(tmp_path):
    """write_temp's own names are what remove_stale_temps recognises (here with
    this process's pid, so kept; a dead pid in their place is removed)."""
    tmp = write_temp(tmp_path / "data.bin", lambda fh: fh.write(b"x"))
    assert remove_stale_temps(tmp_path) == []
    dead = tmp.with_name(tmp.name.replace(f".{os.getpid()}.", f".{_dead_pid()}."))
    tmp.rename(dead)
    assert remove_stale_temps(tmp_path) == [dead]
