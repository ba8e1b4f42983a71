"""A run as a table: one row per sample, one column per scalar of every signal,
written as CSV or given as a pandas ``DataFrame``.

Columns: ``t``; the plant's fields of :data:`~impedance.results.fields.FIELDS`
flattened (joint fields as ``q_1 ... q_n``, task fields as ``r_x, r_y`` with
the task axis names, matrices as ``A_hat_x_y``, row axis then column axis);
then the controller's diagnostics in the same way; then the controller state
as ``state_1 ... state_k``. In the CSV each header carries its column's unit
(``t [s]``, ``q_1 [rad]``, ``f_x [N]``; :func:`csv_headers`), and values have
17 significant digits, so they read back exactly. The ``DataFrame``
(:func:`to_dataframe`; pandas is the optional extra ``impedance[pandas]``)
has the same columns (without units) and values, and each column's unit and
label in ``DataFrame.attrs["units"]`` and ``attrs["labels"]``.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import IO, Any

import numpy as np

from ..errors import InvalidInputError
from ..io import atomic_write
from ..signals import SignalSpec

__all__ = ["column_specs", "csv_columns", "csv_headers", "to_dataframe", "write_csv_table"]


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


def column_specs(
    signals: Iterable[tuple[str, SignalSpec, int]], axes: Sequence[str], n: int
) -> list[tuple[str, SignalSpec]]:
    """Each column of ``signals`` (name, spec, vector length) flattened in
    order, with the spec of the signal it comes from."""
    return [
        (column, spec) for name, spec, k in signals for column in _columns(name, spec, axes, n, k)
    ]


def csv_columns(
    signals: Iterable[tuple[str, SignalSpec, int]], axes: Sequence[str], n: int
) -> list[str]:
    """The headers of ``signals`` (name, spec, vector length) flattened in order."""
    return [column for column, _ in column_specs(signals, axes, n)]


def csv_headers(columns: Sequence[tuple[str, SignalSpec]]) -> list[str]:
    """The CSV headers of :func:`column_specs`' columns: each name with its
    signal's unit in brackets (``"q_1 [rad]"``; a unitless column as it is)."""
    return [f"{name} [{spec.unit}]" if spec.unit else name for name, spec in columns]


def _table(arrays: Mapping[str, np.ndarray]) -> np.ndarray:
    N = len(next(iter(arrays.values())))
    return np.column_stack([arr.reshape(N, -1) for arr in arrays.values()])


def to_dataframe(
    columns: Sequence[tuple[str, SignalSpec]],
    arrays: Mapping[str, np.ndarray],
    attrs: Mapping[str, Any] | None = None,
) -> Any:
    """``arrays`` (each (N, ...), flattened per sample, in order) as a pandas
    ``DataFrame`` under the ``columns`` of :func:`column_specs`, with
    ``attrs["units"]`` and ``attrs["labels"]`` by column and ``attrs`` added.
    Raises :class:`InvalidInputError` when pandas is not installed."""
    try:
        import pandas as pd  # optional: only this function needs it
    except ImportError:
        raise InvalidInputError(
            "to_pandas needs pandas: pip install 'impedance[pandas]' (or pandas itself)"
        ) from None
    names = [name for name, _ in columns]
    frame = pd.DataFrame(_table(arrays), columns=names)
    frame.attrs.update(attrs or {})
    frame.attrs["units"] = {name: spec.unit for name, spec in columns}
    frame.attrs["labels"] = {name: spec.label for name, spec in columns}
    return frame


def write_csv_table(
    path: str | os.PathLike[str], columns: Sequence[str], arrays: Mapping[str, np.ndarray]
) -> Path:
    """Write ``arrays`` (each (N, ...), flattened per sample, in order) under
    ``columns`` as CSV, atomically (parents created; an existing file replaced)."""
    table = _table(arrays)
    header = ",".join(columns)

    def write(fh: IO[bytes]) -> None:
        np.savetxt(fh, table, fmt="%.17g", delimiter=",", header=header, comments="")

    return atomic_write(path, write)
