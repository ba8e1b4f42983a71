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
  solver's statistics (and ``"saturation"``, the actuators' record).

On disk a result is a folder (:mod:`impedance.results.storage`); older formats
are read through a migration.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .._validate import readonly
from ..errors import InvalidInputError
from ..io import json_copy
from ..model.spec import RobotSpec
from ..signals import SignalSpec
from . import storage
from .contact_equilibrium import equilibrium_contact_frame
from .contact_frame import ContactFrame, contact_frame
from .diagnostics import RESERVED, Diagnostics, as_diagnostics
from .export import column_specs, csv_headers, to_dataframe, write_csv_table
from .fields import CONTROLLER_STATE, FIELDS
from .metrics import SETTLING_TOLERANCE, Metrics
from .run_metrics import run_metrics
from .validation import check_arrays, contact_record

if TYPE_CHECKING:  # pragma: no cover - matplotlib is imported only to draw
    from matplotlib.figure import Figure

__all__ = ["SimulationResult"]

_CONTACT_COLUMN = SignalSpec("", "in contact (1) or apart (0)", "scalar")
"""The CSV column of ``contact_state``."""

Signal = tuple[Any, SignalSpec]
"""A diagnostic given to the constructor: its array and its spec."""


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
        arrays = check_arrays(self, self.controller_state)
        t = arrays["t"]
        N, n, m = t.shape[0], arrays["q"].shape[1], arrays["r"].shape[1]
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
        diagnostics = as_diagnostics(self.diagnostics, N, n, m)
        state, spans = contact_record(self.contact_state, self.contact_intervals, t)
        object.__setattr__(self, "contact_state", state)
        object.__setattr__(self, "contact_intervals", spans)
        for name, arr in arrays.items():
            # check_arrays made a copy the caller cannot reach, so read-only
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
        arrays, meta = storage.stored_form(self)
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
            return cls(**storage.constructor_arguments(arrays, meta))
        except InvalidInputError as exc:
            raise InvalidInputError(f"{directory}: {exc}") from None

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
        """The run's :class:`~impedance.results.metrics.Metrics`
        (:func:`~impedance.results.run_metrics.run_metrics`).

        ``window = (t0, t1)`` [s] is the evaluation window of the ``*_max``,
        ``*_rms`` and normal-force metrics (samples with ``t0 <= t <= t1``); by
        default the last 5 s of the run, or the whole run if it is shorter.
        ``settling_tolerance`` [m] is the ‖e‖ threshold of the settling time;
        ``normal`` the constraint normal of the normal-force error. On a
        unilateral surface that error is taken along the surface's normal at
        each sample (``contact_frame()``), ``normal`` unused, and only for a
        controller with a desired force (``regulates_force``; the adaptive
        law has none: nan).

        A run on a unilateral surface (it recorded contact intervals, and its
        ``environment`` names the surface's ``normal``) also gets the contact
        metrics, over their own windows (``Metrics.contact``,
        :mod:`impedance.results.contact_metrics`); their ``f_n`` errors only
        for a controller with a desired force (``regulates_force``).
        """
        return run_metrics(self, window, settling_tolerance=settling_tolerance, normal=normal)

    def contact_frame(self) -> ContactFrame | None:
        """The contact force in the surface's frame at every sample: normal
        ``f_n`` and tangential ``f_t`` forces, the normal and the contact point
        (:func:`~impedance.results.contact_frame.contact_frame`); ``None``
        without a surface (the paper's spring)."""
        return contact_frame(self.r, self.r_e, self.f, self.environment)

    def equilibrium_contact_frame(self) -> ContactFrame | None:
        """The surface's force on the desired motion (``e = 0``) in its frame at
        ``r_d``: the contact force the adaptive law converges to
        (:func:`~impedance.results.contact_equilibrium.equilibrium_contact_frame`);
        ``None`` without a surface."""
        return equilibrium_contact_frame(self.t, self.r_d, self.dr_d, self.r_e, self.environment)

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
