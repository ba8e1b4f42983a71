"""The result of one simulation run: the plant's signals, the controller's own
diagnostics and state, and typed metadata.

A :class:`SimulationResult` holds every signal sampled at ``N`` instants (time
along axis 0), for a robot with ``n`` joints and ``m`` task axes, in SI units:

* the plant's fields (:data:`~impedance.results.fields.FIELDS`): ``t, q, dq,
  tau, r, dr, r_d, dr_d, r_e, f, f_d, f_dist, e, de``, the same for every
  controller;
* :attr:`~SimulationResult.diagnostics`: what the controller records, named,
  with units and labels (:class:`~impedance.results.diagnostics.Diagnostics`),
  and :attr:`~SimulationResult.controller_state`, its raw flat state;
* with a unilateral contact, :attr:`~SimulationResult.contact_state` (every
  sample's contact state) and :attr:`~SimulationResult.contact_intervals`
  (the start and end times of each contact, located by the simulator's events);
* :attr:`~SimulationResult.robot`: the :class:`~impedance.model.spec.RobotSpec`
  it ran on, so that it replays on that robot; ``environment``: the contact
  model's description; ``scenario``: the scenario it came from; ``stats``: the
  solver's statistics.

On disk a result is a folder (:mod:`impedance.results.storage`); older formats
are read through a migration.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .._validate import readonly
from .._version import __version__
from ..errors import InvalidInputError
from ..io import json_copy
from ..model.spec import RobotSpec
from ..signals import SignalSpec, expected_shape
from . import storage
from .contact_metrics import compute_contact_metrics
from .diagnostics import RESERVED, Diagnostics
from .export import column_specs, csv_headers, to_dataframe, write_csv_table
from .fields import CONTROLLER_STATE, FIELDS
from .metrics import SETTLING_TOLERANCE, Metrics, compute_metrics

if TYPE_CHECKING:  # pragma: no cover - matplotlib is imported only to draw
    from matplotlib.figure import Figure

__all__ = ["SimulationResult"]

_CONTACT_COLUMN = SignalSpec("", "in contact (1) or apart (0)", "scalar")
"""The CSV column of ``contact_state``."""

Signal = tuple[Any, SignalSpec]
"""A diagnostic given to the constructor: its array and its spec."""


def _as_float_array(value: Any, name: str) -> np.ndarray:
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


@dataclass(frozen=True, eq=False, repr=False)
class SimulationResult:
    """One simulation run: time series (time along axis 0) and metadata.

    Shapes: ``N`` samples, ``n`` joints (from ``q``), ``m`` task axes (from
    ``r``). Every array is converted to float64, checked for shape and
    finiteness, copied and made read-only. ``t`` must be strictly increasing.
    An incomplete run (``complete=False``) is simply shorter; it is validated
    the same way. ``diagnostics`` maps names to ``(array, SignalSpec)`` pairs
    (or is a :class:`Diagnostics`); after construction it is a
    :class:`Diagnostics`, and its arrays are also readable as attributes
    (``result.c_hat``).

    ``scenario``, ``environment`` and ``stats`` are stored as JSON-normalised
    deep copies (tuples become lists), so a save/load round trip gives equal dicts.

    Raises :class:`InvalidInputError` naming the field and the expected shape.
    """

    t: np.ndarray
    """Time [s], (N,), strictly increasing."""
    q: np.ndarray
    """Joint positions [rad], (N, n)."""
    dq: np.ndarray
    """Joint velocities [rad/s], (N, n)."""
    tau: np.ndarray
    """Joint torques commanded by the controller [N m], (N, n)."""
    r: np.ndarray
    """Tip position, world frame, task axes [m], (N, m)."""
    dr: np.ndarray
    """Tip velocity [m/s], (N, m)."""
    r_d: np.ndarray
    """Desired tip position [m], (N, m)."""
    dr_d: np.ndarray
    """Desired tip velocity [m/s], (N, m)."""
    r_e: np.ndarray
    """Rest position of the constraint (environment) [m], (N, m)."""
    f: np.ndarray
    """Contact force on the tip [N], (N, m) (eq. (5) for the paper's contact)."""
    f_d: np.ndarray
    """Desired contact force [N], (N, m)."""
    f_dist: np.ndarray
    """Unmeasured disturbance force acting on the arm [N], (N, m)."""
    e: np.ndarray
    """Position error ``r_d - r`` [m], (N, m)."""
    de: np.ndarray
    """Position error rate [m/s], (N, m)."""
    diagnostics: Any = dataclasses.field(default_factory=dict)
    """The controller's recorded quantities (:class:`Diagnostics` after construction)."""
    controller: str = ""
    """The controller's kind, e.g. ``"adaptive"`` (``""`` when unknown)."""
    controller_parameters: dict[str, Any] = dataclasses.field(default_factory=dict)
    """The controller's constant parameters (``TaskSpaceController.parameters``,
    JSON-serialisable): its gains or target impedance."""
    controller_state: Any = None
    """The controller's flat state over the run [its own units], (N, k); ``None``
    means no state (k = 0)."""
    robot: RobotSpec | None = None
    """The robot the run was made on (``None``: unknown, e.g. a synthetic result)."""
    environment: dict[str, Any] = dataclasses.field(default_factory=dict)
    """The contact model's description (``Contact.as_dict``), JSON-serialisable."""
    scenario: dict[str, Any] = dataclasses.field(default_factory=dict)
    """JSON-serialisable description of the scenario that produced the run."""
    stats: dict[str, Any] = dataclasses.field(default_factory=dict)
    """Solver statistics (JSON-serialisable), e.g. nfev, njev, wall_time_s,
    method, rtol, atol."""
    complete: bool = True
    """False when the run stopped before its horizon."""
    message: str = ""
    """Why the run stopped early, or ``""``."""
    contact_state: Any = None
    """In contact at each sample (the surface pushes), (N,) bool; ``None`` for a
    contact without events (the paper's bilateral spring, always engaged)."""
    contact_intervals: Any = None
    """Start and end time [s] of each contact, (K, 2), in order, from the
    simulator's events (exact, not sampled); a contact still on at the run's
    end ends at ``t[-1]``. ``None`` with ``contact_state``."""

    def __post_init__(self) -> None:
        arrays = {name: _as_float_array(getattr(self, name), name) for name in FIELDS}
        t, q, r = arrays["t"], arrays["q"], arrays["r"]
        if t.ndim != 1 or t.shape[0] < 1:
            raise InvalidInputError(
                f"t (time): expected shape (N,) with N >= 1 samples, got {t.shape}"
            )
        N = t.shape[0]
        if q.ndim != 2 or q.shape[0] != N or q.shape[1] < 1:
            raise InvalidInputError(
                f"q (joint position): expected shape (N, n) = ({N}, n) with N = len(t), "
                f"got {q.shape}"
            )
        if r.ndim != 2 or r.shape[0] != N or r.shape[1] < 1:
            raise InvalidInputError(
                f"r (tip position): expected shape (N, m) = ({N}, m) with N = len(t), got {r.shape}"
            )
        n, m = q.shape[1], r.shape[1]
        state = np.zeros((N, 0)) if self.controller_state is None else self.controller_state
        arrays["controller_state"] = _as_float_array(state, "controller_state")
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
            _check_finite(name, spec.label, arr, t)
        if N > 1 and not np.all(np.diff(t) > 0.0):
            k = int(np.argmin(np.diff(t) > 0.0))
            raise InvalidInputError(
                f"t (time): must be strictly increasing; t[{k}] = {t[k]:.9g} s, "
                f"t[{k + 1}] = {t[k + 1]:.9g} s"
            )
        for name, kind in (("complete", bool | np.bool_), ("message", str), ("controller", str)):
            if not isinstance(getattr(self, name), kind):
                raise InvalidInputError(
                    f"{name}: expected a {kind.__name__ if isinstance(kind, type) else 'bool'}, "
                    f"got {getattr(self, name)!r}"
                )
        if self.robot is not None:
            if not isinstance(self.robot, RobotSpec):
                raise InvalidInputError(
                    f"robot: expected a RobotSpec (or None), got {type(self.robot).__name__}"
                )
            if len(self.robot.task_axes) != m or (
                self.robot.joint_names and len(self.robot.joint_names) != n
            ):
                raise InvalidInputError(
                    f"robot: its {len(self.robot.task_axes)} task axes and "
                    f"{len(self.robot.joint_names)} joints do not fit the run's m={m}, n={n}"
                )
        diagnostics = _diagnostics(self.diagnostics, N, n, m)
        state, spans = _contact_record(self.contact_state, self.contact_intervals, t)
        object.__setattr__(self, "contact_state", state)
        object.__setattr__(self, "contact_intervals", spans)
        for name, arr in arrays.items():
            # _as_float_array made a copy the caller cannot reach, so read-only
            # really means unchanging.
            object.__setattr__(self, name, readonly(arr))
        object.__setattr__(self, "diagnostics", diagnostics)
        for name in ("controller_parameters", "environment", "scenario", "stats"):
            object.__setattr__(self, name, json_copy(getattr(self, name), name))
        object.__setattr__(self, "complete", bool(self.complete))

    def __setstate__(self, state: dict[str, Any]) -> None:
        # Unpickled arrays are writable again; keep the read-only promise.
        for key, value in state.items():
            object.__setattr__(self, key, value)
        for name in (*FIELDS, "controller_state"):
            readonly(getattr(self, name))

    def __getattr__(self, name: str) -> np.ndarray:
        """A diagnostic by attribute, e.g. ``result.c_hat`` for ``result.diagnostics["c_hat"]``."""
        diagnostics = self.__dict__.get("diagnostics")
        if isinstance(diagnostics, Diagnostics) and name in diagnostics:
            return diagnostics[name]
        have = (", ".join(diagnostics) if isinstance(diagnostics, Diagnostics) else "") or "none"
        raise AttributeError(
            f"SimulationResult has no field or diagnostic {name!r} (this run's controller "
            f"{self.__dict__.get('controller') or '?'!r} records: {have})"
        )

    def __repr__(self) -> str:
        status = "complete" if self.complete else f"incomplete: {self.message!r}"
        return (
            f"SimulationResult(scenario={self.name!r}, controller={self.controller!r}, "
            f"N={self.n_samples}, n={self.n_joints}, m={self.task_dim}, "
            f"t=[{self.t[0]:.6g}, {self.t[-1]:.6g}] s, {status})"
        )

    # ----------------------------------------------------------------- shape

    @property
    def n_joints(self) -> int:
        """Number of joints ``n``."""
        return int(self.q.shape[1])

    @property
    def task_dim(self) -> int:
        """Number of task axes ``m``."""
        return int(self.r.shape[1])

    @property
    def n_samples(self) -> int:
        """Number of samples ``N``."""
        return int(self.t.shape[0])

    @property
    def horizon(self) -> float:
        """Time covered [s]: ``t[-1] - t[0]`` (shorter than planned when incomplete)."""
        return float(self.t[-1] - self.t[0])

    @property
    def name(self) -> str:
        """The scenario's name, or ``"simulation"`` when it has none."""
        return self.scenario.get("name") or "simulation"

    @property
    def task_axes(self) -> tuple[str, ...]:
        """Names of the task axes: the robot's (e.g. ``("x", "y")``) when known,
        else ``("1", ..., "m")``."""
        if self.robot is not None:
            return self.robot.task_axes
        return tuple(str(i + 1) for i in range(self.task_dim))

    @property
    def named_axes(self) -> bool:
        """True when the task axes have world names (the robot is known)."""
        return self.robot is not None

    def arrays(self) -> dict[str, np.ndarray]:
        """The plant's array fields by name, in :data:`FIELDS` order (read-only views)."""
        return {name: getattr(self, name) for name in FIELDS}

    def sample(self, t: float) -> int:
        """Index of the sample nearest to time ``t`` [s] (the first or last one
        outside the run's span; the earlier one on a tie)."""
        if isinstance(t, bool) or not isinstance(t, numbers.Real):
            raise InvalidInputError(f"sample: t must be a number [s], got {t!r}")
        t = float(t)
        if not math.isfinite(t):
            raise InvalidInputError(f"sample: t must be finite, got {t}")
        k = int(np.searchsorted(self.t, t))
        if k == 0:
            return 0
        if k >= self.n_samples:
            return self.n_samples - 1
        return k - 1 if t - self.t[k - 1] <= self.t[k] - t else k

    # ----------------------------------------------------------------- files

    def save(self, directory: str | os.PathLike[str], *, overwrite: bool = False) -> Path:
        """Write the result to the folder ``directory`` (created with its parents),
        atomically (:func:`~impedance.results.storage.write_folder`). Returns the
        folder. Raises :class:`~impedance.errors.OutputError` when it holds a
        result and ``overwrite`` is false, or cannot be written."""
        arrays = dict(self.arrays())
        arrays[storage.STATE_ARRAY] = self.controller_state
        for name, arr in self.diagnostics.items():
            arrays[storage.DIAGNOSTIC_PREFIX + name] = arr
        if self.contact_state is not None:
            arrays[storage.CONTACT_STATE] = self.contact_state
            arrays[storage.CONTACT_INTERVALS] = self.contact_intervals
        meta = {
            "format_version": storage.FORMAT_VERSION,
            "package_version": __version__,
            "complete": self.complete,
            "message": self.message,
            "n_samples": self.n_samples,
            "n_joints": self.n_joints,
            "task_dim": self.task_dim,
            "fields": {name: spec.as_dict() for name, spec in FIELDS.items()},
            "controller": {
                "kind": self.controller,
                "parameters": self.controller_parameters,
                "state_size": int(self.controller_state.shape[1]),
                "diagnostics": {
                    name: spec.as_dict() for name, spec in self.diagnostics.specs.items()
                },
            },
            "robot": None if self.robot is None else self.robot.as_dict(),
            "environment": self.environment,
            "scenario": self.scenario,
            "stats": self.stats,
        }
        return storage.write_folder(directory, arrays, meta, overwrite=overwrite)

    @classmethod
    def load(cls, directory: str | os.PathLike[str]) -> SimulationResult:
        """Read a result written by :meth:`save` (or by an older version: see
        :mod:`impedance.results.storage`) from the folder ``directory``.

        Raises :class:`~impedance.errors.OutputError` when the folder or a file is
        missing or unreadable, :class:`InvalidInputError` when their content is
        not a result.
        """
        arrays, meta = storage.read_folder(directory)
        try:
            return cls._from_stored(arrays, meta)
        except InvalidInputError as exc:
            raise InvalidInputError(f"{directory}: {exc}") from None

    @classmethod
    def _from_stored(
        cls, arrays: Mapping[str, np.ndarray], meta: Mapping[str, Any]
    ) -> SimulationResult:
        missing = [name for name in (*FIELDS, storage.STATE_ARRAY) if name not in arrays]
        keys = ("complete", "message", "scenario", "stats", "controller", "robot")
        missing += [key for key in keys if key not in meta]
        if missing:
            raise InvalidInputError(f"missing {', '.join(missing)}")
        controller = meta["controller"]
        if not isinstance(controller, dict) or not isinstance(controller.get("diagnostics"), dict):
            raise InvalidInputError("meta.json: controller.diagnostics must be a table")
        diagnostics = {}
        for name, spec in controller["diagnostics"].items():
            key = storage.DIAGNOSTIC_PREFIX + name
            if key not in arrays:
                raise InvalidInputError(f"missing the array of diagnostic {name!r}")
            try:
                diagnostics[name] = (arrays[key], SignalSpec(**spec))
            except TypeError:
                raise InvalidInputError(f"meta.json: bad spec of diagnostic {name!r}") from None
        robot = meta["robot"]
        return cls(
            **{name: arrays[name] for name in FIELDS},
            diagnostics=diagnostics,
            controller=controller.get("kind", ""),
            controller_parameters=controller.get("parameters", {}),
            controller_state=arrays[storage.STATE_ARRAY],
            robot=None if robot is None else RobotSpec.from_dict(robot),
            environment=meta.get("environment", {}),
            scenario=meta["scenario"],
            stats=meta["stats"],
            complete=meta["complete"],
            message=meta["message"],
            contact_state=arrays.get(storage.CONTACT_STATE),
            contact_intervals=arrays.get(storage.CONTACT_INTERVALS),
        )

    def _columns(self) -> list[tuple[str, SignalSpec]]:
        """The table's columns with the spec of the signal each comes from."""
        k = self.controller_state.shape[1]
        signals = [
            *((name, spec, 0) for name, spec in FIELDS.items()),
            *(
                (name, spec, self.diagnostics[name].shape[-1] if spec.kind == "vector" else 0)
                for name, spec in self.diagnostics.specs.items()
            ),
            ("state", CONTROLLER_STATE, k),
        ]
        if self.contact_state is not None:
            signals.append(("contact_state", _CONTACT_COLUMN, 0))
        return column_specs(signals, self.task_axes, self.n_joints)

    def _table_arrays(self) -> dict[str, np.ndarray]:
        arrays = {**self.arrays(), **self.diagnostics, "state": self.controller_state}
        if self.contact_state is not None:
            arrays["contact_state"] = self.contact_state.astype(float)
        return arrays

    def csv_columns(self) -> list[str]:
        """The column names of :meth:`to_pandas` and, each with its unit in
        brackets, of :meth:`to_csv` (see :mod:`impedance.results.export`)."""
        return [name for name, _ in self._columns()]

    def to_csv(self, path: str | os.PathLike[str]) -> Path:
        """Write every signal as CSV to ``path`` (atomically; parents created; an
        existing file is replaced), one row per sample; with contact phases, a last
        column ``contact_state`` (1 in contact, 0 apart). Returns the path."""
        return write_csv_table(path, csv_headers(self._columns()), self._table_arrays())

    def to_pandas(self) -> Any:
        """Every signal as a ``pandas.DataFrame``: the columns and values of
        :meth:`to_csv`, one row per sample; each column's unit and label in
        ``df.attrs["units"]`` and ``df.attrs["labels"]`` (e.g.
        ``df.attrs["units"]["f_x"] == "N"``), the run's ``name``, ``controller``
        and ``complete`` in ``df.attrs`` too. Needs pandas (``pip install
        'impedance[pandas]'``; else :class:`InvalidInputError`)."""
        attrs = {"name": self.name, "controller": self.controller, "complete": self.complete}
        return to_dataframe(self._columns(), self._table_arrays(), attrs)

    # ----------------------------------------------------------------- analysis

    def metrics(
        self,
        window: tuple[float, float] | None = None,
        *,
        settling_tolerance: float = SETTLING_TOLERANCE,
        normal: Any = None,
    ) -> Metrics:
        """The run's :class:`~impedance.results.metrics.Metrics`.

        ``window = (t0, t1)`` [s] is the evaluation window of the ``*_max``,
        ``*_rms`` and normal-force metrics (samples with ``t0 <= t <= t1``); by
        default the last 5 s of the run, or the whole run if it is shorter.
        ``settling_tolerance`` [m] is the ‖e‖ threshold of the settling time;
        ``normal`` the constraint normal of the normal-force error.

        A run on a unilateral surface (it recorded contact intervals, and its
        ``environment`` names the surface's ``normal``) also gets the contact
        metrics, over their own windows (``Metrics.contact``,
        :mod:`impedance.results.contact_metrics`).
        """
        base = compute_metrics(
            self.t,
            self.e,
            self.f,
            self.f_d,
            self.tau,
            window=window,
            settling_tolerance=settling_tolerance,
            normal=normal,
            complete=self.complete,
            message=self.message,
        )
        surface_normal = self.environment.get("normal")
        if self.contact_state is None or surface_normal is None:
            return base
        contact = compute_contact_metrics(
            self.t,
            self.r,
            self.r_e,
            self.f,
            self.f_d,
            surface_normal,
            self.contact_state,
            self.contact_intervals,
        )
        return dataclasses.replace(base, contact=contact)

    def plot(self, kind: str = "all", **kwargs: Any) -> Figure | dict[str, Figure]:
        """Figures of the run (:func:`impedance.plotting.plot`): ``kind`` is one of
        :data:`impedance.plotting.FIGURE_KINDS` (one figure, ``kwargs`` passed on)
        or ``"all"`` (a dict of every figure that applies to this run)."""
        # The plotting layer is below this one; imported here only because
        # matplotlib costs a third of a second to import and most uses never draw.
        from ..plotting import plot

        return plot(self, kind, **kwargs)


RESERVED.update(
    {"state", *FIELDS, *(f.name for f in dataclasses.fields(SimulationResult))},
    (name for name in dir(SimulationResult) if not name.startswith("__")),
)


def _symbolic(kind: str) -> str:
    return {"time": "(N,)", "joint": "(N, n)", "task": "(N, m)", "vector": "(N, k)"}.get(
        kind, "(N, m, m)"
    )


def _check_finite(name: str, label: str, arr: np.ndarray, t: np.ndarray) -> None:
    if np.all(np.isfinite(arr)):
        return
    bad = tuple(int(i) for i in np.argwhere(~np.isfinite(arr))[0])
    when = f" (t = {t[bad[0]]:.6g} s)" if name != "t" else ""
    raise InvalidInputError(
        f"{name} ({label}): must be finite; first non-finite value {arr[bad]} at index {bad}{when}"
    )


def _contact_record(state: Any, spans: Any, t: np.ndarray) -> tuple[Any, Any]:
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


def _diagnostics(value: Any, N: int, n: int, m: int) -> Diagnostics:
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
