"""Meshcat playback of runs: an HTML player, a live viewer, notebook display.

A run (a :class:`~impedance.results.result.SimulationResult` or the folder it was saved
to) is drawn from its robot's URDF visual geometry plus the constraint wall
through ``r_e(t)``, the desired path and a marker at ``r_d(t)``, the contact
force ``f(t)`` as an arrow (its scale, in m per N, is written in the scene) and
the trace of the actual tip path; the view faces the task plane with gravity
down the screen (see :mod:`impedance.viewer._scene`). The robot is the one the
result records (:attr:`SimulationResult.robot
<impedance.results.result.SimulationResult.robot>`). The run becomes a meshcat
animation at ``fps`` frames per second that lasts the run's horizon.

* :func:`write_html` writes one self-contained HTML file (no server, no network);
* :func:`show` returns the same player for a Jupyter cell;
* :func:`play_live` serves the run from a meshcat server on 127.0.0.1 until
  ``duration`` passes or Ctrl-C; :func:`live_server` is that server as a context
  manager;
* :func:`build_scene` draws into any meshcat window and returns the
  :class:`Scene` (visualizer, node paths, animation);
* :func:`player_size` (and :func:`player_stats` of a page) tells what a player
  holds: its bytes, its mesh buffers, its animation.

A robot's mesh files are drawn simplified (vertex clustering on a 1.5 mm grid),
quantised and binary, each file embedded once however many links use it; the
simplified meshes are cached under ``~/.cache/impedance/meshes`` (or
``$XDG_CACHE_HOME``, or ``$IMPEDANCE_CACHE_DIR``; see :mod:`._mesh_cache`).

Example::

    from impedance.viewer import write_html
    write_html("out/paper", "out/paper/playback.html")
"""

from __future__ import annotations

import html as _html
import math
import numbers
import os
import sys
import time
from pathlib import Path
from typing import Any

from .. import _exports
from .._validate import as_number
from ..errors import InvalidInputError, OutputError
from ..io import atomic_write_text
from ..results.result import SimulationResult
from ._framing import ViewFrame as ViewFrame
from ._framing import view_frame as view_frame
from ._framing import wall_direction as wall_direction
from ._input import DEFAULT_FPS as DEFAULT_FPS
from ._input import check_fps as _check_fps
from ._input import load_result as _load_result
from ._live import LiveWindow as LiveWindow
from ._live import live_server as live_server
from ._nodes import NODE_NAMES as NODE_NAMES
from ._recorder import RecordingWindow as RecordingWindow
from ._recorder import check_self_contained as check_self_contained
from ._recorder import player_html as player_html
from ._scene import Scene as Scene
from ._scene import build_scene as build_scene
from ._stats import MeshBuffer as MeshBuffer
from ._stats import PlayerStats as PlayerStats
from ._stats import player_stats as player_stats

ResultLike = SimulationResult | str | os.PathLike[str]


def _player(result_or_dir: ResultLike, fps: float, force_scale: float | None) -> str:
    return build_scene(result_or_dir, fps=fps, force_scale=force_scale).html()


def write_html(
    result_or_dir: ResultLike,
    path: str | os.PathLike[str],
    fps: float = DEFAULT_FPS,
    *,
    force_scale: float | None = None,
) -> Path:
    """Write the run's player to ``path`` (one HTML file) and return the path.

    The file holds meshcat's viewer and the whole scene and animation; it needs
    no server and loads nothing from the network (checked: a page that would
    hold an absolute URL raises :class:`OutputError`). It is written atomically.
    Open it in a browser; "Open Controls > Animations" plays and scrubs.
    """
    if not isinstance(path, str | os.PathLike):
        raise InvalidInputError(f"path: expected a file path, got {path!r}")
    target = Path(path)
    if target.is_dir():
        raise OutputError(
            f"{target} is a folder; give a file name such as {target / 'playback.html'}"
        )
    return atomic_write_text(target, _player(result_or_dir, fps, force_scale))


def player_size(
    result_or_dir: ResultLike,
    fps: float = DEFAULT_FPS,
    *,
    force_scale: float | None = None,
) -> PlayerStats:
    """What :func:`write_html` would write for this run, without writing it: the
    page's bytes (``n_bytes``), its mesh buffers, its animation's bytes."""
    return player_stats(_player(result_or_dir, fps, force_scale))


def show(
    result_or_dir: ResultLike,
    fps: float = DEFAULT_FPS,
    height: int = 400,
    *,
    force_scale: float | None = None,
) -> Any:
    """The run's player for a notebook cell: an ``IPython.display.HTML`` with the
    self-contained page in an iframe (``srcdoc``), ``height`` pixels high. No server."""
    from IPython.display import HTML

    if isinstance(height, bool) or not isinstance(height, numbers.Integral) or height <= 0:
        raise InvalidInputError(f"height: expected a positive number of pixels, got {height!r}")
    page = _player(result_or_dir, fps, force_scale)
    return HTML(
        f'<div style="height: {int(height)}px; width: 100%; overflow: hidden; resize: both">'
        f'<iframe srcdoc="{_html.escape(page, quote=True)}" '
        'style="width: 100%; height: 100%; border: none"></iframe></div>'
    )


def _check_duration(duration: Any) -> float | None:
    if duration is None:
        return None
    return as_number(duration, "duration", low=0.0, unit="[s]")


def _pause(seconds: float) -> None:
    """Sleep (a seam for tests to interrupt the serving loop)."""
    time.sleep(seconds)


def play_live(
    result_or_dir: ResultLike,
    port: int | None = None,
    fps: float = DEFAULT_FPS,
    *,
    open_browser: bool = False,
    duration: float | None = None,
    force_scale: float | None = None,
) -> None:
    """Serve the run from a meshcat server on 127.0.0.1 and print its URL.

    Every browser that opens the URL gets the scene and plays the animation from
    the start. Serves for ``duration`` seconds, or until Ctrl-C when ``None``;
    then stops the server (no process is left behind). ``port`` is the web port
    (``None``: a free one); ``open_browser`` opens the system's browser.
    """
    result = _load_result(result_or_dir)
    fps = _check_fps(fps)
    duration = _check_duration(duration)
    try:
        with live_server(port) as (vis, url):
            build_scene(result, vis, fps=fps, force_scale=force_scale)
            print(f"meshcat viewer: {url}", flush=True)
            if duration is None:
                print("serving until Ctrl-C", flush=True)
            if open_browser:
                vis.window.open()
            deadline = math.inf if duration is None else time.monotonic() + duration
            process = vis.window.process
            while time.monotonic() < deadline:
                if process.poll() is not None:
                    raise OutputError(
                        f"the meshcat server stopped (exit status {process.returncode})"
                    )
                _pause(min(0.2, max(deadline - time.monotonic(), 0.0)))
    except KeyboardInterrupt:
        print("\nstopped", file=sys.stderr)


_exports.define_all(globals())  # the names imported `as` themselves, and the functions above
