"""The meshcat scene of a run (impedance.viewer.build_scene) without a browser.

The scene is built on the in-process recorder: no server process, no port.
The tests read back what meshcat would be sent (the recorder keeps it, msgpack
encoded, in meshcat's own scene tree) and compare it with the run.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import psutil
import pytest

import impedance.viewer as viewer
from impedance import RobotModel
from impedance.results import SimulationResult
from impedance.viewer._compact import TRACK_DTYPE, track_arrays
from impedance.viewer._nodes import COLOURS, Palette, _clash, choose_palette
from impedance.viewer._primitives import hex_color
from tests.support.result_factory import make_result

F32 = 4.0 * float(np.finfo(TRACK_DTYPE).eps)
"""The animation's tracks are stored as float32 (what three.js keeps): a value of
size <= 1 read back, or a rotation made from a stored quaternion, is within a
few of its roundings (4 eps32 = 4.8e-7)."""


FORMAT1 = Path(__file__).resolve().parents[1] / "fixtures" / "format1"


def _animation(scene: viewer.Scene) -> dict[str, dict]:
    """The recorded set_animation command, as {node path: {track name: (frames, values)}}."""
    command = scene.window.decoded("/")["animation"]
    assert command is not None, "no animation was sent"
    out: dict[str, dict] = {}
    for entry in command["animations"]:
        clip = entry["clip"]
        tracks = {}
        for track in clip["tracks"]:
            tracks[track["name"]] = track_arrays(track, every_frame=True)
        out[entry["path"]] = {"fps": clip["fps"], "tracks": tracks}
    return out


def _q_at(run: SimulationResult, t: float) -> np.ndarray:
    return np.array([np.interp(t, run.t, run.q[:, j]) for j in range(run.n_joints)])


def _rotation_from_js_quaternion(xyzw: np.ndarray) -> np.ndarray:
    x, y, z, w = xyzw
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


# ------------------------------------------------------------------- scene
def test_scene_has_every_node(scene):
    paths = set(scene.window.paths())
    assert set(scene.nodes) == set(viewer.NODE_NAMES)
    for name in ("wall", "path", "marker", "trace", "tip", "legend"):
        assert scene.nodes[name] in paths, name
    assert {f"{scene.nodes['force_arrow']}/shaft", f"{scene.nodes['force_arrow']}/head"} <= paths
    # The arm: every visual of the URDF (base, 2 links x 2, tip), under arm/visuals.
    assert set(scene.arm_nodes) == {"base_0", "link1_0", "link1_1", "link2_0", "link2_1", "tip_0"}
    assert set(scene.arm_nodes.values()) <= paths
    assert all(p.startswith(scene.nodes["arm"] + "/visuals/") for p in scene.arm_nodes.values())


def test_scene_draws_the_robot_the_result_records(run, scene):
    assert run.robot is not None
    assert scene.robot.spec.name == run.robot.name == "planar_2link.urdf"
    assert scene.robot.task_axes == run.task_axes == ("x", "y")
    assert scene.result is run


def test_nodes_hold_the_expected_shapes(scene):
    def obj(name):
        return scene.window.decoded(scene.nodes[name])["object"]["object"]

    assert obj("path")["object"]["type"] == "Line"
    assert obj("trace")["object"]["type"] == "Line"
    assert obj("wall")["geometries"][0]["type"] == "BoxGeometry"
    assert obj("marker")["geometries"][0]["type"] == "SphereGeometry"
    link2 = scene.window.decoded(scene.arm_nodes["link2_0"])["object"]["object"]
    assert link2["geometries"][0]["type"] == "CylinderGeometry"
    # The URDF material: link2 rgba 1.0 0.50 0.05.
    assert link2["materials"][0]["color"] == (255 << 16) | (127 << 8) | 12


def test_no_process_and_no_port_without_live_viewing(run):
    me = psutil.Process()

    def state():
        children = {p.pid for p in me.children(recursive=True)}
        sockets = {c.laddr for c in me.net_connections(kind="inet")}
        return children, sockets

    before = state()
    scene = viewer.build_scene(run)
    page = scene.html()
    assert isinstance(scene.window, viewer.RecordingWindow)
    assert page.startswith("<!DOCTYPE html>")
    assert state() == before  # no server process, no socket of any kind


def test_tip_follows_forward_kinematics(run, scene):
    robot = RobotModel.paper_arm()
    animation = _animation(scene)
    for node in (scene.nodes["tip"], scene.arm_nodes["tip_0"]):
        frames, positions = animation[node]["tracks"][".position"]
        assert len(frames) == round(run.horizon * scene.fps) + 1
        for k in (0, 1, 7, 16, len(frames) - 1):
            assert frames[k] == k  # key k is frame k: time k / fps
            t = min(run.t[0] + k / scene.fps, run.t[-1])
            expected = robot.forward_kinematics(_q_at(run, t))
            np.testing.assert_allclose(positions[k][:2], expected, rtol=0, atol=F32)
            assert abs(positions[k][2]) < 1e-12  # the arm's plane, z = 0
    # At the first frame the run's own tip position r is shown exactly.
    frames, positions = animation[scene.nodes["tip"]]["tracks"][".position"]
    np.testing.assert_allclose(positions[0][:2], run.r[0], rtol=0, atol=F32)


def test_link_orientation_follows_the_joints(run, scene):
    """link2's cylinder (axis pitched onto the link's x) lies along q1 + q2."""
    frames, quaternions = _animation(scene)[scene.arm_nodes["link2_0"]]["tracks"][".quaternion"]
    for k in (0, 12, len(frames) - 1):
        q = _q_at(run, min(k / scene.fps, run.t[-1]))
        R = _rotation_from_js_quaternion(quaternions[k])
        along = R @ np.array([0.0, 0.0, 1.0])  # the URDF cylinder's axis is its local z
        angle = q[0] + q[1]
        np.testing.assert_allclose(
            np.abs(along @ [np.cos(angle), np.sin(angle), 0.0]), 1.0, atol=F32
        )


def test_animation_lasts_the_horizon(run, scene):
    horizon = run.horizon
    animation = _animation(scene)
    assert len(animation) >= len(scene.arm_nodes) + 5
    for path, clip in animation.items():
        assert clip["fps"] == scene.fps, path
        for frames, _ in clip["tracks"].values():
            # three.js: a clip lasts its last key time / fps.
            assert frames[-1] / clip["fps"] == pytest.approx(horizon, abs=0.5 / scene.fps), path
    assert scene.n_frames / scene.fps == pytest.approx(horizon, abs=1.01 / scene.fps)
    assert scene.duration == pytest.approx(horizon, abs=0.5 / scene.fps)


@pytest.mark.parametrize("fps", [10.0, 24.0, 60.0])
def test_frame_rate_sets_the_frames(run, fps):
    scene = viewer.build_scene(run, fps=fps)
    assert scene.fps == fps
    assert scene.n_frames == round(run.horizon * fps) + 1
    frames, _ = _animation(scene)[scene.nodes["marker"]]["tracks"][".position"]
    np.testing.assert_array_equal(frames, np.arange(scene.n_frames))
    np.testing.assert_allclose(scene.frame_times, np.arange(scene.n_frames) / fps, atol=1e-12)
    for j in range(run.n_joints):
        np.testing.assert_allclose(
            scene.q_frames[:, j], np.interp(scene.frame_times, run.t, run.q[:, j]), atol=1e-12
        )


def test_marker_wall_and_arrow_follow_the_run(run, scene):
    animation = _animation(scene)
    _, marker = animation[scene.nodes["marker"]]["tracks"][".position"]
    _, wall = animation[scene.nodes["wall"]]["tracks"][".position"]
    _, wall_q = animation[scene.nodes["wall"]]["tracks"][".quaternion"]
    _, arrow = animation[scene.nodes["force_arrow"]]["tracks"][".position"]
    _, arrow_q = animation[scene.nodes["force_arrow"]]["tracks"][".quaternion"]
    shaft = animation[scene.nodes["force_arrow"] + "/shaft"]["tracks"][".scale"][1]
    head = animation[scene.nodes["force_arrow"] + "/head"]["tracks"][".scale"][1]
    head_length = scene.head_length
    for k in (0, 9, scene.n_frames - 1):
        t = scene.frame_times[k]
        r_d = [np.interp(t, run.t, run.r_d[:, i]) for i in range(2)]
        r_e = [np.interp(t, run.t, run.r_e[:, i]) for i in range(2)]
        f = np.array([np.interp(t, run.t, run.f[:, i]) for i in range(2)])
        tip = [np.interp(t, run.t, run.r[:, i]) for i in range(2)]
        np.testing.assert_allclose(marker[k][:2], r_d, atol=F32)
        np.testing.assert_allclose(wall[k][:2], r_e, atol=F32)
        # The paper's constraint line x - y + 0.25 = 0, drawn along its direction (1, 1).
        assert wall[k][0] - wall[k][1] + 0.25 == pytest.approx(0.0, abs=F32)
        along = _rotation_from_js_quaternion(wall_q[k])[:, 0]
        np.testing.assert_allclose(np.abs(along), [math.sqrt(0.5), math.sqrt(0.5), 0.0], atol=F32)
        # The force arrow starts at the tip, points along f and is force_scale |f| long.
        np.testing.assert_allclose(arrow[k][:2], tip, atol=1e-6)  # tip from interpolated r
        pointing = _rotation_from_js_quaternion(arrow_q[k])[:, 1]  # meshcat cylinders lie along y
        np.testing.assert_allclose(pointing[:2], f / np.linalg.norm(f), atol=F32)
        length = shaft[k][1] + head[k][1] * head_length
        assert length == pytest.approx(scene.force_scale * np.linalg.norm(f), rel=1e-6)


def test_force_scale_is_stated_in_the_scene(run, scene):
    assert scene.force_scale == pytest.approx(0.01)
    assert scene.legend == "force arrow: 0.01 m per N"
    legend = scene.window.decoded(scene.nodes["legend"])["object"]["object"]
    assert legend["textures"]
    assert legend["images"][0]["url"].startswith("data:image/png;base64,")
    assert "force arrow: 0.01 m per N" in scene.html()
    custom = viewer.build_scene(run, force_scale=0.02)
    assert custom.force_scale == 0.02
    assert custom.legend == "force arrow: 0.02 m per N"


def test_caption_names_the_run(run, scene):
    window = scene.window
    assert window.title == "impedance: paper"
    assert window.caption.startswith(f"paper: {run.horizon:g} s at 30 fps\n")
    assert "force arrow: 0.01 m per N" in window.caption


# ------------------------------------------------------ other results drawn
@pytest.mark.parametrize("folder", ["paper_adaptive", "paper_classical"])
def test_a_format_1_result_is_drawn(folder):
    """Results written by the old code carry no RobotSpec; the migration makes
    one from their scenario's robot table, so they still replay."""
    old = SimulationResult.load(FORMAT1 / folder)
    scene = viewer.build_scene(FORMAT1 / folder, fps=20)
    assert scene.robot.spec.name == "planar_2link.urdf"
    assert scene.n_frames == round(old.horizon * 20) + 1
    np.testing.assert_allclose(scene.q_frames[0], old.q[0], atol=1e-12)
    frames, positions = _animation(scene)[scene.nodes["tip"]]["tracks"][".position"]
    robot = RobotModel.paper_arm()
    k = len(frames) - 1
    np.testing.assert_allclose(positions[k][:2], robot.forward_kinematics(old.q[-1]), atol=F32)
    # The wall comes from the migrated environment: along the paper's line x - y + 0.25 = 0.
    _, wall_q = _animation(scene)[scene.nodes["wall"]]["tracks"][".quaternion"]
    along = _rotation_from_js_quaternion(wall_q[0])[:, 0]
    np.testing.assert_allclose(np.abs(along), [math.sqrt(0.5), math.sqrt(0.5), 0.0], atol=F32)
    assert "<!DOCTYPE html>" in scene.html()


def test_a_synthetic_result_on_a_real_robot_is_drawn():
    """A result the simulator did not make, with a RobotSpec that loads."""
    res = make_result(n_samples=30)
    scene = viewer.build_scene(res, fps=5)
    assert scene.n_frames == round(res.horizon * 5) + 1
    assert scene.robot.nq == 2
    # the synthetic environment has no rest amplitude; its stiffness is isotropic:
    # the wall is drawn along screen right
    _, wall_q = _animation(scene)[scene.nodes["wall"]]["tracks"][".quaternion"]
    along = _rotation_from_js_quaternion(wall_q[0])[:, 0]
    np.testing.assert_allclose(along, scene.view.right, atol=F32)


def test_the_html_player_has_a_time_readout_from_the_runs_start(run, scene):
    assert scene.window.time_origin == run.t[0] == 0.0
    page = scene.html()
    assert '<div id="time-readout">t = 0.00 s</div>' in page
    assert "(0.0 + time).toFixed(2)" in page
    # a bare player (no run) has none
    assert 'id="time-readout"' not in viewer.player_html([])


def test_the_overlay_colours_are_named_in_the_caption(scene):
    """The paper arm (blue and orange links): red trace, green desired path,
    purple force, as the caption says."""
    caption = scene.window.caption
    assert "red: tip trace; green: desired path and r_d(t);" in caption
    assert "purple: force arrow" in caption
    for node, name in (("trace", "red"), ("path", "green")):
        material = scene.window.decoded(scene.nodes[node])["object"]["object"]["materials"][0]
        assert material["color"] == hex_color(COLOURS[name]), node


def test_colours_avoid_the_robots_own():
    """example-robot-data's double pendulum has a red, a green and a blue link:
    the trace and the desired path take other colours, and the caption says so."""
    links = [(1.0, 0.0, 0.0, 1.0), (0.0, 1.0, 0.0, 1.0), (0.0, 0.0, 1.0, 1.0)]
    palette = choose_palette(links)
    assert palette == Palette(trace="magenta", desired="cyan", force="purple")
    chosen = [COLOURS[name] for name in (palette.trace, palette.desired, palette.force)]
    for colour in chosen:
        assert not any(_clash(colour, link[:3]) for link in links)
    assert len(set(chosen)) == 3
    assert choose_palette([]) == Palette()  # the defaults
    # a robot of every hue: the last resort, black, for each role
    rainbow = [colour for name, colour in COLOURS.items() if name != "black"]
    assert choose_palette(rainbow).trace == "black"


def test_the_double_pendulum_is_drawn_in_other_colours(pendulum):
    """A run on the double pendulum (red, green and blue links) names the
    colours it drew in the caption: none of them red or green."""
    res = make_result(n_samples=20, robot=pendulum.spec)
    caption = viewer.build_scene(res, fps=5).window.caption
    assert "magenta: tip trace; cyan: desired path" in caption
