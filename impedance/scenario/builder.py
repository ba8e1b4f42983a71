"""From validated scenario data to the objects of a run: :func:`build_problem`.

The plant is the nominal robot with the ``[mismatch]`` payload added; the
controller gets its own model of the robot (the ``[mismatch]`` mass and
inertia scales; both models from :class:`~impedance.model.mismatch.Mismatch`)
and is built by the registry of
:mod:`impedance.scenario.controllers`; the trajectories, contact, disturbance,
sensor and options come from their tables.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .._params import scenario_arguments
from ..bounds import (
    BYTES_PER_SAMPLE_VALUE,
    MAX_MEMORY_FRACTION,
    MAX_PHASE,
    available_memory,
)
from ..environment.contact import Contact, LinearContact
from ..environment.disturbance import (
    BandLimitedDisturbance,
    Disturbance,
    NoDisturbance,
    RotatingDisturbance,
)
from ..environment.friction import RegularisedCoulomb
from ..environment.normal_law import HuntCrossley, KelvinVoigt, NormalLaw
from ..environment.plane import UnilateralPlane
from ..environment.sensor import SensorModel
from ..environment.surface_contact import UnilateralSurface
from ..errors import InvalidInputError, ModelLoadError, ScenarioError
from ..model.circle import CircleTrajectory
from ..model.mismatch import Mismatch
from ..model.robot import RobotModel
from ..model.trajectory import CosineTrajectory, Trajectory
from ..model.waypoints import WaypointTrajectory
from ..resources import urdf_dir
from ..sim.actuators import Actuators
from ..sim.options import SimulationOptions
from ..sim.problem import Problem
from .controllers import CONTROLLERS
from .surface import surface_contact

__all__ = [
    "VALUES_PER_SAMPLE",
    "build_problem",
    "build_robot",
    "check_extent",
    "contact",
    "options",
    "trajectory",
    "urdf_path",
]


def urdf_path(data: Mapping[str, Any], source: Path | None) -> Path:
    """The robot's URDF: a bundled name, or a path (relative to the scenario file)."""
    name = data["robot"]["urdf"]
    bundled = urdf_dir() / name
    if bundled.is_file():
        return bundled
    path = Path(name)
    if not path.is_absolute() and source is not None:
        path = source.parent / path
    return path


def build_robot(data: Mapping[str, Any], source: Path | None) -> RobotModel:
    """The nominal robot of the ``[robot]`` table: a robot of example-robot-data
    by name, or a URDF; its locked joints, task frame, task kind and axes.
    Raises :class:`ScenarioError` naming the key that does not fit."""
    robot = data["robot"]
    common = {"locked_joints": robot["locked_joints"], "task": robot["task"]}
    try:
        if robot["example_robot_data"]:
            return RobotModel.from_example_robot_data(
                robot["example_robot_data"],
                robot["frame"],
                robot["task_axes"],
                robot["gravity"],
                **common,
            )
        return RobotModel.from_urdf(
            urdf_path(data, source), robot["frame"], robot["task_axes"], robot["gravity"], **common
        )
    except (ModelLoadError, InvalidInputError) as exc:  # each message names its key
        raise ScenarioError(f"[robot] {exc}") from None


def build_problem(
    data: Mapping[str, Any], source: Path | None = None, *, nominal: RobotModel | None = None
) -> Problem:
    """The :class:`~impedance.sim.problem.Problem` that validated scenario
    ``data`` describes (``source``: the file it came from, for relative paths;
    ``nominal``: its :func:`build_robot`, when the caller has loaded it)."""
    if nominal is None:
        nominal = build_robot(data, source)
    mismatch = Mismatch(**scenario_arguments(Mismatch, data))
    plant, belief = mismatch.plant_model(nominal), mismatch.controller_model(nominal)
    m = plant.task_dim
    opts = options(data)  # its sample and step counts first
    check_extent(data, plant.nq, m)
    problem = Problem(
        plant=plant,
        controller=CONTROLLERS[data["controller"]["kind"]].build(data, belief),
        desired=trajectory(data["desired"], "desired"),
        contact=contact(data["environment"], source),
        f_d=np.array(data["force"]["desired"]),
        disturbance=disturbance(data["disturbance"], m),
        options=opts,
        initial_offset=np.array(data["initial"]["offset"]),
        elbow=data["initial"]["elbow"],
        scenario=dict(data),
        sensor=SensorModel(dim=m, **data["sensor"]),
        actuators=actuators(data["limits"], plant),
    )
    if isinstance(problem.contact, UnilateralSurface):
        check_start_outside(problem)
    return problem


def check_start_outside(problem: Problem) -> None:
    """A surface's tool starts apart from the surface (gap >= 0 at t = 0), or
    :class:`ScenarioError` naming the keys that place them: a tool that starts
    inside the material would be thrown out by the first step's force."""
    n = problem.plant.nq
    r0 = problem.plant.forward_kinematics(problem.initial_state()[:n])
    contact = problem.contact
    assert isinstance(contact, UnilateralSurface)
    gap = contact.contact_point(r0).gap
    if gap < 0.0:
        raise ScenarioError(
            f"environment.shape: the tool starts {-gap * 1e3:.3g} mm inside the surface (tool "
            f"at r(0) = {np.round(r0, 4).tolist()} m); move the surface (environment.rest."
            "offset, environment.shape) or the start (desired, initial.offset)"
        )


def options(data: Mapping[str, Any]) -> SimulationOptions:
    """The ``[simulation]`` and ``[plant]`` tables; finite ``[limits]`` need the
    sampled mode (the continuous mode has no control instants to limit)."""
    opts = SimulationOptions(**scenario_arguments(SimulationOptions, data))
    limits = data["limits"]
    keys = ("controller_torque", "torque_rate")
    given = [key for key in keys if np.any(np.asarray(limits[key]) > 0.0)]
    if given and opts.mode != "sampled":
        raise ScenarioError(
            f"limits.{given[0]} is set: the controller's limits act at the control instants of "
            'the sampled mode; set simulation.mode = "sampled" (or the limits to 0: none; '
            "limits.torque, the actuators' saturation, acts in both modes)"
        )
    return opts


def actuators(limits: Mapping[str, Any], plant: RobotModel) -> Actuators:
    """The plant's actuators of the ``[limits]`` table: ``torque = "model"`` the
    robot's effort limits (a robot that declares none: none, with a warning),
    ``"none"``, or numbers (0: that joint unlimited), checked against its joints."""
    spec, on = limits["torque"], limits["on_saturation"]
    if spec == "model":
        if plant.effort_limit is None:
            warnings.warn(
                f'limits.torque = "model": the robot {plant.spec.name!r} declares no effort '
                'limits, so its actuators do not saturate (set limits.torque = "none" to say '
                "so, or give the limits [N m])",
                UserWarning,
                stacklevel=2,
            )
        return Actuators.of(plant, on)
    if spec == "none":
        return Actuators(None, on, "none")
    values = np.asarray(spec, dtype=float)
    if values.ndim == 0:  # one number for every joint
        values = np.full(plant.nq, float(values))
    if len(values) != plant.nq:
        raise ScenarioError(
            f"limits.torque: {len(values)} limits [N m] for a robot of {plant.nq} joints; give "
            "one number for every joint or one per joint"
        )
    effort = np.where(values > 0.0, values, np.inf)
    return Actuators(None if np.all(values == 0.0) else effort, on, "scenario")


def trajectory(spec: Mapping[str, Any], where: str = "trajectory") -> Trajectory:
    """A trajectory table (``kind = "cosine"``, ``"waypoints"`` or ``"circle"``) at
    ``where``; a value the trajectory refuses is a :class:`ScenarioError` naming ``where``."""
    try:
        if spec["kind"] == "circle":
            keys = ("times", "points", "centre", "radius", "axis", "start_direction", "laps")
            missing = [key for key in (*keys, "ramp") if spec.get(key) is None]
            if missing:
                raise ScenarioError(f"missing key {where}.{missing[0]!r} (kind 'circle')")
            return CircleTrajectory(*(spec[key] for key in (*keys, "ramp", "pitch")))
        if spec["kind"] == "waypoints":
            missing = [key for key in ("times", "points") if spec.get(key) is None]
            if missing:
                raise ScenarioError(f"missing key {where}.{missing[0]!r} (kind 'waypoints')")
            return WaypointTrajectory(spec["times"], spec["points"])
        return CosineTrajectory(
            offset=spec["offset"],
            amplitude=spec["amplitude"],
            omega=spec["omega"],
            phase=spec["phase"],
        )
    except ScenarioError:
        raise
    except InvalidInputError as exc:
        raise ScenarioError(f"[{where}] {exc}") from None


VALUES_PER_SAMPLE = (4, 10, 32)
"""A result sample holds about ``4 n + 10 m + 32`` floats (joints ``q, dq, tau``
and the requested torque; the task's positions, velocities, forces and
targets; time, contact and the controller's diagnostics) besides the
controller state: the memory estimate of :func:`check_extent`."""


def check_extent(data: Mapping[str, Any], n: int, m: int) -> None:
    """Refuse what overflows or exhausts before a run starts, naming the key:
    a phase ``omega * horizon`` above :data:`~impedance.bounds.MAX_PHASE` (of
    the trajectories and the disturbances) and a result estimated to need more
    than :data:`~impedance.bounds.MAX_MEMORY_FRACTION` of the available memory
    (``n`` joints, ``m`` task axes)."""
    horizon = data["simulation"]["horizon"]
    rates: list[tuple[str, float]] = []
    for where, spec in (
        ("desired", data["desired"]),
        ("environment.rest", data["environment"]["rest"]),
    ):
        if spec["kind"] == "cosine":
            omega = spec["omega"] if isinstance(spec["omega"], list) else [spec["omega"]]
            rates.append((f"{where}.omega [rad/s]", max(abs(w) for w in omega)))
    disturbance = data["disturbance"]
    if disturbance["kind"] == "rotating":
        rates.append(("disturbance.omega [rad/s]", abs(disturbance["omega"])))
    elif disturbance["kind"] == "band_limited":
        rates.append(
            ("disturbance.cutoff (2 pi cutoff) [rad/s]", 2.0 * math.pi * disturbance["cutoff"])
        )
    for key, rate in rates:
        if rate * horizon > MAX_PHASE:
            raise ScenarioError(
                f"{key} = {rate:.3g} over simulation.horizon = {horizon:g} s turns "
                f"{rate * horizon:.3g} rad, more than {MAX_PHASE:g} (impedance.bounds.MAX_PHASE): "
                f"keep |omega| <= {MAX_PHASE / horizon:.3g} rad/s or shorten the horizon"
            )
    available = available_memory()
    samples = horizon / data["simulation"]["sample_period"] + 1.0
    per_joint, per_axis, fixed = VALUES_PER_SAMPLE
    values = per_joint * n + per_axis * m + fixed + 4 * m * m  # + the adaptive state, about 4 m^2
    estimate = samples * values * BYTES_PER_SAMPLE_VALUE
    if available is not None and estimate > MAX_MEMORY_FRACTION * available:
        raise ScenarioError(
            f"simulation.horizon / simulation.sample_period = {samples:.3g} samples need about "
            f"{estimate / 2**30:.3g} GiB, more than {MAX_MEMORY_FRACTION:g} of the "
            f"{available / 2**30:.3g} GiB available: lengthen simulation.sample_period or "
            "shorten the horizon"
        )


def contact(spec: Mapping[str, Any], source: Path | None = None) -> Contact:
    """The ``[environment]`` table: eq. (5)'s spring, a unilateral plane, or a
    unilateral surface of any convex shape (:mod:`~impedance.scenario.surface`;
    ``source``: the scenario file, for a mesh's relative path)."""
    rest = trajectory(spec["rest"], "environment.rest")
    if spec["kind"] == "linear_spring":
        return LinearContact(spec["stiffness"], rest)
    if spec["kind"] == "plane" and spec["normal"] is None:
        raise ScenarioError("missing key 'environment.normal' (kind 'plane': its outward normal)")
    stiffness = spec["stiffness"]
    if not isinstance(stiffness, float | int):
        raise ScenarioError(
            f"environment.stiffness: a surface's stiffness along its normal is one number, got "
            f"{stiffness!r}"
        )
    law: NormalLaw
    if spec["law"] == "kelvin_voigt":
        law = KelvinVoigt(stiffness, spec["damping"])
    else:
        law = HuntCrossley(stiffness, spec["exponent"], spec["damping"])
    friction = RegularisedCoulomb(**scenario_arguments(RegularisedCoulomb, {"environment": spec}))
    rough = friction if friction.mu > 0.0 else None
    if spec["kind"] == "surface":
        return surface_contact(spec, rest, law, rough, source)
    normal = spec["normal"]
    if isinstance(normal, Mapping):
        normal = trajectory(normal, "environment.normal")
    return UnilateralPlane(rest, normal, law, rough)


def disturbance(spec: Mapping[str, Any], dim: int) -> Disturbance:
    """The ``[disturbance]`` table for a task of dimension ``dim``."""
    kind = spec["kind"]
    if kind == "none":
        return NoDisturbance(dim)
    if kind == "rotating":
        if dim != 2:
            raise ScenarioError(f"disturbance.kind 'rotating' needs a planar task, got m={dim}")
        return RotatingDisturbance(**scenario_arguments(RotatingDisturbance, {"disturbance": spec}))
    table = {"disturbance": spec}
    return BandLimitedDisturbance(**scenario_arguments(BandLimitedDisturbance, table), dim=dim)
