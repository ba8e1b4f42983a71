"""Scenarios: every parameter of a run, loaded from TOML and validated.

A scenario file (see ``sims/paper.toml``) has the sections ``[robot]``,
``[desired]``, ``[environment]`` (with ``[environment.rest]``), ``[force]``,
``[disturbance]``, ``[controller]``, ``[mismatch]``, ``[sensor]``, ``[gains]``,
``[initial]`` and ``[simulation]``. Loading
checks types, shapes and values, fills documented defaults for keys a file
leaves out, and rejects unknown keys, naming the nearest valid one.

:func:`load_scenario` takes a bundled name (``"paper"``), a path, or a dict;
:meth:`Scenario.with_overrides` applies ``{"gains.Q_a": 2.0}``-style changes
(the command line's ``--set key=value``).
"""

from __future__ import annotations

import copy
import difflib
import math
import tomllib
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .errors import ImpedanceError, InvalidInputError, ScenarioError
from .resources import PAPER_URDF, scenario_dir, urdf_dir
from .robot import PAPER_GRAVITY
from .sensor import SensorModel
from .simulate import METHODS, Problem

__all__ = ["CONTROLLERS", "SCHEMA", "Scenario", "list_scenarios", "load_scenario", "parse_value"]

CONTROLLERS = ("adaptive", "classical", "force-tracking")
"""The controller kinds a scenario can name."""


@dataclass(frozen=True)
class Key:
    """One scenario key: its checker, default (``REQUIRED`` if none) and meaning."""

    check: Callable[[Any, str], Any]
    default: Any
    doc: str


REQUIRED = object()


# ----------------------------------------------------------------- checkers
def _number(lo: float = -math.inf, hi: float = math.inf, *, strict_lo: bool = False):
    def check(value: Any, where: str) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ScenarioError(f"{where}: expected a number, got {value!r}")
        value = float(value)
        ok = (value > lo if strict_lo else value >= lo) and value <= hi and math.isfinite(value)
        if not ok:
            bounds = f"{'>' if strict_lo else '>='} {lo}" + (
                f" and <= {hi}" if hi < math.inf else ""
            )
            raise ScenarioError(f"{where}: must be finite and {bounds}, got {value!r}")
        return value

    return check


def _integer(lo: int) -> Callable[[Any, str], int]:
    def check(value: Any, where: str) -> int:
        if isinstance(value, bool) or not isinstance(value, int) or value < lo:
            raise ScenarioError(f"{where}: expected an integer >= {lo}, got {value!r}")
        return value

    return check


def _choice(*options: Any) -> Callable[[Any, str], Any]:
    def check(value: Any, where: str) -> Any:
        if value not in options:
            near = difflib.get_close_matches(str(value), [str(o) for o in options], n=1)
            hint = f"; did you mean {near[0]!r}?" if near else ""
            raise ScenarioError(f"{where}: must be one of {list(options)}, got {value!r}{hint}")
        return value

    return check


def _string(value: Any, where: str) -> str:
    if not isinstance(value, str):
        raise ScenarioError(f"{where}: expected a string, got {value!r}")
    return value


def _vector(size: int | None = None) -> Callable[[Any, str], list[float]]:
    """A list of numbers; ``size=None`` means the task dimension (checked later)."""

    def check(value: Any, where: str) -> list[float]:
        if not isinstance(value, list) or not value:
            raise ScenarioError(f"{where}: expected a list of numbers, got {value!r}")
        out = [_number()(v, f"{where}[{i}]") for i, v in enumerate(value)]
        if size is not None and len(out) != size:
            raise ScenarioError(f"{where}: expected {size} numbers, got {len(out)}")
        return out

    return check


def _gain(value: Any, where: str) -> float | list:
    """A scalar (s I), a diagonal (list) or a matrix (list of rows)."""
    if isinstance(value, list) and value and isinstance(value[0], list):
        return [_vector()(row, f"{where}[{i}]") for i, row in enumerate(value)]
    if isinstance(value, list):
        return _vector()(value, where)
    return _number()(value, where)


def _axes(value: Any, where: str) -> list[str]:
    if not isinstance(value, list) or not all(isinstance(a, str) for a in value):
        raise ScenarioError(
            f"{where}: expected a list of axis names like ['x', 'y'], got {value!r}"
        )
    return value


_TRAJECTORY = {
    "kind": Key(_choice("cosine"), "cosine", "p(t) = offset + amplitude cos(omega t + phase)"),
    "offset": Key(_vector(), REQUIRED, "[m]"),
    "amplitude": Key(_vector(), REQUIRED, "[m]"),
    "omega": Key(_number(), 0.0, "[rad/s]"),
    "phase": Key(_number(), 0.0, "[rad]"),
}

_ZERO: list[float] = []
"""The default of a task vector that is zero: filled with one zero per task axis."""

SCHEMA: dict[str, Any] = {
    "name": Key(_string, REQUIRED, "scenario name"),
    "description": Key(_string, "", "free text"),
    "robot": {
        "urdf": Key(_string, PAPER_URDF, "bundled URDF name, or a path"),
        "frame": Key(_string, "tip", "end-effector frame"),
        "task_axes": Key(_axes, ["x", "y"], "world axes forming r"),
        "gravity": Key(_vector(3), list(PAPER_GRAVITY), "[m/s^2], world frame"),
    },
    "desired": dict(_TRAJECTORY),
    "environment": {
        "stiffness": Key(_gain, REQUIRED, "K_e [N/m]: scalar, diagonal or matrix"),
        "rest": dict(_TRAJECTORY),
    },
    "force": {"desired": Key(_vector(), REQUIRED, "f_d [N]")},
    "disturbance": {
        "kind": Key(_choice("none", "rotating", "band_limited"), "none", "f_tilde model"),
        "amplitude": Key(_number(0.0), 0.25, "rotating: |f_tilde| [N]"),
        "omega": Key(_number(), 5.0, "rotating: [rad/s]"),
        "bound": Key(_number(0.0), 0.25, "band_limited: bound on |f_tilde| [N]"),
        "cutoff": Key(_number(0.0, strict_lo=True), 2.0, "band_limited: [Hz]"),
        "seed": Key(_integer(0), 0, "band_limited: RNG seed"),
        "components": Key(_integer(1), 8, "band_limited: sinusoids"),
    },
    "controller": {
        "kind": Key(_choice(*CONTROLLERS), "adaptive", "adaptive | classical | force-tracking"),
        "impedance": {
            "M_m": Key(_gain, 1.0, "classical and force-tracking: M_m of eq. (4) [kg]"),
            "D_m": Key(_gain, 20.0, "D_m of eq. (4) [N s/m]"),
            "K_m": Key(_gain, 400.0, "K_m of eq. (4) [N/m]"),
        },
        "force_tracking": {
            "K_I": Key(_number(0.0, strict_lo=True), 5.0, "force-error integral gain [1/s]"),
            "normal": Key(_vector(), REQUIRED, "constraint normal n (unit vector)"),
        },
    },
    "mismatch": {
        "mass_scale": Key(_number(0.0, strict_lo=True), 1.0, "controller's link masses / plant's"),
        "inertia_scale": Key(_number(0.0, strict_lo=True), 1.0, "controller's inertias / plant's"),
        "payload": Key(_number(0.0), 0.0, "unmodelled tip payload on the plant [kg]"),
    },
    "sensor": {
        "noise_std": Key(_number(0.0), 0.0, "white force noise per axis and sample [N]"),
        "bias": Key(_vector(), _ZERO, "constant force-sensor offset [N] (default zero)"),
        "filter_cutoff": Key(_number(0.0), 0.0, "first-order low-pass cutoff [Hz]; 0 = off"),
        "delay_samples": Key(_integer(0), 0, "delay of q, q_dot, f in control periods"),
        "seed": Key(_integer(0), 0, "noise RNG seed"),
    },
    "gains": {
        name: Key(_gain, REQUIRED, doc)
        for name, doc in [
            ("Q_a", "eq. (22)"),
            ("Q_b", "eq. (23)"),
            ("Q_c", "eq. (21)"),
            ("A_m", "eq. (8) [1/s]"),
            ("B_m", "eq. (8) [1/s^2]"),
            ("P_1", "eq. (11)"),
            ("P_2", "eq. (11)"),
            ("A_hat0", "A_hat(0) [1/s]"),
            ("B_hat0", "B_hat(0) [1/s^2]"),
            ("c_hat0", "c_hat(0) [m/s^2]"),
        ]
    }
    | {"P_0": Key(_gain, None, "eq. (11), optional: completed from P_1, P_2 when absent")},
    "initial": {
        "offset": Key(_vector(), _ZERO, "r(0) - r_d(0) [m] (default zero); the arm starts at rest"),
        "elbow": Key(_choice(1, -1), 1, "IK solution by the sign of the last joint"),
    },
    "simulation": {
        "horizon": Key(_number(0.0, strict_lo=True), 10.0, "[s]"),
        "sample_period": Key(_number(0.0, strict_lo=True), 5e-3, "result sampling [s]"),
        "mode": Key(_choice("continuous", "sampled"), "continuous", "controller timing"),
        "control_period": Key(_number(0.0, strict_lo=True), 1e-3, "sampled mode [s]"),
        "method": Key(_choice(*METHODS), "auto", "solve_ivp method, or auto"),
        "rtol": Key(_number(0.0, strict_lo=True), 5e-8, "relative tolerance"),
        "atol": Key(_number(0.0, strict_lo=True), 1e-10, "absolute tolerance"),
    },
}

_TASK_VECTORS = (
    ("controller", "force_tracking", "normal"),
    ("desired", "offset"),
    ("desired", "amplitude"),
    ("environment", "rest", "offset"),
    ("environment", "rest", "amplitude"),
    ("force", "desired"),
    ("initial", "offset"),
    ("sensor", "bias"),
)


def _validate(data: Mapping[str, Any], schema: dict[str, Any], where: str) -> dict[str, Any]:
    if not isinstance(data, Mapping):
        raise ScenarioError(f"{where or 'scenario'}: expected a table, got {data!r}")
    unknown = [k for k in data if k not in schema]
    if unknown:
        key = unknown[0]
        near = difflib.get_close_matches(key, list(schema), n=1, cutoff=0.5)
        hint = f"; did you mean {near[0]!r}?" if near else f"; valid keys: {sorted(schema)}"
        raise ScenarioError(f"unknown key {_join(where, key)!r}{hint}")
    out: dict[str, Any] = {}
    for key, spec in schema.items():
        path = _join(where, key)
        if isinstance(spec, dict):
            out[key] = _validate(data.get(key, {}), spec, path)
        elif key in data and not (data[key] is None and spec.default is None):
            out[key] = spec.check(data[key], path)
        elif spec.default is REQUIRED:
            raise ScenarioError(f"missing key {path!r} ({spec.doc})")
        else:
            out[key] = copy.deepcopy(spec.default)
    return out


def _join(where: str, key: str) -> str:
    return f"{where}.{key}" if where else key


@dataclass(frozen=True, eq=False)
class Scenario:
    """A validated scenario. ``data`` is the full, defaults-filled nested dict
    (JSON-serialisable); ``source`` the file it came from, if any."""

    data: dict[str, Any]
    source: Path | None = None

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], source: Path | None = None) -> Scenario:
        checked = _validate(data, SCHEMA, "")
        m = len(checked["robot"]["task_axes"])
        for path in _TASK_VECTORS:
            table = checked
            for part in path[:-1]:
                table = table[part]
            value = table[path[-1]]
            if value == _ZERO:
                value = table[path[-1]] = [0.0] * m
            if len(value) != m:
                raise ScenarioError(
                    f"{'.'.join(path)}: expected {m} numbers (one per task axis "
                    f"{checked['robot']['task_axes']}), got {len(value)}"
                )
        SensorModel(m, **checked["sensor"]).require_sampled(
            checked["simulation"]["mode"], error=ScenarioError
        )
        scenario = cls(checked, source)
        scenario.build()  # every object validates its own parameters now, not mid-run
        return scenario

    @property
    def name(self) -> str:
        return self.data["name"]

    def __getitem__(self, dotted: str) -> Any:
        value: Any = self.data
        for part in dotted.split("."):
            value = value[part]
        return value

    def with_overrides(self, overrides: Mapping[str, Any]) -> Scenario:
        """A new scenario with dotted keys replaced, e.g. ``{"gains.Q_a": 2.0}``."""
        data = copy.deepcopy(self.data)
        for dotted, value in overrides.items():
            node: Any = data
            schema: Any = SCHEMA
            parts = dotted.split(".")
            for i, part in enumerate(parts):
                if not isinstance(schema, dict) or part not in schema:
                    options = list(schema) if isinstance(schema, dict) else []
                    near = difflib.get_close_matches(part, options, n=1, cutoff=0.5)
                    hint = f"; did you mean {'.'.join([*parts[:i], near[0]])!r}?" if near else ""
                    raise ScenarioError(f"unknown key {dotted!r}{hint}")
                schema = schema[part]
                if i < len(parts) - 1:
                    node = node[part]
            if isinstance(schema, dict):
                raise ScenarioError(f"{dotted!r} is a table; set one of its keys {list(schema)}")
            node[parts[-1]] = value
        return Scenario.from_dict(data, self.source)

    def build(self):
        """The objects this scenario describes (see :class:`impedance.simulate.Problem`)."""
        try:
            return Problem.from_scenario(self)
        except ScenarioError:
            raise
        except ImpedanceError as exc:
            # Bad values keep their class (e.g. GainsError), with the scenario named.
            where = f" ({self.source})" if self.source else ""
            kind = type(exc) if isinstance(exc, InvalidInputError) else ScenarioError
            raise kind(f"scenario {self.name!r}{where}: {exc}") from exc

    def urdf_path(self) -> Path:
        """The robot's URDF: a bundled name, or a path (relative to the scenario file)."""
        name = self.data["robot"]["urdf"]
        bundled = urdf_dir() / name
        if bundled.is_file():
            return bundled
        path = Path(name)
        if not path.is_absolute() and self.source is not None:
            path = self.source.parent / path
        return path


def list_scenarios() -> dict[str, Path]:
    """The bundled scenarios: name -> file."""
    return {p.stem: p for p in sorted(scenario_dir().glob("*.toml"))}


def load_scenario(spec: str | Path | Mapping[str, Any]) -> Scenario:
    """A scenario by bundled name (``"paper"``), TOML path, or dict."""
    if isinstance(spec, Mapping):
        return Scenario.from_dict(spec)
    path = Path(spec)
    if not path.suffix and not path.exists():
        bundled = list_scenarios()
        if str(spec) not in bundled:
            near = difflib.get_close_matches(str(spec), list(bundled), n=1)
            hint = f"; did you mean {near[0]!r}?" if near else ""
            raise ScenarioError(
                f"no bundled scenario {str(spec)!r}{hint} (available: {', '.join(bundled)})"
            )
        path = bundled[str(spec)]
    if not path.is_file():
        raise ScenarioError(f"scenario file not found: {path}")
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"{path}: not valid TOML: {exc}") from None
    try:
        return Scenario.from_dict(data, source=path.resolve())
    except ScenarioError as exc:
        raise ScenarioError(f"{path}: {exc}") from None


def parse_value(text: str) -> Any:
    """A command-line value as TOML would read it: ``2``, ``1.5``, ``[1, 2]``,
    ``"band_limited"``; a bare word is a string."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text
