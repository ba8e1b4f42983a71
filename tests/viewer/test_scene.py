"""The meshcat playback (impedance.viewer) without a browser.

The scene tests run on the in-process recorder: no server process, no port.
They read back what meshcat would be sent (the recorder keeps it, msgpack
encoded, in meshcat's own scene tree) and compare it with the run. The last
tests start the loopback live server (a child process) and check that it goes.
"""

from __future__ import annotations

import math
import os
import re
import time
from pathlib import Path

import numpy as np
import psutil
import pytest
from processes import alive

import impedance.viewer as viewer
from impedance import RobotModel
from impedance.errors import InvalidInputError, OutputError
from impedance.result import SimulationResult
from impedance.scenario import load_scenario
from impedance.simulate import simulate

HORIZON = 1.0
FPS = 30.0


@pytest.fixture(scope="module")
def run() -> SimulationResult:
    """The paper's scenario over 1 s (about 0.2 s to compute)."""
    return simulate(load_scenario("paper").with_overrides({"simulation.horizon": HORIZON}))


@pytest.fixture(scope="module")
def scene(run) -> viewer.Scene:
    return viewer.build_scene(run, fps=FPS)


def _animation(scene: viewer.Scene) -> dict[str, dict]:
    """The recorded set_animation command, as {node path: {track name: (frames, values)}}."""
    command = scene.window.decoded("/")["animation"]
    assert command is not None, "no animation was sent"
    out: dict[str, dict] = {}
    for entry in command["animations"]:
        clip = entry["clip"]
        tracks = {}
        for track in clip["tracks"]:
            frames = np.array([key["time"] for key in track["keys"]], dtype=float)
            values = np.array([key["value"] for key in track["keys"]], dtype=float)
            tracks[track["name"]] = (frames, values)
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
    for name in ("wall", "path", "marker", "trace", "tip", "legend"):
        assert scene.nodes[name] in paths, name
    assert {f"{scene.nodes['force_arrow']}/shaft", f"{scene.nodes['force_arrow']}/head"} <= paths
    # The arm: every visual of the URDF (base, 2 links x 2, tip), under arm/visuals.
    assert set(scene.arm_nodes) == {"base_0", "link1_0", "link1_1", "link2_0", "link2_1", "tip_0"}
    assert set(scene.arm_nodes.values()) <= paths
    assert all(p.startswith(scene.nodes["arm"] + "/visuals/") for p in scene.arm_nodes.values())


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
    horizon = run.t[-1] - run.t[0]
    for node in (scene.nodes["tip"], scene.arm_nodes["tip_0"]):
        frames, positions = animation[node]["tracks"][".position"]
        assert len(frames) == round(horizon * FPS) + 1
        for k in (0, 1, 7, 16, len(frames) - 1):
            assert frames[k] == k  # key k is frame k: time k / fps
            t = min(run.t[0] + k / FPS, run.t[-1])
            expected = robot.forward_kinematics(_q_at(run, t))
            np.testing.assert_allclose(positions[k][:2], expected, rtol=0, atol=1e-9)
            assert abs(positions[k][2]) < 1e-12  # the arm's plane, z = 0
    # At the first frame the run's own tip position r is shown exactly.
    frames, positions = animation[scene.nodes["tip"]]["tracks"][".position"]
    np.testing.assert_allclose(positions[0][:2], run.r[0], rtol=0, atol=1e-9)


def test_link_orientation_follows_the_joints(run, scene):
    """link2's cylinder (axis pitched onto the link's x) lies along q1 + q2."""
    frames, quaternions = _animation(scene)[scene.arm_nodes["link2_0"]]["tracks"][".quaternion"]
    for k in (0, 12, len(frames) - 1):
        q = _q_at(run, min(k / FPS, run.t[-1]))
        R = _rotation_from_js_quaternion(quaternions[k])
        along = R @ np.array([0.0, 0.0, 1.0])  # the URDF cylinder's axis is its local z
        angle = q[0] + q[1]
        np.testing.assert_allclose(
            np.abs(along @ [np.cos(angle), np.sin(angle), 0.0]), 1.0, atol=1e-9
        )


def test_animation_lasts_the_horizon(run, scene):
    horizon = run.t[-1] - run.t[0]
    animation = _animation(scene)
    assert len(animation) >= len(scene.arm_nodes) + 5
    for path, clip in animation.items():
        assert clip["fps"] == FPS, path
        for frames, _ in clip["tracks"].values():
            # three.js: a clip lasts its last key time / fps.
            assert frames[-1] / clip["fps"] == pytest.approx(horizon, abs=0.5 / FPS), path
    assert scene.n_frames / scene.fps == pytest.approx(horizon, abs=1.01 / FPS)
    assert scene.duration == pytest.approx(horizon, abs=0.5 / FPS)


@pytest.mark.parametrize("fps", [10.0, 24.0, 60.0])
def test_frame_rate_sets_the_frames(run, fps):
    scene = viewer.build_scene(run, fps=fps)
    horizon = run.t[-1] - run.t[0]
    assert scene.n_frames == round(horizon * fps) + 1
    frames, _ = _animation(scene)[scene.nodes["marker"]]["tracks"][".position"]
    np.testing.assert_array_equal(frames, np.arange(scene.n_frames))
    np.testing.assert_allclose(scene.frame_times, np.arange(scene.n_frames) / fps, atol=1e-12)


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
        np.testing.assert_allclose(marker[k][:2], r_d, atol=1e-9)
        np.testing.assert_allclose(wall[k][:2], r_e, atol=1e-9)
        # The paper's constraint line x - y + 0.25 = 0, drawn along its direction (1, 1).
        assert wall[k][0] - wall[k][1] + 0.25 == pytest.approx(0.0, abs=1e-9)
        along = _rotation_from_js_quaternion(wall_q[k])[:, 0]
        np.testing.assert_allclose(np.abs(along), [math.sqrt(0.5), math.sqrt(0.5), 0.0], atol=1e-9)
        # The force arrow starts at the tip, points along f and is force_scale |f| long.
        np.testing.assert_allclose(arrow[k][:2], tip, atol=1e-6)  # tip from interpolated r
        pointing = _rotation_from_js_quaternion(arrow_q[k])[:, 1]  # meshcat cylinders lie along y
        np.testing.assert_allclose(pointing[:2], f / np.linalg.norm(f), atol=1e-9)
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
    assert custom.legend == "force arrow: 0.02 m per N"


def test_view_faces_the_task_plane_with_gravity_down(scene):
    view = scene.view
    np.testing.assert_allclose(view.right, [1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(view.up, [0, 1, 0], atol=1e-12)
    np.testing.assert_allclose(view.normal, [0, 0, 1], atol=1e-12)
    # /meshcat is placed so world x -> viewer x (screen right), world y -> viewer z
    # (meshcat's camera up), world z -> viewer -y (towards the camera on the -y axis).
    T = np.array(scene.window.decoded("/meshcat")["transform"]["matrix"]).reshape(4, 4).T
    np.testing.assert_allclose(T[:3, :3], [[1, 0, 0], [0, 0, -1], [0, 1, 0]], atol=1e-12)
    camera = scene.window.decoded("/Cameras/default/rotated/<object>")["properties"]
    values = {p["property"]: p["value"] for p in camera}
    assert values["position"][:2] == [0.0, 0.0]
    assert values["position"][2] == view.distance > 0


def test_view_of_other_planes():
    right, up, normal = viewer.view_frame(("y", "z"), np.array([0.0, 0.0, -9.81]))
    np.testing.assert_allclose([right, up, normal], [[0, 1, 0], [0, 0, 1], [1, 0, 0]], atol=1e-12)
    # No gravity in the plane: the second task axis is up.
    right, up, _ = viewer.view_frame(("x", "y"), np.array([0.0, 0.0, -9.81]))
    np.testing.assert_allclose([right, up], [[1, 0, 0], [0, 1, 0]], atol=1e-12)
    right, up, normal = viewer.view_frame(("x", "y", "z"), np.array([0.0, 0.0, -9.81]))
    np.testing.assert_allclose([right, up, normal], [[1, 0, 0], [0, 0, 1], [0, -1, 0]], atol=1e-12)


def test_wall_direction_rules():
    view = (np.array([1.0, 0, 0]), np.array([0, 1.0, 0]), np.array([0, 0, 1.0]))

    def embed(v):
        return np.r_[np.asarray(v, dtype=float), 0.0]

    def scenario(amplitude, stiffness):
        return {
            "robot": {"task_axes": ["x", "y"]},
            "environment": {"stiffness": stiffness, "rest": {"amplitude": amplitude}},
        }

    d = viewer.wall_direction(scenario([-0.1, -0.1], 150.0), embed, view)
    np.testing.assert_allclose(np.abs(d), [math.sqrt(0.5), math.sqrt(0.5), 0], atol=1e-12)
    # A still constraint: across the stiffest direction (here y), i.e. along x.
    d = viewer.wall_direction(scenario([0.0, 0.0], [10.0, 1000.0]), embed, view)
    np.testing.assert_allclose(np.abs(d), [1, 0, 0], atol=1e-12)
    d = viewer.wall_direction(scenario([0.0, 0.0], [1000.0, 10.0]), embed, view)
    np.testing.assert_allclose(np.abs(d), [0, 1, 0], atol=1e-12)
    # Isotropic and still: screen right.
    d = viewer.wall_direction(scenario([0.0, 0.0], 150.0), embed, view)
    np.testing.assert_allclose(d, [1, 0, 0], atol=1e-12)


# -------------------------------------------------------------------- HTML
_ANY_URL = re.compile(r"(?i)\b(?:https?|ftp)://")
_CDN_NAMES = re.compile(r"(?i)\bcdn[a-z0-9-]*\.|jsdelivr\.|unpkg\.|googleapis\.|cloudflare\.")


def test_html_player_is_self_contained(run, tmp_path):
    path = viewer.write_html(run, tmp_path / "player" / "playback.html")
    assert path == tmp_path / "player" / "playback.html"
    page = path.read_text(encoding="utf-8")
    assert page.startswith("<!DOCTYPE html>")
    assert page.rstrip().endswith("</html>")
    assert "MeshCat.Viewer" in page
    assert "meshcatPlayerReady" in page
    assert _ANY_URL.search(page) is None, _ANY_URL.search(page)
    assert _CDN_NAMES.search(page) is None
    # Nothing is loaded from elsewhere: no external scripts, styles or frames.
    assert re.search(r"(?i)<(script|link|iframe|img)\b[^>]*\b(src|href)\s*=", page) is None
    assert "fetch(" not in page.split("var viewer = new MeshCat.Viewer", 1)[1]
    assert os.listdir(path.parent) == ["playback.html"]  # written atomically, no temp left


def test_html_from_a_result_folder(run, tmp_path):
    folder = run.save(tmp_path / "run")
    first = viewer.write_html(folder, tmp_path / "a.html", fps=10)
    page = first.read_text()
    assert len(page) > 500_000
    # the folder and the file in it are the same run: the same page, which overwrites
    # (pages differ only in meshcat's random object ids, which have a fixed length)
    second = viewer.write_html(folder / "result.npz", first, fps=10)
    assert len(second.read_text()) == len(page)
    from_file = viewer.build_scene(folder / "result.npz", fps=10)
    np.testing.assert_array_equal(from_file.q_frames, viewer.build_scene(run, fps=10).q_frames)


def test_urls_never_reach_the_page():
    page = viewer.player_html([], title="see https://example.org", caption="http://x.y/z")
    assert _ANY_URL.search(page) is None
    assert "&lt;link removed&gt;" in page
    with pytest.raises(OutputError, match="absolute URL"):
        viewer.check_self_contained('<script src="https://cdn.example.com/three.js"></script>')
    with pytest.raises(OutputError, match="CDN"):
        viewer.check_self_contained('<script src="//cdn.jsdelivr.net/x.js"></script>')
    with pytest.raises(OutputError, match="scene command"):
        viewer.player_html([b"\x81\xa3url\xb0http://evil.org/"])


def test_show_embeds_the_player(run):
    cell = viewer.show(run, fps=10, height=300)
    markup = cell.data
    assert markup.startswith('<div style="height: 300px;')
    assert 'srcdoc="&lt;!DOCTYPE html&gt;' in markup
    inner = markup.split('srcdoc="', 1)[1].split('" style=', 1)[0]
    assert '"' not in inner
    assert "<" not in inner
    assert _ANY_URL.search(markup) is None


# ---------------------------------------------------------------- bad input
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


def test_other_bad_input(run, tmp_path):
    with pytest.raises(InvalidInputError, match="SimulationResult or the folder"):
        viewer.build_scene(42)
    with pytest.raises(OutputError, match="is a folder"):
        viewer.write_html(run, tmp_path)
    with pytest.raises(InvalidInputError, match="height"):
        viewer.show(run, height=0)
    with pytest.raises(InvalidInputError, match="force_scale"):
        viewer.build_scene(run, force_scale=-1.0)
    with pytest.raises(InvalidInputError, match="duration"):
        viewer.play_live(run, duration=-1)
    with pytest.raises(InvalidInputError, match="port"):
        viewer.play_live(run, port="8000", duration=0)
    anonymous = SimulationResult(**run.arrays(), scenario={"name": "custom"})
    with pytest.raises(InvalidInputError, match=r"robot\.urdf"):
        viewer.build_scene(anonymous)


# ------------------------------------------------------------- live server
def test_live_server_stops_on_ctrl_c():
    with pytest.raises(KeyboardInterrupt), viewer.live_server() as (vis, url):  # noqa: PT012
        pid = vis.window.process.pid
        assert url.startswith("http://127.0.0.1:")
        assert url.endswith("/static/")
        assert alive(pid)
        raise KeyboardInterrupt
    assert not alive(pid)


def test_play_live_prints_the_url_and_leaves_nothing(run, capsys, monkeypatch):
    started = []
    real_popen = viewer._live.subprocess.Popen

    def recording_popen(*args, **kwargs):
        proc = real_popen(*args, **kwargs)
        started.append(proc)
        return proc

    monkeypatch.setattr(viewer._live.subprocess, "Popen", recording_popen)
    t0 = time.monotonic()
    viewer.play_live(run, duration=0.3)
    assert time.monotonic() - t0 < 20
    out = capsys.readouterr().out
    assert re.search(r"meshcat viewer: http://127\.0\.0\.1:\d+/static/", out)
    assert len(started) == 1
    assert started[0].returncode is not None
    assert not alive(started[0].pid)

    # Ctrl-C while serving: play_live returns, the server is gone.
    def interrupt(_seconds):
        raise KeyboardInterrupt

    monkeypatch.setattr(viewer, "_pause", interrupt)
    viewer.play_live(run)  # duration None: until Ctrl-C
    assert len(started) == 2
    assert not alive(started[1].pid)
    assert "stopped" in capsys.readouterr().err


def test_busy_port_is_reported():
    with viewer.live_server() as (_, url):
        port = int(url.rsplit(":", 1)[1].split("/")[0])
        with pytest.raises(OutputError, match=f"127.0.0.1:{port}"), viewer.live_server(port):
            pass  # pragma: no cover - the server cannot start


def test_result_path_types(run, tmp_path):
    folder = run.save(tmp_path / "r")
    assert viewer.build_scene(str(folder), fps=5).n_frames == 6
    assert viewer.build_scene(Path(folder), fps=5).result.n_samples == run.n_samples
