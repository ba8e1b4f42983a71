"""The real-arm scenarios (sims/panda_plane.toml, sims/ur5_plane.toml): their
files, the scenario keys of a redundant or spatial arm, and the bad input a
user can give them, each a package error naming the key and saying what to do,
with nothing written when a scenario fails to load; and the three controllers
through ``impedance compare``."""

from __future__ import annotations

import numpy as np
import pytest

from impedance.cli import main
from impedance.errors import ScenarioError
from impedance.resources import scenario_dir
from impedance.scenario import load_scenario

ARMS = ("panda_plane", "ur5_plane")


@pytest.mark.parametrize("name", ARMS)
def test_the_scenario_builds_its_robot_and_task(name):
    scenario = load_scenario(name)
    problem = scenario.build()
    plant, controller = problem.plant, problem.controller
    assert plant.task.is_pose
    assert (plant.task_dim, plant.task_rows) == (3, 6)
    assert plant.spec.source == "example_robot_data"
    assert controller.damping.enabled
    assert controller.orientation is not None
    # the tool's z axis into the plane: R_d's third column is -n
    n = np.array([0.0, -np.sin(np.radians(15.0)), np.cos(np.radians(15.0))])
    np.testing.assert_allclose(controller.orientation.target[:, 2], -n, atol=1e-12)
    # f_d = 15 N along n; the rest point 5 mm above the desired path along n
    np.testing.assert_allclose(problem.f_d, 15.0 * n, atol=1e-12)
    gap = problem.contact.rest_position(1.234) - problem.desired.evaluate(1.234).p
    np.testing.assert_allclose(gap, 0.005 * n, atol=1e-12)
    # one lap per 4 s, 3 laps, a 0.1 m circle
    assert scenario["simulation.horizon"] == 12.0
    p = problem.desired.evaluate(np.linspace(0.0, 4.0, 401)).p
    np.testing.assert_allclose(p[0], p[-1], atol=1e-12)
    assert np.linalg.norm(p - problem.desired.offset, axis=1) == pytest.approx(0.05, abs=1e-12)


BAD = [
    (
        {"robot.example_robot_data": "pandaa"},
        r"example_robot_data = 'pandaa'.*did you mean 'panda'",
    ),
    (
        {"robot.locked_joints": ["panda_finger_joint3"]},
        r"locked_joints.*did you mean 'panda_finger_joint",
    ),
    ({"robot.frame": "panda_hand_tc"}, r"frame 'panda_hand_tc'.*did you mean 'panda_hand_tcp'"),
    ({"posture.rest": [0.0] * 6}, r"\[posture\].*n = 7 joints.*give 7 joint positions"),
    ({"posture.rest": [0.0] * 7}, r"\[posture\].*outside the joint limits: panda_joint4 = 0 rad"),
    ({"orientation.target_rpy": []}, r"orientation.target_rpy: robot.task = 'pose' needs"),
    ({"robot.task": "position"}, r"orientation.target_rpy is set but robot.task = 'position'"),
    ({"robot.urdf": "planar_2link.urdf"}, r"either urdf or example_robot_data, not both"),
    ({"controller.singularity.max_damping": 0.0}, r"singularity.*both be positive"),
    ({"desired.phase": [0.0, 1.0]}, r"desired.phase: expected one number, or 3 .*got 2"),
]


@pytest.mark.parametrize(("overrides", "match"), BAD, ids=[next(iter(o)) for o, _ in BAD])
def test_bad_input_names_the_key(overrides, match):
    with pytest.raises(ScenarioError, match=match):
        load_scenario("panda_plane").with_overrides(overrides)


@pytest.mark.parametrize(
    ("overrides", "match"),
    [
        ({"robot.task_axes": ["x", "y", "z"]}, r"m = 3 axes but planar_2link has only n = 2"),
        ({"robot.task": "pose"}, r"task = 'pose' has m = 6 rows.*planar arm holds a position task"),
    ],
    ids=["m > n", "pose on a planar arm"],
)
def test_tasks_the_paper_arm_cannot_hold(overrides, match):
    with pytest.raises(ScenarioError, match=match):
        load_scenario("paper").with_overrides(overrides)


def test_nothing_is_written_for_a_scenario_that_fails_to_load(tmp_path, capsys):
    text = (scenario_dir() / "panda_plane.toml").read_text(encoding="utf-8")
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace('example_robot_data = "panda"', 'example_robot_data = "pnda"'))
    out = tmp_path / "out"
    assert main(["run", str(bad), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "did you mean 'panda'" in err
    assert err.count("\n") == 1
    assert not out.exists()
    assert main(["compare", str(bad), "--out", str(out)]) == 2
    assert not out.exists()


@pytest.mark.slow
def test_compare_runs_the_three_controllers_on_the_panda(tmp_path, capsys):
    out = tmp_path / "compare"
    args = ["compare", "panda_plane", "--out", str(out), "--set", "simulation.horizon=2.0"]
    assert main([*args, "--figures", "none"]) == 0  # a Panda's overlays: test_readability.py
    table = capsys.readouterr().out
    for kind in ("adaptive", "classical", "force-tracking"):
        assert (out / kind / "result.npz").is_file()
        assert kind in table
    assert (out / "metrics.md").is_file()
