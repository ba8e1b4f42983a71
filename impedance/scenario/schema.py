"""The scenario schema: every key, its check, default and meaning.

A scenario (see ``sims/paper.toml``) has the tables ``[robot]``,
``[desired]``, ``[environment]`` (with ``[environment.rest]`` and, for a
plane, ``[environment.friction]``), ``[force]``,
``[disturbance]``, ``[controller]``, ``[mismatch]``, ``[sensor]``, ``[gains]``,
``[initial]`` and ``[simulation]``; a redundant or spatial arm (see
``sims/panda_plane.toml``) also ``[posture]``, ``[orientation]`` (a pose task)
and ``[controller.singularity]``. :func:`validate` checks types, shapes and
values, fills documented defaults for keys a file leaves out, and rejects
unknown keys, naming the nearest valid one. A table that only some
controllers read (``[gains]`` for the adaptive law, ``[controller.impedance]``
for the baselines) needs its required keys only when the chosen controller
reads it (:mod:`impedance.scenario.controllers`).

Every check is one of the package's shared validators
(:mod:`impedance._validate`), raising :class:`~impedance.errors.ScenarioError`.
"""

from __future__ import annotations

import copy
import difflib
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from .._validate import as_choice, as_integer, as_number, as_string, quote
from ..bounds import (
    MAX_COMPONENTS,
    MAX_DELAY_SAMPLES,
    MAX_GRAVITY,
    MAX_MAGNITUDE,
    MAX_SCALE,
    MAX_SEED,
    MAX_STEPS_PER_HOLD,
    MIN_SCALE,
    MIN_TOLERANCE,
)
from ..errors import ScenarioError
from ..model.paper import PAPER_GRAVITY
from ..model.task import AXES, TASK_KINDS
from ..resources import PAPER_URDF
from ..sim.options import ENGINES, HOLDS, METHODS, MODES, PHYSICS_INTEGRATORS
from .controllers import CONTROLLERS, controller_kinds

__all__ = [
    "AUTO_AXES",
    "PER_AXIS",
    "REQUIRED",
    "SCHEMA",
    "TASK_VECTORS",
    "ZERO",
    "Key",
    "validate",
]


@dataclass(frozen=True)
class Key:
    """One scenario key: its checker, default (``REQUIRED`` if none) and meaning."""

    check: Callable[[Any, str], Any]
    default: Any
    doc: str


REQUIRED = object()
"""The default of a key that must be given."""


# ----------------------------------------------------------------- checkers
def _number(lo: float | None = None, hi: float | None = None, *, strict_lo: bool = False):
    """A finite number in the given range, and at most
    :data:`~impedance.bounds.MAX_MAGNITUDE` in magnitude (so that no product
    of two overflows)."""

    def check(value: Any, where: str) -> float:
        number = as_number(value, where, low=lo, high=hi, strict_low=strict_lo, error=ScenarioError)
        if abs(number) > MAX_MAGNITUDE:
            low = (
                f"{'>' if strict_lo else '>='} {lo:g}"
                if lo is not None
                else f">= {-MAX_MAGNITUDE:g}"
            )
            raise ScenarioError(
                f"{where}: must be {low} and <= {MAX_MAGNITUDE:g} "
                f"(impedance.bounds.MAX_MAGNITUDE), got {number:g}"
            )
        return number

    return check


def _integer(lo: int, hi: int) -> Callable[[Any, str], int]:
    def check(value: Any, where: str) -> int:
        return as_integer(value, where, low=lo, high=hi, error=ScenarioError)

    return check


def _choice(*options: Any) -> Callable[[Any, str], Any]:
    def check(value: Any, where: str) -> Any:
        return as_choice(value, where, options, error=ScenarioError)

    return check


def _controller_kind(value: Any, where: str) -> str:
    """A kind of :data:`~impedance.scenario.controllers.CONTROLLERS`, read when
    checked (so a controller registered after import is accepted)."""
    return as_choice(value, where, controller_kinds(), error=ScenarioError)


def _string(value: Any, where: str) -> str:
    return as_string(value, where, error=ScenarioError)


def _vector(
    size: int | None = None, bound: float | None = None
) -> Callable[[Any, str], list[float]]:
    """A list of numbers (each within ``±bound`` where given); ``size=None``
    means the task dimension (checked later)."""
    entry = _number(None if bound is None else -bound, bound)

    def check(value: Any, where: str) -> list[float]:
        if not isinstance(value, list) or not value:
            raise ScenarioError(f"{where}: expected a list of numbers, got {quote(value)}")
        out = [entry(v, f"{where}[{i}]") for i, v in enumerate(value)]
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
            f"{where}: expected a list of axis names like ['x', 'y'], got {quote(value)}"
        )
    return value


def _names(value: Any, where: str) -> list[str]:
    if not isinstance(value, list) or not all(isinstance(a, str) for a in value):
        raise ScenarioError(f"{where}: expected a list of joint names, got {quote(value)}")
    return value


def _boolean(value: Any, where: str) -> bool:
    if not isinstance(value, bool):
        raise ScenarioError(f"{where}: expected true or false, got {quote(value)}")
    return value


def _limit(value: Any, where: str) -> float | list[float]:
    """A torque limit: a number >= 0 for every joint, or one per joint (checked
    against n later); 0 is no limit (a scenario is JSON, which has no inf)."""
    values = value if isinstance(value, list) else [value]
    if not values:
        raise ScenarioError(f"{where}: expected a number or one number per joint, got []")
    for i, v in enumerate(values):
        label = f"{where}[{i}]" if isinstance(value, list) else where
        if isinstance(v, bool) or not isinstance(v, int | float) or not 0.0 <= v <= MAX_MAGNITUDE:
            raise ScenarioError(
                f"{label}: expected a finite number >= 0 and <= {MAX_MAGNITUDE:g} (0: no limit), "
                f"got {quote(v)}"
            )
    return [float(v) for v in values] if isinstance(value, list) else float(value)


def _vector_or_default(value: Any, where: str) -> list[float]:
    """A list of numbers, or ``[]`` for "the default" (documented per key)."""
    if value == []:
        return []
    return _vector()(value, where)


def _joint_gain(value: Any, where: str) -> float | list[float]:
    """A scalar (every joint) or one number per joint (checked against n later)."""
    if isinstance(value, list):
        return _vector()(value, where)
    return _number(0.0)(value, where)


def _number_or_vector(value: Any, where: str) -> float | list[float]:
    """A scalar (every axis), or one number per task axis (checked against m later)."""
    return _vector()(value, where) if isinstance(value, list) else _number()(value, where)


def _points(value: Any, where: str) -> list[list[float]]:
    """A list of points, each a list of numbers (their length is the task's, checked later)."""
    if not isinstance(value, list) or not value:
        raise ScenarioError(
            f"{where}: expected a list of points (lists of numbers), got {quote(value)}"
        )
    return [_vector()(point, f"{where}[{i}]") for i, point in enumerate(value)]


TRAJECTORY_KINDS = ("cosine", "waypoints")
"""``kind`` of a trajectory table: ``cosine`` needs ``offset`` and ``amplitude``,
``waypoints`` needs ``times`` and ``points`` (checked by the builder)."""

_TRAJECTORY = {
    "kind": Key(
        _choice(*TRAJECTORY_KINDS),
        "cosine",
        "cosine: p(t) = offset + amplitude cos(omega t + phase); waypoints: rest-to-rest "
        "septic (C3) moves through points at times",
    ),
    "offset": Key(_vector(), REQUIRED, "cosine: [m]"),
    "amplitude": Key(_vector(), REQUIRED, "cosine: [m]"),
    "omega": Key(_number_or_vector, 0.0, "cosine: [rad/s], one for every axis or one per axis"),
    "phase": Key(_number_or_vector, 0.0, "cosine: [rad], one for every axis or one per axis"),
    "times": Key(_vector(), None, "waypoints: strictly increasing times [s]"),
    "points": Key(_points, None, "waypoints: one point [m] per time"),
}

TRAJECTORY_TABLES = ("desired", "environment.rest")
"""The trajectory tables; one of kind ``waypoints`` needs no ``offset``/``amplitude``."""


def _normal(value: Any, where: str) -> Any:
    """A plane's outward normal: a list of numbers, or a trajectory table (which
    the plane accepts only if it does not change)."""
    if isinstance(value, Mapping):
        return _validate(value, _TRAJECTORY, where, set())
    return _vector()(value, where)


ZERO: list[float] = []
"""The default of a task vector that is zero: filled with one zero per task axis."""

AUTO_AXES = None
"""The default of ``robot.task_axes``: ``["x", "y"]`` for a position task, and a
pose's ``["x", "y", "z"]`` (filled in by :func:`validate`)."""

SCHEMA: dict[str, Any] = {
    "name": Key(_string, REQUIRED, "scenario name"),
    "description": Key(_string, "", "free text"),
    "robot": {
        "urdf": Key(
            _string, PAPER_URDF, "bundled URDF name, or a path ('' with example_robot_data)"
        ),
        "example_robot_data": Key(
            _string, "", "a robot of example-robot-data by name (e.g. 'panda'), instead of urdf"
        ),
        "locked_joints": Key(_names, [], "joints held at the reference posture (e.g. fingers)"),
        "frame": Key(_string, "tip", "end-effector frame"),
        "task": Key(_choice(*TASK_KINDS), "position", "'position' (translation) or 'pose'"),
        "task_axes": Key(
            _axes, AUTO_AXES, "world axes forming r (default x, y; a pose's are x, y, z)"
        ),
        "gravity": Key(_vector(3, MAX_GRAVITY), list(PAPER_GRAVITY), "[m/s^2], world frame"),
    },
    "posture": {
        "rest": Key(
            _vector_or_default, [], "q_rest [rad], one per joint; [] = the robot's reference"
        ),
        "stiffness": Key(_joint_gain, 10.0, "K_p [N m/rad] (inertia-weighted: [1/s^2])"),
        "damping": Key(_joint_gain, 5.0, "K_d [N m s/rad] (inertia-weighted: [1/s])"),
        "inertia_weighted": Key(_boolean, False, "tau_0 = x_0 (false) or M x_0 (true)"),
        "compensate": Key(_boolean, True, "add C dq + G to tau_0 (null-space gravity)"),
    },
    "orientation": {
        "target_rpy": Key(
            _vector_or_default, [], "pose task: R_d as roll, pitch, yaw [rad] (world x, y, z)"
        ),
        "stiffness": Key(_gain, 100.0, "K_R [1/s^2]: scalar, per world axis, or matrix"),
        "damping": Key(_gain, 20.0, "D_R [1/s]: scalar, per world axis, or matrix"),
    },
    "desired": dict(_TRAJECTORY),
    "environment": {
        "kind": Key(
            _choice("linear_spring", "plane"),
            "linear_spring",
            "linear_spring: eq. (5), bilateral; plane: a unilateral surface",
        ),
        "stiffness": Key(
            _gain, REQUIRED, "K_e [N/m]: scalar, diagonal or matrix (plane: a scalar > 0)"
        ),
        "rest": dict(_TRAJECTORY),
        "normal": Key(_normal, None, "plane: outward unit normal n (out of the material)"),
        "law": Key(
            _choice("kelvin_voigt", "hunt_crossley"),
            "kelvin_voigt",
            "plane: normal law, max(0, K_e d + D_e dd) or max(0, K_e d^nu (1 + 3/2 D_e dd))",
        ),
        "damping": Key(
            _number(), 0.0, "plane: D_e [N s/m] (kelvin_voigt) or d [s/m] (hunt_crossley), >= 0"
        ),
        "exponent": Key(_number(), 1.5, "plane, hunt_crossley: nu > 0"),
        "friction": {
            "mu": Key(_number(), 0.0, "plane: Coulomb friction coefficient mu >= 0"),
            "speed": Key(_number(), 1e-3, "plane: regularising slip speed v_eps > 0 [m/s]"),
        },
    },
    "force": {"desired": Key(_vector(), REQUIRED, "f_d [N]")},
    "disturbance": {
        "kind": Key(_choice("none", "rotating", "band_limited"), "none", "f_tilde model"),
        "amplitude": Key(_number(0.0), 0.25, "rotating: |f_tilde| [N]"),
        "omega": Key(_number(), 5.0, "rotating: [rad/s]"),
        "bound": Key(_number(0.0), 0.25, "band_limited: bound on |f_tilde| [N]"),
        "cutoff": Key(_number(0.0, strict_lo=True), 2.0, "band_limited: [Hz]"),
        "seed": Key(_integer(0, MAX_SEED), 0, "band_limited: RNG seed"),
        "components": Key(_integer(1, MAX_COMPONENTS), 8, "band_limited: sinusoids"),
    },
    "controller": {
        "kind": Key(_controller_kind, "adaptive", "a registered kind: adaptive | classical | ..."),
        "impedance": {
            "M_m": Key(_gain, 1.0, "classical and force-tracking: M_m of eq. (4) [kg]"),
            "D_m": Key(_gain, 20.0, "D_m of eq. (4) [N s/m]"),
            "K_m": Key(_gain, 400.0, "K_m of eq. (4) [N/m]"),
        },
        "force_tracking": {
            "K_I": Key(_number(0.0, strict_lo=True), 5.0, "force-error integral gain [1/s]"),
            "normal": Key(_vector(), REQUIRED, "constraint normal n (unit vector)"),
        },
        "adaptation": {
            "out_of_contact": Key(
                _choice("adapt", "freeze", "leak"),
                "adapt",
                "adaptive: with |f| below force_threshold, adapt (the paper's law), freeze "
                "the integrals of (21)-(23), or leak them back to zero",
            ),
            "force_threshold": Key(
                _number(), 0.5, "adaptive: |f| [N] below which it is out of contact"
            ),
            "leakage": Key(_number(), 1.0, "adaptive, leak: decay rate of the integrals [1/s]"),
        },
        "singularity": {
            "threshold": Key(
                _number(0.0), 0.0, "damp below this smallest singular value of J [m/rad]; 0 = off"
            ),
            "max_damping": Key(_number(0.0), 0.0, "lambda^2 at a singularity [1/kg]"),
            "max_condition": Key(
                _number(1.0, strict_lo=True),
                1e3,
                "step and compute refuse cond(J) above this when not damped",
            ),
        },
    },
    "mismatch": {
        "mass_scale": Key(_number(MIN_SCALE, MAX_SCALE), 1.0, "controller's link masses / plant's"),
        "inertia_scale": Key(_number(MIN_SCALE, MAX_SCALE), 1.0, "controller's inertias / plant's"),
        "payload": Key(_number(0.0, MAX_SCALE), 0.0, "unmodelled tip payload on the plant [kg]"),
    },
    "sensor": {
        "noise_std": Key(_number(0.0), 0.0, "white force noise per axis and sample [N]"),
        "bias": Key(_vector(), ZERO, "constant force-sensor offset [N] (default zero)"),
        "filter_cutoff": Key(_number(0.0), 0.0, "first-order low-pass cutoff [Hz]; 0 = off"),
        "delay_samples": Key(
            _integer(0, MAX_DELAY_SAMPLES), 0, "delay of q, dq, f in control periods"
        ),
        "seed": Key(_integer(0, MAX_SEED), 0, "noise RNG seed"),
    },
    "gains": {
        name: Key(_gain, REQUIRED, doc)
        for name, doc in [
            ("Q_a", "eq. (22) [1/m^2] on int varpi de^T (P_2 unitless; see docs)"),
            ("Q_b", "eq. (23) [1/(m^2 s^2)] on int varpi e^T (P_2 unitless)"),
            ("Q_c", "eq. (21) [1/s^2] on int varpi (P_2 unitless)"),
            ("A_m", "eq. (8) [1/s]"),
            ("B_m", "eq. (8) [1/s^2]"),
            ("P_1", "eq. (11) [1/s]: varpi = P_1 xi + P_2 dxi in m/s"),
            ("P_2", "eq. (11) [1], unitless: sets the unit of varpi, m/s"),
            ("A_hat0", "A_hat(0) [1/s]"),
            ("B_hat0", "B_hat(0) [1/s^2]"),
            ("c_hat0", "c_hat(0) [m/s^2]"),
        ]
    }
    | {"P_0": Key(_gain, None, "eq. (11) [1/s^2], optional: completed from P_1, P_2 when absent")},
    "initial": {
        "offset": Key(_vector(), ZERO, "r(0) - r_d(0) [m] (default zero); the arm starts at rest"),
        "elbow": Key(_choice(1, -1), 1, "IK solution by the sign of the last joint"),
    },
    "limits": {
        "torque": Key(_limit, 0.0, "[N m] |tau_i| <= torque_i (sampled mode); 0 = no limit"),
        "torque_rate": Key(
            _limit, 0.0, "[N m/s] |tau_i(t_k) - tau_i(t_k-1)| <= rate_i T; 0 = no limit"
        ),
    },
    "plant": {
        "engine": Key(
            _choice(*ENGINES), "pinocchio", "the plant: pinocchio, or mujoco (sampled mode)"
        ),
        "timestep": Key(
            _number(0.0, strict_lo=True), 1e-4, "mujoco: physics step [s], divides control_period"
        ),
        "integrator": Key(_choice(*PHYSICS_INTEGRATORS), "RK4", "mujoco: its integrator"),
    },
    "simulation": {
        "horizon": Key(_number(0.0, strict_lo=True), 10.0, "[s]"),
        "sample_period": Key(_number(0.0, strict_lo=True), 5e-3, "result sampling [s]"),
        "mode": Key(_choice(*MODES), "continuous", "controller timing"),
        "control_period": Key(_number(0.0, strict_lo=True), 1e-3, "sampled mode [s]"),
        "hold": Key(
            _choice(*HOLDS),
            "rk4",
            "sampled mode: the plant over a hold, fixed-step rk4 or heun (2nd order, faster) "
            "or adaptive (method, rtol, atol)",
        ),
        "hold_steps": Key(
            _integer(1, MAX_STEPS_PER_HOLD),
            1,
            "sampled mode, hold = rk4 or heun: steps per control period",
        ),
        "method": Key(_choice(*METHODS), "auto", "solve_ivp method, or auto"),
        "rtol": Key(_number(MIN_TOLERANCE), 5e-8, "relative tolerance"),
        "atol": Key(_number(MIN_TOLERANCE), 1e-10, "absolute tolerance"),
    },
}

PER_AXIS = (
    ("desired", "omega"),
    ("desired", "phase"),
    ("environment", "rest", "omega"),
    ("environment", "rest", "phase"),
)
"""Keys that take one number for every task axis or a list of one per axis."""

TASK_VECTORS = (
    ("controller", "force_tracking", "normal"),
    ("desired", "offset"),
    ("desired", "amplitude"),
    ("environment", "rest", "offset"),
    ("environment", "rest", "amplitude"),
    ("force", "desired"),
    ("initial", "offset"),
    ("sensor", "bias"),
)


def validate(data: Mapping[str, Any]) -> dict[str, Any]:
    """``data`` checked against :data:`SCHEMA`, defaults filled (a new dict).
    The tables that the chosen controller does not read keep their given keys
    but need none (see the module docstring)."""
    kind = data.get("controller", {}).get("kind", "adaptive") if isinstance(data, Mapping) else None
    entry = CONTROLLERS.get(kind) if isinstance(kind, str) else None
    used = set(entry.tables) if entry is not None else set()
    optional = {
        table for other in CONTROLLERS.values() for table in other.tables if table not in used
    }
    for dotted in TRAJECTORY_TABLES:  # a waypoints table needs no cosine keys
        table: Any = data if isinstance(data, Mapping) else {}
        for part in dotted.split("."):
            table = table.get(part, {}) if isinstance(table, Mapping) else {}
        if isinstance(table, Mapping) and table.get("kind") == "waypoints":
            optional.add(dotted)
    robot = data.get("robot") if isinstance(data, Mapping) else None
    if isinstance(robot, Mapping) and robot.get("urdf") and robot.get("example_robot_data"):
        raise ScenarioError(
            "robot: give either urdf or example_robot_data, not both "
            f"(urdf = {quote(robot['urdf'])}, "
            f"example_robot_data = {quote(robot['example_robot_data'])})"
        )
    out = _validate(data, SCHEMA, "", optional)
    if out["robot"]["example_robot_data"]:
        out["robot"]["urdf"] = ""  # not used: the robot comes from example-robot-data
    if out["robot"]["task_axes"] is AUTO_AXES:
        out["robot"]["task_axes"] = list(AXES if out["robot"]["task"] == "pose" else ("x", "y"))
    return out


def _validate(
    data: Mapping[str, Any], schema: dict[str, Any], where: str, optional: set[str]
) -> dict[str, Any]:
    if not isinstance(data, Mapping):
        raise ScenarioError(f"{where or 'scenario'}: expected a table, got {quote(data)}")
    unknown = [k for k in data if k not in schema]
    if unknown:
        key = unknown[0]
        near = difflib.get_close_matches(key, list(schema), n=1, cutoff=0.5)
        hint = f"; did you mean {near[0]!r}?" if near else f"; valid keys: {sorted(schema)}"
        raise ScenarioError(f"unknown key {_join(where, key)!r}{hint}")
    out: dict[str, Any] = {}
    lenient = where in optional
    for key, spec in schema.items():
        path = _join(where, key)
        if isinstance(spec, dict):
            out[key] = _validate(data.get(key, {}), spec, path, optional)
        elif key in data and not (data[key] is None and spec.default is None):
            out[key] = spec.check(data[key], path)
        elif spec.default is REQUIRED:
            if not lenient:
                raise ScenarioError(f"missing key {path!r} ({spec.doc})")
        else:
            out[key] = copy.deepcopy(spec.default)
    return out


def _join(where: str, key: str) -> str:
    return f"{where}.{key}" if where else key
