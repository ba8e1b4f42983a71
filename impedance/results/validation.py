"""Checks of a result's arrays at construction: every field real, finite and
of the shape its kind and the run's ``N, n, m`` give (``t`` strictly
increasing), and the contact record (:class:`~impedance.results.result.SimulationResult`
calls these; each raises :class:`~impedance.errors.InvalidInputError` naming
the field and the expected shape)."""

from __future__ import annotations

from typing import Any

import numpy as np

from .._validate import readonly
from ..errors import InvalidInputError
from ..signals import expected_shape
from .fields import CONTROLLER_STATE, FIELDS

__all__ = ["check_arrays", "contact_record"]


def as_float_array(value: Any, name: str) -> np.ndarray:
    """``value`` as a new float64 array (never a view of the caller's data)."""
    spec = FIELDS.get(name, CONTROLLER_STATE)
    try:
        arr = np.array(value)
    except (TypeError, ValueError) as exc:  # ragged nested lists
        raise InvalidInputError(f"{name} ({spec.label}): not an array of numbers ({exc})") from None
    if arr.dtype.kind not in "iuf":
        raise InvalidInputError(
            f"{name} ({spec.label}): expected real numbers, got an array of dtype {arr.dtype}"
        )
    return arr.astype(float, copy=False) if arr.dtype != np.float64 else arr


def check_arrays(fields: Any, controller_state: Any) -> dict[str, np.ndarray]:
    """The plant's fields (attributes of ``fields`` named as in :data:`FIELDS`)
    and ``controller_state`` (``None``: k = 0) as new float64 arrays, checked:
    shapes from ``t`` (N,), ``q`` (N, n), ``r`` (N, m), finite values, ``t``
    strictly increasing."""
    arrays = {name: as_float_array(getattr(fields, name), name) for name in FIELDS}
    t, q, r = arrays["t"], arrays["q"], arrays["r"]
    if t.ndim != 1 or t.shape[0] < 1:
        raise InvalidInputError(f"t (time): expected shape (N,) with N >= 1 samples, got {t.shape}")
    N = t.shape[0]
    if q.ndim != 2 or q.shape[0] != N or q.shape[1] < 1:
        raise InvalidInputError(
            f"q (joint position): expected shape (N, n) = ({N}, n) with N = len(t), got {q.shape}"
        )
    if r.ndim != 2 or r.shape[0] != N or r.shape[1] < 1:
        raise InvalidInputError(
            f"r (tip position): expected shape (N, m) = ({N}, m) with N = len(t), got {r.shape}"
        )
    n, m = q.shape[1], r.shape[1]
    state = np.zeros((N, 0)) if controller_state is None else controller_state
    arrays["controller_state"] = as_float_array(state, "controller_state")
    if arrays["controller_state"].ndim != 2:
        raise InvalidInputError(
            f"controller_state ({CONTROLLER_STATE.label}): expected shape (N, k) = ({N}, k), "
            f"got {arrays['controller_state'].shape}"
        )
    for name, arr in arrays.items():
        spec = FIELDS.get(name, CONTROLLER_STATE)
        k = arr.shape[1] if arr.ndim == 2 else None
        expected = expected_shape(spec.kind, N, n, m, k)
        if arr.shape != expected:
            raise InvalidInputError(
                f"{name} ({spec.label}): expected shape {_symbolic(spec.kind)} = {expected} "
                f"(N={N} samples, n={n} joints, m={m} task axes), got {arr.shape}"
            )
        check_finite(name, spec.label, arr, t)
    if N > 1 and not np.all(np.diff(t) > 0.0):
        k = int(np.argmin(np.diff(t) > 0.0))
        raise InvalidInputError(
            f"t (time): must be strictly increasing; t[{k}] = {t[k]:.9g} s, "
            f"t[{k + 1}] = {t[k + 1]:.9g} s"
        )
    return arrays


def _symbolic(kind: str) -> str:
    return {"time": "(N,)", "joint": "(N, n)", "task": "(N, m)", "vector": "(N, k)"}.get(
        kind, "(N, m, m)"
    )


def check_finite(name: str, label: str, arr: np.ndarray, t: np.ndarray) -> None:
    if np.all(np.isfinite(arr)):
        return
    bad = tuple(int(i) for i in np.argwhere(~np.isfinite(arr))[0])
    when = f" (t = {t[bad[0]]:.6g} s)" if name != "t" else ""
    raise InvalidInputError(
        f"{name} ({label}): must be finite; first non-finite value {arr[bad]} at index {bad}{when}"
    )


def contact_record(state: Any, spans: Any, t: np.ndarray) -> tuple[Any, Any]:
    """The contact state (N,) bool and intervals (K, 2) [s], checked (read-only
    copies), or ``(None, None)``."""
    if state is None and spans is None:
        return None, None
    if state is None or spans is None:
        raise InvalidInputError(
            "contact_state and contact_intervals: give both (a unilateral contact) or neither"
        )
    state_arr = np.array(state)
    if state_arr.dtype != bool or state_arr.shape != t.shape:
        raise InvalidInputError(
            f"contact_state (in contact at each sample): expected {t.shape} booleans, got "
            f"{state_arr.dtype} of shape {state_arr.shape}"
        )
    try:
        spans_arr = np.array(spans, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"contact_intervals: not an array of times [s] ({exc})") from None
    if spans_arr.size == 0:
        spans_arr = spans_arr.reshape(0, 2)
    if spans_arr.ndim != 2 or spans_arr.shape[1] != 2:
        raise InvalidInputError(
            f"contact_intervals (start, end of each contact [s]): expected shape (K, 2), got "
            f"{spans_arr.shape}"
        )
    flat = spans_arr.ravel()
    if not (np.all(np.isfinite(flat)) and np.all(np.diff(flat) >= 0.0)):
        raise InvalidInputError(
            "contact_intervals: must be finite, each start <= its end <= the next start, got "
            f"{spans_arr.tolist()[:5]}"
        )
    if len(flat) and (flat[0] < t[0] - 1e-9 or flat[-1] > t[-1] + 1e-9):
        raise InvalidInputError(
            f"contact_intervals: must lie within the run [{t[0]:.6g}, {t[-1]:.6g}] s, got "
            f"[{flat[0]:.6g}, {flat[-1]:.6g}] s"
        )
    return readonly(state_arr), readonly(spans_arr)
