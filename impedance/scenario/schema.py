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
(:mod:`impedance._validate`, through :mod:`impedance.scenario.checks`),
raising :class:`~impedance.errors.ScenarioError`.

**One source per key.** A table whose keys a class of a lower layer owns is
made from that class (:func:`~impedance.scenario.keys.derived`):
``[simulation]`` and ``[plant]`` from
:class:`~impedance.sim.options.SimulationOptions`, ``[controller.adaptation]``
from :class:`~impedance.control.adaptive.free_space.OutOfContact`,
``[controller.singularity]`` from
:class:`~impedance.control.operational.SingularityDamping`, the parameters of
``[disturbance]`` from the disturbances', ``[sensor]`` from
:class:`~impedance.environment.sensor.SensorModel` (its ``bias``, a vector of
the task's size, written here), ``[environment.friction]`` from
:class:`~impedance.environment.friction.RegularisedCoulomb`, ``[mismatch]``
from :class:`~impedance.model.mismatch.Mismatch` and the surface following of
``[orientation]`` from
:class:`~impedance.control.surface_following.SurfaceFollowing`. Each of their
fields is a :func:`~impedance._params.param` holding its scenario key,
default, check, meaning and unit; the class runs the same check on direct
construction (with the unit in the message), the schema here on a scenario,
and the builder takes the arguments back by the same keys
(:func:`~impedance._params.scenario_arguments`). Where a class takes a matrix
or a vector and the scenario a scalar, the default is a named constant of the
class's module that both use: ``[posture]``'s of
:mod:`~impedance.control.posture`, ``[orientation]``'s of
:mod:`~impedance.control.orientation`, ``[controller.impedance]``'s of
:mod:`~impedance.control.baselines.classical`, ``[controller.force_tracking]``'s
of :mod:`~impedance.control.baselines.force_tracking`, ``max_condition``'s of
:mod:`~impedance.control.checks` and ``[initial] elbow``'s of
:mod:`~impedance.sim.problem` (tests/scenario/test_schema_sources.py holds
each to its class). The other defaults are written here: the keys that choose
what the builder makes (``kind``, ``law``...), the robot's, the trajectories',
``[limits]`` and ``[environment]``'s. A few of them still repeat a class's
default (the normal laws' ``damping`` and ``exponent``, the trajectories'
``omega``, ``phase`` and ``pitch``, ``[posture]``'s two flags); the same test
holds those equal.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from .._validate import as_choice, quote
from ..bounds import MAX_GRAVITY
from ..control.adaptive.free_space import OutOfContact
from ..control.baselines.classical import (
    DEFAULT_TARGET_DAMPING,
    DEFAULT_TARGET_MASS,
    DEFAULT_TARGET_STIFFNESS,
)
from ..control.baselines.force_tracking import DEFAULT_CONTACT_FORCE, DEFAULT_FORCE_GAIN
from ..control.checks import DEFAULT_MAX_CONDITION
from ..control.operational import SingularityDamping
from ..control.orientation import (
    DEFAULT_FOLLOW_SURFACE,
    DEFAULT_ORIENTATION_DAMPING,
    DEFAULT_ORIENTATION_STIFFNESS,
)
from ..control.posture import DEFAULT_POSTURE_DAMPING, DEFAULT_POSTURE_STIFFNESS
from ..control.surface_following import SurfaceFollowing
from ..environment.disturbance import BandLimitedDisturbance, RotatingDisturbance
from ..environment.friction import RegularisedCoulomb
from ..environment.sensor import SensorModel
from ..errors import ScenarioError
from ..model.mismatch import Mismatch
from ..model.paper import PAPER_GRAVITY
from ..model.task import AXES, TASK_KINDS
from ..resources import PAPER_URDF
from ..sim.options import SimulationOptions
from ..sim.problem import DEFAULT_ELBOW
from .checks import actuator_limit as _actuator_limit
from .checks import axes as _axes
from .checks import boolean as _boolean
from .checks import choice as _choice
from .checks import gain as _gain
from .checks import joint_gain as _joint_gain
from .checks import limit as _limit
from .checks import names as _names
from .checks import number as _number
from .checks import number_or_vector as _number_or_vector
from .checks import points as _points
from .checks import string as _string
from .checks import vector as _vector
from .checks import vector_or_default as _vector_or_default
from .controllers import CONTROLLERS, controller_kinds
from .keys import REQUIRED, Key, check_table, derived
from .surface import SURFACE_SHAPES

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


def _controller_kind(value: Any, where: str) -> str:
    """A kind of :data:`~impedance.scenario.controllers.CONTROLLERS`, read when
    checked (so a controller registered after import is accepted)."""
    return as_choice(value, where, controller_kinds(), error=ScenarioError)


TRAJECTORY_KINDS = ("cosine", "waypoints", "circle")
"""``kind`` of a trajectory table: ``cosine`` needs ``offset`` and ``amplitude``,
``waypoints`` needs ``times`` and ``points``, ``circle`` those and ``centre``,
``radius``, ``axis``, ``start_direction``, ``laps``, ``ramp`` (checked by the builder)."""

_TRAJECTORY = {
    "kind": Key(
        _choice(*TRAJECTORY_KINDS),
        "cosine",
        "cosine: p(t) = offset + amplitude cos(omega t + phase); waypoints: rest-to-rest "
        "septic (C3) moves through points at times; circle: approach, circle or helix, leave",
    ),
    "offset": Key(_vector(), REQUIRED, "cosine: [m]"),
    "amplitude": Key(_vector(), REQUIRED, "cosine: [m]"),
    "omega": Key(_number_or_vector, 0.0, "cosine: [rad/s], one for every axis or one per axis"),
    "phase": Key(_number_or_vector, 0.0, "cosine: [rad], one for every axis or one per axis"),
    "times": Key(_vector(), None, "waypoints: increasing times [s]; circle: its 4 phases' [s]"),
    "points": Key(_points, None, "waypoints: one point [m] per time; circle: [from, to] [m]"),
    "centre": Key(_vector(3), None, "circle: its centre [m]"),
    "radius": Key(_number(0.0, strict_lo=True), None, "circle: its radius [m]"),
    "axis": Key(_vector(3), None, "circle: its plane's normal (rotation right-handed about it)"),
    "start_direction": Key(_vector(3), None, "circle: from the centre to angle 0"),
    "laps": Key(_number(0.0, strict_lo=True), None, "circle: turns, 2 pi laps rad"),
    "ramp": Key(_number(0.0, strict_lo=True), None, "circle: spin-up and spin-down time [s]"),
    "pitch": Key(_number(), 0.0, "circle: advance along the axis [m/rad] (a helix)"),
}

TRAJECTORY_TABLES = ("desired", "environment.rest")
"""The trajectory tables; one of kind ``waypoints`` or ``circle`` needs no
``offset``/``amplitude``."""


def _normal(value: Any, where: str) -> Any:
    """A plane's outward normal: a list of numbers, or a trajectory table (which
    the plane accepts only if it does not change)."""
    if isinstance(value, Mapping):
        return check_table(value, _TRAJECTORY, where, set())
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
        "stiffness": Key(
            _joint_gain, DEFAULT_POSTURE_STIFFNESS, "K_p [N m/rad] (inertia-weighted: [1/s^2])"
        ),
        "damping": Key(
            _joint_gain, DEFAULT_POSTURE_DAMPING, "K_d [N m s/rad] (inertia-weighted: [1/s])"
        ),
        "inertia_weighted": Key(_boolean, False, "tau_0 = x_0 (false) or M x_0 (true)"),
        "compensate": Key(_boolean, True, "add C dq + G to tau_0 (null-space gravity)"),
    },
    "orientation": {
        "target_rpy": Key(
            _vector_or_default, [], "pose task: R_d as roll, pitch, yaw [rad] (world x, y, z)"
        ),
        "stiffness": Key(
            _gain, DEFAULT_ORIENTATION_STIFFNESS, "K_R [1/s^2]: scalar, per world axis, or matrix"
        ),
        "damping": Key(
            _gain, DEFAULT_ORIENTATION_DAMPING, "D_R [1/s]: scalar, per world axis, or matrix"
        ),
        "follow_surface": Key(
            _boolean, DEFAULT_FOLLOW_SURFACE, "pose task: tool z axis against the measured normal"
        ),
        **derived(SurfaceFollowing, "orientation"),
    },
    "desired": dict(_TRAJECTORY),
    "environment": {
        "kind": Key(
            _choice("linear_spring", "plane", "surface"),
            "linear_spring",
            "linear_spring: eq. (5), bilateral; plane: a unilateral plane; surface: a unilateral "
            "surface of any convex shape ([environment.shape])",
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
        "friction": derived(RegularisedCoulomb, "environment.friction"),
        "shape": {
            "kind": Key(_choice("", *SURFACE_SHAPES), "", "surface: " + " | ".join(SURFACE_SHAPES)),
            "radius": Key(_number(), 0.0, "surface: sphere, cylinder, capsule radius [m]"),
            "length": Key(_number(), 0.0, "surface: cylinder, capsule length along its axis [m]"),
            "size": Key(_vector_or_default, [], "surface: box edges along its x, y, z [m]"),
            "mesh": Key(
                _string, "", "surface: convex mesh file (relative to the scenario's folder)"
            ),
            "axis": Key(_vector(3), [0.0, 0.0, 1.0], "surface: the shape's z axis in the world"),
            "tool_radius": Key(_number(0.0), 0.0, "surface: the tool's ball at the task frame [m]"),
        },
    },
    "force": {"desired": Key(_vector(), REQUIRED, "f_d [N]")},
    "disturbance": {
        "kind": Key(_choice("none", "rotating", "band_limited"), "none", "f_tilde model"),
        **derived(RotatingDisturbance, "disturbance"),
        **derived(BandLimitedDisturbance, "disturbance"),
    },
    "controller": {
        "kind": Key(_controller_kind, "adaptive", "a registered kind: adaptive | classical | ..."),
        "impedance": {
            "M_m": Key(
                _gain, DEFAULT_TARGET_MASS, "classical and force-tracking: M_m of eq. (4) [kg]"
            ),
            "D_m": Key(_gain, DEFAULT_TARGET_DAMPING, "D_m of eq. (4) [N s/m]"),
            "K_m": Key(_gain, DEFAULT_TARGET_STIFFNESS, "K_m of eq. (4) [N/m]"),
        },
        "force_tracking": {
            "K_I": Key(
                _number(0.0, strict_lo=True), DEFAULT_FORCE_GAIN, "force-error integral gain [1/s]"
            ),
            "normal": Key(_vector(), REQUIRED, "constraint normal n (unit vector)"),
            "contact_force": Key(
                _number(0.0),
                DEFAULT_CONTACT_FORCE,
                "|f| above which it is in contact (f_d and the integral) [N]",
            ),
        },
        "adaptation": derived(OutOfContact, "controller.adaptation"),
        "singularity": {
            **derived(SingularityDamping, "controller.singularity"),
            "max_condition": Key(  # the controller's argument, its default the controller's
                _number(1.0, strict_lo=True),
                DEFAULT_MAX_CONDITION,
                "step and compute refuse cond(J) above this when not damped",
            ),
        },
    },
    "mismatch": derived(Mismatch, "mismatch"),
    "sensor": derived(
        SensorModel,
        "sensor",
        bias=Key(_vector(), ZERO, "constant force-sensor offset [N] (default zero)"),
    ),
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
        "elbow": Key(_choice(1, -1), DEFAULT_ELBOW, "IK solution by the sign of the last joint"),
    },
    "limits": {  # docs/scenarios.md, "Limits": the plant's actuators, then the controller's clip
        "torque": Key(_actuator_limit, "model", "[N m] actuator saturation: model | none | N m"),
        "on_saturation": Key(_choice("warn", "error"), "warn", "a saturation warns or stops"),
        "controller_torque": Key(
            _limit, 0.0, "[N m] the controller's clip (sampled mode); 0 = no limit"
        ),
        "torque_rate": Key(
            _limit, 0.0, "[N m/s] |tau_i(t_k) - tau_i(t_k-1)| <= rate_i T; 0 = no limit"
        ),
    },
    "plant": derived(SimulationOptions, "plant"),
    "simulation": derived(SimulationOptions, "simulation"),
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
        if isinstance(table, Mapping) and table.get("kind") in ("waypoints", "circle"):
            optional.add(dotted)
    robot = data.get("robot") if isinstance(data, Mapping) else None
    if isinstance(robot, Mapping) and robot.get("urdf") and robot.get("example_robot_data"):
        raise ScenarioError(
            "robot: give either urdf or example_robot_data, not both "
            f"(urdf = {quote(robot['urdf'])}, "
            f"example_robot_data = {quote(robot['example_robot_data'])})"
        )
    out = check_table(data, SCHEMA, "", optional)
    if out["robot"]["example_robot_data"]:
        out["robot"]["urdf"] = ""  # not used: the robot comes from example-robot-data
    if out["robot"]["task_axes"] is AUTO_AXES:
        out["robot"]["task_axes"] = list(AXES if out["robot"]["task"] == "pose" else ("x", "y"))
    return out
