"""A catalogue of bad inputs, each of which must end in a package error that
names the problem: from the public constructors and functions (the class and
the message), and from every command of the CLI (exit status 2, one line on
stderr, no traceback, nothing half-written).

The classes: files of the wrong kind (a scenario that is a result archive, a
folder, UTF-16, truncated TOML; a URDF that is binary, empty, truncated or not
a robot; a result folder whose meta.json or result.npz is missing, empty, not
JSON, truncated, not a zip, a corrupt compressed member, arrays missing, of a
wrong shape or type or not finite); numbers that are strings, booleans,
``None``, NaN or infinite; wrong shapes and ragged lists; unknown names; paths
that are not paths or cannot be written. Messages quote at most
``MAX_QUOTE`` characters of a bad value, never "finite and >= -inf", and stay
short (:data:`MAX_MESSAGE`).
"""

from __future__ import annotations

import json
import math
import shutil
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
import pytest

import impedance
import impedance.viewer as viewer
from impedance import (
    AdaptiveGains,
    AdaptiveImpedanceController,
    BandLimitedDisturbance,
    ClassicalImpedanceController,
    ClosedLoop,
    ControlLoop,
    CosineTrajectory,
    ForceSensor,
    ForceTrackingImpedanceController,
    GainsError,
    ImpedanceError,
    InvalidInputError,
    LinearContact,
    ModelLoadError,
    NoDisturbance,
    OptionalDependencyError,
    OutputError,
    RobotModel,
    RotatingDisturbance,
    ScenarioError,
    SensorModel,
    SimulationOptions,
    SimulationResult,
    SingularConfigurationError,
    StepState,
    TorqueLimits,
    TrajectoryPoint,
    UnknownFrameError,
    design_from_Q,
    load_scenario,
    metrics_table,
    recover_Q,
    simulate,
)
from impedance._validate import MAX_QUOTE
from impedance.cli import main
from impedance.errors import OutputExistsError
from impedance.plotting import overlay_figures, paper_figures, save_figure
from impedance.studies import compare, plan_sweep, sweep
from tests.support.paper_inputs import GAINS, PAPER_TOML, PAPER_URDF

MAX_MESSAGE = 600
"""No message is longer: what a message quotes is capped (a 70 kB archive
once went into one)."""

IMPEDANCE = {"M_m": 1.0, "D_m": 20.0, "K_m": 400.0, "f_d": [5.0, 5.0]}
LONG = list(range(10_000))
"""A value whose repr is 60 kB: messages must not quote it whole."""


# ----------------------------------------------------------------- the files


class Files(NamedTuple):
    root: Path
    result: Path
    """A saved 0.1 s paper run."""
    run: SimulationResult


def _edit_npz(folder: Path, change: Callable[[dict[str, np.ndarray]], None]) -> None:
    with np.load(folder / "result.npz") as data:
        arrays = {name: data[name] for name in data.files}
    change(arrays)
    np.savez(folder / "result.npz", **arrays)


def _edit_meta(folder: Path, change: Callable[[dict[str, Any]], None]) -> None:
    meta = json.loads((folder / "meta.json").read_text(encoding="utf-8"))
    change(meta)
    (folder / "meta.json").write_text(json.dumps(meta), encoding="utf-8")


def _corrupt_member(folder: Path) -> None:
    """Flip bytes inside the first compressed member: a zlib or CRC error."""
    data = bytearray((folder / "result.npz").read_bytes())
    for i in range(200, 400):
        data[i] ^= 0xFF
    (folder / "result.npz").write_bytes(bytes(data))


BROKEN_RESULTS: dict[str, tuple[Callable[[Path], Any], type, str]] = {
    "no meta.json": (lambda d: (d / "meta.json").unlink(), OutputError, r"meta\.json is missing"),
    "no result.npz": (
        lambda d: (d / "result.npz").unlink(),
        OutputError,
        r"result\.npz is missing",
    ),
    "meta.json empty": (
        lambda d: (d / "meta.json").write_text(""),
        InvalidInputError,
        "not valid JSON",
    ),
    "meta.json not JSON": (
        lambda d: (d / "meta.json").write_text("{oops"),
        InvalidInputError,
        "not valid JSON",
    ),
    "meta.json binary": (
        lambda d: (d / "meta.json").write_bytes(b"\xff\xfe\x00\x01"),
        InvalidInputError,
        "not valid JSON",
    ),
    "meta.json a list": (
        lambda d: (d / "meta.json").write_text("[1, 2]"),
        InvalidInputError,
        "expected a JSON object, got list",
    ),
    "meta.json of format 9": (
        lambda d: _edit_meta(d, lambda m: m.update(format_version="9")),
        InvalidInputError,
        "unsupported format_version '9'",
    ),
    "meta.json without robot": (
        lambda d: _edit_meta(d, lambda m: m.pop("robot")),
        InvalidInputError,
        "missing robot",
    ),
    "meta.json robot a list": (
        lambda d: _edit_meta(d, lambda m: m.update(robot=[1])),
        InvalidInputError,
        "robot: expected a table",
    ),
    "meta.json robot incomplete": (
        lambda d: _edit_meta(d, lambda m: m.update(robot={"source": "urdf"})),
        InvalidInputError,
        "robot: missing name",
    ),
    "meta.json controller a string": (
        lambda d: _edit_meta(d, lambda m: m.update(controller="adaptive")),
        InvalidInputError,
        "controller.diagnostics must be a table",
    ),
    "meta.json diagnostic spec": (
        lambda d: _edit_meta(d, lambda m: m["controller"]["diagnostics"].update(u0={"unit": 1})),
        InvalidInputError,
        "bad spec of diagnostic 'u0'",
    ),
    "meta.json complete a string": (
        lambda d: _edit_meta(d, lambda m: m.update(complete="yes")),
        InvalidInputError,
        "complete: expected a bool",
    ),
    "meta.json NaN in stats": (
        lambda d: _edit_meta(d, lambda m: m["stats"].update(nfev=math.nan)),
        InvalidInputError,
        "stats must be JSON-serialisable",
    ),
    "result.npz truncated": (
        lambda d: (d / "result.npz").write_bytes((d / "result.npz").read_bytes()[:500]),
        InvalidInputError,
        r"result\.npz is not a result archive \(not a zip file\)",
    ),
    "result.npz text": (
        lambda d: (d / "result.npz").write_text("not an archive"),
        InvalidInputError,
        r"result\.npz is not a result archive \(not a zip file\)",
    ),
    "result.npz corrupt member": (
        _corrupt_member,
        InvalidInputError,
        r"result\.npz is not a readable result archive \((BadZipFile|error): ",
    ),
    "result.npz without q": (
        lambda d: _edit_npz(d, lambda a: a.pop("q")),
        InvalidInputError,
        "missing q",
    ),
    "result.npz q of one joint": (
        lambda d: _edit_npz(d, lambda a: a.update(q=a["q"][:, :1])),
        InvalidInputError,
        r"expected shape \(N, n\)",
    ),
    "result.npz NaN in f": (
        lambda d: _edit_npz(d, lambda a: a["f"].__setitem__((3, 0), np.nan)),
        InvalidInputError,
        r"f \(contact force\): must be finite; first non-finite value nan at index \(3, 0\)",
    ),
    "result.npz strings": (
        lambda d: _edit_npz(d, lambda a: a.update(q=np.array(["a"] * len(a["t"])))),
        InvalidInputError,
        "expected real numbers, got an array of dtype <U1",
    ),
    "result.npz pickled objects": (
        lambda d: _edit_npz(d, lambda a: a.update(q=np.array([{}] * len(a["t"]), dtype=object))),
        InvalidInputError,
        "Object arrays cannot be loaded when allow_pickle=False",
    ),
}


@pytest.fixture(scope="module")
def files(tmp_path_factory) -> Files:
    root = tmp_path_factory.mktemp("bad")
    run = simulate(load_scenario("paper").with_overrides({"simulation.horizon": 0.1}))
    result = run.save(root / "result")
    (root / "afile").write_text("a file, not a folder")
    (root / "empty").mkdir()
    (root / "binary.urdf").write_bytes(bytes(range(256)) * 8)
    (root / "empty.urdf").write_text("")
    (root / "truncated.urdf").write_text(PAPER_URDF.read_text(encoding="utf-8")[:900])
    (root / "page.urdf").write_text("<html><body>not a robot</body></html>")
    text = PAPER_URDF.read_text(encoding="utf-8")
    (root / "continuous.urdf").write_text(text.replace('type="revolute"', 'type="continuous"'))
    toml = PAPER_TOML.read_text(encoding="utf-8")
    (root / "utf16.toml").write_text(toml, encoding="utf-16")
    (root / "truncated.toml").write_text(toml[:1500] + "\n[gains\n", encoding="utf-8")
    (root / "empty.toml").write_text("")
    for name, old, new in [
        ("nan_horizon", "horizon = 10.0", "horizon = nan"),
        ("inf_stiffness", "stiffness = 150.0", "stiffness = inf"),
        ("string_horizon", "horizon = 10.0", 'horizon = "10"'),
        ("bool_horizon", "horizon = 10.0", "horizon = true"),
        ("short_offset", "offset = [0.0, 0.35]", "offset = [0.0]"),
        ("typo", "horizon = 10.0", "horizn = 10.0"),
        ("negative_gain", "Q_a = 1.5", "Q_a = -1.5"),
        ("binary_urdf", 'urdf = "planar_2link.urdf"', f'urdf = "{root / "binary.urdf"}"'),
        ("missing_urdf", 'urdf = "planar_2link.urdf"', 'urdf = "nowhere.urdf"'),
        ("bad_frame", 'frame = "tip"', 'frame = "tipp"'),
    ]:
        assert old in toml, name
        (root / f"{name}.toml").write_text(toml.replace(old, new, 1), encoding="utf-8")
    for name, (damage, _, _) in BROKEN_RESULTS.items():
        folder = root / "broken" / name.replace(" ", "_")
        shutil.copytree(result, folder)
        damage(folder)
    return Files(root, result, run)


def _broken(files: Files, name: str) -> Path:
    return files.root / "broken" / name.replace(" ", "_")


# ----------------------------------------------------------------- the API


class Case(NamedTuple):
    call: Callable[[Files], Any]
    error: type[ImpedanceError]
    match: str
    max_length: int = MAX_MESSAGE
    """The longest message allowed."""


def _gains(**changes: Any) -> Callable[[Files], Any]:
    return lambda f: AdaptiveGains.create(2, **{**GAINS, **changes})


def _arm() -> RobotModel:
    return RobotModel.paper_arm()


REST = CosineTrajectory(offset=[0.05, 0.3], amplitude=[-0.1, -0.1], omega=2.0)


# ------------------------------------------------- the discrete-time controller API


def _controller(**options: Any) -> AdaptiveImpedanceController:
    return AdaptiveImpedanceController(_arm(), AdaptiveGains.create(2, **GAINS), **options)


_Q, _DQ, _F = [0.9, 1.6], [0.2, -0.1], [1.0, -2.0]
_POINT = TrajectoryPoint(np.array([0.0, 0.35]), np.zeros(2), np.zeros(2))


def _step(q=_Q, dq=_DQ, f=_F, reference=_POINT, dt=1e-3, state=None, **options) -> Any:
    controller = _controller(**options)
    if state is None:
        state = controller.reset((_Q, _DQ, _F), _POINT)
    return controller.step(state, (q, dq, f), reference, dt)


def _compute(q=_Q, dq=_DQ, f=_F, reference=_POINT, state=None) -> Any:
    controller = _controller()
    x = np.zeros(14) if state is None else state
    return controller.compute(0.0, q, dq, f, reference, x)


_STEP_CASES: dict[str, Case] = {
    "step q too long": Case(
        lambda f: _step(q=[0.1, 0.2, 0.3]),
        InvalidInputError,
        r"measurement\.q \[rad\]: expected shape \(2,\)",
    ),
    "step q NaN": Case(
        lambda f: _step(q=[math.nan, 1.0]), InvalidInputError, r"measurement\.q .*must be finite"
    ),
    "step dq inf": Case(
        lambda f: _step(dq=[0.0, math.inf]), InvalidInputError, r"measurement\.dq .*must be finite"
    ),
    "step q a string": Case(
        lambda f: _step(q="ab"), InvalidInputError, r"measurement\.q .*real numbers"
    ),
    "step f of 3": Case(
        lambda f: _step(f=[1.0, 2.0, 3.0]), InvalidInputError, r"measurement\.f \[N\]"
    ),
    "step f None": Case(lambda f: _step(f=None), InvalidInputError, r"measurement\.f"),
    "step reference a tuple of 2": Case(
        lambda f: _step(reference=(1.0, 2.0)),
        InvalidInputError,
        "reference: expected a TrajectoryPoint",
    ),
    "step reference NaN": Case(
        lambda f: _step(reference=TrajectoryPoint([math.nan, 0.3], [0, 0], [0, 0])),
        InvalidInputError,
        r"reference\.p \[m\]: must be finite",
    ),
    "step reference ragged": Case(
        lambda f: _step(reference=([0.0], [0.0, 0.0], [0.0, 0.0])),
        InvalidInputError,
        r"reference\.p",
    ),
    "step dt zero": Case(
        lambda f: _step(dt=0.0), InvalidInputError, r"dt \[s\]: must be finite and > 0"
    ),
    "step dt a string": Case(
        lambda f: _step(dt="1ms"), InvalidInputError, r"dt \[s\]: expected a number"
    ),
    "step state a tuple": Case(
        lambda f: _step(state=(np.zeros(14), 0.0, None)),
        InvalidInputError,
        "state: expected the StepState",
    ),
    "step state too short": Case(
        lambda f: _step(state=StepState(np.zeros(3), 0.0)),
        InvalidInputError,
        r"state\.x .*shape \(14,\)",
    ),
    "step state NaN": Case(
        lambda f: _step(state=StepState(np.full(14, math.nan), 0.0)),
        InvalidInputError,
        r"state\.x .*finite",
    ),
    "step at a singularity": Case(
        lambda f: _step(q=[0.5, 0.0]), SingularConfigurationError, r"cond\(J\) = .* > max_condition"
    ),
    "step near a singularity": Case(
        lambda f: _step(q=[0.5, 1e-3]),
        SingularConfigurationError,
        "move it away from the singularity",
    ),
    "compute at a singularity": Case(
        lambda f: _compute(q=[0.5, 0.0]), SingularConfigurationError, "damp the inverse"
    ),
    "compute q NaN": Case(
        lambda f: _compute(q=[math.nan, 0.0]), InvalidInputError, r"q \[rad\]: must be finite"
    ),
    "compute f too short": Case(
        lambda f: _compute(f=[1.0]), InvalidInputError, r"f \[N\]: expected shape"
    ),
    "compute state of 3": Case(
        lambda f: _compute(state=np.zeros(3)), InvalidInputError, "state \\(the controller state\\)"
    ),
    "compute reference a dict": Case(
        lambda f: _compute(reference={"p": 1}), InvalidInputError, "reference: expected"
    ),
    "reset q of 1": Case(
        lambda f: _controller().reset(([0.1], _DQ, _F), _POINT),
        InvalidInputError,
        r"measurement\.q",
    ),
    "reset tau NaN": Case(
        lambda f: _controller().reset((_Q, _DQ, _F), _POINT, tau=[math.nan, 0.0]),
        InvalidInputError,
        r"tau \[N m\]",
    ),
    "reset trajectory without a time": Case(
        lambda f: _controller().reset((_Q, _DQ, _F), REST, t=math.nan),
        InvalidInputError,
        r"t \[s\]",
    ),
    "max_condition below 1": Case(
        lambda f: _controller(max_condition=0.5), InvalidInputError, "max_condition"
    ),
    "limits a string": Case(
        lambda f: TorqueLimits(2, torque="high"), InvalidInputError, r"limits\.torque \[N m\]"
    ),
    "limits negative": Case(
        lambda f: TorqueLimits(2, torque_rate=-1.0), InvalidInputError, "must be > 0"
    ),
    "limits of 3 joints": Case(
        lambda f: _controller(limits=TorqueLimits(3, torque=1.0)),
        InvalidInputError,
        "TorqueLimits of 2 joints",
    ),
    "limits wrong shape": Case(
        lambda f: TorqueLimits(2, torque=[1.0, 2.0, 3.0]), InvalidInputError, "one per joint"
    ),
    "force sensor not a rotation": Case(
        lambda f: ForceSensor(np.ones((3, 3))),
        InvalidInputError,
        r"ForceSensor\.rotation: not a rotation",
    ),
    "force sensor unknown convention": Case(
        lambda f: ForceSensor(measures="wrist"), InvalidInputError, r"ForceSensor\.measures"
    ),
    "force sensor a string": Case(
        lambda f: _controller(force_sensor="ati"),
        InvalidInputError,
        "force_sensor must be a ForceSensor",
    ),
    "force sensor reading of 4": Case(
        lambda f: _step(f=[1.0, 2.0, 3.0, 4.0], force_sensor=ForceSensor()),
        InvalidInputError,
        r"measurement\.f",
    ),
    "loop of a number": Case(
        lambda f: ControlLoop(42, REST, 1e-3), InvalidInputError, "TaskSpaceController"
    ),
    "loop period negative": Case(
        lambda f: ControlLoop(_controller(), REST, -1e-3), InvalidInputError, r"period \[s\]"
    ),
    "loop time backwards": Case(lambda f: _loop_backwards(), InvalidInputError, "does not follow"),
    "loop q NaN": Case(
        lambda f: ControlLoop(_controller(), REST, 1e-3)(0.0, [math.nan, 1.0], _DQ, _F),
        InvalidInputError,
        r"measurement\.q",
    ),
    "mujoco missing": Case(
        lambda f: _without_mujoco(), OptionalDependencyError, r"pip install 'impedance\[mujoco\]'"
    ),
    "mujoco plane with friction": Case(
        lambda f: simulate(
            load_scenario("approach_press_slide").with_overrides(
                {"simulation.mode": "sampled", "plant.engine": "mujoco", "simulation.horizon": 0.01}
            )
        ),
        InvalidInputError,
        "frictionless",
    ),
    "mujoco in continuous mode": Case(
        lambda f: load_scenario("paper").with_overrides({"plant.engine": "mujoco"}),
        InvalidInputError,
        'needs simulation.mode = "sampled"',
    ),
    "limits in continuous mode": Case(
        lambda f: load_scenario("paper").with_overrides({"limits.controller_torque": 2.0}),
        ScenarioError,
        "limits.controller_torque is set",
    ),
    "limits negative in a scenario": Case(
        lambda f: load_scenario("paper").with_overrides({"limits.torque_rate": -2.0}),
        ScenarioError,
        r"limits\.torque_rate: expected a finite number >= 0",
    ),
    "limits of 3 joints in a scenario": Case(
        lambda f: load_scenario("paper").with_overrides(
            {"simulation.mode": "sampled", "limits.torque": [1.0, 2.0, 3.0]}
        ),
        ScenarioError,
        "one per joint",
    ),
    "hold unknown": Case(
        lambda f: load_scenario("paper").with_overrides({"simulation.hold": "rk5"}),
        ScenarioError,
        "did you mean 'rk4'",
    ),
    "hold steps zero": Case(
        lambda f: load_scenario("paper").with_overrides({"simulation.hold_steps": 0}),
        ScenarioError,
        "hold_steps",
    ),
    "engine unknown": Case(
        lambda f: load_scenario("paper").with_overrides({"plant.engine": "mujocco"}),
        ScenarioError,
        "did you mean 'mujoco'",
    ),
    "physics step zero": Case(
        lambda f: load_scenario("paper").with_overrides({"plant.timestep": 0.0}),
        ScenarioError,
        "plant.timestep",
    ),
    "max_condition in a scenario": Case(
        lambda f: load_scenario("paper").with_overrides(
            {"controller.singularity.max_condition": 0.5}
        ),
        ScenarioError,
        "max_condition",
    ),
}


def _loop_backwards() -> Any:
    loop = ControlLoop(_controller(), REST, 1e-3)
    loop(0.1, _Q, _DQ, _F)
    return loop(0.05, _Q, _DQ, _F)


def _without_mujoco() -> Any:
    saved = sys.modules.get("mujoco", "absent")
    sys.modules["mujoco"] = None  # type: ignore[assignment]  # import mujoco raises ImportError
    try:
        return simulate(
            load_scenario("paper").with_overrides(
                {"simulation.mode": "sampled", "plant.engine": "mujoco", "simulation.horizon": 0.01}
            )
        )
    finally:
        if saved == "absent":
            del sys.modules["mujoco"]
        else:
            sys.modules["mujoco"] = saved


API: dict[str, Case] = {
    # robots
    "urdf path an int": Case(lambda f: RobotModel.from_urdf(42, "tip"), InvalidInputError, "path"),
    "urdf path None": Case(lambda f: RobotModel.from_urdf(None, "tip"), InvalidInputError, "path"),
    "urdf frame None": Case(
        lambda f: RobotModel.from_urdf(PAPER_URDF, None), InvalidInputError, "frame"
    ),
    "urdf frame an int": Case(
        lambda f: RobotModel.from_urdf(PAPER_URDF, 3), InvalidInputError, "frame"
    ),
    "urdf frame unknown": Case(
        lambda f: RobotModel.from_urdf(PAPER_URDF, "tipp"), UnknownFrameError, "'tipp'"
    ),
    "urdf missing": Case(
        lambda f: RobotModel.from_urdf(f.root / "no.urdf", "tip"), ModelLoadError, "not found"
    ),
    "urdf a folder": Case(
        lambda f: RobotModel.from_urdf(f.root, "tip"), ModelLoadError, "not found"
    ),
    "urdf binary": Case(
        lambda f: RobotModel.from_urdf(f.root / "binary.urdf", "tip"),
        ModelLoadError,
        "could not parse URDF .*binary.urdf",
    ),
    "urdf empty": Case(
        lambda f: RobotModel.from_urdf(f.root / "empty.urdf", "tip"),
        ModelLoadError,
        "could not parse URDF",
    ),
    "urdf truncated": Case(
        lambda f: RobotModel.from_urdf(f.root / "truncated.urdf", "tip"),
        ModelLoadError,
        "could not parse URDF",
    ),
    "urdf not a robot": Case(
        lambda f: RobotModel.from_urdf(f.root / "page.urdf", "tip"),
        ModelLoadError,
        "could not parse URDF",
    ),
    "urdf continuous joints": Case(
        lambda f: RobotModel.from_urdf(f.root / "continuous.urdf", "tip"),
        ModelLoadError,
        "nq != nv",
    ),
    "task axes a number": Case(
        lambda f: RobotModel.from_urdf(PAPER_URDF, "tip", 5), InvalidInputError, "task_axes"
    ),
    "task axes repeated": Case(
        lambda f: RobotModel.from_urdf(PAPER_URDF, "tip", ["x", "x"]),
        InvalidInputError,
        "task_axes must be distinct",
    ),
    "task axes unknown": Case(
        lambda f: RobotModel.from_urdf(PAPER_URDF, "tip", ["x", "w"]),
        InvalidInputError,
        "task_axes",
    ),
    "gravity a string": Case(
        lambda f: RobotModel.from_urdf(PAPER_URDF, "tip", ("x", "y"), "down"),
        InvalidInputError,
        "gravity",
    ),
    "gravity of 2": Case(
        lambda f: RobotModel.from_urdf(PAPER_URDF, "tip", ("x", "y"), [0.0, -9.81]),
        InvalidInputError,
        r"gravity .*shape \(3,\)",
    ),
    "gravity NaN": Case(
        lambda f: RobotModel.from_urdf(PAPER_URDF, "tip", ("x", "y"), [0.0, math.nan, 0.0]),
        InvalidInputError,
        "gravity .*must be finite",
    ),
    "example robot unknown": Case(
        lambda f: RobotModel.from_example_robot_data("nope", "tip", ("x", "y")),
        ModelLoadError,
        "'nope'",
        # example-robot-data's own text lists its ~90 robots (model/robot.py quotes it)
        max_length=1200,
    ),
    "example robot None": Case(
        lambda f: RobotModel.from_example_robot_data(None, "tip", ("x", "y")),
        InvalidInputError,
        "robot",
    ),
    "joint state NaN": Case(
        lambda f: _arm().terms([math.nan, 0.1], [0.0, 0.0]), InvalidInputError, "must be finite"
    ),
    "joint state a string": Case(
        lambda f: _arm().terms("ab", [0.0, 0.0]), InvalidInputError, "expected real numbers"
    ),
    "joint state too short": Case(
        lambda f: _arm().terms([0.1], [0.0, 0.0]), InvalidInputError, r"shape \(2,\)"
    ),
    # gains
    "gain None": Case(_gains(Q_a=None), GainsError, "Q_a: expected a scalar"),
    "gain a string": Case(_gains(A_m="20"), GainsError, "A_m: expected real numbers"),
    "gain a bool": Case(_gains(P_1=True), GainsError, "P_1: expected a scalar"),
    "gain NaN": Case(_gains(B_m=math.nan), GainsError, "B_m: must be finite, got nan"),
    "gain inf": Case(_gains(Q_b=math.inf), GainsError, "Q_b: must be finite, got inf"),
    "gain complex": Case(_gains(Q_c=1j), GainsError, "Q_c: expected real numbers"),
    "gain a dict": Case(_gains(P_2={"a": 1}), GainsError, "P_2: expected real numbers"),
    "gain ragged": Case(_gains(A_hat0=[[1, 2], [3]]), GainsError, "A_hat0: expected a scalar"),
    "gain of 3": Case(_gains(B_hat0=[1.0, 2.0, 3.0]), GainsError, r"got shape \(3,\)"),
    "gain of 10000": Case(_gains(Q_a=LONG), GainsError, r"got shape \(10000,\)"),
    "gain not positive": Case(_gains(Q_a=-1.0), GainsError, "Q_a must be positive definite"),
    "c_hat0 None": Case(_gains(c_hat0=None), GainsError, "c_hat0"),
    "c_hat0 a string": Case(_gains(c_hat0="1"), GainsError, "c_hat0 .*expected real numbers"),
    "c_hat0 ragged": Case(_gains(c_hat0=[[1, 2], [3]]), GainsError, "c_hat0"),
    "c_hat0 NaN": Case(_gains(c_hat0=[1.0, math.nan]), GainsError, "c_hat0 .*must be finite"),
    "gains dimension 0": Case(
        lambda f: AdaptiveGains.create(0, **GAINS), GainsError, "dim: expected an integer >= 1"
    ),
    "gains dimension a string": Case(
        lambda f: AdaptiveGains.create("2", **GAINS), GainsError, "dim: expected an integer"
    ),
    "gains missing": Case(
        lambda f: AdaptiveGains.create(2, Q_a=1.0), GainsError, "missing \\['Q_b'"
    ),
    "gains unknown": Case(
        lambda f: AdaptiveGains.create(2, **GAINS, Q_z=1.0), GainsError, "unknown \\['Q_z'\\]"
    ),
    "Q None": Case(lambda f: design_from_Q(20.0, 400.0, None), GainsError, "Q: expected"),
    "Q NaN": Case(
        lambda f: design_from_Q(20.0, 400.0, math.nan, dim=2), GainsError, "Q: must be finite"
    ),
    "A_m unstable": Case(
        lambda f: design_from_Q(-20.0, 400.0, 1.0, dim=2), GainsError, "not asymptotically"
    ),
    "P_1 None": Case(lambda f: recover_Q(20.0, 400.0, None, 6.56, dim=2), GainsError, "P_1"),
    # trajectories, environment, sensor, options
    "offset None": Case(
        lambda f: CosineTrajectory(offset=None, amplitude=[0.1, 0.1]),
        InvalidInputError,
        "trajectory offset",
    ),
    "offset a string": Case(
        lambda f: CosineTrajectory(offset="ab", amplitude=[0.1, 0.1]),
        InvalidInputError,
        "trajectory offset: expected real numbers",
    ),
    "offset ragged": Case(
        lambda f: CosineTrajectory(offset=[[0.0], [1.0, 2.0]], amplitude=[0.1, 0.1]),
        InvalidInputError,
        "trajectory offset",
    ),
    "offset NaN": Case(
        lambda f: CosineTrajectory(offset=[0.0, math.nan], amplitude=[0.1, 0.1]),
        InvalidInputError,
        "trajectory offset: must be finite",
    ),
    "omega a string": Case(
        lambda f: CosineTrajectory(offset=[0.0, 0.0], amplitude=[0.1, 0.1], omega="2"),
        InvalidInputError,
        "trajectory omega: expected real numbers",
    ),
    "phase None": Case(
        lambda f: CosineTrajectory(offset=[0.0, 0.0], amplitude=[0.1, 0.1], phase=None),
        InvalidInputError,
        "trajectory phase",
    ),
    "amplitude of 3": Case(
        lambda f: CosineTrajectory(offset=[0.0, 0.0], amplitude=[0.1, 0.1, 0.1]),
        InvalidInputError,
        r"trajectory amplitude: expected shape \(2,\)",
    ),
    "stiffness None": Case(lambda f: LinearContact(None, REST), InvalidInputError, "K_e"),
    "stiffness NaN": Case(
        lambda f: LinearContact(math.nan, REST), InvalidInputError, "K_e .*must be finite"
    ),
    "stiffness a string": Case(
        lambda f: LinearContact("150", REST), InvalidInputError, "K_e .*expected real numbers"
    ),
    "stiffness negative": Case(
        lambda f: LinearContact(-150.0, REST), InvalidInputError, "positive definite"
    ),
    "rest not a trajectory": Case(
        lambda f: LinearContact(150.0, [0.0, 0.0]), InvalidInputError, "rest must be a Trajectory"
    ),
    "amplitude negative": Case(
        lambda f: RotatingDisturbance(-1.0, 5.0), InvalidInputError, "must be finite and >= 0"
    ),
    "amplitude a string": Case(
        lambda f: RotatingDisturbance("a", 5.0), InvalidInputError, "expected a number"
    ),
    "cutoff zero": Case(
        lambda f: BandLimitedDisturbance(bound=0.25, cutoff=0.0, seed=0, dim=2),
        InvalidInputError,
        "cutoff: must be finite and > 0",
    ),
    "seed a float": Case(
        lambda f: BandLimitedDisturbance(bound=0.25, cutoff=2.0, seed=1.5, dim=2),
        InvalidInputError,
        "seed: expected an integer",
    ),
    "disturbance dimension 0": Case(lambda f: NoDisturbance(0), InvalidInputError, "dim"),
    "noise NaN": Case(lambda f: SensorModel(2, noise_std=math.nan), InvalidInputError, "noise_std"),
    "bias of 1": Case(lambda f: SensorModel(2, bias=[1.0]), InvalidInputError, "bias"),
    "delay a float": Case(
        lambda f: SensorModel(2, delay_samples=1.5), InvalidInputError, "delay_samples"
    ),
    "horizon NaN": Case(
        lambda f: SimulationOptions(horizon=math.nan), InvalidInputError, "horizon"
    ),
    "horizon a string": Case(
        lambda f: SimulationOptions(horizon="10"), InvalidInputError, "horizon: expected a number"
    ),
    "method unknown": Case(
        lambda f: SimulationOptions(method="Euler"), InvalidInputError, "method: must be one of"
    ),
    "sample period beyond the horizon": Case(
        lambda f: SimulationOptions(horizon=1.0, sample_period=2.0),
        InvalidInputError,
        "exceeds the horizon",
    ),
    # controllers
    "M_m None": Case(
        lambda f: ClassicalImpedanceController(_arm(), **{**IMPEDANCE, "M_m": None}),
        InvalidInputError,
        "M_m",
    ),
    "D_m NaN": Case(
        lambda f: ClassicalImpedanceController(_arm(), **{**IMPEDANCE, "D_m": math.nan}),
        InvalidInputError,
        "D_m",
    ),
    "f_d of 1": Case(
        lambda f: ClassicalImpedanceController(_arm(), **{**IMPEDANCE, "f_d": [1.0]}),
        InvalidInputError,
        "f_d",
    ),
    "controller model None": Case(
        lambda f: ClassicalImpedanceController(None, **IMPEDANCE),
        InvalidInputError,
        "model must be a RobotModel",
    ),
    "normal zero": Case(
        lambda f: ForceTrackingImpedanceController(_arm(), **IMPEDANCE, normal=[0.0, 0.0]),
        InvalidInputError,
        "normal",
    ),
    "normal None": Case(
        lambda f: ForceTrackingImpedanceController(_arm(), **IMPEDANCE, normal=None),
        InvalidInputError,
        "normal",
    ),
    "K_I negative": Case(
        lambda f: ForceTrackingImpedanceController(
            _arm(), **IMPEDANCE, normal=[1.0, -1.0], K_I=-1.0
        ),
        InvalidInputError,
        "K_I",
    ),
    "adaptive gains a dict": Case(
        lambda f: AdaptiveImpedanceController(_arm(), GAINS),
        InvalidInputError,
        "gains must be AdaptiveGains",
    ),
    "closed loop of None": Case(
        lambda f: ClosedLoop(None), InvalidInputError, "ClosedLoop: expected a Problem"
    ),
    # scenarios
    "simulate None": Case(lambda f: simulate(None), InvalidInputError, "simulate: expected"),
    "simulate a number": Case(lambda f: simulate(42), InvalidInputError, "simulate: expected"),
    "scenario unknown": Case(lambda f: simulate("papr"), ScenarioError, "did you mean 'paper'"),
    "scenario None": Case(lambda f: load_scenario(None), ScenarioError, "expected a scenario"),
    "scenario a folder": Case(lambda f: load_scenario(f.root), ScenarioError, "is a folder"),
    "scenario a result archive": Case(
        lambda f: load_scenario(f.result / "result.npz"), ScenarioError, "not a text file"
    ),
    "scenario UTF-16": Case(
        lambda f: load_scenario(f.root / "utf16.toml"), ScenarioError, "not a text file"
    ),
    "scenario truncated": Case(
        lambda f: load_scenario(f.root / "truncated.toml"), ScenarioError, "not valid TOML"
    ),
    "scenario empty": Case(
        lambda f: load_scenario(f.root / "empty.toml"), ScenarioError, "missing key 'name'"
    ),
    "scenario horizon NaN": Case(
        lambda f: load_scenario(f.root / "nan_horizon.toml"),
        ScenarioError,
        "simulation.horizon: must be finite and > 0, got nan",
    ),
    "scenario stiffness inf": Case(
        lambda f: load_scenario(f.root / "inf_stiffness.toml"),
        ScenarioError,
        "environment.stiffness: must be finite, got inf",
    ),
    "scenario horizon a string": Case(
        lambda f: load_scenario(f.root / "string_horizon.toml"),
        ScenarioError,
        "simulation.horizon: expected a number, got '10'",
    ),
    "scenario horizon a bool": Case(
        lambda f: load_scenario(f.root / "bool_horizon.toml"),
        ScenarioError,
        "simulation.horizon: expected a number, got True",
    ),
    "scenario offset too short": Case(
        lambda f: load_scenario(f.root / "short_offset.toml"),
        ScenarioError,
        "desired.offset: expected 2 numbers",
    ),
    "scenario key typo": Case(
        lambda f: load_scenario(f.root / "typo.toml"),
        ScenarioError,
        "did you mean 'horizon'",
    ),
    "scenario gain not positive": Case(
        lambda f: load_scenario(f.root / "negative_gain.toml"),
        GainsError,
        "Q_a must be positive definite",
    ),
    "scenario URDF binary": Case(
        lambda f: load_scenario(f.root / "binary_urdf.toml"),
        ScenarioError,
        "could not parse URDF",
    ),
    "scenario URDF missing": Case(
        lambda f: load_scenario(f.root / "missing_urdf.toml"),
        ScenarioError,
        "URDF file not found",
    ),
    "scenario frame unknown": Case(
        lambda f: load_scenario(f.root / "bad_frame.toml"),
        ScenarioError,
        "frame 'tipp' is not in model",
    ),
    "override a table": Case(
        lambda f: load_scenario("paper").with_overrides({"gains": 1.0}),
        ScenarioError,
        "'gains' is a table",
    ),
    "override None": Case(
        lambda f: load_scenario("paper").with_overrides({"gains.Q_a": None}),
        ScenarioError,
        "gains.Q_a: expected a number, got None",
    ),
    "override a long list": Case(
        lambda f: load_scenario("paper").with_overrides({"desired.offset": LONG}),
        ScenarioError,
        "desired.offset: expected 2 numbers .*got 10000",
    ),
    "override controller unknown": Case(
        lambda f: load_scenario("paper").with_overrides({"controller.kind": "pid"}),
        ScenarioError,
        "controller.kind: must be one of",
    ),
    # results on disk and their files
    "load a missing folder": Case(
        lambda f: SimulationResult.load(f.root / "nowhere"), OutputError, "no such folder"
    ),
    "load a file": Case(
        lambda f: SimulationResult.load(f.root / "afile"), OutputError, "it is a file"
    ),
    "load an empty folder": Case(
        lambda f: SimulationResult.load(f.root / "empty"), OutputError, r"meta\.json is missing"
    ),
    "load None": Case(lambda f: SimulationResult.load(None), InvalidInputError, "result folder"),
    **{
        f"load: {name}": Case(
            (lambda f, name=name: SimulationResult.load(_broken(f, name))), error, match
        )
        for name, (_, error, match) in BROKEN_RESULTS.items()
    },
    "save under a file": Case(
        lambda f: f.run.save(f.root / "afile" / "run"), OutputError, "Not a directory"
    ),
    "save where nothing can be made": Case(
        lambda f: f.run.save("/proc/impedance-bad-input"), OutputError, "cannot create folder"
    ),
    "save None": Case(lambda f: f.run.save(None), InvalidInputError, "result folder"),
    "save over a result": Case(
        lambda f: f.run.save(f.result), OutputExistsError, "pass overwrite=True"
    ),
    "csv None": Case(lambda f: f.run.to_csv(None), InvalidInputError, "path"),
    "csv under a file": Case(
        lambda f: f.run.to_csv(f.root / "afile" / "r.csv"), OutputError, "afile"
    ),
    "plot an unknown kind": Case(
        lambda f: f.run.plot("speed"), InvalidInputError, "unknown kind 'speed'"
    ),
    "plot an unknown option": Case(
        lambda f: f.run.plot("gains", color="r"),
        InvalidInputError,
        "kind 'gains' takes the options title; got color",
    ),
    "metrics window reversed": Case(
        lambda f: f.run.metrics((0.1, 0.0)), InvalidInputError, "window"
    ),
    "metrics normal zero": Case(
        lambda f: f.run.metrics(normal=[0.0, 0.0]), InvalidInputError, "normal"
    ),
    "sample a string": Case(lambda f: f.run.sample("1"), InvalidInputError, "sample: t"),
    "result arrays of strings": Case(
        lambda f: SimulationResult(**{**f.run.arrays(), "q": "abc"}),
        InvalidInputError,
        "q \\(joint position\\): expected real numbers",
    ),
    "result array None": Case(
        lambda f: SimulationResult(**{**f.run.arrays(), "f": None}),
        InvalidInputError,
        "f \\(contact force\\)",
    ),
    "metrics table of a number": Case(
        lambda f: metrics_table({"a": 1}), InvalidInputError, "row 'a' is a int"
    ),
    # studies
    "compare unknown controller": Case(
        lambda f: compare("paper", ["pid"]), ScenarioError, "unknown controller 'pid'"
    ),
    "compare controllers a number": Case(
        lambda f: compare("paper", 3), ScenarioError, "controllers: expected a list"
    ),
    "compare into a file": Case(
        lambda f: compare("paper", ["classical"], f.root / "afile" / "c"),
        OutputError,
        "Not a directory",
    ),
    "compare into None-like": Case(
        lambda f: compare("paper", ["classical"], 3), InvalidInputError, "compare: out"
    ),
    "grid not a dict": Case(
        lambda f: plan_sweep("paper", [1, 2]), ScenarioError, "grid must be a dict"
    ),
    "grid NaN": Case(
        lambda f: plan_sweep("paper", {"gains.Q_a": [math.nan]}),
        ScenarioError,
        "gains.Q_a: must be finite, got nan",
    ),
    "grid inf in a list": Case(
        lambda f: plan_sweep("paper", {"sensor.bias": [[math.inf, 0.0]]}),
        ScenarioError,
        r"sensor.bias\[0\]: must be finite, got inf",
    ),
    "grid None": Case(
        lambda f: plan_sweep("paper", {"gains.Q_a": [None]}),
        ScenarioError,
        "gains.Q_a: expected a number, got None",
    ),
    "grid of a string": Case(
        lambda f: plan_sweep("paper", {"gains.Q_a": "1,2"}), ScenarioError, "has no values"
    ),
    "grid key unknown": Case(
        lambda f: plan_sweep("paper", {"gains.Qa": [1.0]}), ScenarioError, "did you mean"
    ),
    "seeds a bool": Case(lambda f: plan_sweep("paper", {}, True), ScenarioError, "seeds"),
    "seeds a float": Case(lambda f: plan_sweep("paper", {}, 1.5), ScenarioError, "seeds"),
    "workers zero": Case(
        lambda f: sweep("paper", {"gains.Q_a": [1.5]}, f.root / "s", workers=0),
        InvalidInputError,
        "workers: expected an integer >= 1",
    ),
    "executor unknown": Case(
        lambda f: sweep("paper", {"gains.Q_a": [1.5]}, f.root / "s", executor="threads"),
        InvalidInputError,
        "executor: must be one of",
    ),
    "sweep into a file": Case(
        lambda f: sweep("paper", {"gains.Q_a": [1.5]}, f.root / "afile"),
        OutputError,
        "it is a file, not a folder",
    ),
    "sweep into None": Case(
        lambda f: sweep("paper", {"gains.Q_a": [1.5]}, None), InvalidInputError, "sweep folder"
    ),
    "sweep into a result": Case(
        lambda f: sweep("paper", {"gains.Q_a": [1.5]}, f.result),
        OutputExistsError,
        "holds files of no sweep",
    ),
    # figures and the viewer
    "paper figures under a file": Case(
        lambda f: paper_figures(f.run, f.root / "afile" / "figs"), OutputError, "Not a directory"
    ),
    "figure format unknown": Case(
        lambda f: save_figure(f.run.plot("force"), f.root / "fig", ("xyz",)),
        InvalidInputError,
        "unsupported format",
    ),
    "overlay of nothing": Case(lambda f: overlay_figures({}), InvalidInputError, "no runs"),
    "player path None": Case(lambda f: viewer.write_html(f.run, None), InvalidInputError, "path"),
    "player path a folder": Case(
        lambda f: viewer.write_html(f.run, f.root), OutputError, "is a folder"
    ),
    "player fps zero": Case(
        lambda f: viewer.write_html(f.run, f.root / "p.html", fps=0), InvalidInputError, "fps"
    ),
    "player fps NaN": Case(
        lambda f: viewer.write_html(f.run, f.root / "p.html", fps=math.nan),
        InvalidInputError,
        "fps",
    ),
    "player fps a string": Case(
        lambda f: viewer.write_html(f.run, f.root / "p.html", fps="30"), InvalidInputError, "fps"
    ),
    "player force scale negative": Case(
        lambda f: viewer.write_html(f.run, f.root / "p.html", force_scale=-1.0),
        InvalidInputError,
        "force_scale",
    ),
    "player of a number": Case(
        lambda f: viewer.write_html(42, f.root / "p.html"), InvalidInputError, "SimulationResult"
    ),
    "player of a broken result": Case(
        lambda f: viewer.write_html(_broken(f, "result.npz corrupt member"), f.root / "p.html"),
        InvalidInputError,
        "not a readable result archive",
    ),
    "live port negative": Case(
        lambda f: viewer.play_live(f.run, port=-1, duration=0.0), InvalidInputError, "port"
    ),
    "live duration NaN": Case(
        lambda f: viewer.play_live(f.run, duration=math.nan), InvalidInputError, "duration"
    ),
    # the discrete-time controller API (reset, step, compute, ControlLoop)
    **_STEP_CASES,
}


def _snapshot(root: Path) -> dict[str, bytes]:
    return {str(p.relative_to(root)): p.read_bytes() for p in root.rglob("*") if p.is_file()}


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
@pytest.mark.parametrize("name", list(API))
def test_the_api_refuses_bad_input(files, name):
    """The error class and its message; the message short, quoting no long value;
    nothing written into the test's folder."""
    case = API[name]
    before = _snapshot(files.root)
    with pytest.raises(case.error, match=case.match) as info:
        case.call(files)
    message = str(info.value)
    assert len(message) <= case.max_length, (len(message), message[:200])
    assert "-inf" not in message
    assert "Traceback" not in message
    assert _snapshot(files.root) == before


def test_the_catalogue_is_big_enough():
    """About a hundred cases run against every landing (the issue): here more."""
    assert len(API) + len(CLI) >= 150


def test_a_long_bad_value_is_quoted_short():
    with pytest.raises(ScenarioError) as info:
        load_scenario("paper").with_overrides({"description": LONG})
    assert len(str(info.value)) < 40 + MAX_QUOTE + len("description: expected a string, got ")
    with pytest.raises(GainsError) as info:
        AdaptiveGains.create(2, **{**GAINS, "Q_a": [[math.nan] * 3000] * 2})
    assert len(str(info.value)) <= MAX_QUOTE + 60


# ----------------------------------------------------------------- the CLI


class CliCase(NamedTuple):
    argv: Callable[[Files, Path], list[str]]
    """The arguments, given the files and an output folder that must stay absent."""
    match: str


def _run_set(item: str, match: str) -> CliCase:
    """``impedance run paper --set ITEM``, refused with ``match``."""
    return CliCase(lambda f, out: ["run", "paper", "--out", str(out), "--set", item], match)


def _run_file(name: str, match: str) -> CliCase:
    """``impedance run <a file of the fixture>``, refused with ``match``."""
    return CliCase(lambda f, out: ["run", str(f.root / name), "--out", str(out)], match)


def _sweep_grid(grid: str, match: str) -> CliCase:
    """``impedance sweep paper --grid GRID``, refused with ``match``."""
    return CliCase(lambda f, out: ["sweep", "paper", "--grid", grid, "--out", str(out)], match)


CLI: dict[str, CliCase] = {
    "run a result archive": CliCase(
        lambda f, out: ["run", str(f.result / "result.npz"), "--out", str(out)], "not a text file"
    ),
    "run a folder": CliCase(lambda f, out: ["run", str(f.root), "--out", str(out)], "is a folder"),
    "run UTF-16": CliCase(
        lambda f, out: ["run", str(f.root / "utf16.toml"), "--out", str(out)], "not a text file"
    ),
    "run truncated TOML": _run_file("truncated.toml", "not valid TOML"),
    "run a NaN horizon": _run_file("nan_horizon.toml", "must be finite and > 0, got nan"),
    "run a binary URDF": _run_file("binary_urdf.toml", "could not parse URDF"),
    "run an unknown frame": _run_file("bad_frame.toml", "frame 'tipp'"),
    "run --set NaN": _run_set(
        "simulation.horizon=nan", "simulation.horizon: must be finite and > 0, got nan"
    ),
    "run --set inf gain": _run_set("gains.Q_a=inf", "gains.Q_a: must be finite, got inf"),
    "run --set a string": _run_set("gains.Q_a=fast", "gains.Q_a: expected a number, got 'fast'"),
    "run --set a table": _run_set("gains=1", "'gains' is a table"),
    "run --set no value": _run_set("gains.Q_a", "--set expects key=value"),
    "run --set limits in continuous mode": _run_set(
        "limits.controller_torque=2", "limits.controller_torque is set"
    ),
    "run --set engine unknown": _run_set("plant.engine=bullet", "plant.engine: must be one of"),
    "run --set hold unknown": _run_set("simulation.hold=euler", "simulation.hold: must be one of"),
    "run under a file": CliCase(
        lambda f, out: ["run", "paper", "--out", str(f.root / "afile" / "x")], "Not a directory"
    ),
    "run where nothing can be made": CliCase(
        lambda f, out: ["run", "paper", "--out", "/proc/impedance-bad-input"],
        "cannot create folder",
    ),
    "run over a result": CliCase(
        lambda f, out: ["run", "paper", "--out", str(f.result)], "pass --force to replace it"
    ),
    "show a result archive": CliCase(
        lambda f, out: ["show", str(f.result / "result.npz")], "not a text file"
    ),
    "show an unknown scenario": CliCase(lambda f, out: ["show", "papr"], "did you mean 'paper'"),
    "show --set unknown key": CliCase(
        lambda f, out: ["show", "paper", "--set", "gains.Qa=1"], "did you mean 'gains.Q_a'"
    ),
    "paper under a file": CliCase(
        lambda f, out: ["paper", "--out", str(f.root / "afile" / "p")], "Not a directory"
    ),
    "view a missing folder": CliCase(
        lambda f, out: ["view", str(f.root / "nowhere"), "--html", str(out / "p.html")],
        "no such folder",
    ),
    "view a file": CliCase(
        lambda f, out: ["view", str(f.root / "afile"), "--html", str(out / "p.html")],
        "it is a file",
    ),
    "view fps NaN": CliCase(
        lambda f, out: ["view", str(f.result), "--html", str(out / "p.html"), "--fps", "nan"],
        "fps",
    ),
    "view a negative port": CliCase(
        lambda f, out: ["view", str(f.result), "--live", "--port", "-1", "--duration", "0"],
        "port",
    ),
    **{
        f"view: {name}": CliCase(
            (
                lambda f, out, name=name: [
                    "view",
                    str(_broken(f, name)),
                    "--html",
                    str(out / "p.html"),
                ]
            ),
            match,
        )
        for name, (_, _, match) in BROKEN_RESULTS.items()
    },
    "compare an unknown controller": CliCase(
        lambda f, out: ["compare", "paper", "--controllers", "pid", "--out", str(out)],
        "unknown controller 'pid'",
    ),
    "compare a repeated controller": CliCase(
        lambda f, out: [
            "compare",
            "paper",
            "--controllers",
            "classical,classical",
            "--out",
            str(out),
        ],
        "more than once",
    ),
    "compare a result archive": CliCase(
        lambda f, out: ["compare", str(f.result / "result.npz"), "--out", str(out)],
        "not a text file",
    ),
    "compare --set NaN": CliCase(
        lambda f, out: [
            "compare",
            "paper",
            "--set",
            "environment.stiffness=nan",
            "--out",
            str(out),
        ],
        "environment.stiffness: must be finite, got nan",
    ),
    "compare under a file": CliCase(
        lambda f, out: ["compare", "paper", "--out", str(f.root / "afile" / "c")],
        "Not a directory",
    ),
    "sweep a NaN grid value": _sweep_grid(
        "gains.Q_a=1,nan", "--grid gains.Q_a: values must be finite"
    ),
    "sweep an inf grid value": _sweep_grid(
        "gains.Q_a=inf", "--grid gains.Q_a: values must be finite"
    ),
    "sweep a NaN inside a list": _sweep_grid("sensor.bias=[nan, 0]", "sensor.bias"),
    "sweep a string grid value": _sweep_grid(
        "gains.Q_a=fast", "gains.Q_a: expected a number, got 'fast'"
    ),
    "sweep an empty grid value": _sweep_grid("gains.Q_a=1,,2", "empty value"),
    "sweep an unknown key": _sweep_grid("gains.Qa=1", "did you mean 'gains.Q_a'"),
    "sweep nothing": CliCase(lambda f, out: ["sweep", "paper", "--out", str(out)], "nothing to"),
    "sweep zero seeds": CliCase(
        lambda f, out: ["sweep", "paper", "--seeds", "0", "--out", str(out)], "seeds"
    ),
    "sweep zero workers": CliCase(
        lambda f, out: ["sweep", "paper", "--seeds", "1", "--workers", "0", "--out", str(out)],
        "workers",
    ),
    "sweep a scheduler without dask": CliCase(
        lambda f, out: [
            "sweep",
            "paper",
            "--seeds",
            "1",
            "--scheduler",
            "tcp://127.0.0.1:1",
            "--out",
            str(out),
        ],
        "needs the dask executor",
    ),
    "sweep into a file": CliCase(
        lambda f, out: ["sweep", "paper", "--seeds", "1", "--out", str(f.root / "afile")],
        "it is a file, not a folder",
    ),
    "sweep into a result": CliCase(
        lambda f, out: ["sweep", "paper", "--seeds", "1", "--out", str(f.result)],
        "holds files of no sweep .*pass --force to replace it",
    ),
}


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
@pytest.mark.parametrize("name", list(CLI))
def test_the_cli_refuses_bad_input(files, tmp_path, capsys, name):
    """Exit status 2, one line naming the command and the problem, no traceback,
    nothing written (the output folder never made, the test's files unchanged)."""
    case = CLI[name]
    out = tmp_path / "never"
    argv = case.argv(files, out)
    before = _snapshot(files.root)
    assert main(argv) == 2
    captured = capsys.readouterr()
    err = captured.err
    assert err.startswith(f"impedance {argv[0]}: error: "), err
    assert err.count("\n") == 1, err
    assert "Traceback" not in err
    assert "overwrite=True" not in err
    assert len(err) <= MAX_MESSAGE + 40, len(err)
    assert __import__("re").search(case.match, err), err
    assert not out.exists()
    assert _snapshot(files.root) == before


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_native_parser_output_stays_out_of_the_cli(files, tmp_path):
    """Pinocchio's URDF parser prints its own report on stderr (C++): a run of
    a scenario with a binary URDF still says one line, in a fresh process."""
    script = Path(sys.executable).parent / "impedance"
    argv = [str(script), "run", str(files.root / "binary_urdf.toml"), "--out", str(tmp_path / "x")]
    proc = subprocess.run(argv, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1, proc.stderr
    assert proc.stderr.startswith("impedance run: error: ")
    assert "XML_ERROR" in proc.stderr  # the parser's reason, inside the one line
    assert not (tmp_path / "x").exists()


def test_every_error_is_an_impedance_error():
    """The package's errors all derive from ImpedanceError (so one except catches them)."""
    for name in dir(impedance.errors):
        thing = getattr(impedance.errors, name)
        if (
            isinstance(thing, type)
            and issubclass(thing, Exception)
            and thing.__module__ == ("impedance.errors")
        ):
            assert issubclass(thing, ImpedanceError), name
