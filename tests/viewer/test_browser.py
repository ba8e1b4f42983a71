"""The meshcat playback in a real browser: headless Chromium driven by Playwright.

Uses the system's Chromium (``/usr/bin/chromium``, or ``$CHROMIUM``), never a
downloaded one. Where it (or Playwright) is missing these tests skip, except
when the environment variable ``CI`` is set: then they fail.

The screenshots are read by colour: the URDF gives link1 blue (0.12, 0.47,
0.71) and link2 orange (1.0, 0.50, 0.05); nothing else in the scene has those
hues (the background and the wall are grey).
"""

from __future__ import annotations

import colorsys
import io
import os
import shutil
from pathlib import Path

import numpy as np
import psutil
import pytest

import impedance.viewer as viewer
from impedance import RobotModel, load_scenario, simulate
from impedance.results import SimulationResult
from impedance.viewer._animation import CONTACT_COLOR
from impedance.viewer._nodes import WALL_GREY
from tests.support.processes import alive
from tests.support.result_factory import held

pytestmark = pytest.mark.browser

FORMAT1 = Path(__file__).resolve().parents[1] / "fixtures" / "format1"
VIEWPORT = {"width": 400, "height": 300}
"""The page's size [px]. Chromium renders here in software (SwiftShader): a
page's cost grows with its pixels, and 400 x 300 shows every part the tests
look at (the pixel counts below are fractions of it)."""
FRAME_PIXELS = VIEWPORT["width"] * VIEWPORT["height"]
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--enable-unsafe-swiftshader",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
MIN_PIXELS = FRAME_PIXELS // 1200
"""Fewest pixels of a link's colour that count as "the link is drawn" (1/1200 of
the frame: 100 px; the 2-link arm's links cover 3 to 10 times that)."""


def _chromium() -> str:
    """The Chromium executable, or skip (fail under CI) with the reason."""
    path = os.environ.get("CHROMIUM") or shutil.which("chromium") or "/usr/bin/chromium"
    reason = None
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        reason = "the playwright package is not installed (pip install playwright)"
    if reason is None and not Path(path).is_file():
        reason = f"Chromium not found at {path} (apt-get install chromium, or set $CHROMIUM)"
    if reason is not None:
        if os.environ.get("CI"):
            pytest.fail(f"browser tests cannot run: {reason} (CI is set, so this is an error)")
        pytest.skip(reason)
    return path


@pytest.fixture(scope="module")
def browser():
    executable = _chromium()
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        instance = p.chromium.launch(executable_path=executable, args=CHROMIUM_ARGS)
        try:
            yield instance
        finally:
            instance.close()


@pytest.fixture(scope="module")
def tab(browser):
    """One page, at VIEWPORT, for the module's tests: each test loads its document
    into it. A navigation within one page keeps its renderer process; a player
    load then costs Chromium 1.6-2.0 CPU-seconds, against 2.8-3.7 s in a new
    context (measured here, four players in turn). Its uncaught script errors
    collect in ``tab.errors`` and the URLs it requests in ``tab.requests``."""
    context = browser.new_context(viewport=VIEWPORT)
    try:
        page = context.new_page()
        page.errors = []  # type: ignore[attr-defined]
        page.requests = []  # type: ignore[attr-defined]
        page.on("pageerror", lambda exc: page.errors.append(str(exc)))
        page.on("request", lambda request: page.requests.append(request.url))
        yield page
    finally:
        context.close()


def _clear(tab) -> None:
    tab.errors.clear()
    tab.requests.clear()


@pytest.fixture
def page(tab):
    """The module's page for one test: no errors or requests yet, and left on
    ``about:blank`` (nothing drawing) after the test."""
    _clear(tab)
    yield tab
    tab.goto("about:blank")


# -------------------------------------------------------------- pixels
def _pixels(png: bytes) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=float) / 255.0


def _mask(image: np.ndarray, rgb: tuple[float, float, float], hue_tol: float = 0.04) -> np.ndarray:
    """Pixels of ``rgb``'s hue (within ``hue_tol`` of a turn), saturated and not dark:
    the colour under any shading."""
    hue = colorsys.rgb_to_hsv(*rgb)[0]
    mx, mn = image.max(axis=2), image.min(axis=2)
    sat = np.where(mx > 0, (mx - mn) / np.maximum(mx, 1e-9), 0.0)
    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    delta = np.maximum(mx - mn, 1e-9)
    h = (
        np.where(
            mx == r,
            ((g - b) / delta) % 6,
            np.where(mx == g, (b - r) / delta + 2, (r - g) / delta + 4),
        )
        / 6.0
    )
    dist = np.abs((h - hue + 0.5) % 1.0 - 0.5)
    return (dist < hue_tol) & (sat > 0.5) & (mx > 0.25)


LINK1 = (0.12, 0.47, 0.71)
LINK2 = (1.0, 0.50, 0.05)


def _centroid(mask: np.ndarray) -> np.ndarray:
    rows, cols = np.nonzero(mask)
    return np.array([cols.mean(), rows.mean()])  # (x right, y down) in pixels


def _settle(page) -> None:
    """Let the viewer render what was last set (two animation frames)."""
    page.evaluate("new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")


def _show_time(page, t: float) -> np.ndarray:
    page.evaluate("t => { viewer.animator.pause(); viewer.animator.seek(t); }", t)
    _settle(page)
    return _pixels(page.screenshot())


# --------------------------------------------------------------- tests
@pytest.fixture(scope="module")
def paper_player_file(run, tmp_path_factory) -> Path:
    return viewer.write_html(run, tmp_path_factory.mktemp("player") / "playback.html")


@pytest.fixture
def paper_player(tab, paper_player_file):
    """The paper run's player in the module's page, loaded once for the tests
    that read it when they run one after the other (they pause it to look; a
    page load costs Chromium about 2 CPU-seconds). Its ``errors`` and ``requests``
    are those since the load."""
    uri = paper_player_file.as_uri()
    if tab.url != uri:
        _clear(tab)
        tab.goto(uri)
        tab.wait_for_function("window.meshcatPlayerReady === true", timeout=20_000)
    yield tab
    tab.evaluate("viewer.animator.pause()")


def test_player_draws_the_arm_moving_as_kinematics_says(paper_player, run):
    """The paper run (the session's ``run``: 1 s of the paper scenario)."""
    page = paper_player
    requests = page.requests
    horizon = run.horizon
    assert horizon == pytest.approx(1.0)
    assert page.errors == []
    # Nothing but the file itself (and data: URLs) is ever requested.
    assert [u for u in requests if not u.startswith(("file://", "data:"))] == []
    assert page.evaluate("viewer.animator.duration") == pytest.approx(horizon, abs=1e-9)

    robot = RobotModel.paper_arm()
    times = (0.0, horizon)
    shots = [_show_time(page, t) for t in times]
    assert page.evaluate("viewer.animator.time_scrubber.__max") == pytest.approx(horizon)
    centroids = {}
    for t, image in zip(times, shots, strict=True):
        for name, rgb in (("link1", LINK1), ("link2", LINK2)):
            mask = _mask(image, rgb)
            assert mask.sum() > MIN_PIXELS, f"{name} is not drawn at t = {t} s ({mask.sum()} px)"
            centroids[name, t] = _centroid(mask)

    def midpoints(t: float) -> dict[str, np.ndarray]:
        q = np.array([np.interp(t, run.t, run.q[:, j]) for j in range(2)])
        elbow = 0.3 * np.array([np.cos(q[0]), np.sin(q[0])])
        tip = robot.forward_kinematics(q)
        return {"link1": elbow / 2, "link2": (elbow + tip) / 2}

    start, end = midpoints(times[0]), midpoints(times[1])
    compared = []
    for name in ("link1", "link2"):
        world = end[name] - start[name]  # metres, (x, y)
        moved = centroids[name, times[1]] - centroids[name, times[0]]
        screen = np.array([moved[0], -moved[1]])  # pixels, (right, up)
        if np.linalg.norm(world) < 0.02:
            continue  # too small a move to judge the direction
        assert np.linalg.norm(screen) > 10, f"{name} did not move on screen"
        cosine = screen @ world / np.linalg.norm(screen) / np.linalg.norm(world)
        assert cosine > 0.9, f"{name} moved {screen} px on screen, kinematics says {world} m"
        compared.append(name)
    # link2 moves about 0.1 m over the first second: its direction was judged
    # (without this, the loop above could skip every link and check nothing)
    assert "link2" in compared
    # link2 moves (mostly) up and to the right over the first second.
    assert end["link2"][0] > start["link2"][0]
    assert end["link2"][1] > start["link2"][1]


def test_the_player_shows_the_time_of_the_frame(paper_player, run):
    """The readout follows seeking (the scrubber) and playing: t0 + the clock."""
    page = paper_player
    for t in (0.5, 0.25, run.horizon):
        page.evaluate("t => { viewer.animator.pause(); viewer.animator.seek(t); }", t)
        _settle(page)
        text = page.evaluate("document.getElementById('time-readout').textContent")
        assert text == f"t = {run.t[0] + t:.2f} s"
    page.evaluate("viewer.animator.seek(0); viewer.animator.play()")
    page.wait_for_function(
        "parseFloat(document.getElementById('time-readout').textContent.slice(4)) > 0.05",
        timeout=20_000,
    )
    assert page.errors == []


def test_notebook_cell_plays_inline(page, run):
    height = VIEWPORT["height"] - 50  # the cell's frame, inside the page
    cell = viewer.show(run, fps=10, height=height)
    page.set_content(f"<!DOCTYPE html><html><body style='margin:0'>{cell.data}</body></html>")
    page.wait_for_function("document.querySelector('iframe') !== null")
    frame = page.frames[1]  # the srcdoc iframe
    frame.wait_for_function("window.meshcatPlayerReady === true", timeout=20_000)
    assert frame.evaluate("viewer.animator.duration") == pytest.approx(run.horizon, abs=1e-9)
    frame.evaluate("viewer.animator.pause(); viewer.animator.seek(0.5)")
    _settle(frame)
    image = _pixels(page.screenshot())
    assert _mask(image[:height], LINK2).sum() > MIN_PIXELS
    assert page.errors == []


def test_format_1_result_plays(page, tmp_path):
    """A result written by the old code (format 1) replays on its robot."""
    old = SimulationResult.load(FORMAT1 / "paper_adaptive")
    path = viewer.write_html(FORMAT1 / "paper_adaptive", tmp_path / "old.html", fps=20)
    page.goto(path.as_uri())
    page.wait_for_function("window.meshcatPlayerReady === true", timeout=20_000)
    assert page.evaluate("viewer.animator.duration") == pytest.approx(old.horizon, abs=1e-9)
    for t in (0.0, old.horizon):
        image = _show_time(page, t)
        for name, rgb in (("link1", LINK1), ("link2", LINK2)):
            drawn = _mask(image, rgb).sum()
            assert drawn > MIN_PIXELS, f"{name} is not drawn at t = {t} s ({drawn} px)"
    assert page.errors == []


def test_player_colours_the_wall_in_contact(page, tmp_path):
    """On a unilateral table the wall's material turns CONTACT_COLOR while the tip
    touches it (approach_press_slide over 2 s: touch at 1.25 s), in the browser."""
    press = simulate(
        load_scenario("approach_press_slide").with_overrides({"simulation.horizon": 2.0})
    )
    path = viewer.write_html(press, tmp_path / "playback.html")
    page.goto(path.as_uri())
    page.wait_for_function("window.meshcatPlayerReady === true", timeout=20_000)
    assert page.errors == []
    colour = """t => { viewer.animator.pause(); viewer.animator.seek(t);
        const wall = viewer.scene_tree.find(["meshcat", "wall", "<object>"]).object;
        return [wall.material.color.r, wall.material.color.g, wall.material.color.b]; }"""
    start = press.contact_intervals[0, 0]
    assert page.evaluate(colour, start - 0.3) == pytest.approx(WALL_GREY, abs=1e-6)
    assert page.evaluate(colour, start + 0.3) == pytest.approx(CONTACT_COLOR, abs=1e-6)


# ------------------------------------------------------------ real arms
def _mesh_vertex_counts(page) -> dict[str, int]:
    """Each arm node's three.js mesh: its vertex count (0 without a position attribute)."""
    return page.evaluate(
        "(() => { const out = {}; viewer.scene_tree.find(['meshcat', 'arm', 'visuals']).object"
        ".traverse(o => { if (o.isMesh) { const p = o.geometry.attributes.position;"
        " out[o.parent.name] = p ? p.count : 0; } }); return out; })()"
    )


def _leaf(path: str) -> str:
    return path.rsplit("/", 1)[-1]


def _readout(page) -> float:
    return float(page.evaluate("document.getElementById('time-readout').textContent")[4:-2])


PANDA_FPS = 20.0
"""Frame rate of the Panda player the browser watches [1/s]."""
PLAYING_HORIZON = 20.0
"""Length of the Panda animation watched playing [s]: software rendering here takes
up to ~3 s a frame on a loaded machine, so a short run ends within a frame or two,
before the test can read the readout twice."""


@pytest.fixture(scope="module")
def panda_long_run(panda_run) -> SimulationResult:
    """The session's 1 s Panda run, held at rest until PLAYING_HORIZON (the
    animation's length without simulating 19 s more)."""
    return held(panda_run, PLAYING_HORIZON)


def _open_player(page, path: Path) -> list[str]:
    page.goto(path.as_uri())
    page.wait_for_function("window.meshcatPlayerReady === true", timeout=60_000)
    return page.requests


def _check_meshes_drawn(page, run) -> None:
    """Every link's mesh has vertices in three.js, and the arm covers many pixels
    (the screenshot with the arm shown against the one with it hidden)."""
    counts = _mesh_vertex_counts(page)
    assert set(counts) == set(viewer.build_scene(run, fps=5.0).arm_nodes)
    assert all(n > 0 for n in counts.values()), counts
    shown = _show_time(page, 0.25)
    page.evaluate(
        "viewer.scene_tree.find(['meshcat', 'arm']).object.visible = false;"
        " viewer.needs_render = true"
    )
    _settle(page)
    hidden = _pixels(page.screenshot())
    robot_pixels = np.any(np.abs(shown - hidden) > 0.05, axis=2)
    drawn = robot_pixels.sum()
    assert drawn > FRAME_PIXELS // 48, f"the arm is not drawn ({drawn} px)"  # 1/48 of the frame


def test_the_small_ur5_player_draws_its_meshes(page, ur5_run, tmp_path):
    path = viewer.write_html(ur5_run, tmp_path / "playback.html")
    assert path.stat().st_size <= 3_000_000
    requests = _open_player(page, path)
    _check_meshes_drawn(page, ur5_run)
    assert page.errors == []
    assert [u for u in requests if not u.startswith(("file://", "data:"))] == []


def _world_matrix(page, path: list[str]) -> np.ndarray:
    """The 4x4 world matrix (three.js, after the last render) of the node at ``path``."""
    elements = page.evaluate(
        "p => Array.from(viewer.scene_tree.find(p).object.matrixWorld.elements)", path
    )
    return np.array(elements).reshape(4, 4).T  # three.js stores column-major


def _project(page, point: np.ndarray) -> np.ndarray:
    """Pixel (x right, y down) of a point of the viewer's frame, by the camera's matrices."""
    view = np.array(page.evaluate("Array.from(viewer.camera.matrixWorldInverse.elements)"))
    projection = np.array(page.evaluate("Array.from(viewer.camera.projectionMatrix.elements)"))
    clip = projection.reshape(4, 4).T @ view.reshape(4, 4).T @ np.r_[point, 1.0]
    ndc = clip[:2] / clip[3]
    return np.array([(ndc[0] + 1) / 2 * VIEWPORT["width"], (1 - ndc[1]) / 2 * VIEWPORT["height"]])


def test_the_panda_player_plays_by_itself_and_draws_the_robot_where_kinematics_says(
    page, panda_long_run, tmp_path
):
    """The Panda's player at its new size (meshes simplified and binary, under
    3 MB), in one page load:

    * the time readout advances with no click (the animation starts when the
      first frame is drawn, not when meshcat loads it: a long load no longer
      eats a short run);
    * every link's mesh is loaded (its vertex count as the file says), nothing
      but the file is requested;
    * the robot is drawn (showing and hiding the arm changes many pixels, among
      them the pixel where the hand's origin projects), and the hand mesh sits
      where forward kinematics puts it at two times 0.9 s apart, to float32
      precision, the two places 4 cm or more apart."""
    import pinocchio as pin

    run = panda_long_run
    scene = viewer.build_scene(run, fps=PANDA_FPS)  # what write_html writes, kept for its frames
    path = tmp_path / "panda.html"
    path.write_text(scene.html(), encoding="utf-8")
    assert path.stat().st_size <= 3_000_000
    page.goto(path.as_uri())
    # No click, no play(): a frame while playing whose readout is past the start
    # (polled every frame: rendering here is slow enough that a poll between two
    # page calls could fall after the end, when meshcat rewinds the clock).
    page.wait_for_function(
        "window.meshcatPlayerReady === true && viewer.animator.playing && parseFloat("
        f"document.getElementById('time-readout').textContent.slice(4)) > {run.t[0] + 0.01}",
        timeout=60_000,
    )
    assert page.errors == []
    assert [u for u in page.requests if not u.startswith(("file://", "data:"))] == []
    counts = _mesh_vertex_counts(page)
    stats = viewer.player_stats(path.read_text())
    expected = {_leaf(m.path): m.n_vertices for m in stats.meshes}
    expected.update({_leaf(a): expected[_leaf(b)] for a, b in stats.shared})
    assert counts == expected  # every link's mesh, the shared finger too (56 829 vertices)

    robot = RobotModel.from_spec(run.robot)
    model, geometry = robot.pin_model, viewer._scene.visual_geometry(run.robot, robot.pin_model)
    data, gdata = model.createData(), geometry.createData()
    hand_id = geometry.getGeometryId("panda_hand_0")
    # three.js is y-up: meshcat turns its z-up world by -90 deg about x into three.js's.
    y_up = np.array([[1.0, 0, 0, 0], [0, 0, 1, 0], [0, -1, 0, 0], [0, 0, 0, 1]])
    root = y_up @ scene.view.root_transform()
    hand_path = ["meshcat", "arm", "visuals", "panda_hand_0"]
    places = []
    for t in (0.05, 0.95):
        shown = _show_time(page, t)
        page.evaluate(
            "viewer.scene_tree.find(['meshcat', 'arm']).object.visible = false;"
            " viewer.needs_render = true"
        )
        _settle(page)
        hidden = _pixels(page.screenshot())
        page.evaluate(
            "viewer.scene_tree.find(['meshcat', 'arm']).object.visible = true;"
            " viewer.needs_render = true"
        )
        _settle(page)
        robot_pixels = np.any(np.abs(shown - hidden) > 0.05, axis=2)
        assert robot_pixels.sum() > FRAME_PIXELS // 24, f"the arm is not drawn at t = {t} s"
        k = round(t * PANDA_FPS)
        pin.forwardKinematics(model, data, scene.q_frames[k])
        pin.updateGeometryPlacements(model, data, geometry, gdata)
        expected = root @ gdata.oMg[hand_id].homogeneous  # the hand in three.js's world
        drawn = _world_matrix(page, hand_path)
        np.testing.assert_allclose(drawn, expected, rtol=0, atol=2e-6)  # float32 on ~1 m
        x, y = np.round(_project(page, drawn[:3, 3])).astype(int)
        window = robot_pixels[max(y - 3, 0) : y + 4, max(x - 3, 0) : x + 4]
        assert window.any(), f"nothing of the robot drawn where the hand is at t = {t} s"
        places.append(drawn[:3, 3])
    assert np.linalg.norm(places[1] - places[0]) > 0.04


# ------------------------------------------------------------ live server
def _listening(pid: int) -> list[tuple[str, int]]:
    """The (address, port) pairs process ``pid`` listens on (TCP)."""
    connections = psutil.Process(pid).net_connections(kind="inet")
    return [tuple(c.laddr)[:2] for c in connections if c.status == psutil.CONN_LISTEN]


def test_live_server_on_loopback_only(page, run):
    with viewer.live_server() as (vis, url):
        process = vis.window.process
        web_port = int(url.rsplit(":", 1)[1].split("/")[0])
        listening = _listening(process.pid)
        assert (("127.0.0.1", web_port)) in listening
        assert len(listening) >= 2  # the web server and the ZeroMQ socket
        assert all(ip == "127.0.0.1" for ip, _ in listening), listening

        viewer.build_scene(run, vis)
        page.goto(url)
        page.wait_for_function(
            "typeof viewer !== 'undefined' && viewer.connection"
            " && viewer.connection.readyState === WebSocket.OPEN"
            " && viewer.num_messages_received > 10",
            timeout=20_000,
        )
        # The whole scene arrives, animation included; the arm is drawn.
        page.wait_for_function("viewer.animator.duration > 0.99", timeout=20_000)
        assert page.evaluate("viewer.animator.duration") == pytest.approx(run.horizon, abs=1e-9)
        image = _show_time(page, 0.5)
        assert _mask(image, LINK2).sum() > MIN_PIXELS
        assert page.errors == []
    assert process.returncode is not None
    assert not alive(process.pid), "the meshcat server process is still there"
