"""A result on disk: the folder layout, its format versions, and reading older ones.

A saved result is a folder with ``result.npz`` (the arrays, no pickles) and
``meta.json`` (everything else, JSON). ``meta.json`` is written last, so a
folder that has it holds a complete save.

Format 2 (written by this version)::

    result.npz   the plant's fields (FIELDS), "controller_state" (N, k),
                 each diagnostic as "diagnostics.<name>", and for a unilateral
                 contact (optional) "contact_state" (N,) bool and
                 "contact_intervals" (K, 2) [s]
    meta.json    format_version "2", package_version, complete, message,
                 n_samples, n_joints, task_dim, fields {name: spec},
                 controller {kind, state_size, parameters, diagnostics {name: spec}},
                 robot (RobotSpec.as_dict, or null), environment, scenario, stats
                 (a value the scenario holds: a reference to its key, references.py)

Format 1 (package 0.1.0 before the layered layout) stored the adaptive law's
``u0, e_m, de_m, varpi, A_hat, B_hat, c_hat`` for every controller (zeros or
constants for the baselines) and no controller state; :func:`migrate` turns
it into format 2 on reading: the adaptive runs keep all seven, the baselines
keep ``u0`` and their offset ``c`` (format 1's ``c_hat``), the controller
state is empty, the robot is the scenario's ``[robot]`` (without joint names).
"""

from __future__ import annotations

import io
import json
import os
import zipfile
import zlib
from collections.abc import Mapping
from pathlib import Path
from typing import IO, Any

import numpy as np

from .._validate import as_matrix, as_path
from .._version import __version__
from ..errors import InvalidInputError, OutputError, OutputExistsError
from ..io import make_dir, os_reason, remove_stale_temps, write_temp
from ..model.spec import RobotSpec
from ..signals import SignalSpec
from .fields import FIELDS
from .references import from_references, to_references

__all__ = [
    "DIAGNOSTIC_PREFIX",
    "FORMAT_VERSION",
    "META_FILE",
    "READABLE_VERSIONS",
    "RESULT_FILE",
    "check_save_target",
    "migrate",
    "read_folder",
    "write_folder",
]

FORMAT_VERSION = "2"
"""Version of the on-disk layout written by :func:`write_folder`."""
READABLE_VERSIONS = ("1", "2")
"""Versions :func:`read_folder` reads (older ones through :func:`migrate`)."""

RESULT_FILE = "result.npz"
META_FILE = "meta.json"
DIAGNOSTIC_PREFIX = "diagnostics."
"""Prefix of the diagnostics' names in ``result.npz``."""
STATE_ARRAY = "controller_state"
CONTACT_STATE = "contact_state"
"""Optional: every sample's contact state (a unilateral contact), (N,) bool."""
CONTACT_INTERVALS = "contact_intervals"
"""Optional, with ``contact_state``: the contact intervals [s], (K, 2)."""

_V1_ADAPTIVE = ("u0", "e_m", "de_m", "varpi", "A_hat", "B_hat", "c_hat")
"""What format 1 stored beyond the plant's fields, for every controller."""
_V1_OFFSET_LABELS = {
    "classical": "impedance offset M_m⁻¹ (f_d − f)",
    "force-tracking": "impedance offset M_m⁻¹ (f_d − f + K_I N z)",
}
"""The labels the baselines give their offset ``c`` (format 1's ``c_hat``)."""


def check_save_target(directory: str | os.PathLike[str], *, overwrite: bool = False) -> Path:
    """Create the folder ``directory`` (with its parents) for a save, and return it.

    Raises :class:`OutputError` when it already holds a result (``result.npz``
    or ``meta.json``) and ``overwrite`` is false, or cannot be created or
    written into (a file is created and removed to find out). Saving checks
    this itself; call it before a long run to fail before the work.
    """
    directory = as_path(directory, "result folder")
    make_dir(directory)
    if not directory.is_dir():
        raise OutputError(f"cannot create folder {directory}: a file of that name exists")
    probe = directory / f".write-test-{os.getpid()}"
    try:
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        raise OutputError(f"cannot write into {directory}: {os_reason(exc)}") from exc
    if not overwrite:
        for path in (directory / RESULT_FILE, directory / META_FILE):
            if path.exists():
                raise OutputExistsError(f"{directory} already holds a result: {path} exists")
    return directory


def write_folder(
    directory: str | os.PathLike[str],
    arrays: Mapping[str, np.ndarray],
    meta: Mapping[str, Any],
    *,
    overwrite: bool = False,
) -> Path:
    """Write ``arrays`` to ``result.npz`` and then ``meta`` to ``meta.json``.

    Each goes to a temporary file in the folder first and is moved into place
    with ``os.replace``; the old ``meta.json`` is removed before the new
    ``result.npz`` goes in, so an old ``meta.json`` never vouches for a new
    ``result.npz``. Temporary files that a killed save left in the folder are
    removed first (:func:`~impedance.io.remove_stale_temps`). On failure no
    temporary file is left and no new file is left half-written. Raises
    :class:`OutputError` (path and OS reason), :class:`OutputExistsError` when
    the folder holds a result and ``overwrite`` is false.
    """
    directory = check_save_target(directory, overwrite=overwrite)
    remove_stale_temps(directory)  # left by a save that was killed
    npz_path, meta_path = directory / RESULT_FILE, directory / META_FILE

    def write_npz(fh: IO[bytes]) -> None:
        np.savez_compressed(fh, **arrays)  # type: ignore[arg-type]  # numpy stubs: **kwargs

    def write_meta(fh: IO[bytes]) -> None:
        text = io.TextIOWrapper(fh, encoding="utf-8", newline="\n")
        try:
            json.dump(meta, text, indent=2, allow_nan=False)
            text.write("\n")
            text.flush()
        finally:
            text.detach()

    temps: list[Path] = []
    placed: list[Path] = []
    try:
        temps.append(write_temp(npz_path, write_npz))
        temps.append(write_temp(meta_path, write_meta))
        meta_path.unlink(missing_ok=True)
        os.replace(temps[0], npz_path)
        placed.append(npz_path)
        os.replace(temps[1], meta_path)
    except BaseException as exc:
        for path in temps:
            path.unlink(missing_ok=True)
        if len(placed) == 1:  # new npz without its meta.json: take it back out
            npz_path.unlink(missing_ok=True)
        if isinstance(exc, OSError):
            where = exc.filename or directory
            raise OutputError(
                f"cannot write the result to {directory} ({where}): {os_reason(exc)}"
            ) from exc
        raise
    return directory


def stored_form(result: Any) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """The arrays of ``result.npz`` and the metadata of ``meta.json`` of
    ``result`` (a :class:`~impedance.results.result.SimulationResult`), in
    format :data:`FORMAT_VERSION`: every parameter once (:func:`.references.to_references`)."""
    arrays = dict(result.arrays())
    arrays[STATE_ARRAY] = result.controller_state
    for name, arr in result.diagnostics.items():
        arrays[DIAGNOSTIC_PREFIX + name] = arr
    if result.contact_state is not None:
        arrays[CONTACT_STATE] = result.contact_state
        arrays[CONTACT_INTERVALS] = result.contact_intervals
    meta = {
        "format_version": FORMAT_VERSION,
        "package_version": __version__,
        "complete": result.complete,
        "message": result.message,
        "n_samples": result.n_samples,
        "n_joints": result.n_joints,
        "task_dim": result.task_dim,
        "fields": {name: spec.as_dict() for name, spec in FIELDS.items()},
        "controller": {
            "kind": result.controller,
            "parameters": to_references(result.controller_parameters, result.scenario),
            "state_size": int(result.controller_state.shape[1]),
            "diagnostics": {
                name: spec.as_dict() for name, spec in result.diagnostics.specs.items()
            },
        },
        "robot": None if result.robot is None else result.robot.as_dict(),
        "environment": to_references(result.environment, result.scenario, "environment"),
        "scenario": result.scenario,
        "stats": result.stats,
    }
    return arrays, meta


def constructor_arguments(
    arrays: Mapping[str, np.ndarray], meta: Mapping[str, Any]
) -> dict[str, Any]:
    """The keyword arguments of :class:`~impedance.results.result.SimulationResult`
    from a folder's arrays and metadata (format 2: :func:`read_folder` migrates
    older ones). Raises :class:`InvalidInputError` naming what is missing."""
    missing = [name for name in (*FIELDS, STATE_ARRAY) if name not in arrays]
    keys = ("complete", "message", "scenario", "stats", "controller", "robot")
    missing += [key for key in keys if key not in meta]
    if missing:
        raise InvalidInputError(f"missing {', '.join(missing)}")
    controller = meta["controller"]
    if not isinstance(controller, dict) or not isinstance(controller.get("diagnostics"), dict):
        raise InvalidInputError("meta.json: controller.diagnostics must be a table")
    diagnostics = {}
    for name, spec in controller["diagnostics"].items():
        key = DIAGNOSTIC_PREFIX + name
        if key not in arrays:
            raise InvalidInputError(f"missing the array of diagnostic {name!r}")
        try:
            diagnostics[name] = (arrays[key], SignalSpec(**spec))
        except TypeError:
            raise InvalidInputError(f"meta.json: bad spec of diagnostic {name!r}") from None
    robot, scenario = meta["robot"], meta["scenario"]
    return dict(
        **{name: arrays[name] for name in FIELDS},
        diagnostics=diagnostics,
        controller=controller.get("kind", ""),
        controller_parameters=from_references(controller.get("parameters", {}), scenario),
        controller_state=arrays[STATE_ARRAY],
        robot=None if robot is None else RobotSpec.from_dict(robot),
        environment=from_references(meta.get("environment", {}), scenario),
        scenario=scenario,
        stats=meta["stats"],
        complete=meta["complete"],
        message=meta["message"],
        contact_state=arrays.get(CONTACT_STATE),
        contact_intervals=arrays.get(CONTACT_INTERVALS),
    )


def read_folder(directory: str | os.PathLike[str]) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """The arrays and metadata of a saved result, in format 2 (older formats migrated).

    Raises :class:`OutputError` when the folder, ``result.npz`` or ``meta.json``
    is missing or unreadable (a folder without ``meta.json`` is an unfinished
    save), :class:`InvalidInputError` when their content is not a result of a
    readable format.
    """
    directory = as_path(directory, "result folder")
    npz_path, meta_path = directory / RESULT_FILE, directory / META_FILE
    if directory.is_file():
        raise OutputError(
            f"cannot load a result from {directory}: it is a file; give the folder that "
            f"holds {RESULT_FILE} and {META_FILE}"
        )
    if not directory.is_dir():
        raise OutputError(f"cannot load a result from {directory}: no such folder")
    if not meta_path.is_file():
        raise OutputError(
            f"cannot load a result from {directory}: {META_FILE} is missing (not a result "
            "folder, or its save did not finish)"
        )
    if not npz_path.is_file():
        raise OutputError(f"cannot load a result from {directory}: {RESULT_FILE} is missing")
    try:
        meta = json.loads(meta_path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise OutputError(f"cannot read {meta_path}: {os_reason(exc)}") from exc
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InvalidInputError(f"{meta_path} is not valid JSON: {_short(exc)}") from None
    except RecursionError:
        raise InvalidInputError(
            f"{meta_path} nests its JSON too deeply to be a result's metadata"
        ) from None
    if not isinstance(meta, dict):
        raise InvalidInputError(f"{meta_path}: expected a JSON object, got {type(meta).__name__}")
    version = meta.get("format_version")
    if version not in READABLE_VERSIONS:
        raise InvalidInputError(
            f"{meta_path}: unsupported format_version {version!r}; this version of "
            f"impedance reads formats {', '.join(READABLE_VERSIONS)}"
        )
    if not zipfile.is_zipfile(npz_path):
        raise InvalidInputError(
            f"{npz_path} is not a result archive (not a zip file); it is damaged or not "
            "written by impedance: run the simulation again"
        )
    try:
        with np.load(npz_path, allow_pickle=False) as data:
            arrays = {name: data[name] for name in data.files}
    except OSError as exc:
        raise OutputError(f"cannot read {npz_path}: {os_reason(exc)}") from exc
    except (ValueError, zipfile.BadZipFile, EOFError, zlib.error) as exc:
        raise InvalidInputError(
            f"{npz_path} is not a readable result archive ({type(exc).__name__}: "
            f"{_short(exc)}); it is damaged: run the simulation again"
        ) from None
    if version == "1":
        arrays, meta = migrate(arrays, meta, where=str(meta_path))
    return arrays, meta


def migrate(
    arrays: Mapping[str, np.ndarray], meta: Mapping[str, Any], *, where: str = "result"
) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """A format-1 result's arrays and metadata in format 2 (see the module docstring)."""
    missing = [key for key in ("complete", "message", "scenario", "stats") if key not in meta]
    missing_arrays = [name for name in (*FIELDS, *_V1_ADAPTIVE) if name not in arrays]
    if missing or missing_arrays:
        raise InvalidInputError(
            f"{where}: not a complete format-1 result (missing {missing + missing_arrays})"
        )
    scenario = meta["scenario"] if isinstance(meta["scenario"], dict) else {}
    controller = scenario.get("controller", {})
    kind = controller.get("kind", "adaptive") if isinstance(controller, dict) else "adaptive"
    v1_specs = meta.get("fields", {})
    names = _V1_ADAPTIVE if kind == "adaptive" else ("u0", "c_hat")
    diagnostics: dict[str, dict[str, str]] = {}
    out = {name: np.asarray(arrays[name]) for name in FIELDS}
    for name in names:
        new = "c" if (kind != "adaptive" and name == "c_hat") else name
        spec = v1_specs.get(name, {})
        diagnostics[new] = {
            "unit": str(spec.get("unit", "")),
            "label": _V1_OFFSET_LABELS.get(kind, "impedance offset")
            if new == "c"
            else str(spec.get("label", name)),
            "kind": str(spec.get("kind", "task")),
        }
        out[DIAGNOSTIC_PREFIX + new] = np.asarray(arrays[name])
    n_samples = len(out["t"])
    out[STATE_ARRAY] = np.zeros((n_samples, 0))
    m = out["r"].shape[1] if out["r"].ndim == 2 else 0
    robot = _v1_robot(scenario)
    stats = dict(meta["stats"]) if isinstance(meta["stats"], dict) else {}
    stats["migrated_from_format"] = "1"
    new_meta = {
        **{key: meta[key] for key in ("complete", "message", "scenario")},
        "format_version": FORMAT_VERSION,
        "package_version": meta.get("package_version"),
        "stats": stats,
        "controller": {
            "kind": kind,
            "state_size": 0,
            "parameters": {},
            "diagnostics": diagnostics,
        },
        "robot": robot,
        "environment": _v1_environment(scenario, m),
    }
    return out, new_meta


def _v1_robot(scenario: Mapping[str, Any]) -> dict[str, Any] | None:
    """The robot of a format-1 result, from its scenario's ``[robot]`` table."""
    robot = scenario.get("robot")
    if not isinstance(robot, dict) or "urdf" not in robot:
        return None
    return {
        "source": "urdf",
        "name": robot["urdf"],
        "frame": robot.get("frame", "tip"),
        "task_axes": list(robot.get("task_axes", ["x", "y"])),
        "gravity": list(robot.get("gravity", [0.0, -9.81, 0.0])),
        "locked_joints": [],
        "joint_names": [],
    }


def _v1_environment(scenario: Mapping[str, Any], m: int) -> dict[str, Any]:
    """The contact of a format-1 result (always eq. 5's spring), from its scenario."""
    env = scenario.get("environment")
    if not isinstance(env, dict) or "stiffness" not in env or m == 0:
        return {}
    try:
        stiffness = as_matrix(env["stiffness"], m, "environment.stiffness").tolist()
    except InvalidInputError:
        return {}
    rest = env.get("rest", {})
    if isinstance(rest, dict):  # per-axis omega and phase, as CosineTrajectory.as_dict writes
        rest = {
            **rest,
            **{
                key: [float(rest[key])] * m if isinstance(rest.get(key), int | float) else rest[key]
                for key in ("omega", "phase")
                if key in rest
            },
        }
    return {"kind": "linear_spring", "stiffness": stiffness, "rest": rest}


MAX_DETAIL = 200
"""At most this many characters of an exception's text go into a message."""


def _short(exc: BaseException) -> str:
    return str(exc) if len(str(exc)) <= MAX_DETAIL else str(exc)[:MAX_DETAIL] + " ..."
