"""A run as a CSV table: one row per sample, one column per scalar of every signal.

Columns: ``t``; the plant's fields of :data:`~impedance.results.fields.FIELDS`
flattened (joint fields as ``q_1 ... q_n``, task fields as ``r_x, r_y`` with
the task axis names, matrices as ``A_hat_x_y``, row axis then column axis);
then the controller's diagnostics in the same way; then the controller state
as ``state_1 ... state_k``. Values have 17 significant digits, so they read
back exactly.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import IO

import numpy as np

from ..io import atomic_write
from ..signals import SignalSpec

__all__ = ["csv_columns", "write_csv_table"]


def _columns(name: str, spec: SignalSpec, axes: Sequence[str], n: int, k: int) -> list[str]:
    if spec.kind in ("time", "scalar"):
        return [name]
    if spec.kind == "joint":
        return [f"{name}_{j + 1}" for j in range(n)]
    if spec.kind == "task":
        return [f"{name}_{a}" for a in axes]
    if spec.kind == "task_matrix":
        return [f"{name}_{a}_{b}" for a in axes for b in axes]
    return [f"{name}_{j + 1}" for j in range(k)]


def csv_columns(
    signals: Iterable[tuple[str, SignalSpec, int]], axes: Sequence[str], n: int
) -> list[str]:
    """The headers of ``signals`` (name, spec, vector length) flattened in order."""
    columns: list[str] = []
    for name, spec, k in signals:
        columns.extend(_columns(name, spec, axes, n, k))
    return columns


def write_csv_table(
    path: str | os.PathLike[str], columns: Sequence[str], arrays: Mapping[str, np.ndarray]
) -> Path:
    """Write ``arrays`` (each (N, ...), flattened per sample, in order) under
    ``columns`` as CSV, atomically (parents created; an existing file replaced)."""
    N = len(next(iter(arrays.values())))
    table = np.column_stack([arr.reshape(N, -1) for arr in arrays.values()])
    header = ",".join(columns)

    def write(fh: IO[bytes]) -> None:
        np.savetxt(fh, table, fmt="%.17g", delimiter=",", header=header, comments="")

    return atomic_write(path, write)
