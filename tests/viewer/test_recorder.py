"""The self-contained HTML player (impedance.viewer._recorder, write_html,
show): no network, no server, a page that plays the recorded scene."""

from __future__ import annotations

import os
import re

import meshcat
import numpy as np
import pytest

import impedance.viewer as viewer
from impedance.errors import InvalidInputError, OutputError
from impedance.viewer import _recorder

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


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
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
    from_meta = viewer.build_scene(folder / "meta.json", fps=10)
    np.testing.assert_array_equal(from_meta.q_frames, from_file.q_frames)


def test_the_page_holds_the_recorded_scene(run):
    scene = viewer.build_scene(run, fps=10)
    commands = scene.window.scene_commands()
    assert commands
    assert all(isinstance(c, bytes) for c in commands)
    page = viewer.player_html(commands, title="T <b>", caption="line 1\nline 2")
    assert page == viewer.player_html(commands, title="T <b>", caption="line 1\nline 2")
    assert "T &lt;b&gt;" in page  # the title is escaped
    assert "<b>" not in page.split("<body", 1)[0]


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
    viewer.check_self_contained("<!DOCTYPE html><html></html>")  # a clean page passes


def test_every_part_of_the_page_is_checked(tmp_path, monkeypatch):
    """The page is checked in parts (its base64 commands cannot match): a CDN in
    the names of shared meshes (not stripped) is refused, and so is an absolute
    URL in meshcat's viewer, which is checked once, alone."""
    with pytest.raises(OutputError, match="a CDN"):
        viewer.player_html([b"\x90"], shared=[("/meshcat/cdn.example.org", "/meshcat/a")])
    dist = tmp_path / "viewer" / "dist"
    dist.mkdir(parents=True)
    (dist / "main.min.js").write_text('var three = "https://example.org/three.js";')
    monkeypatch.setattr(meshcat, "__file__", str(tmp_path / "__init__.py"))
    with pytest.raises(OutputError, match="absolute URL"):
        _recorder.viewer_javascript.__wrapped__()


def test_show_embeds_the_player(run):
    cell = viewer.show(run, fps=10, height=300)
    markup = cell.data
    assert markup.startswith('<div style="height: 300px;')
    assert 'srcdoc="&lt;!DOCTYPE html&gt;' in markup
    inner = markup.split('srcdoc="', 1)[1].split('" style=', 1)[0]
    assert '"' not in inner
    assert "<" not in inner
    assert _ANY_URL.search(markup) is None


def test_html_needs_a_recording_window(run):
    class Window:
        def __init__(self):
            self.sent = []

        def send(self, command):
            self.sent.append(command)

    window = Window()
    scene = viewer.build_scene(run, window, fps=5)
    assert window.sent  # the commands went to the given window
    with pytest.raises(InvalidInputError, match="RecordingWindow"):
        scene.html()
