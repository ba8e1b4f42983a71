"""Which schema keys a scenario file must give to leave nothing to a default.

Not a test module: ``from scenario_keys import missing_keys`` in tests.

Every key of :data:`~impedance.scenario.schema.SCHEMA` must be written in a
bundled scenario, except the keys of a variant the scenario does not use:

* a trajectory table's cosine keys when its ``kind`` is ``"waypoints"`` or
  ``"circle"``, its waypoint keys (``times``, ``points``) when it is
  ``"cosine"``, and the circle's own keys unless it is ``"circle"``;
* the plane's keys (``normal``, ``law``, ``damping``, ``exponent``,
  ``friction``) on the paper's spring (``environment.kind = "linear_spring"``),
  and a Kelvin-Voigt law's ``exponent``;
* ``robot.urdf`` when the robot comes from example-robot-data, and
  ``robot.example_robot_data`` when it comes from a URDF;
* the posture task's keys on a square task (m = n: its null space is empty)
  and the orientation's on a position task; the surface-following keys
  (``orientation.follow_surface``, ``force_scale``, ``slip_speed``,
  ``normal_time_constant``) unless
  the file turns following on (its default, off, is the fixed orientation);
* the parameters of the other disturbance kinds (all of them for ``"none"``);
* ``gains.P_0``, completed from ``P_1, P_2`` (optional in the paper too).
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import Any

from impedance.scenario.schema import SCHEMA, Key

COSINE_ONLY = {"offset", "amplitude", "omega", "phase"}
WAYPOINTS_ONLY = {"times", "points"}
CIRCLE_ONLY = {"centre", "radius", "axis", "start_direction", "laps", "ramp", "pitch"}
FOLLOW_KEYS = {
    "orientation.follow_surface",
    "orientation.force_scale",
    "orientation.slip_speed",
    "orientation.normal_time_constant",
}
PLANE_ONLY = {"normal", "law", "damping", "exponent"}
DISTURBANCE_KEYS = {
    "rotating": {"amplitude", "omega"},
    "band_limited": {"bound", "cutoff", "seed", "components"},
}
"""The parameters each disturbance kind reads."""


def schema_keys(schema: Mapping[str, Any] = SCHEMA, prefix: str = "") -> Iterator[str]:
    """Every dotted key of ``schema``."""
    for name, spec in schema.items():
        if isinstance(spec, Key):
            yield f"{prefix}{name}"
        else:
            yield from schema_keys(spec, f"{prefix}{name}.")


_ABSENT = object()


def given(data: Mapping[str, Any], dotted: str) -> bool:
    """True when the raw TOML ``data`` writes ``dotted``."""
    return _value(data, dotted, _ABSENT) is not _ABSENT


def _value(data: Mapping[str, Any], dotted: str, default: Any) -> Any:
    node: Any = data
    for part in dotted.split("."):
        if not isinstance(node, Mapping) or part not in node:
            return default
        node = node[part]
    return node


def unused_keys(data: Mapping[str, Any], n_joints: int, task_dim: int) -> set[str]:
    """The keys of variants the scenario ``data`` does not use (module docstring)."""
    keys = set(schema_keys())
    unused = {"gains.P_0"}
    for key in keys:
        table, _, leaf = key.rpartition(".")
        if table in ("desired", "environment.rest"):
            kind = _value(data, f"{table}.kind", "cosine")
            used = {
                "cosine": COSINE_ONLY,
                "waypoints": WAYPOINTS_ONLY,
                "circle": WAYPOINTS_ONLY | CIRCLE_ONLY,
            }.get(kind, set())
            if leaf in (COSINE_ONLY | WAYPOINTS_ONLY | CIRCLE_ONLY) - used:
                unused.add(key)
    if _value(data, "environment.kind", "linear_spring") == "linear_spring":
        unused |= {f"environment.{leaf}" for leaf in PLANE_ONLY}
        unused |= {k for k in keys if k.startswith("environment.friction.")}
    elif _value(data, "environment.law", "kelvin_voigt") == "kelvin_voigt":
        unused.add("environment.exponent")
    if _value(data, "environment.kind", "linear_spring") != "surface":
        unused |= {k for k in keys if k.startswith("environment.shape.")}
    else:  # a surface: its shape's keys, not the plane's normal
        unused.add("environment.normal")
    unused.add(
        "robot.urdf" if _value(data, "robot.example_robot_data", "") else "robot.example_robot_data"
    )
    if task_dim == n_joints:
        unused |= {k for k in keys if k.startswith("posture.")}
    if _value(data, "orientation.follow_surface", False) is not True:
        unused |= FOLLOW_KEYS
    if _value(data, "robot.task", "position") != "pose":
        unused |= {k for k in keys if k.startswith("orientation.")}
    disturbance = _value(data, "disturbance.kind", "none")
    used = DISTURBANCE_KEYS.get(disturbance, set())
    unused |= {
        k for k in keys if k.startswith("disturbance.") and k.split(".")[1] not in {"kind", *used}
    }
    return unused


def missing_keys(data: Mapping[str, Any], n_joints: int, task_dim: int) -> list[str]:
    """The keys the scenario ``data`` leaves to a default but should write."""
    unused = unused_keys(data, n_joints, task_dim)
    return [k for k in schema_keys() if k not in unused and not given(data, k)]
