"""The plant's actuators saturate at the robot's effort limits (impedance.sim.actuators):
in continuous mode inside the right-hand side, in sampled mode on the held torque
the plant (Pinocchio's or MuJoCo's) gets; a run records it, and with
``limits.on_saturation = "error"`` stops there, its partial result incomplete."""

from __future__ import annotations

import re

import numpy as np
import pytest

import impedance
from impedance.control.controller import TaskSpaceController
from impedance.results.result import SimulationResult
from impedance.results.saturation import saturation_of
from impedance.scenario import load_scenario
from impedance.sim.closed_loop import ClosedLoop
from impedance.sim.driver import run
from impedance.sim.hold import PinocchioPlant

PANDA_EFFORT = [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0]
UR5_EFFORT = [150.0, 150.0, 150.0, 28.0, 28.0, 28.0]
ARMS = {"panda": ("panda_plane", PANDA_EFFORT), "ur5": ("ur5_plane", UR5_EFFORT)}
"""Each arm's bundled scenario and its URDF's effort limits [N m]."""


def _demand(effort: list[float]) -> np.ndarray:
    """A command beyond every limit but the last joint's (alternating signs),
    which is within its own: each joint tells whether it was clipped, and to what."""
    limit = np.asarray(effort)
    signs = np.where(np.arange(len(limit)) % 2 == 0, 1.0, -1.0)
    demand = 3.0 * limit * signs
    demand[-1] = 0.5 * limit[-1]
    return demand


def _problem(name: str, **overrides):
    return load_scenario(name).with_overrides(overrides).build()


@pytest.mark.parametrize("arm", sorted(ARMS))
def test_the_continuous_plant_applies_the_torque_clipped_at_the_urdf_limits(arm):
    name, effort = ARMS[arm]
    problem = _problem(name, **{"simulation.horizon": 0.01})
    np.testing.assert_array_equal(problem.actuators.effort, effort)  # the URDF's, by default
    loop = ClosedLoop(problem)
    y = problem.initial_state()
    n = loop.n
    q, dq = y[:n], y[n : 2 * n]
    command = _demand(effort)
    real = loop._compute
    loop._compute = lambda *a: real(*a)._replace(tau=command)
    _, J, f = loop._tip(0.0, q, dq)
    clipped = np.clip(command, -np.asarray(effort), effort)
    assert clipped[-1] == command[-1]
    assert np.all(np.abs(clipped[:-1]) == effort[:-1])
    ddq = loop.rhs(0.0, y)[n : 2 * n]
    np.testing.assert_array_equal(ddq, loop.plant_acceleration(0.0, q, dq, clipped, J, f))
    assert not np.allclose(ddq, loop.plant_acceleration(0.0, q, dq, command, J, f))
    jac = loop.jacobian(0.0, y)  # the implicit solvers' Jacobian sees the same plant
    assert np.all(np.isfinite(jac))


@pytest.mark.parametrize("engine", ["pinocchio", "mujoco"])
@pytest.mark.parametrize("arm", sorted(ARMS))
def test_the_sampled_plant_gets_the_torque_clipped_at_the_urdf_limits(arm, engine, monkeypatch):
    """Every hold's torque, as the plant applies it (MuJoCo: its ``qfrc_applied``),
    is ``clip(command, ±limit)`` of the controller's command, bit for bit."""
    if engine == "mujoco":
        pytest.importorskip("mujoco")
        from impedance.sim.mujoco_plant import MujocoPlant

        plant_class: type = MujocoPlant
    else:
        plant_class = PinocchioPlant
    name, effort = ARMS[arm]
    overrides = {"simulation.mode": "sampled", "plant.engine": engine}
    problem = _problem(name, **overrides, **{"simulation.horizon": 0.005})
    command = _demand(effort)
    real_step, real_advance = TaskSpaceController._step, plant_class.advance
    applied: list[np.ndarray] = []

    def loud(self, *args):
        return real_step(self, *args)._replace(tau=command.copy())

    def advance(self, t, y, tau, *args):
        hold = real_advance(self, t, y, tau, *args)
        if engine == "mujoco":
            applied.append(self._data.qfrc_applied[self.robot.qpos].copy())
        else:
            applied.append(np.array(tau))
        return hold

    monkeypatch.setattr(TaskSpaceController, "_step", loud)
    monkeypatch.setattr(plant_class, "advance", advance)
    result = run(problem, check_path=False)
    clipped = np.clip(command, -np.asarray(effort), effort)
    assert len(applied) == 5
    for tau in applied:
        np.testing.assert_array_equal(tau, clipped)
    record = saturation_of(result)
    assert record is not None
    assert record.counted_over == "control instants"
    assert record.fraction == [1.0] * (len(effort) - 1) + [0.0]  # every instant but the last's
    assert record.first_time[:-1] == [0.0] * (len(effort) - 1)


@pytest.mark.slow  # two 10 s paper runs
def test_the_papers_run_is_the_same_with_and_without_its_limits(paper_run, paper_scenario):
    """Its URDF's 1000 N m are never reached: the run with saturation on is the run
    without limits, bit for bit (continuous mode, and a sampled run)."""
    assert paper_run.stats["saturation"]["effort_limit"] == [1000.0, 1000.0]
    assert paper_run.stats["saturation"]["fraction"] == [0.0, 0.0]
    free = impedance.simulate(paper_scenario.with_overrides({"limits.torque": "none"}))
    assert "saturation" not in free.stats or free.stats["saturation"]["effort_limit"] is None
    _assert_same_run(paper_run, free)
    sampled = paper_scenario.with_overrides(
        {"simulation.mode": "sampled", "simulation.horizon": 2.0}
    )
    limited = impedance.simulate(sampled)
    _assert_same_run(limited, impedance.simulate(sampled.with_overrides({"limits.torque": "none"})))


def _assert_same_run(a: SimulationResult, b: SimulationResult) -> None:
    for name, values in a.arrays().items():
        np.testing.assert_array_equal(values, b.arrays()[name], err_msg=name)
    assert set(a.diagnostics) == set(b.diagnostics)


SATURATING = {"limits.torque": [30.0, 2.0], "simulation.horizon": 1.0}
"""The paper's arm with 2 N m on joint 2 (its torque reaches 5.6 N m): joint 2
saturates from t = 15 ms; joint 1's 30 N m are never reached."""


@pytest.fixture(scope="module")
def saturated_run() -> SimulationResult:
    return impedance.simulate(load_scenario("paper").with_overrides(SATURATING))


def test_a_saturated_run_records_what_its_joints_got_and_when(saturated_run):
    result = saturated_run
    record = saturation_of(result)
    assert record is not None
    assert record.saturated
    commanded = result.diagnostics["tau_commanded"]
    np.testing.assert_array_equal(result.tau, np.clip(commanded, [-30.0, -2.0], [30.0, 2.0]))
    over = np.abs(commanded) > [30.0, 2.0]
    np.testing.assert_array_equal(result.diagnostics["saturated"], over.astype(float))
    assert record.fraction[0] == 0.0
    assert record.first_time[0] is None
    assert record.fraction[1] == pytest.approx(over[:, 1].mean(), abs=0.0)
    assert 0.0 < record.fraction[1] < 1.0
    assert record.first_time[1] == pytest.approx(result.t[np.argmax(over[:, 1])], abs=0.0)
    assert record.peak[1] == pytest.approx(np.abs(commanded[:, 1]).max() / 2.0, rel=1e-12)
    assert record.peak[1] > 1.0 > record.peak[0]
    warning = record.warning("paper")
    assert warning is not None
    assert "joint 2 (joint2) saturated at 2 N m" in warning
    assert "joint 1" not in warning
    assert result.metrics().saturated_run == record.cell() == f"j2 {100 * record.fraction[1]:.3g} %"


def test_a_run_within_its_limits_says_so(paper_run):
    record = saturation_of(paper_run)
    assert record is not None
    assert not record.saturated
    assert record.warning("paper") is None
    assert paper_run.metrics().saturated_run == "no"
    assert "tau_commanded" not in paper_run.diagnostics


def test_the_saturation_record_survives_save_and_load(saturated_run, tmp_path):
    loaded = SimulationResult.load(saturated_run.save(tmp_path / "run"))
    assert saturation_of(loaded) == saturation_of(saturated_run)
    np.testing.assert_array_equal(
        loaded.diagnostics["tau_commanded"], saturated_run.diagnostics["tau_commanded"]
    )


MESSAGE = re.compile(
    r"joint 2 \(joint2\) was commanded (-?[\d.]+) N m at t = ([\d.]+) s, beyond its effort "
    r'limit of 2 N m \(limits.on_saturation = "error"\)'
)


@pytest.mark.parametrize("mode", ["continuous", "sampled"])
def test_on_saturation_error_stops_the_run_naming_joint_time_and_torque(mode, tmp_path):
    scenario = load_scenario("paper").with_overrides(
        {**SATURATING, "limits.on_saturation": "error", "simulation.mode": mode}
    )
    with pytest.raises(impedance.SimulationError) as caught:
        impedance.simulate(scenario)
    match = MESSAGE.search(str(caught.value))
    assert match is not None, str(caught.value)
    torque, when = float(match.group(1)), float(match.group(2))
    assert abs(torque) > 2.0
    assert 0.0 < when < 0.05  # 15 ms (continuous: the first sample), 12 ms (sampled: the instant)
    partial = caught.value.result
    assert partial is not None
    assert not partial.complete
    assert partial.t[-1] <= when + 1e-12
    assert np.all(np.abs(partial.tau[:, 1]) <= 2.0)
    loaded = SimulationResult.load(partial.save(tmp_path / "partial"))
    assert not loaded.complete
    assert MESSAGE.search(loaded.message)


def test_a_joint_beyond_its_velocity_limit_is_reported_not_stopped(tmp_path):
    """The paper's arm with a 0.01 rad/s velocity limit (its joints move at up to
    ~0.8 rad/s): the run completes, its record names the first sample above it."""
    from impedance.resources import PAPER_URDF, urdf_dir

    text = (urdf_dir() / PAPER_URDF).read_text().replace('velocity="1000"', 'velocity="0.01"')
    urdf = tmp_path / "slow.urdf"
    urdf.write_text(text)
    scenario = load_scenario("paper").with_overrides(
        {"robot.urdf": str(urdf), "simulation.horizon": 0.5}
    )
    result = impedance.simulate(scenario)
    assert result.complete
    record = saturation_of(result)
    assert record is not None
    assert record.velocity_limit == [0.01, 0.01]
    fast = np.abs(result.dq) > 0.01
    for j in range(2):
        assert record.velocity_first_time[j] == result.t[np.argmax(fast[:, j])]
        assert record.velocity_peak[j] == np.abs(result.dq[:, j]).max() / 0.01
    assert not record.saturated
    warning = record.warning("paper")
    assert warning is not None
    assert "joint 1 (joint1) exceeded its velocity limit from t = " in warning
    assert result.metrics().saturated_run == "j1 v, j2 v"
