"""Writing files safely, and JSON for metadata.

* :func:`atomic_write` / :func:`atomic_write_text`: a temporary file beside the
  target, synced, then ``os.replace``: readers see the old file or the whole
  new one, never a part;
* :func:`write_temp`: the first half of that, for callers that place several
  files in an order of their own (a result's ``result.npz`` before its
  ``meta.json``);
* :func:`remove_stale_temps`: the temporary files a killed process left in a
  folder, removed by the next save into it;
* :func:`make_dir`, :func:`os_reason`: folders and OS error texts for messages;
* :func:`json_copy`, :func:`write_json`: JSON-normalised deep copies (numpy
  scalars and arrays, tuples and paths let in) and atomic JSON files.

Every failure to write is an :class:`~impedance.errors.OutputError` naming the
path and the operating system's reason.
"""

from __future__ import annotations

import json
import os
import re
import secrets
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import IO, Any

import numpy as np

from ._validate import as_path
from .errors import InvalidInputError, OutputError

__all__ = [
    "TEMP_SUFFIX",
    "atomic_write",
    "atomic_write_text",
    "json_copy",
    "json_default",
    "make_dir",
    "os_reason",
    "remove_stale_temps",
    "write_json",
    "write_temp",
]

TEMP_SUFFIX = ".tmp"
"""Temporary files are named ``.<target>.<pid>.<8 hex>.tmp`` beside their target."""

_TEMP_NAME = re.compile(
    r"^\.(?P<target>.+)\.(?P<pid>[0-9]+)\.[0-9a-f]{8}" + re.escape(TEMP_SUFFIX) + "$"
)
"""The package's own temporary file names (:func:`write_temp`), and nothing else."""


def _alive(pid: int) -> bool:
    """Whether a process ``pid`` exists (one we may not signal counts as alive)."""
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError, OSError):
        return True
    return True


def remove_stale_temps(directory: str | os.PathLike[str]) -> list[Path]:
    """Remove the temporary files of :func:`write_temp` that a process which no
    longer runs left in ``directory`` (killed while saving); return them.

    Only names of this package's pattern (``.<target>.<pid>.<8 hex>.tmp``) are
    touched, and only when no process ``pid`` exists: a save in progress in
    another process keeps its file. A folder that does not exist, or cannot
    be listed, has nothing to remove; a file that cannot be removed stays.
    """
    removed: list[Path] = []
    try:
        entries = list(os.scandir(directory))
    except OSError:
        return removed
    for entry in entries:
        match = _TEMP_NAME.match(entry.name)
        if match is None or _alive(int(match["pid"])):
            continue
        try:
            if entry.is_file(follow_symlinks=False):
                os.unlink(entry.path)
                removed.append(Path(entry.path))
        except OSError:
            continue
    return removed


def os_reason(exc: OSError) -> str:
    """The operating system's reason for ``exc``, for a message."""
    return exc.strerror or str(exc)


def make_dir(directory: Path) -> None:
    """Create ``directory`` with its parents, or :class:`OutputError`."""
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"cannot create folder {directory}: {os_reason(exc)}") from exc


def write_temp(target: Path, write: Callable[[IO[bytes]], None]) -> Path:
    """Write a new temporary file beside ``target`` with ``write(fh)``; return its path.

    The file is hidden (leading dot), created with the usual permissions (umask
    applies) and synced to disk. On any failure it is removed and the error re-raised.
    """
    name = f".{target.name}.{os.getpid()}.{secrets.token_hex(4)}{TEMP_SUFFIX}"
    tmp = target.with_name(name)
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0), 0o666)
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return tmp


def atomic_write(target: str | os.PathLike[str], write: Callable[[IO[bytes]], None]) -> Path:
    """Write ``target`` atomically: ``write(fh)`` into a temporary file in the same
    folder, then ``os.replace`` it. Creates missing parent folders.

    Raises :class:`InvalidInputError` when ``target`` is not a path,
    :class:`OutputError` (with the path and the OS reason) when the folder
    cannot be created or written; other exceptions from ``write`` propagate. No
    temporary file is left behind either way.
    """
    target = as_path(target, "path")
    make_dir(target.parent)
    try:
        tmp = write_temp(target, write)
        try:
            os.replace(tmp, target)
        except BaseException:
            tmp.unlink(missing_ok=True)
            raise
    except OSError as exc:
        raise OutputError(f"cannot write {target}: {os_reason(exc)}") from exc
    return target


def atomic_write_text(target: str | os.PathLike[str], text: str) -> Path:
    """:func:`atomic_write` of ``text`` as UTF-8."""
    data = text.encode()

    def write(fh: IO[bytes]) -> None:
        fh.write(data)

    return atomic_write(target, write)


def json_default(value: Any) -> Any:
    """Let numpy scalars and arrays, and paths into JSON (``json.dumps(default=...)``)."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    raise TypeError(f"{type(value).__name__} {value!r} is not JSON-serialisable")


def json_copy(value: Any, name: str) -> dict[str, Any]:
    """A deep, JSON-normalised copy of the dict ``value`` (tuples become lists), or
    :class:`InvalidInputError` naming ``name`` when it is not a JSON-able dict."""
    if not isinstance(value, Mapping):
        raise InvalidInputError(f"{name}: expected a dict, got {type(value).__name__}")
    try:
        text = json.dumps(dict(value), default=json_default, allow_nan=False)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(
            f"{name} must be JSON-serialisable (strings, finite numbers, lists, dicts): {exc}"
        ) from None
    return json.loads(text)


def write_json(path: str | os.PathLike[str], value: Any, *, indent: int = 1) -> Path:
    """``value`` as a JSON file (finite numbers only), written atomically."""
    text = json.dumps(value, indent=indent, default=json_default, allow_nan=False)
    return atomic_write_text(path, text + "\n")
