"""The live viewer (impedance.viewer._live, play_live): the loopback meshcat
server is a child process that goes when its context ends."""

from __future__ import annotations

import re
import time

import pytest

import impedance.viewer as viewer
from impedance.errors import OutputError
from tests.support.processes import alive


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_live_server_stops_on_ctrl_c():
    with pytest.raises(KeyboardInterrupt), viewer.live_server() as (vis, url):  # noqa: PT012
        pid = vis.window.process.pid
        assert url.startswith("http://127.0.0.1:")
        assert url.endswith("/static/")
        assert alive(pid)
        raise KeyboardInterrupt
    assert not alive(pid)


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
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
    captured = capsys.readouterr()
    assert "serving until Ctrl-C" in captured.out
    assert "stopped" in captured.err


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_busy_port_is_reported():
    with viewer.live_server() as (_, url):
        port = int(url.rsplit(":", 1)[1].split("/")[0])
        with pytest.raises(OutputError, match=f"127.0.0.1:{port}"), viewer.live_server(port):
            pass  # pragma: no cover - the server cannot start
