"""Bad input at the extremes: hostile TOML files, numbers at the edge of
floating point, counts that would exhaust time or memory, and constructors
given anything. Each ends in a package error naming the key or argument and
the range that works (the bounds of :mod:`impedance.bounds`, listed in
docs/errors.md), before any work; through the CLI, exit status 2, one line,
no traceback, no output folder.
"""

from __future__ import annotations

import json
import math
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from impedance import (
    AdaptiveGains,
    BandLimitedDisturbance,
    CosineTrajectory,
    ForceSensor,
    InvalidInputError,
    LinearContact,
    NoDisturbance,
    RobotModel,
    RotatingDisturbance,
    ScenarioError,
    SensorModel,
    SimulationOptions,
    TorqueLimits,
    bounds,
    load_scenario,
    recover_Q,
)
from impedance._validate import MAX_QUOTE, as_integer, as_number, quote
from impedance.cli import main
from impedance.environment.normal_law import HuntCrossley, KelvinVoigt
from impedance.environment.plane import UnilateralPlane, constant_normal
from impedance.errors import GainsError, ImpedanceError
from impedance.model.mismatch import perturbed_model
from impedance.model.waypoints import WaypointTrajectory
from impedance.scenario import builder
from tests.support.paper_inputs import GAINS, PAPER_TOML, PAPER_URDF

HUGE = 1e308


@pytest.fixture(scope="module")
def paper():
    return load_scenario("paper")


def _toml(tmp_path: Path, name: str, old: str, new: str) -> Path:
    text = PAPER_TOML.read_text(encoding="utf-8")
    assert old in text, old
    path = tmp_path / f"{name}.toml"
    path.write_text(text.replace(old, new, 1), encoding="utf-8")
    return path


def _cli(argv: list[str], capsys) -> str:
    """``main(argv)`` must exit 2 with one line on stderr, no traceback; the line."""
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"impedance {argv[0]}: error: "), err
    assert err.count("\n") == 1, err
    assert "Traceback" not in err
    return err


# ------------------------------------------------------------- hostile TOML


DEEP = 5000
"""Far past tomllib's recursion limit (about 490 levels)."""


@pytest.mark.parametrize(
    "value",
    [
        "[" * DEEP + "]" * DEEP,
        "{a = " * DEEP + "1" + "}" * DEEP,
        "[" * 100 + "]" * 100,  # inside tomllib's limit, past the package's
        "[" * (bounds.MAX_NESTING + 1) + "1.0" + "]" * (bounds.MAX_NESTING + 1),
    ],
    ids=["arrays 5000", "inline tables 5000", "arrays 100", "arrays MAX_NESTING + 1"],
)
def test_deep_nesting_names_the_file_and_the_bound(tmp_path, value):
    path = _toml(tmp_path, "deep", "Q_a = 1.5", f"Q_a = {value}")
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    message = str(info.value)
    assert message.startswith(str(path)), message
    assert f"nested more than {bounds.MAX_NESTING} levels" in message
    assert len(message) < 400


def test_nesting_within_the_bound_reaches_the_key(tmp_path):
    """A nest the parser reads is refused by the key it is at, not by depth."""
    value = "[" * 5 + "1.0" + "]" * 5
    path = _toml(tmp_path, "nest", "Q_a = 1.5", f"Q_a = {value}")
    with pytest.raises(ScenarioError, match=r"gains\.Q_a"):
        load_scenario(path)


def test_deep_values_through_the_api_and_the_command_line(paper, capsys):
    deep: Any = 1.0
    for _ in range(DEEP):
        deep = [deep]
    with pytest.raises(ScenarioError, match="nested more than"):
        paper.with_overrides({"gains.Q_a": deep})
    with pytest.raises(ScenarioError, match="nested more than"):
        load_scenario({"name": "x", "gains": {"Q_a": deep}})
    err = _cli(["show", "paper", "--set", "gains.Q_a=" + "[" * DEEP + "]" * DEEP], capsys)
    assert "nested more than" in err


def test_quoting_a_deep_or_long_value_does_not_recurse():
    deep: Any = []
    for _ in range(DEEP):
        deep = [deep]
    assert len(quote(deep)) <= MAX_QUOTE
    assert quote(10**5000) == "<an integer of 5001 digits>"
    assert "5001 digits" in quote([10**5000])
    with pytest.raises(InvalidInputError, match="expected a number, got"):
        as_number(deep, "x")


@pytest.mark.parametrize("digits", [400, 5000])
def test_an_integer_of_hundreds_of_digits_is_refused(tmp_path, digits):
    path = _toml(tmp_path, "digits", "Q_a = 1.5", "Q_a = " + "9" * digits)
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    message = str(info.value)
    assert ("gains.Q_a" in message and "digits" in message) or "not valid TOML" in message
    assert len(message) < 400
    with pytest.raises(InvalidInputError, match=r"x: must be finite.*401 digits"):
        as_number(10**400, "x")
    with pytest.raises(InvalidInputError, match=r"x: expected an integer <= 10"):
        as_integer(10**400, "x", low=1, high=10)


@pytest.mark.parametrize(
    "key", ["disturbance.components", "disturbance.seed", "sensor.delay_samples"]
)
def test_a_long_integer_count_is_refused_by_its_key(paper, key):
    with pytest.raises(ScenarioError, match=re.escape(key) + r": expected an integer <="):
        paper.with_overrides({key: 10**400})


def test_dotted_table_headers_thousands_deep(tmp_path):
    path = tmp_path / "headers.toml"
    path.write_text(PAPER_TOML.read_text(encoding="utf-8") + "\n[" + ".".join(["a"] * 5000) + "]\n")
    with pytest.raises(ScenarioError, match=f"nested more than {bounds.MAX_NESTING} levels"):
        load_scenario(path)


def test_bound_scenario_file_size(tmp_path):
    path = tmp_path / "big.toml"
    padding = "# " + "x" * 98 + "\n"
    path.write_text(PAPER_TOML.read_text(encoding="utf-8") + padding * 10_001, encoding="utf-8")
    with pytest.raises(ScenarioError, match=r"bytes, more than .*MAX_SCENARIO_BYTES"):
        load_scenario(path)


def test_a_byte_order_mark_is_accepted(tmp_path, paper):
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf" + PAPER_TOML.read_bytes())
    assert load_scenario(path).data == load_scenario(PAPER_TOML).data


# ------------------------------------------- numbers at the edge of floating point


EVERY_NUMBER = [
    "simulation.horizon",
    "simulation.sample_period",
    "simulation.control_period",
    "simulation.rtol",
    "simulation.atol",
    "gains.Q_a",
    "gains.A_m",
    "gains.B_m",
    "gains.P_1",
    "gains.P_2",
    "gains.A_hat0",
    "desired.omega",
    "desired.phase",
    "environment.stiffness",
    "environment.rest.omega",
    "disturbance.amplitude",
    "disturbance.omega",
    "disturbance.bound",
    "disturbance.cutoff",
    "mismatch.mass_scale",
    "mismatch.inertia_scale",
    "mismatch.payload",
    "sensor.noise_std",
    "sensor.filter_cutoff",
    "controller.adaptation.force_threshold",
    "controller.singularity.max_condition",
    "plant.timestep",
    "limits.torque",
]
VECTORS = [
    "desired.offset",
    "desired.amplitude",
    "force.desired",
    "initial.offset",
    "sensor.bias",
    "gains.c_hat0",
    "robot.gravity",
]


@pytest.mark.parametrize("sign", [1.0, -1.0])
@pytest.mark.parametrize("key", EVERY_NUMBER)
def test_a_number_near_the_largest_float_is_refused_naming_key_and_range(paper, key, sign):
    with pytest.raises(ScenarioError) as info:
        paper.with_overrides({key: sign * HUGE})
    message = str(info.value)
    assert message.startswith(key), message
    assert re.search(r"[<>]=? -?[0-9]", message), message  # the range that works


@pytest.mark.parametrize("key", VECTORS)
def test_a_vector_entry_near_the_largest_float_is_refused(paper, key):
    size = 3 if key == "robot.gravity" else 2
    with pytest.raises(ScenarioError, match=re.escape(key) + r"\[0\]: must be"):
        paper.with_overrides({key: [HUGE] + [0.0] * (size - 1)})


def test_the_magnitude_bound_itself_is_accepted(paper):
    """MAX_MAGNITUDE is a bound, not an off-by-one: the environment's stiffness at it builds."""
    stiff = paper.with_overrides({"environment.stiffness": bounds.MAX_MAGNITUDE})
    assert stiff["environment.stiffness"] == bounds.MAX_MAGNITUDE
    with pytest.raises(ScenarioError, match="MAX_MAGNITUDE"):
        paper.with_overrides({"environment.stiffness": 1.0000001 * bounds.MAX_MAGNITUDE})


def test_a_plane_normal_of_huge_entries_has_a_unit_length():
    """np.linalg.norm([1e308, 1e308]) is inf (n / inf = [0, 0]); the scaled norm is not."""
    n = constant_normal([HUGE, HUGE], 2)
    np.testing.assert_allclose(n, [math.sqrt(0.5)] * 2, rtol=1e-15)
    plane = UnilateralPlane(
        CosineTrajectory([0.0, 0.0], [0.0, 0.0]), [HUGE, -HUGE], KelvinVoigt(1e3)
    )
    assert math.isclose(float(np.hypot(*plane.normal)), 1.0, rel_tol=1e-15)
    assert bounds.safe_norm([HUGE, HUGE]) == pytest.approx(math.sqrt(2.0) * HUGE, rel=1e-15)
    assert bounds.safe_norm([3.0, 4.0]) == 5.0
    assert bounds.safe_norm([0.0, 0.0]) == 0.0
    assert bounds.safe_norm([1e-320, 1e-320]) > 0.0  # no underflow either


def test_a_huge_plane_normal_in_a_scenario_is_refused(paper, capsys, tmp_path):
    plane = {
        "environment.kind": "plane",
        "environment.normal": [HUGE, HUGE],
    }
    with pytest.raises(ScenarioError, match=r"environment\.normal\[0\]"):
        paper.with_overrides(plane)
    out = tmp_path / "never"
    items = ["environment.kind=plane", "environment.normal=[1e308, 1e308]"]
    argv = ["run", "paper", "--out", str(out)] + [a for i in items for a in ("--set", i)]
    assert "environment.normal[0]" in _cli(argv, capsys)
    assert not out.exists()


def test_a_trajectory_too_fast_is_refused_by_its_table(paper):
    with pytest.raises(ScenarioError, match=r"\[desired\] trajectory omega, amplitude"):
        paper.with_overrides({"desired.omega": 1e4})
    with pytest.raises(ScenarioError, match=r"\[environment\.rest\] .*MAX_SPEED"):
        paper.with_overrides(
            {
                "environment.rest.omega": 1e6,
                "environment.rest.amplitude": [0.01, 0.0],
                "simulation.horizon": 0.05,  # a phase within MAX_PHASE
            }
        )
    with pytest.raises(InvalidInputError, match="peak speed"):
        CosineTrajectory([0.0], [HUGE / 2], omega=1e9)  # a product that overflows: refused


def test_a_phase_over_the_horizon_is_bounded(paper):
    """omega * horizon <= MAX_PHASE: an amplitude of zero moves nothing, yet the phase counts."""
    fast = {"desired.amplitude": [0.0, 0.0], "desired.omega": 1e5, "simulation.horizon": 1e3}
    with pytest.raises(ScenarioError, match=r"desired\.omega .*MAX_PHASE") as info:
        paper.with_overrides(fast)
    assert "rad/s or shorten the horizon" in str(info.value)
    paper.with_overrides({**fast, "desired.omega": bounds.MAX_PHASE / 1e3})  # at the bound
    with pytest.raises(ScenarioError, match=r"disturbance\.omega .*MAX_PHASE"):
        paper.with_overrides(
            {"disturbance.kind": "rotating", "disturbance.omega": 1e5, "simulation.horizon": 1e3}
        )


def test_waypoints_too_close_in_time_are_refused():
    with pytest.raises(InvalidInputError, match="give the move more time"):
        WaypointTrajectory([0.0, 1e-300], [[0.0, 0.0], [1.0, 1.0]])
    with pytest.raises(InvalidInputError, match=r"waypoints\.times .*MAX_MAGNITUDE"):
        WaypointTrajectory([0.0, HUGE], [[0.0, 0.0], [1.0, 1.0]])
    WaypointTrajectory([0.0, 1.0], [[0.0, 0.0], [0.1, 0.1]])  # an ordinary move stays


# ------------------------------------------------------------- resource bounds


def _options(**changes: Any) -> SimulationOptions:
    return SimulationOptions(**changes)


def test_bound_samples():
    limit = bounds.MAX_SAMPLES - 1
    SimulationOptions(horizon=limit * 1e-3, sample_period=1e-3)  # exactly MAX_SAMPLES
    with pytest.raises(InvalidInputError, match=r"simulation\.sample_period .*MAX_SAMPLES"):
        SimulationOptions(horizon=10.0, sample_period=1e-12)


def test_bound_control_steps():
    with pytest.raises(InvalidInputError, match=r"simulation\.control_period .*MAX_CONTROL_STEPS"):
        SimulationOptions(mode="sampled", control_period=1e-300, sample_period=5e-3)
    steps = bounds.MAX_CONTROL_STEPS
    SimulationOptions(mode="sampled", horizon=steps * 1e-3, sample_period=1.0, control_period=1e-3)


def test_bound_steps_per_hold_and_in_all():
    with pytest.raises(InvalidInputError, match=r"simulation\.hold_steps: expected an integer <="):
        SimulationOptions(mode="sampled", hold_steps=bounds.MAX_STEPS_PER_HOLD + 1)
    SimulationOptions(mode="sampled", horizon=1.0, hold_steps=bounds.MAX_STEPS_PER_HOLD)
    with pytest.raises(InvalidInputError, match=r"hold_steps .*MAX_FIXED_STEPS_TOTAL"):
        SimulationOptions(mode="sampled", horizon=100.0, hold_steps=bounds.MAX_STEPS_PER_HOLD)
    # the adaptive hold takes no fixed steps
    SimulationOptions(mode="sampled", horizon=100.0, hold="adaptive", hold_steps=1000)


def test_bound_physics_steps():
    with pytest.raises(InvalidInputError, match=r"plant\.timestep .*MAX_PHYSICS_STEPS"):
        SimulationOptions(mode="sampled", engine="mujoco", physics_step=1e-8)


def test_bound_tolerances():
    with pytest.raises(InvalidInputError, match=r"simulation\.rtol: must be finite and >= 1e-14"):
        SimulationOptions(rtol=1e-300)
    SimulationOptions(rtol=bounds.MIN_TOLERANCE, atol=bounds.MIN_TOLERANCE)


def test_bound_delay_buffer(paper):
    with pytest.raises(InvalidInputError, match=r"sensor\.delay_samples: expected an integer <="):
        SensorModel(2, delay_samples=10**15)
    SensorModel(2, delay_samples=bounds.MAX_DELAY_SAMPLES)
    sampled = {"simulation.mode": "sampled", "sensor.delay_samples": bounds.MAX_DELAY_SAMPLES + 1}
    with pytest.raises(ScenarioError, match=r"sensor\.delay_samples"):
        paper.with_overrides(sampled)


def test_bound_components():
    make = dict(bound=0.1, cutoff=2.0, seed=0, dim=2)
    with pytest.raises(InvalidInputError, match=r"disturbance\.components: expected an integer <="):
        BandLimitedDisturbance(**make, components=10**15)
    BandLimitedDisturbance(**make, components=bounds.MAX_COMPONENTS)


def test_bound_seed_and_joints():
    with pytest.raises(InvalidInputError, match=r"disturbance\.seed"):
        BandLimitedDisturbance(bound=0.1, cutoff=2.0, seed=bounds.MAX_SEED + 1, dim=2)
    with pytest.raises(InvalidInputError, match=r"TorqueLimits\.dim .*<= 1_000"):
        TorqueLimits(bounds.MAX_JOINTS + 1, torque=1.0)
    with pytest.raises(InvalidInputError, match=r"disturbance dim"):
        BandLimitedDisturbance(bound=0.1, cutoff=2.0, seed=0, dim=10**12)


def test_bound_memory(paper, monkeypatch):
    """A result estimated past MAX_MEMORY_FRACTION of the available memory is refused."""
    monkeypatch.setattr(builder, "available_memory", lambda: 2**20)  # a 1 MiB machine
    with pytest.raises(ScenarioError, match=r"simulation\.sample_period .*GiB available"):
        paper.with_overrides({"simulation.horizon": 9.0})
    monkeypatch.setattr(builder, "available_memory", lambda: 2**34)
    paper.with_overrides({"simulation.horizon": 9.0})


@pytest.mark.parametrize(
    ("override", "key"),
    [
        ({"disturbance.kind": "band_limited", "disturbance.components": 10**15}, "components"),
        ({"simulation.mode": "sampled", "sensor.delay_samples": 10**15}, "delay_samples"),
        ({"simulation.mode": "sampled", "simulation.control_period": 1e-300}, "control_period"),
        ({"mismatch.mass_scale": HUGE}, "mass_scale"),
        ({"robot.gravity": [0.0, -HUGE, 0.0]}, "gravity"),
        ({"simulation.mode": "sampled", "simulation.hold_steps": 10**18}, "hold_steps"),
        ({"simulation.sample_period": 1e-12}, "sample_period"),
    ],
)
def test_what_would_exhaust_is_refused_at_once(paper, override, key):
    """Each of these once ran out of memory or for ever: refused in well under a second."""
    import time

    start = time.perf_counter()
    with pytest.raises(InvalidInputError, match=key):
        paper.with_overrides(override)
    assert time.perf_counter() - start < 5.0


# ------------------------------------------------- constructors and methods


@pytest.mark.parametrize("dim", [-1, 0, 2.5, "2", True, None, 10**15])
def test_torque_limits_check_the_joint_count(dim):
    with pytest.raises(InvalidInputError, match=r"TorqueLimits\.dim \(joints\)"):
        TorqueLimits(dim, torque=1.0)


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda s: s.to_world([1, 2, 3], np.eye(2)), r"to_world: R"),
        (lambda s: s.to_world([1, 2, 3], "R"), r"to_world: R"),
        (lambda s: s.to_world([1, 2, 3], [[1, 0, 0], [0, 1]]), r"to_world: R"),
        (lambda s: s.to_world([1, 2, math.nan], np.eye(3)), r"to_world: reading .*finite"),
        (lambda s: s.to_world([1, 2], np.eye(3)), r"to_world: reading"),
        (lambda s: s.to_world("abc", np.eye(3)), r"to_world: reading .*real numbers"),
        (lambda s: s.to_world([1, 2, 3], np.full((3, 3), np.inf)), r"to_world: R.*finite"),
        (lambda s: s.from_world([1, 2], np.eye(3)), r"from_world: f_world"),
        (lambda s: s.from_world([1, 2, 3], "x"), r"from_world: R"),
        (lambda s: s.from_world([1, 2, 3], np.eye(4)), r"from_world: R"),
    ],
)
def test_the_force_sensor_checks_its_arguments(call, match):
    with pytest.raises(InvalidInputError, match=match):
        call(ForceSensor())


def test_the_force_sensor_still_converts():
    sensor = ForceSensor()
    f = sensor.to_world([1.0, 2.0, 3.0, 0.1, 0.2, 0.3], np.eye(3))
    np.testing.assert_array_equal(f, [-1.0, -2.0, -3.0])
    np.testing.assert_array_equal(sensor.from_world(f, np.eye(3)), [1.0, 2.0, 3.0])


@pytest.mark.parametrize(
    "overrides",
    [[("gains.Q_a", 2.0)], (("gains.Q_a", 2.0),), "gains.Q_a=2", None, {3: 2.0}, {("a",): 1}],
)
def test_with_overrides_takes_a_mapping_of_dotted_names(paper, overrides):
    with pytest.raises(ScenarioError, match="with_overrides: "):
        paper.with_overrides(overrides)


def test_a_joint_locked_twice_is_named(paper):
    with pytest.raises(
        InvalidInputError, match=r"locked_joints: names \['joint2'\] more than once"
    ):
        RobotModel.from_urdf(PAPER_URDF, "tip", ("y",), locked_joints=["joint2", "joint2"])
    with pytest.raises(ScenarioError, match=r"robot.*locked_joints: names \['joint1'\]"):
        paper.with_overrides({"robot.locked_joints": ["joint1", "joint1"]})
    for bad in (5, {"joint1": 1}, b"joint1"):
        with pytest.raises(InvalidInputError, match="expected a list of joint names"):
            RobotModel.from_urdf(PAPER_URDF, "tip", ("y",), locked_joints=bad)


@pytest.mark.parametrize(
    ("call", "error", "match"),
    [
        (lambda: NoDisturbance(10**12), InvalidInputError, "disturbance dim"),
        (lambda: RotatingDisturbance(HUGE, 1.0), InvalidInputError, "disturbance.amplitude"),
        (lambda: RotatingDisturbance(0.1, HUGE), InvalidInputError, "disturbance.omega"),
        (
            lambda: BandLimitedDisturbance(bound=0.1, cutoff=HUGE, seed=0, dim=2),
            InvalidInputError,
            "disturbance.cutoff",
        ),
        (lambda: SensorModel(2, noise_std=HUGE), InvalidInputError, "sensor.noise_std"),
        (lambda: SensorModel(2, bias=[HUGE, 0.0]), InvalidInputError, "sensor.bias"),
        (lambda: SensorModel(10**9), InvalidInputError, "sensor dim"),
        (lambda: LinearContact(HUGE, CosineTrajectory([0, 0], [0, 0])), InvalidInputError, "K_e"),
        (lambda: KelvinVoigt(HUGE), InvalidInputError, "stiffness"),
        (lambda: HuntCrossley(1e3, 1.5, HUGE), InvalidInputError, "damping"),
        (lambda: AdaptiveGains.create(2, **{**GAINS, "A_m": HUGE}), GainsError, "A_m"),
        (lambda: AdaptiveGains.create(2, **{**GAINS, "Q_a": HUGE}), GainsError, "Q_a"),
        (lambda: AdaptiveGains.create(2, **{**GAINS, "c_hat0": HUGE}), GainsError, "c_hat0"),
        (lambda: AdaptiveGains.create(2, **{**GAINS, "P_1": 10**400}), GainsError, "P_1"),
        (lambda: AdaptiveGains.create(10**9, **{**GAINS, "c_hat0": 1.0}), GainsError, "dim"),
        (lambda: recover_Q(np.eye(2) * HUGE, np.eye(2), np.eye(2), np.eye(2)), GainsError, "A_m"),
        (lambda: recover_Q(np.eye(2), np.eye(2), np.eye(2) * HUGE, np.eye(2)), GainsError, "P_1"),
        (
            lambda: perturbed_model(RobotModel.paper_arm(), mass_scale=HUGE),
            InvalidInputError,
            "mass_scale: must be within",
        ),
        (
            lambda: perturbed_model(RobotModel.paper_arm(), inertia_scale=1e-9),
            InvalidInputError,
            "inertia_scale: must be within",
        ),
        (
            lambda: perturbed_model(RobotModel.paper_arm(), payload=HUGE),
            InvalidInputError,
            "payload",
        ),
        (
            lambda: RobotModel.from_urdf(PAPER_URDF, "tip", ("x", "y"), [0.0, -HUGE, 0.0]),
            InvalidInputError,
            "gravity .*MAX_GRAVITY",
        ),
    ],
)
def test_constructors_refuse_numbers_they_cannot_hold(call, error, match):
    with pytest.raises(error, match=match) as info:
        call()
    assert len(str(info.value)) < 400


# ------------------------------------------------- a failed command leaves nothing


def test_the_normal_overflow_run_is_refused_before_it_starts(tmp_path, capsys):
    """It once ran, wrote meta.json with complete: true, then failed in the
    contact metrics; now the run never starts and no folder is made."""
    out = tmp_path / "out"
    argv = ["run", "paper", "--out", str(out), "--set", "environment.kind=plane"]
    argv += ["--set", "environment.normal=[1e308, 1e308]"]
    _cli(argv, capsys)
    assert not out.exists()


def test_a_command_failing_after_the_run_leaves_no_complete_result(tmp_path, capsys, monkeypatch):
    """A failure after the simulation (here: the metrics) must not leave a
    folder that SimulationResult.load reads as complete."""
    from impedance.results.result import SimulationResult

    def broken(self, *args, **kwargs):
        raise InvalidInputError("metrics: broken on purpose")

    monkeypatch.setattr(SimulationResult, "metrics", broken)
    out = tmp_path / "out"
    _cli(["run", "paper", "--out", str(out), "--set", "simulation.horizon=0.05"], capsys)
    # the metrics come before the save: nothing was saved (test_cli.py covers a
    # failure after the save, which marks the saved result incomplete)
    assert not (out / "meta.json").exists()


# ------------------------------------------------- the command line, in a process

IN_A_PROCESS = {
    "components": (
        ["--set", "disturbance.kind=band_limited", "--set", f"disturbance.components={10**15}"],
        "disturbance.components",
    ),
    "control period": (
        ["--set", "simulation.mode=sampled", "--set", "simulation.control_period=1e-300"],
        "simulation.control_period",
    ),
    "horizon": (["--set", "simulation.horizon=1e308"], "simulation.horizon"),
    "400 digits": (["--set", "gains.Q_a=" + "9" * 400], "gains.Q_a"),
}
"""Overrides that would allocate, loop or convert without end if they were not
refused at once, and what the refusal names."""

_DRIVER = """
import contextlib, io, json, sys
from impedance.cli import main
answers = []
for argv in json.loads(sys.stdin.read()):
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        try:
            code = main(argv)
        except SystemExit as exc:
            code = exc.code
    answers.append([code, err.getvalue()])
print(json.dumps(answers))
"""
"""Runs ``impedance`` once per argv of its stdin, in one process, and prints
each exit code and stderr (one interpreter for every case: each start costs 2 s)."""


@pytest.fixture(scope="module")
def refusals(tmp_path_factory) -> dict[str, tuple[int, str, Path]]:
    """The command line in a process of its own (a timeout guards the test
    session against a hang, a crash or an allocation that never ends) given
    every case of IN_A_PROCESS and a TOML file nested DEEP levels: per case,
    the exit code, stderr and the output folder it was given."""
    folder = tmp_path_factory.mktemp("refusals")
    deep = _toml(folder, "deep", "Q_a = 1.5", "Q_a = " + "[" * DEEP + "]" * DEEP)
    cases = {
        name: (["run", "paper", "--out", str(folder / f"never-{k}"), *args], folder / f"never-{k}")
        for k, (name, (args, _)) in enumerate(IN_A_PROCESS.items())
    }
    cases["deep"] = (["run", str(deep), "--out", str(folder / "x")], folder / "x")
    proc = subprocess.run(
        [sys.executable, "-c", _DRIVER],
        input=json.dumps([argv for argv, _ in cases.values()]),
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    answers = json.loads(proc.stdout)
    pairs = zip(cases.items(), answers, strict=True)
    return {name: (code, err, out) for (name, (_, out)), (code, err) in pairs}


@pytest.mark.parametrize("case", list(IN_A_PROCESS))
@pytest.mark.slow  # a process of its own: left out of make test-fast
def test_the_cli_in_a_process_refuses_at_once(refusals, case):
    code, err, out = refusals[case]
    assert code == 2, err[-500:]
    assert err.startswith("impedance run: error: "), err[-500:]
    assert err.count("\n") == 1, err[-500:]
    assert IN_A_PROCESS[case][1] in err
    assert not out.exists()


@pytest.mark.slow  # a process of its own: left out of make test-fast
def test_the_cli_in_a_process_refuses_a_deep_file(refusals):
    code, err, out = refusals["deep"]
    assert code == 2
    assert err.count("\n") == 1, err[-500:]
    assert "nested more than" in err
    assert not out.exists()


def test_every_bound_is_documented():
    """docs/errors.md names every bound of impedance.bounds."""
    text = (Path(__file__).resolve().parents[1] / "docs" / "errors.md").read_text(encoding="utf-8")
    for name in bounds.__all__:
        if name.isupper():
            assert name in text, name
    assert ImpedanceError  # the one hierarchy the docs describe


# ------------------------------------------------- other file kinds: JSON nested deep


DEEP_JSON = "[" * 100_000 + "]" * 100_000
"""Past the JSON decoder's recursion limit: json.loads raises RecursionError."""


def test_a_deep_run_record_is_an_output_error(tmp_path):
    from impedance.errors import OutputError
    from impedance.studies.sweeps.runs import read_record

    path = tmp_path / "run.json"
    path.write_text(DEEP_JSON, encoding="utf-8")
    with pytest.raises(OutputError, match="delete it to run that run again"):
        read_record(path)


def test_a_deep_sweep_plan_is_refused(tmp_path, paper):
    from impedance.errors import OutputExistsError
    from impedance.studies import plan_sweep
    from impedance.studies.sweeps.runner import PLAN_FILE, check_sweep_folder

    (tmp_path / PLAN_FILE).write_text(DEEP_JSON, encoding="utf-8")
    plan = plan_sweep(paper, {"gains.Q_a": [1.5]})
    with pytest.raises(OutputExistsError, match="cannot be read"):
        check_sweep_folder(plan, tmp_path)


def test_a_deep_meta_json_is_invalid_input(tmp_path):
    from impedance.results.result import SimulationResult

    run = SimulationResult.load  # the loader of impedance.results.storage
    folder = tmp_path / "r"
    folder.mkdir()
    (folder / "meta.json").write_text(DEEP_JSON, encoding="utf-8")
    (folder / "result.npz").write_bytes(b"")
    with pytest.raises(InvalidInputError, match=r"meta\.json"):
        run(folder)


# ------------------------------------------------- a run that would crawl ends


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_a_hold_too_stiff_to_integrate_ends_the_run(paper):
    """Initial estimates of 1e9 make the sampled plant's holds stiff past any
    solver (once: minutes for each millisecond); the hold's budget of
    derivative evaluations ends the run with a SimulationError instead. (The
    arm's actuators, 1000 N m, would saturate the torque that makes them
    stiff: without them here.)"""
    import time

    from impedance import simulate
    from impedance.errors import SimulationError
    from impedance.sim.hold import MAX_HOLD_EVALUATIONS

    stiff = paper.with_overrides(
        {
            "simulation.horizon": 0.01,
            "simulation.mode": "sampled",
            "gains.A_hat0": 1e9,
            "limits.torque": "none",
        }
    )
    start = time.perf_counter()
    with pytest.raises(SimulationError, match=f"more than {MAX_HOLD_EVALUATIONS} derivative"):
        simulate(stiff)
    assert time.perf_counter() - start < 120.0


def test_the_hold_budget_counts_calls():
    from impedance.sim.hold_result import HoldBudgetError, budgeted

    fun = budgeted(lambda t, y: y, 3)
    for _ in range(3):
        fun(0.0, np.zeros(1))
    with pytest.raises(HoldBudgetError, match="more than 3 derivative evaluations"):
        fun(0.5, np.zeros(1))
