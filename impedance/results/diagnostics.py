"""A controller's recorded quantities: named arrays with units and labels.

:class:`Diagnostics` is a read-only mapping ``name -> array`` (time along axis
0) that also knows each array's :class:`~impedance.signals.SignalSpec`
(:meth:`Diagnostics.spec`). Which names a run has depends on its controller:
the adaptive law records ``u0, e_m, de_m, varpi, A_hat, B_hat, c_hat``, the
classical impedance ``u0, c``, the force-tracking one also ``z``.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import Any

import numpy as np

from .._validate import readonly
from ..errors import InvalidInputError
from ..signals import KINDS, SignalSpec, expected_shape

__all__ = ["RESERVED", "Diagnostics", "as_diagnostics"]

RESERVED: set[str] = set()
"""Names a diagnostic may not take: the result container's fields and
attributes (filled in by :mod:`impedance.results.result`, which owns them) and
the CSV's ``state`` columns."""


class Diagnostics(Mapping[str, np.ndarray]):
    """Named, unit-annotated arrays of one run (read-only, validated).

    ``arrays`` maps names to arrays of ``N`` samples; ``specs`` gives each
    one's unit, label and shape kind (``"task"`` (N, m), ``"task_matrix"``
    (N, m, m), ``"joint"`` (N, n), ``"scalar"`` (N,), ``"vector"`` (N, k)).
    """

    def __init__(
        self,
        arrays: Mapping[str, Any],
        specs: Mapping[str, SignalSpec],
        *,
        N: int,
        n: int,
        m: int,
    ) -> None:
        if set(arrays) != set(specs):
            raise InvalidInputError(
                f"diagnostics: the arrays {sorted(arrays)} and their specs {sorted(specs)} "
                "must name the same quantities"
            )
        self._arrays: dict[str, np.ndarray] = {}
        self._specs: dict[str, SignalSpec] = {}
        for name, spec in specs.items():
            if not (isinstance(name, str) and name.isidentifier()) or name in RESERVED:
                raise InvalidInputError(
                    f"diagnostics: {name!r} cannot name a diagnostic (a Python identifier, not "
                    f"one of {', '.join(sorted(RESERVED))})"
                )
            if not isinstance(spec, SignalSpec) or spec.kind not in KINDS or spec.kind == "time":
                raise InvalidInputError(f"diagnostics[{name!r}]: bad spec {spec!r}")
            arr = _float_array(arrays[name], f"diagnostics[{name!r}]")
            if spec.kind == "vector" and arr.ndim != 2:
                raise InvalidInputError(
                    f"diagnostics[{name!r}] ({spec.label}): expected shape (N, k), got {arr.shape}"
                )
            k = arr.shape[1] if arr.ndim == 2 else None
            shape = expected_shape(spec.kind, N, n, m, k)
            if arr.shape != shape:
                raise InvalidInputError(
                    f"diagnostics[{name!r}] ({spec.label}): expected shape {shape} for a "
                    f"{spec.kind!r} signal of N={N} samples, got {arr.shape}"
                )
            if not np.all(np.isfinite(arr)):
                raise InvalidInputError(f"diagnostics[{name!r}] ({spec.label}): must be finite")
            self._arrays[name] = readonly(arr)
            self._specs[name] = spec

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self._arrays[name]
        except KeyError:
            have = ", ".join(self._arrays) or "none"
            raise KeyError(f"no diagnostic {name!r}; this run records: {have}") from None

    def __iter__(self) -> Iterator[str]:
        return iter(self._arrays)

    def __len__(self) -> int:
        return len(self._arrays)

    def __repr__(self) -> str:
        return f"Diagnostics({', '.join(self._arrays)})"

    def spec(self, name: str) -> SignalSpec:
        """Unit, label and kind of ``name``."""
        self[name]  # the KeyError with the list of names
        return self._specs[name]

    @property
    def specs(self) -> dict[str, SignalSpec]:
        """Every spec by name (a copy)."""
        return dict(self._specs)

    def __setstate__(self, state: dict[str, Any]) -> None:
        # Unpickled arrays are writable again; keep the read-only promise.
        self.__dict__.update(state)
        for arr in self._arrays.values():
            readonly(arr)


def _float_array(value: Any, name: str) -> np.ndarray:
    """``value`` as a new float64 array, or :class:`InvalidInputError`."""
    try:
        arr = np.array(value)
    except (TypeError, ValueError) as exc:  # ragged nested lists
        raise InvalidInputError(f"{name}: not an array of numbers ({exc})") from None
    if arr.dtype.kind not in "iuf":
        raise InvalidInputError(f"{name}: expected real numbers, got an array of dtype {arr.dtype}")
    return arr.astype(float, copy=True)


def as_diagnostics(value: Any, N: int, n: int, m: int) -> Diagnostics:
    """``value`` (a :class:`Diagnostics` or ``{name: (array, SignalSpec)}``) validated
    against the run's shape."""
    if isinstance(value, Diagnostics):
        return Diagnostics(dict(value), value.specs, N=N, n=n, m=m)
    if not isinstance(value, Mapping):
        raise InvalidInputError(
            f"diagnostics: expected {{name: (array, SignalSpec)}}, got {type(value).__name__}"
        )
    arrays, specs = {}, {}
    for name, item in value.items():
        if not (isinstance(item, tuple) and len(item) == 2 and isinstance(item[1], SignalSpec)):
            raise InvalidInputError(
                f"diagnostics[{name!r}]: expected an (array, SignalSpec) pair, got "
                f"{type(item).__name__}"
            )
        arrays[name], specs[name] = item
    return Diagnostics(arrays, specs, N=N, n=n, m=m)
