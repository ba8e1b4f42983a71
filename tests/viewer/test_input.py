"""What the viewer takes (impedance.viewer._input): results and folders, the
frame rate, the arrow scale, and the robot a result records."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import pytest

import impedance.viewer as viewer
from impedance.errors import InvalidInputError, OutputError
from impedance.model.spec import RobotSpec
from impedance.results import SimulationResult
from impedance.viewer._input import robot_of
from tests.support.result_factory import make_result


def test_folder_without_a_result(tmp_path):
    with pytest.raises(OutputError, match=r"meta\.json is missing"):
        viewer.build_scene(tmp_path)
    (tmp_path / "meta.json").write_text("{}")
    with pytest.raises(OutputError, match=r"result\.npz is missing"):
        viewer.write_html(tmp_path, tmp_path / "x.html")
    with pytest.raises(OutputError, match="no such folder"):
        viewer.show(tmp_path / "nowhere")
    assert not (tmp_path / "x.html").exists()


@pytest.mark.parametrize("fps", [0, -30.0, math.nan, math.inf, "30", True, None, 1e6])
def test_bad_fps(run, tmp_path, fps):
    for call in (
        lambda: viewer.build_scene(run, fps=fps),
        lambda: viewer.write_html(run, tmp_path / "x.html", fps=fps),
        lambda: viewer.show(run, fps=fps),
        lambda: viewer.play_live(run, fps=fps, duration=0),  # fails before any server starts
    ):
        with pytest.raises(InvalidInputError, match="fps"):
            call()
    assert not (tmp_path / "x.html").exists()


def test_too_many_frames_are_refused(run):
    long = make_result(n_samples=20, t=[k * 1e4 for k in range(20)])  # 1.9e5 s
    with pytest.raises(InvalidInputError, match="more than 200000; lower fps"):
        viewer.build_scene(long, fps=2.0)


def test_other_bad_input(run, tmp_path):
    with pytest.raises(InvalidInputError, match="SimulationResult or the folder"):
        viewer.build_scene(42)
    with pytest.raises(OutputError, match="is a folder"):
        viewer.write_html(run, tmp_path)
    with pytest.raises(InvalidInputError, match="path: expected a file path"):
        viewer.write_html(run, 42)
    with pytest.raises(InvalidInputError, match="height"):
        viewer.show(run, height=0)
    with pytest.raises(InvalidInputError, match="force_scale"):
        viewer.build_scene(run, force_scale=-1.0)
    with pytest.raises(InvalidInputError, match="duration"):
        viewer.play_live(run, duration=-1)
    with pytest.raises(InvalidInputError, match="port"):
        viewer.play_live(run, port="8000", duration=0)


def test_a_result_without_a_robot_is_refused(run, tmp_path):
    anonymous = dataclasses.replace(run, robot=None, scenario={"name": "custom"})
    message = (
        r"cannot draw 'custom': the run records no robot \(result\.robot is None\); "
        r"the viewer draws runs made by impedance\.simulate"
    )
    with pytest.raises(InvalidInputError, match=message):
        viewer.build_scene(anonymous)
    with pytest.raises(InvalidInputError, match=message):
        viewer.write_html(anonymous, tmp_path / "x.html")
    # the scenario's robot table is not read: only result.robot names the robot
    old_style = dataclasses.replace(anonymous, scenario={"robot": {"urdf": "planar_2link.urdf"}})
    with pytest.raises(InvalidInputError, match="records no robot"):
        viewer.build_scene(old_style)
    assert not (tmp_path / "x.html").exists()


def test_a_result_whose_robot_does_not_fit_is_refused():
    three_joints = make_result(n_samples=10, n=3)  # the 2-joint arm's spec, 3 joints of data
    with pytest.raises(
        InvalidInputError, match=r"has 2 joints and 2 task axes, the run has 3 and 2"
    ):
        robot_of(three_joints)


def test_a_robot_that_cannot_be_loaded_is_refused():
    missing = dataclasses.replace(make_result().robot, name="/nowhere/arm.urdf")
    with pytest.raises(InvalidInputError, match=r"cannot draw 'synthetic': .*nowhere"):
        viewer.build_scene(make_result(n_samples=10, robot=missing))
    built = RobotSpec(
        source="model", name="arm", frame="tip", task_axes=("x", "y"), gravity=(0, 0, 0)
    )
    with pytest.raises(InvalidInputError, match="cannot draw 'synthetic'"):
        viewer.build_scene(make_result(n_samples=10, robot=built))


def test_result_path_types(run, tmp_path):
    folder = run.save(tmp_path / "r")
    assert viewer.build_scene(str(folder), fps=5).n_frames == 6
    loaded = viewer.build_scene(Path(folder), fps=5).result
    assert loaded.n_samples == run.n_samples
    assert isinstance(loaded, SimulationResult)
    assert loaded.robot == run.robot
