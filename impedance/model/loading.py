"""Where a robot's Pinocchio model comes from, and what a model must be.

* :func:`load_urdf`: a fixed-base URDF file (urdfdom's report on a malformed
  file kept inside the error message);
* :func:`load_example_robot_data`: a robot of ``example-robot-data`` by name,
  with its SRDF reference posture (:mod:`~impedance.model.example_robots`);
* :func:`load_spec`: the description a :class:`~impedance.model.spec.RobotSpec`
  records (the bundled URDF by file name, else by path);
* :func:`check_structure`: what :class:`~impedance.model.robot.RobotModel`
  accepts (joints with ``nq == nv``, at least one, and the task frame; the
  joint limits are checked by :mod:`~impedance.model.joint_limits`).

Joints named in ``locked_joints`` are removed from the model, held at the
robot's reference posture (``pinocchio.buildReducedModel``). Each loader returns
a :class:`LoadedModel`: the Pinocchio model and what a ``RobotModel`` records of
where it came from; ``RobotModel.from_urdf``, ``from_example_robot_data``,
``paper_arm`` and ``from_spec`` construct from it.
"""

from __future__ import annotations

import difflib
from collections.abc import Sequence
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin

from .._native import captured_stderr
from .._validate import quote
from ..errors import InvalidInputError, ModelLoadError, UnknownFrameError
from ..resources import urdf_dir
from . import example_robots
from .spec import RobotSpec

__all__ = [
    "LoadedModel",
    "Source",
    "check_structure",
    "load_example_robot_data",
    "load_spec",
    "load_urdf",
    "nearest",
]

Source = tuple[str, str, tuple[str, ...]]
"""``(kind, name, locked joints)`` of :class:`~impedance.model.spec.RobotSpec`."""


class LoadedModel(NamedTuple):
    """A robot's description, loaded: what a ``RobotModel`` is constructed from."""

    model: pin.Model
    """The fixed-base Pinocchio model, locked joints removed (the caller's to keep)."""
    name: str
    """The default label: the URDF file's stem, or the example-robot-data name."""
    source: Source
    """Where it came from: ``("urdf", file, locked)`` (a bundled file by name, else
    its absolute path) or ``("example_robot_data", name, locked)``."""
    reference_posture: np.ndarray | None
    """The SRDF reference posture [rad] without the locked joints (example-robot-data),
    or ``None`` (a URDF has none)."""


def load_urdf(path: str | Path, locked_joints: Sequence[str] = ()) -> LoadedModel:
    """Load a fixed-base URDF (no floating root joint), ``locked_joints`` removed
    (held at their neutral position)."""
    if not isinstance(path, str | Path):
        raise InvalidInputError(f"path: expected a URDF file path, got {path!r}")
    path = Path(path)
    if not path.is_file():
        raise ModelLoadError(f"URDF file not found: {path}")
    native = captured_stderr()  # urdfdom prints its own report to stderr
    try:
        with native:
            model = pin.buildModelFromUrdf(str(path))
    except Exception as exc:  # Pinocchio raises ValueError/RuntimeError from C++
        raise ModelLoadError(f"could not parse URDF {path}: {exc}{native.detail()}") from exc
    locked = _names(locked_joints, "locked_joints")
    model = _lock(model, locked, pin.neutral(model), str(path))
    return LoadedModel(model, path.stem, ("urdf", _urdf_name(path), locked), None)


def load_example_robot_data(robot: str, locked_joints: Sequence[str] = ()) -> LoadedModel:
    """Load the robot ``robot`` of ``example-robot-data`` (no meshes read), with
    ``locked_joints`` held at its reference posture ``q0`` (its SRDF ``default``
    where it has one); ``q0`` without them is the result's reference posture.
    An unknown robot raises :class:`ModelLoadError` naming the nearest known names."""
    if not isinstance(robot, str):
        raise InvalidInputError(f"robot: expected an example-robot-data name, got {robot!r}")
    known = example_robots.robot_names()
    if robot not in known:
        near = difflib.get_close_matches(robot, known, n=3, cutoff=0.5)
        hint = f"; did you mean {' or '.join(repr(n) for n in near)}?" if near else ""
        raise ModelLoadError(
            f"example_robot_data = {robot!r} is not a robot of example-robot-data{hint} "
            f"Its robots: {', '.join(known)}"
        )
    loaded = example_robots.load_model(robot)  # model and SRDF posture, no meshes
    locked = _names(locked_joints, "locked_joints")
    q0 = loaded.q0
    model = _lock(loaded.model, locked, q0, robot)
    kept = [loaded.model.idx_qs[loaded.model.getJointId(j)] for j in model.names[1:]]
    posture = q0[kept] if model.nq == model.nv else None
    return LoadedModel(model, robot, ("example_robot_data", robot, locked), posture)


def load_spec(spec: RobotSpec, locked_joints: Sequence[str]) -> LoadedModel:
    """Load the description ``spec`` names, with ``locked_joints`` removed.
    Raises :class:`ModelLoadError` for a model that was built in Python (it has
    no description to load)."""
    if spec.source == "urdf":
        bundled = urdf_dir() / spec.name
        return load_urdf(bundled if bundled.is_file() else Path(spec.name), locked_joints)
    if spec.source == "example_robot_data":
        return load_example_robot_data(spec.name, locked_joints)
    raise ModelLoadError(
        f"robot {spec.name!r} was built from a Pinocchio model in Python and has no "
        "description to load again; pass the RobotModel itself"
    )


def check_structure(model: pin.Model, frame: str, robot: str) -> None:
    """Raise :class:`ModelLoadError` unless every joint of ``model`` has
    ``nq == nv`` and there is at least one, :class:`UnknownFrameError` (naming the
    nearest frames) unless it has the frame ``frame``. ``robot`` labels messages."""
    bad = [
        f"{model.names[i]} (nq={j.nq}, nv={j.nv})"
        for i, j in enumerate(model.joints)
        if i > 0 and j.nq != j.nv
    ]
    if bad:
        raise ModelLoadError(
            f"joints with nq != nv are not supported: {', '.join(bad)}. In URDF use "
            "'revolute' joints with wide limits instead of 'continuous'."
        )
    if model.nv == 0:
        raise ModelLoadError("the model has no joints (nv = 0)")
    if not model.existFrame(frame):
        frames = [f.name for f in model.frames]
        raise UnknownFrameError(
            f"frame {frame!r} is not in model {robot!r}{nearest(frame, frames)}; "
            f"its frames are: {', '.join(frames)}"
        )


def nearest(name: str, names: Sequence[str]) -> str:
    """``" (did you mean 'x'?)"`` for the names closest to ``name``, or ``""``."""
    near = difflib.get_close_matches(name, list(names), n=2, cutoff=0.6)
    return f" (did you mean {' or '.join(repr(n) for n in near)}?)" if near else ""


def _names(value: Any, name: str) -> tuple[str, ...]:
    """``value`` as a tuple of distinct joint names, or :class:`InvalidInputError`."""
    names = tuple(value) if isinstance(value, list | tuple) else None
    if names is None or not all(isinstance(v, str) for v in names):
        raise InvalidInputError(f"{name}: expected a list of joint names, got {quote(value)}")
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise InvalidInputError(f"{name}: names {repeated} more than once; name each joint once")
    return names


def _lock(model: pin.Model, locked: tuple[str, ...], q_ref: np.ndarray, where: str) -> pin.Model:
    """``model`` without the joints ``locked`` (held at ``q_ref``), or unchanged."""
    if not locked:
        return model
    names = list(model.names)[1:]
    unknown = [j for j in locked if j not in names]
    if unknown:
        hints = "".join(nearest(j, names) for j in unknown)
        raise ModelLoadError(
            f"locked_joints: {unknown} not among the joints of {where}{hints}; its joints are: "
            f"{names}. Name joints to lock from that list"
        )
    ids = [model.getJointId(j) for j in locked]
    return pin.buildReducedModel(model, ids, q_ref)


def _urdf_name(path: Path) -> str:
    """A bundled URDF's file name (portable across machines), else the absolute path."""
    resolved = path.resolve()
    bundled = urdf_dir().resolve() / resolved.name
    return resolved.name if bundled == resolved else str(resolved)
