"""What a task space is made of: :class:`TaskSpace`.

A task is one frame of the robot seen through some rows of its frame
Jacobian in ``LOCAL_WORLD_ALIGNED`` (the frame's origin, world axes):

* ``"position"``: the frame's translation along some world axes, ``m`` of
  ``x, y, z`` (the paper's planar arm uses ``("x", "y")``; a spatial arm
  ``("x", "y", "z")``). The task point ``r`` is the frame's origin.
* ``"pose"``: the translation along ``x, y, z`` followed by the orientation,
  three angular rows, so ``m = 6``. The translation rows carry the task-space
  law (the paper's adaptive law, or a baseline); the angular rows a fixed
  rotational impedance on the SO(3) log error
  (:mod:`impedance.model.orientation`, :mod:`impedance.control.orientation`).

In both, ``r`` and every task-space vector the laws and the environment see
(``r_d``, ``f``, ``f_d``) have the **translation** dimension
:attr:`TaskSpace.translation_dim`; the Jacobian ``J`` and ``J̇ q̇`` have all
:attr:`TaskSpace.dim` rows. A task needs ``m <= n`` (as many joints as rows
at least: docs/paper-reading.md, "Redundant and spatial arms").
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from ..errors import InvalidInputError

__all__ = ["AXES", "TASK_KINDS", "TaskKind", "TaskSpace", "check_task_axes"]

TaskKind = Literal["position", "pose"]

TASK_KINDS: tuple[str, ...] = ("position", "pose")
"""The kinds of task a robot model can be seen through."""

AXES = ("x", "y", "z")
"""The world translation axes a task can be made of."""

_AXIS_INDEX = {"x": 0, "y": 1, "z": 2}
_ANGULAR_ROWS = (3, 4, 5)
"""The angular rows of a 6 x n frame Jacobian (Pinocchio puts linear first)."""


@dataclass(frozen=True)
class TaskSpace:
    """A task space: its kind and its translation axes (see the module docstring).

    Build it with :meth:`create`, which checks the kind, the axes and
    ``m <= n`` and says what to do when they do not fit the robot.
    """

    kind: TaskKind
    """``"position"`` or ``"pose"``."""
    axes: tuple[str, ...]
    """World translation axes of ``r``, e.g. ``("x", "y")``; all three for a pose."""

    @classmethod
    def create(
        cls,
        kind: Any = "position",
        axes: Sequence[str] | None = None,
        n_joints: int | None = None,
        *,
        robot: str = "the robot",
    ) -> TaskSpace:
        """The task of ``kind`` on ``axes`` (a pose's default and only axes are
        ``x, y, z``; a position task's default ``x, y``), checked against a robot of
        ``n_joints`` joints. Raises :class:`InvalidInputError` naming the key."""
        if not isinstance(kind, str) or kind not in TASK_KINDS:
            raise InvalidInputError(
                f"task: expected one of {', '.join(repr(k) for k in TASK_KINDS)}, got {kind!r}"
            )
        if kind == "pose" and n_joints is not None and n_joints < 6:
            raise InvalidInputError(
                f"task = 'pose' has m = 6 rows (3 translation, 3 orientation) but {robot} "
                f"has only n = {n_joints} joints (m > n): a pose needs 6 joints or more. "
                "A planar arm holds a position task: set task = 'position' with at most "
                f"{n_joints} task_axes"
            )
        if axes is None:
            axes = AXES if kind == "pose" else ("x", "y")
        checked = check_task_axes(axes)
        if kind == "pose" and checked != AXES:
            raise InvalidInputError(
                f"task = 'pose' holds the frame's whole pose: its translation axes are "
                f"x, y, z, got task_axes {list(checked)}; leave task_axes out, or use "
                "task = 'position' for a subset of axes"
            )
        task = cls(kind, checked)  # type: ignore[arg-type]
        if n_joints is not None and task.dim > n_joints:
            raise InvalidInputError(
                f"task_axes {list(checked)} has m = {task.dim} axes but {robot} has only "
                f"n = {n_joints} joints (m > n); choose at most {n_joints} axes"
            )
        return task

    @property
    def is_pose(self) -> bool:
        return self.kind == "pose"

    @property
    def translation_dim(self) -> int:
        """Dimension of ``r`` and of every task vector of the laws (``r_d``, ``f``)."""
        return len(self.axes)

    @property
    def dim(self) -> int:
        """Rows ``m`` of the task Jacobian: the translation's, plus 3 for a pose."""
        return len(self.axes) + (3 if self.is_pose else 0)

    @property
    def translation_rows(self) -> np.ndarray:
        """Indices of the translation rows in a 6-row frame Jacobian."""
        return np.array([_AXIS_INDEX[a] for a in self.axes])

    def to_world(self, vector: Any) -> np.ndarray:
        """A translation vector on the task's axes (a force [N], a normal) as a
        world 3-vector, zero on the axes the task does not have."""
        world = np.zeros(3)
        world[self.translation_rows] = np.asarray(vector, dtype=float)
        return world

    @property
    def rows(self) -> np.ndarray:
        """Indices of the task's rows in a 6-row frame Jacobian (linear, then angular)."""
        angular = _ANGULAR_ROWS if self.is_pose else ()
        return np.array([*self.translation_rows.tolist(), *angular])

    def row_index(self) -> Any:
        """The rows as a slice where they are consecutive (a view of the Jacobian,
        not a copy: an index array costs about 1 us on the hot path), else the array."""
        rows = self.rows
        first = int(rows[0])
        if np.array_equal(rows, np.arange(first, first + len(rows))):
            return slice(first, first + len(rows))
        return rows

    def describe(self) -> str:
        """``"position (x, y)"`` or ``"pose (x, y, z + orientation)"``."""
        axes = ", ".join(self.axes)
        return f"pose ({axes} + orientation)" if self.is_pose else f"position ({axes})"


def check_task_axes(task_axes: Any) -> tuple[str, ...]:
    """``task_axes`` as a tuple of distinct names among ``x, y, z`` (a string
    ``"xy"`` is read as its letters), or :class:`InvalidInputError`."""
    if isinstance(task_axes, str):
        task_axes = tuple(task_axes)
    try:
        axes = tuple(task_axes)
    except TypeError:
        axes = ()
    if not axes or any(a not in AXES for a in axes) or len(set(axes)) != len(axes):
        raise InvalidInputError(
            f"task_axes must be distinct names among 'x', 'y', 'z', got {task_axes!r}"
        )
    return axes
