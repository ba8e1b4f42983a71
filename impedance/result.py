"""The result of one simulation run: named, read-only time series plus metadata.

A :class:`SimulationResult` holds every signal of the closed loop sampled at
``N`` instants (time along axis 0), for a robot with ``n`` joints and ``m`` task
axes, in SI units. :data:`FIELDS` describes each array (unit, human-readable
label, kind) and drives validation, CSV headers and plot labels.

Symbols follow the paper (Huang, Ge & Lee):

* ``f = K_e (r_e - r)`` is the contact force on the tip, eq. (5);
* ``e = r_d - r`` the position error, eq. (6);
* ``e_m`` the reference-model error state, eq. (8);
* ``varpi`` the adaptation signal ``ϖ = P₁ᵀ ξ + P₂ᵀ ξ̇`` with ``ξ = e - e_m``;
* ``A_hat``, ``B_hat``, ``c_hat`` the adapted impedance parameters, eqs. (22), (23), (21);
* ``u0 = r̈_d + Â ė + B̂ e - ĉ`` the commanded task acceleration (Section 4).

On disk (:meth:`SimulationResult.save`) a result is a folder with
``result.npz`` (the arrays, no pickles) and ``meta.json`` (scenario, solver
statistics, units, versions). ``meta.json`` is written last, so a folder that
has it holds a complete save.
"""

from __future__ import annotations

import dataclasses
import io
import json
import math
import numbers
import os
import re
import secrets
import zipfile
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any, Literal

import numpy as np

from ._validate import readonly
from .errors import InvalidInputError, OutputError

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

__all__ = [
    "FIELDS",
    "FORMAT_VERSION",
    "FieldSpec",
    "Metrics",
    "SimulationResult",
    "atomic_write",
    "atomic_write_text",
    "check_save_target",
    "metrics_table",
    "render_markdown",
]

FORMAT_VERSION = "1"
"""Version of the on-disk layout written by :meth:`SimulationResult.save`."""

RESULT_FILE = "result.npz"
META_FILE = "meta.json"

SETTLING_TOLERANCE = 1e-3
"""Default ‖e‖ threshold [m] of :attr:`Metrics.settling_time` (1 mm)."""

DEFAULT_METRICS_WINDOW = 5.0
"""Length [s] of the default evaluation window of :meth:`SimulationResult.metrics`."""


@dataclass(frozen=True)
class FieldSpec:
    """What one array of a :class:`SimulationResult` holds.

    ``kind`` fixes the shape: ``"time"`` (N,), ``"joint"`` (N, n), ``"task"``
    (N, m), ``"task_matrix"`` (N, m, m).
    """

    unit: str
    """SI unit, e.g. ``"m/s"``; ``""`` for a quantity whose unit depends on the gains."""
    label: str
    """Human-readable name, e.g. ``"tip position"``."""
    kind: Literal["joint", "task", "task_matrix", "time"]


FIELDS: dict[str, FieldSpec] = {
    "t": FieldSpec("s", "time", "time"),
    "q": FieldSpec("rad", "joint position", "joint"),
    "dq": FieldSpec("rad/s", "joint velocity", "joint"),
    "tau": FieldSpec("N m", "joint torque (commanded)", "joint"),
    "r": FieldSpec("m", "tip position", "task"),
    "dr": FieldSpec("m/s", "tip velocity", "task"),
    "r_d": FieldSpec("m", "desired position", "task"),
    "dr_d": FieldSpec("m/s", "desired velocity", "task"),
    "r_e": FieldSpec("m", "constraint rest position", "task"),
    "f": FieldSpec("N", "contact force", "task"),
    "f_d": FieldSpec("N", "desired contact force", "task"),
    "f_dist": FieldSpec("N", "disturbance force (unmeasured)", "task"),
    "e": FieldSpec("m", "position error", "task"),
    "de": FieldSpec("m/s", "position error rate", "task"),
    "e_m": FieldSpec("m", "reference-model error", "task"),
    "de_m": FieldSpec("m/s", "reference-model error rate", "task"),
    # ϖ = P₁ᵀξ + P₂ᵀξ̇: its unit is that of P₁ times metres; P is only fixed up to Q (eq. 11).
    "varpi": FieldSpec("", "adaptation signal", "task"),
    "A_hat": FieldSpec("1/s", "adapted damping Â", "task_matrix"),
    "B_hat": FieldSpec("1/s^2", "adapted stiffness B̂", "task_matrix"),
    "c_hat": FieldSpec("m/s^2", "adapted offset ĉ", "task"),
    "u0": FieldSpec("m/s^2", "commanded task acceleration", "task"),
}
"""Every array field of :class:`SimulationResult`, in storage and CSV order."""

_META_KEYS = ("scenario", "stats", "complete", "message")


# --------------------------------------------------------------------------- files


def _os_reason(exc: OSError) -> str:
    return exc.strerror or str(exc)


def _write_temp(target: Path, write: Callable[[IO[bytes]], None]) -> Path:
    """Write a new temporary file beside ``target`` with ``write(fh)``; return its path.

    The file is hidden (leading dot), created with the usual permissions (umask
    applies) and synced to disk. On any failure it is removed and the error re-raised.
    """
    tmp = target.with_name(f".{target.name}.{os.getpid()}.{secrets.token_hex(4)}.tmp")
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
    folder, then ``os.replace`` it. Readers see the old file or the whole new one,
    never a part. Creates missing parent folders.

    Raises :class:`OutputError` (with the path and the OS reason) when the folder
    cannot be created or written; other exceptions from ``write`` propagate. No
    temporary file is left behind either way.
    """
    target = Path(target)
    _make_dir(target.parent)
    try:
        tmp = _write_temp(target, write)
        try:
            os.replace(tmp, target)
        except BaseException:
            tmp.unlink(missing_ok=True)
            raise
    except OSError as exc:
        raise OutputError(f"cannot write {target}: {_os_reason(exc)}") from exc
    return target


def atomic_write_text(target: str | os.PathLike[str], text: str) -> Path:
    """:func:`atomic_write` of ``text`` as UTF-8."""
    return atomic_write(target, lambda fh: fh.write(text.encode()))


def check_save_target(directory: str | os.PathLike[str], *, overwrite: bool = False) -> Path:
    """Create the folder ``directory`` (with its parents) for a
    :meth:`SimulationResult.save`, and return it. Raises :class:`OutputError`
    when it already holds a result (``result.npz`` or ``meta.json``) and
    ``overwrite`` is false, or cannot be created. ``save`` checks this itself;
    call it before a long run to fail before the work."""
    directory = Path(directory)
    _make_dir(directory)
    if not overwrite:
        for path in (directory / RESULT_FILE, directory / META_FILE):
            if path.exists():
                raise OutputError(
                    f"{directory} already holds a result: {path} already exists; pass "
                    "overwrite=True (--force on the command line) to replace it"
                )
    return directory


def _make_dir(directory: Path) -> None:
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"cannot create folder {directory}: {_os_reason(exc)}") from exc
    if not directory.is_dir():  # pragma: no cover - mkdir(exist_ok) raises for a file
        raise OutputError(f"cannot create folder {directory}: a file of that name exists")


def _json_default(value: Any) -> Any:
    """Let numpy scalars and arrays, tuples and paths into JSON."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    raise TypeError(f"{type(value).__name__} {value!r} is not JSON-serialisable")


def _json_copy(value: Any, name: str) -> dict[str, Any]:
    """A deep, JSON-normalised copy of the dict ``value`` (tuples become lists)."""
    if not isinstance(value, Mapping):
        raise InvalidInputError(f"{name}: expected a dict, got {type(value).__name__}")
    try:
        text = json.dumps(dict(value), default=_json_default, allow_nan=False)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(
            f"{name} must be JSON-serialisable (strings, finite numbers, lists, dicts): {exc}"
        ) from None
    return json.loads(text)


# --------------------------------------------------------------------------- result


def _as_float_array(value: Any, name: str) -> np.ndarray:
    """``value`` as a new float64 array (never a view of the caller's data)."""
    spec = FIELDS[name]
    try:
        arr = np.array(value)
    except (TypeError, ValueError) as exc:  # ragged nested lists
        raise InvalidInputError(f"{name} ({spec.label}): not an array of numbers ({exc})") from None
    if arr.dtype.kind not in "iuf":
        raise InvalidInputError(
            f"{name} ({spec.label}): expected real numbers, got an array of dtype {arr.dtype}"
        )
    return arr.astype(float, copy=False) if arr.dtype != np.float64 else arr


def _expected_shape(kind: str, N: int, n: int, m: int) -> tuple[tuple[int, ...], str]:
    if kind == "time":
        return (N,), "(N,)"
    if kind == "joint":
        return (N, n), "(N, n)"
    if kind == "task":
        return (N, m), "(N, m)"
    return (N, m, m), "(N, m, m)"


@dataclass(frozen=True, eq=False, repr=False)
class SimulationResult:
    """One simulation run: time series (time along axis 0) and metadata.

    Shapes: ``N`` samples, ``n`` joints (from ``q``), ``m`` task axes (from
    ``r``). Every array is converted to float64, checked for shape and
    finiteness, copied and made read-only. ``t`` must be strictly increasing.
    An incomplete run (``complete=False``) is simply shorter; it is validated
    the same way.

    ``scenario`` and ``stats`` are stored as JSON-normalised deep copies (tuples
    become lists), so a save/load round trip gives equal dicts.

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
    """Contact force on the tip ``K_e (r_e - r)`` [N], (N, m), eq. (5)."""
    f_d: np.ndarray
    """Desired contact force [N], (N, m)."""
    f_dist: np.ndarray
    """Unmeasured disturbance force acting on the arm [N], (N, m)."""
    e: np.ndarray
    """Position error ``r_d - r`` [m], (N, m)."""
    de: np.ndarray
    """Position error rate [m/s], (N, m)."""
    e_m: np.ndarray
    """Reference-model error state [m], (N, m), eq. (8)."""
    de_m: np.ndarray
    """Reference-model error rate [m/s], (N, m), eq. (8)."""
    varpi: np.ndarray
    """Adaptation signal ``ϖ = P₁ᵀ ξ + P₂ᵀ ξ̇``, (N, m) (unit set by ``P``)."""
    A_hat: np.ndarray
    """Adapted impedance parameter ``Â`` [1/s], (N, m, m), eq. (22)."""
    B_hat: np.ndarray
    """Adapted impedance parameter ``B̂`` [1/s^2], (N, m, m), eq. (23)."""
    c_hat: np.ndarray
    """Adapted impedance parameter ``ĉ`` [m/s^2], (N, m), eq. (21)."""
    u0: np.ndarray
    """Commanded task acceleration [m/s^2], (N, m)."""
    scenario: dict[str, Any] = dataclasses.field(default_factory=dict)
    """JSON-serialisable description of the scenario that produced the run."""
    stats: dict[str, Any] = dataclasses.field(default_factory=dict)
    """Solver statistics (JSON-serialisable), e.g. nfev, njev, n_steps, wall_time_s,
    method, rtol, atol."""
    complete: bool = True
    """False when the run stopped before its horizon."""
    message: str = ""
    """Why the run stopped early, or ``""``."""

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
        for name, arr in arrays.items():
            spec = FIELDS[name]
            expected, symbolic = _expected_shape(spec.kind, N, n, m)
            if arr.shape != expected:
                raise InvalidInputError(
                    f"{name} ({spec.label}): expected shape {symbolic} = {expected} "
                    f"(N={N} samples, n={n} joints, m={m} task axes), got {arr.shape}"
                )
            if not np.all(np.isfinite(arr)):
                bad = tuple(int(i) for i in np.argwhere(~np.isfinite(arr))[0])
                when = f" (t = {t[bad[0]]:.6g} s)" if name != "t" else ""
                raise InvalidInputError(
                    f"{name} ({spec.label}): must be finite; first non-finite value "
                    f"{arr[bad]} at index {bad}{when}"
                )
        if N > 1 and not np.all(np.diff(t) > 0.0):
            k = int(np.argmin(np.diff(t) > 0.0))
            raise InvalidInputError(
                f"t (time): must be strictly increasing; t[{k}] = {t[k]:.9g} s, "
                f"t[{k + 1}] = {t[k + 1]:.9g} s"
            )
        if not isinstance(self.complete, bool | np.bool_):
            raise InvalidInputError(f"complete: expected a bool, got {self.complete!r}")
        if not isinstance(self.message, str):
            raise InvalidInputError(f"message: expected a str, got {self.message!r}")
        scenario = _json_copy(self.scenario, "scenario")
        stats = _json_copy(self.stats, "stats")
        _task_axes_from(scenario, m)  # validates robot.task_axes when given
        for name, arr in arrays.items():
            # _as_float_array made a copy the caller cannot reach, so read-only
            # really means unchanging.
            object.__setattr__(self, name, readonly(arr))
        object.__setattr__(self, "scenario", scenario)
        object.__setattr__(self, "stats", stats)
        object.__setattr__(self, "complete", bool(self.complete))

    def __setstate__(self, state: dict[str, Any]) -> None:
        # Unpickled arrays are writable again; keep the read-only promise.
        for key, value in state.items():
            object.__setattr__(self, key, value)
        for name in FIELDS:
            arr = getattr(self, name)
            if arr.flags.writeable:
                readonly(arr)

    def __repr__(self) -> str:
        name = self.name
        status = "complete" if self.complete else f"incomplete: {self.message!r}"
        return (
            f"SimulationResult(scenario={name!r}, N={self.n_samples}, n={self.n_joints}, "
            f"m={self.task_dim}, t=[{self.t[0]:.6g}, {self.t[-1]:.6g}] s, {status})"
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
        """Names of the task axes: the scenario's ``robot.task_axes`` when present,
        else ``("1", ..., "m")``."""
        return _task_axes_from(self.scenario, self.task_dim)

    def arrays(self) -> dict[str, np.ndarray]:
        """The array fields by name, in :data:`FIELDS` order (read-only views)."""
        return {name: getattr(self, name) for name in FIELDS}

    def sample(self, t: float) -> int:
        """Index of the sample nearest to time ``t`` [s] (the first or last one
        outside the run's span; the earlier one on a tie)."""
        if not isinstance(t, numbers.Real):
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

    def _meta(self) -> dict[str, Any]:
        from . import __version__  # lazy: the package imports this module

        return {
            "format_version": FORMAT_VERSION,
            "package_version": __version__,
            "complete": self.complete,
            "message": self.message,
            "n_samples": self.n_samples,
            "n_joints": self.n_joints,
            "task_dim": self.task_dim,
            "fields": {
                name: {"unit": spec.unit, "label": spec.label, "kind": spec.kind}
                for name, spec in FIELDS.items()
            },
            "scenario": self.scenario,
            "stats": self.stats,
        }

    def save(self, directory: str | os.PathLike[str], *, overwrite: bool = False) -> Path:
        """Write the result to the folder ``directory`` (created with its parents).

        Writes ``result.npz`` (``np.savez_compressed``, every array, no pickles)
        and then ``meta.json`` (scenario, stats, complete, message, field units,
        package and format versions). Each goes to a temporary file in the same
        folder first and is moved into place with ``os.replace``; ``meta.json``
        comes last, so a folder with a ``meta.json`` holds a complete save. When
        overwriting, the old ``meta.json`` is removed before the new
        ``result.npz`` goes in. On failure no temporary file is left and no new
        file is left half-written.

        Returns the folder. Raises :class:`OutputError` when ``result.npz`` or
        ``meta.json`` exists and ``overwrite`` is false, or when the folder cannot
        be created or written (with the path and the OS reason).
        """
        directory = check_save_target(directory, overwrite=overwrite)
        npz_path, meta_path = directory / RESULT_FILE, directory / META_FILE
        meta = self._meta()
        arrays = self.arrays()

        def write_npz(fh: IO[bytes]) -> None:
            np.savez_compressed(fh, **arrays)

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
            temps.append(_write_temp(npz_path, write_npz))
            temps.append(_write_temp(meta_path, write_meta))
            meta_path.unlink(missing_ok=True)  # an old meta.json must not vouch for a new npz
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
                    f"cannot write the result to {directory} ({where}): {_os_reason(exc)}"
                ) from exc
            raise
        return directory

    @classmethod
    def load(cls, directory: str | os.PathLike[str]) -> SimulationResult:
        """Read a result written by :meth:`save` from the folder ``directory``.

        Raises :class:`OutputError` when the folder, ``result.npz`` or
        ``meta.json`` is missing or unreadable (a folder without ``meta.json`` is
        an unfinished save), :class:`InvalidInputError` when their content is not
        a result of format version ``"1"``.
        """
        directory = Path(directory)
        npz_path, meta_path = directory / RESULT_FILE, directory / META_FILE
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
            raise OutputError(f"cannot read {meta_path}: {_os_reason(exc)}") from exc
        except (UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise InvalidInputError(f"{meta_path} is not valid JSON: {exc}") from None
        if not isinstance(meta, dict):
            raise InvalidInputError(
                f"{meta_path}: expected a JSON object, got {type(meta).__name__}"
            )
        version = meta.get("format_version")
        if version != FORMAT_VERSION:
            raise InvalidInputError(
                f"{meta_path}: unsupported format_version {version!r}; this version of "
                f"impedance reads format {FORMAT_VERSION!r}"
            )
        missing_meta = [key for key in _META_KEYS if key not in meta]
        if missing_meta:
            raise InvalidInputError(f"{meta_path}: missing key(s) {', '.join(missing_meta)}")
        try:
            with np.load(npz_path, allow_pickle=False) as data:
                names = set(data.files)
                arrays = {name: data[name] for name in FIELDS if name in names}
        except OSError as exc:
            raise OutputError(f"cannot read {npz_path}: {_os_reason(exc)}") from exc
        except (ValueError, zipfile.BadZipFile, EOFError) as exc:
            raise InvalidInputError(f"{npz_path} is not a readable result archive: {exc}") from None
        missing = [name for name in FIELDS if name not in arrays]
        if missing:
            raise InvalidInputError(f"{npz_path}: missing array(s) {', '.join(missing)}")
        try:
            return cls(**arrays, **{key: meta[key] for key in _META_KEYS})
        except InvalidInputError as exc:
            raise InvalidInputError(f"{directory}: {exc}") from None

    def to_csv(self, path: str | os.PathLike[str]) -> Path:
        """Write the arrays as CSV to ``path`` (atomically; parents created; an
        existing file is replaced). Returns the path.

        One row per sample. Columns: ``t``, then every field of :data:`FIELDS`
        flattened: joint fields as ``q_1 ... q_n``, task fields as ``r_x, r_y``
        (the task axis names, see :attr:`task_axes`), matrices as ``A_hat_x_y``
        (row axis, then column axis). Values are written with 17 significant
        digits, so they read back exactly. No comment line.
        """
        columns = self.csv_columns()
        table = np.column_stack([arr.reshape(self.n_samples, -1) for arr in self.arrays().values()])
        header = ",".join(columns)

        def write(fh: IO[bytes]) -> None:
            np.savetxt(fh, table, fmt="%.17g", delimiter=",", header=header, comments="")

        return atomic_write(path, write)

    def csv_columns(self) -> list[str]:
        """The column headers of :meth:`to_csv`."""
        axes = self.task_axes
        joints = [str(i + 1) for i in range(self.n_joints)]
        columns: list[str] = []
        for name, spec in FIELDS.items():
            if spec.kind == "time":
                columns.append(name)
            elif spec.kind == "joint":
                columns.extend(f"{name}_{j}" for j in joints)
            elif spec.kind == "task":
                columns.extend(f"{name}_{a}" for a in axes)
            else:
                columns.extend(f"{name}_{a}_{b}" for a in axes for b in axes)
        return columns

    # ----------------------------------------------------------------- analysis

    def metrics(
        self,
        window: tuple[float, float] | None = None,
        *,
        settling_tolerance: float = SETTLING_TOLERANCE,
    ) -> Metrics:
        """Tracking metrics of the run (see :class:`Metrics`).

        ``window = (t0, t1)`` [s] is the evaluation window of the ``*_max``,
        ``*_rms`` metrics (samples with ``t0 <= t <= t1``); by default the last
        5 s of the run, or the whole run if it is shorter. Peaks, bound, final
        value and settling time always use the whole run.
        ``settling_tolerance`` [m] is the ‖e‖ threshold of the settling time.
        """
        t = self.t
        if window is None:
            t1 = float(t[-1])
            t0 = max(float(t[0]), t1 - DEFAULT_METRICS_WINDOW)
        else:
            try:
                t0, t1 = (float(v) for v in window)
            except (TypeError, ValueError):
                raise InvalidInputError(
                    f"metrics: window must be a pair (t0, t1) of times [s], got {window!r}"
                ) from None
            if not (math.isfinite(t0) and math.isfinite(t1) and t0 <= t1):
                raise InvalidInputError(
                    f"metrics: window must be finite with t0 <= t1, got ({t0}, {t1})"
                )
        if not (isinstance(settling_tolerance, int | float) and settling_tolerance > 0.0):
            raise InvalidInputError(
                f"metrics: settling_tolerance must be a positive number [m], "
                f"got {settling_tolerance!r}"
            )
        inside = (t >= t0) & (t <= t1)
        if not np.any(inside):
            raise InvalidInputError(
                f"metrics: window ({t0:.6g}, {t1:.6g}) s holds no sample; the run covers "
                f"[{t[0]:.6g}, {t[-1]:.6g}] s"
            )
        e_norm = np.linalg.norm(self.e, axis=1)
        force_err = self.f_d - self.f
        e_win, t_win = e_norm[inside], t[inside]
        if t_win.size > 1:
            sq = e_win**2
            mean_sq = np.sum(0.5 * (sq[1:] + sq[:-1]) * np.diff(t_win)) / (t_win[-1] - t_win[0])
        else:
            mean_sq = e_win[0] ** 2
        return Metrics(
            window=(t0, t1),
            position_error_max=float(np.max(e_win)),
            position_error_rms=float(np.sqrt(mean_sq)),
            position_error_peak=float(np.max(e_norm)),
            position_error_final=float(e_norm[-1]),
            force_error_max=readonly(np.max(np.abs(force_err[inside]), axis=0)),
            force_error_bound=float(np.max(np.linalg.norm(force_err, axis=1))),
            torque_peak=readonly(np.max(np.abs(self.tau), axis=0)),
            settling_time=_settling_time(t, e_norm, float(settling_tolerance)),
            settling_tolerance=float(settling_tolerance),
        )

    def plot(self, kind: str = "all", **kwargs: Any) -> Figure | dict[str, Figure]:
        """Figures of the run (see :mod:`impedance.plotting`).

        ``kind`` is one of ``"position"``, ``"force"``, ``"torque"``, ``"gains"``,
        ``"error"`` (one :class:`~matplotlib.figure.Figure`, ``kwargs`` passed to
        the figure function), or ``"all"`` (a dict of all five by kind).
        """
        from . import plotting  # lazy: matplotlib is heavy

        return plotting.plot(self, kind, **kwargs)


def _task_axes_from(scenario: Mapping[str, Any], m: int) -> tuple[str, ...]:
    robot = scenario.get("robot")
    axes = robot.get("task_axes") if isinstance(robot, Mapping) else None
    if axes is None:
        return tuple(str(i + 1) for i in range(m))
    ok = (
        isinstance(axes, Sequence)
        and not isinstance(axes, str)
        and len(axes) == m
        and all(isinstance(a, str) and re.fullmatch(r"[A-Za-z0-9]+", a) for a in axes)
        and len(set(axes)) == m
    )
    if not ok:
        raise InvalidInputError(
            f"scenario robot.task_axes: expected {m} distinct alphanumeric names (one per task "
            f"axis of r), got {axes!r}"
        )
    return tuple(axes)


def _settling_time(t: np.ndarray, e_norm: np.ndarray, tol: float) -> float:
    """First time [s] after which ``e_norm`` stays below ``tol``; linear
    interpolation between the last sample at or above ``tol`` and the next one.
    ``t[0]`` if every sample is below, ``nan`` if the last one is not."""
    above = np.flatnonzero(e_norm >= tol)
    if above.size == 0:
        return float(t[0])
    k = int(above[-1])
    if k == t.size - 1:
        return math.nan
    e0, e1 = e_norm[k], e_norm[k + 1]
    s = (e0 - tol) / (e0 - e1)  # e0 >= tol > e1, so 0 <= s < 1
    return float(t[k] + s * (t[k + 1] - t[k]))


# --------------------------------------------------------------------------- metrics


@dataclass(frozen=True, eq=False)
class Metrics:
    """Summary numbers of one run (:meth:`SimulationResult.metrics`).

    ``*_max`` and ``*_rms`` are over the evaluation ``window``; ``*_peak``,
    ``*_bound``, ``*_final`` and ``settling_time`` over the whole run. ‖·‖ is
    the Euclidean norm over the task axes.
    """

    window: tuple[float, float]
    """Evaluation window ``(t0, t1)`` [s]."""
    position_error_max: float
    """max ‖e‖ over the window [m]."""
    position_error_rms: float
    """RMS of ‖e‖ over the window [m] (time-weighted, trapezoidal rule)."""
    position_error_peak: float
    """max ‖e‖ over the whole run [m]."""
    position_error_final: float
    """‖e‖ at the last sample [m]."""
    force_error_max: np.ndarray
    """max |f_d - f| per task axis over the window [N], (m,)."""
    force_error_bound: float
    """max ‖f_d - f‖ over the whole run [N] (the bound of eq. (24))."""
    torque_peak: np.ndarray
    """max |tau| per joint over the whole run [N m], (n,)."""
    settling_time: float
    """First time [s] after which ‖e‖ stays below ``settling_tolerance``; nan if never."""
    settling_tolerance: float = SETTLING_TOLERANCE
    """‖e‖ threshold of ``settling_time`` [m]."""

    def as_dict(self) -> dict[str, Any]:
        """JSON-friendly copy: floats and lists of floats; nan becomes ``None``."""

        def clean(value: Any) -> Any:
            if isinstance(value, np.ndarray | tuple | list):
                return [clean(v) for v in value]
            value = float(value)
            return value if math.isfinite(value) else None

        return {f.name: clean(getattr(self, f.name)) for f in dataclasses.fields(self)}


_TABLE_COLUMNS: tuple[tuple[str, Callable[[Metrics], str]], ...] = (
    ("‖e‖ max [mm]", lambda m: _fmt(1e3 * m.position_error_max)),
    ("‖e‖ rms [mm]", lambda m: _fmt(1e3 * m.position_error_rms)),
    ("‖e‖ peak [mm]", lambda m: _fmt(1e3 * m.position_error_peak)),
    ("‖e‖ final [mm]", lambda m: _fmt(1e3 * m.position_error_final)),
    ("settling [s]", lambda m: _fmt(m.settling_time)),
    ("f_d − f max per axis [N]", lambda m: ", ".join(_fmt(v) for v in m.force_error_max)),
    ("‖f_d − f‖ peak [N]", lambda m: _fmt(m.force_error_bound)),
    ("τ peak per joint [N m]", lambda m: ", ".join(_fmt(v) for v in m.torque_peak)),
)


def _fmt(value: float) -> str:
    return "never" if math.isnan(value) else f"{value:.4g}"


def render_markdown(headers: Sequence[str], rows: Sequence[Sequence[str]], labels: int = 1) -> str:
    """A Markdown table (no trailing newline) of cell texts: the first ``labels``
    columns left-aligned with ``|`` escaped, the others (numbers) right-aligned."""
    lines = [
        "| " + " | ".join(headers) + " |",
        "|" + "---|" * labels + "---:|" * (len(headers) - labels),
    ]
    for cells in rows:
        escaped = [str(c).replace("|", "\\|") for c in cells[:labels]]
        lines.append("| " + " | ".join([*escaped, *cells[labels:]]) + " |")
    return "\n".join(lines)


def metrics_table(rows: Mapping[str, Metrics]) -> str:
    """A Markdown table of :class:`Metrics`, one row per named run.

    Position errors are shown in millimetres; "max" and "rms" are over each
    run's evaluation window (given in the window column), per-axis and
    per-joint values are comma-separated. Returns the table without a trailing
    newline.
    """
    headers = ["run", "window [s]", *(h for h, _ in _TABLE_COLUMNS)]
    cells = []
    for name, m in rows.items():
        if not isinstance(m, Metrics):
            raise InvalidInputError(
                f"metrics_table: row {name!r} is a {type(m).__name__}, expected Metrics"
            )
        window = f"{m.window[0]:.4g}–{m.window[1]:.4g}"
        cells.append([name, window, *(cell(m) for _, cell in _TABLE_COLUMNS)])
    return render_markdown(headers, cells)
