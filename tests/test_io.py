"""impedance.io: atomic file writes and JSON for metadata."""

from __future__ import annotations

import errno
import json
import os
import re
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
