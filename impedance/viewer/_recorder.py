"""An in-process meshcat "window" that records the scene, and the static HTML player.

:class:`RecordingWindow` stands in for meshcat's ``ViewerWindow`` (which talks
to a ZeroMQ server): ``meshcat.Visualizer(window=RecordingWindow())`` sends its
commands here, where they are kept in the same scene tree the meshcat server
keeps (``meshcat.servers.tree``), with the same rules. No process, socket or
port is involved. ``Visualizer.static_html()`` asks the window for the scene
(``get_scene``), which :func:`player_html` turns into one self-contained page,
each mesh geometry in it once and the animation's tracks as binary arrays
(:mod:`._compact`).
"""

from __future__ import annotations

import base64
import functools
import html
import json
import math
import re
from pathlib import Path
from typing import Any

import umsgpack

from ..errors import ImpedanceError, OutputError
from ._compact import compact_animation, share_meshes
from ._meshcat import SceneTree, find_node, meshcat, walk

__all__ = [
    "RecordingWindow",
    "check_self_contained",
    "player_html",
    "strip_urls",
    "viewer_javascript",
]

_MESHCAT_COMMANDS = ("set_transform", "set_object", "delete", "set_property", "set_animation")

_URL = re.compile(r"(?i)\b(?:https?|ftp)://[^\s\"'`<>)]*")
"""An absolute web URL."""
_URL_BYTES = re.compile(rb"(?i)\b(?:https?|ftp)://")
_CDN = re.compile(r"(?i)\bcdn[a-z0-9-]*\.|jsdelivr\.|unpkg\.|googleapis\.|cloudflare\.")
"""A content-delivery host name. Every pattern holds a dot, which base64 (the
encoded commands) never does, so random data cannot match."""
_XHTML_NS = '"http://www.w3.org/1999/xhtml"'
_COLLADA_NS = "http://www.collada.org/2005/11/COLLADASchema"
"""The XML namespace every COLLADA (``.dae``) mesh declares: a name, not a resource
(nothing is ever fetched from it), but an absolute URL in the page."""
_COLLADA_URN = "urn:x-collada:2005:11:COLLADASchema"
"""What the recorder writes in its place: three.js's COLLADA loader finds elements by
their local names and ignores the namespace."""


def _split_path(path: str) -> list[str]:
    return [part for part in path.split("/") if part]


class RecordingWindow:
    """Keeps what a meshcat server would keep, in this process.

    ``tree`` is a ``meshcat.servers.tree.SceneTree`` updated exactly as
    ``ZMQWebSocketBridge.handle_zmq`` updates its own; each node holds the
    msgpack-encoded commands (``object``, ``properties``, ``transform``,
    ``animation``). ``n_commands`` counts the commands received.

    ``title`` and ``caption`` (plain text) label the HTML player, and
    ``time_origin`` [s] (the run's first time, or ``None``: no readout) puts
    the time of the animation's current frame in its corner; the scene
    builder sets them.
    """

    web_url: str | None = None

    def __init__(self) -> None:
        self.tree = SceneTree()
        self.n_commands = 0
        self.title = "meshcat"
        self.caption = ""
        self.time_origin: float | None = None

    def __repr__(self) -> str:
        return f"<RecordingWindow: {self.n_commands} commands, no server>"

    # ------------------------------------------------------- the window API
    def send(self, command: Any) -> None:
        """Record one meshcat command (an object with ``lower()``)."""
        self.record(command.lower())

    def record(self, data: dict[str, Any]) -> None:
        """Record one lowered command (a dict with ``type`` and ``path``)."""
        kind = data["type"]
        if kind not in _MESHCAT_COMMANDS:
            raise ImpedanceError(f"the recorder cannot keep a {kind!r} command")
        if kind == "set_object":
            _name_collada_namespace(data)
        elif kind == "set_animation":
            compact_animation(data)
        path = _split_path(data.get("path", ""))
        packed = umsgpack.packb(data)
        self.n_commands += 1
        if kind == "delete":
            if path:
                parent = find_node(self.tree, path[:-1])
                parent.pop(path[-1], None)
            else:
                self.tree = SceneTree()
            return
        node = find_node(self.tree, path)
        if kind == "set_transform":
            node.transform = packed
        elif kind == "set_object":
            node.object = packed
            node.properties = []
        elif kind == "set_property":
            node.properties.append(packed)
        else:  # set_animation
            node.animation = packed

    def get_scene(self) -> str:
        """The static HTML player of the recorded scene (``Visualizer.static_html``)."""
        scene = share_meshes(self.scene_commands())
        return player_html(
            scene.commands,
            shared=scene.shared,
            title=self.title,
            caption=self.caption,
            time_origin=self.time_origin,
        )

    def open(self) -> RecordingWindow:
        """Nothing to open: there is no server."""
        raise ImpedanceError("a recording window has no server to open; write the HTML instead")

    def wait(self) -> str:
        """No browser ever connects; return at once."""
        return "ok"

    def get_image(self) -> Any:
        """Screenshots need a browser."""
        raise ImpedanceError("a recording window cannot capture images (no browser)")

    def close(self) -> None:
        """Nothing to close."""

    # ------------------------------------------------------------- reading
    def scene_commands(self) -> list[bytes]:
        """Every recorded command, msgpack-encoded, in replay order: objects,
        properties and transforms node by node (parents first), animations last
        (so every node an animation drives exists when it loads)."""
        commands: list[bytes] = []
        animations: list[bytes] = []
        for node in walk(self.tree):
            if node.object is not None:
                commands.append(node.object)
            commands.extend(node.properties)
            if node.transform is not None:
                commands.append(node.transform)
            if node.animation is not None:
                animations.append(node.animation)
        return commands + animations

    def decoded(self, path: str) -> dict[str, Any]:
        """The recorded commands of the node at ``path`` (e.g. ``"/meshcat/wall"``),
        decoded: ``{"object": ..., "transform": ..., "properties": [...], "animation": ...}``."""
        node = find_node(self.tree, _split_path(path))
        unpack = umsgpack.unpackb
        return {
            "object": None if node.object is None else unpack(node.object),
            "transform": None if node.transform is None else unpack(node.transform),
            "properties": [unpack(p) for p in node.properties],
            "animation": None if node.animation is None else unpack(node.animation),
        }

    def paths(self) -> list[str]:
        """Every node path of the tree that holds an object, e.g. ``"/meshcat/wall"``."""
        out: list[str] = []

        def visit(node: Any, prefix: str) -> None:
            if node.object is not None:
                out.append(prefix or "/")
            for name, child in node.items():
                visit(child, f"{prefix}/{name}")

        visit(self.tree, "")
        return out


def _name_collada_namespace(data: dict[str, Any]) -> None:
    """A COLLADA mesh's namespace URL replaced by a URN, in place (see
    :data:`_COLLADA_URN`): the robots' visual meshes (the Panda's, the UR5's) are
    ``.dae`` files, embedded whole in the player."""
    obj = data.get("object", {}).get("object", {})
    if obj.get("format") == "dae" and isinstance(obj.get("data"), str):
        obj["data"] = obj["data"].replace(_COLLADA_NS, _COLLADA_URN)


@functools.cache
def viewer_javascript() -> str:
    """meshcat's bundled viewer (``main.min.js``), made safe to inline.

    Its one absolute URL, the XHTML namespace passed to ``createElementNS``, is
    replaced by the document's own namespace (the same string at run time). Its
    websocket address, ``ws://${location.host}``, is relative to the page and
    never used by the static player (it does not connect). Read and checked
    (:func:`check_self_contained`) once per process: :func:`player_html` checks
    its pages without it.
    """
    path = Path(meshcat.__file__).parent / "viewer" / "dist" / "main.min.js"
    try:
        source = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise OutputError(f"cannot read meshcat's viewer {path}: {exc}") from exc
    source = source.replace(
        f"createElementNS({_XHTML_NS},", "createElementNS(document.documentElement.namespaceURI,"
    )
    if "</script" in source.lower():
        raise OutputError(f"{path} contains '</script' and cannot be inlined")
    check_self_contained(source)
    return source


_TEMPLATE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{title}</title>
<style>
body {{ margin: 0; }}
#meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}
#caption {{ position: absolute; right: 8px; bottom: 8px; max-width: 60vw; padding: 4px 8px;
  font: 12px/1.35 sans-serif; color: #222; background: rgba(255, 255, 255, 0.8);
  border-radius: 4px; white-space: pre-line; pointer-events: none; }}
#time-readout {{ position: absolute; left: 8px; bottom: 8px; padding: 4px 8px;
  font: bold 16px/1.2 monospace; color: #222; background: rgba(255, 255, 255, 0.8);
  border-radius: 4px; pointer-events: none; }}
</style>
</head>
<body>
<div id="meshcat-pane"></div>
<div id="caption">{caption}</div>
{readout}<script>
{viewer}
</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
(function () {{
  var commands = [
{commands}
  ];
  for (var i = 0; i < commands.length; i++) {{
    var text = atob(commands[i]);
    var bytes = new Uint8Array(text.length);
    for (var j = 0; j < text.length; j++) bytes[j] = text.charCodeAt(j);
    viewer.handle_command_bytearray(bytes);
  }}
  var shared = {shared};
  function split(path) {{ return path.split("/").filter(function (s) {{ return s.length > 0; }}); }}
  for (var k = 0; k < shared.length; k++) {{  // a mesh embedded once, drawn at several nodes
    var to = viewer.scene_tree.find(split(shared[k][0]).concat(["<object>"])).object;
    var from = viewer.scene_tree.find(split(shared[k][1]).concat(["<object>"])).object;
    to.geometry.dispose();
    to.geometry = from.geometry;
  }}
  viewer.set_dirty();
  // meshcat starts the animation's clock as it loads, before the first frame is
  // drawn (parsing, shaders): the time spent there would be skipped, a short run
  // over before it shows. Start it again once the first frame is on screen.
  var started = false;
  function start() {{
    if (started) return;
    started = true;
    if (viewer.animator.actions.length > 0) {{ viewer.animator.reset(); viewer.animator.play(); }}
    window.meshcatPlayerReady = true;
  }}
  window.requestAnimationFrame(function () {{ window.requestAnimationFrame(start); }});
  window.setTimeout(start, 3000);  // a hidden page draws no frame
}})();
</script>
{readout_script}</body>
</html>
"""


_READOUT = '<div id="time-readout">t = {start} s</div>\n'
_READOUT_SCRIPT = """<script>
(function () {{
  // The time of the frame shown: the animation's clock (the latest of its
  // actions, as meshcat's own scrubber reads it) after the run's first time.
  var readout = document.getElementById("time-readout"), shown = null;
  function update() {{
    var actions = viewer.animator.actions, time = 0;
    for (var i = 0; i < actions.length; i++) time = Math.max(time, actions[i].time);
    var text = "t = " + ({origin} + time).toFixed(2) + " s";
    if (text !== shown) {{ readout.textContent = text; shown = text; }}
    window.requestAnimationFrame(update);
  }}
  update();
}})();
</script>
"""


def player_html(
    commands: list[bytes],
    *,
    shared: list[tuple[str, str]] | tuple[()] = (),
    title: str = "meshcat",
    caption: str = "",
    time_origin: float | None = None,
) -> str:
    """One self-contained HTML page: meshcat's viewer inlined, then ``commands``
    (msgpack-encoded meshcat commands) replayed in order, synchronously, at load.
    Once the first frame is drawn the animation starts from its beginning and
    the page sets ``window.meshcatPlayerReady = true``; ``viewer`` is the
    ``MeshCat.Viewer`` (``viewer.animator.seek(t)`` shows time ``t``). With a
    ``time_origin`` [s] the page shows the time of the frame on screen,
    ``time_origin`` plus the animation's clock, in its lower-left corner
    (``#time-readout``, two decimals). Each ``(node, source)`` of ``shared``
    gives the mesh at ``node`` the geometry of the mesh at ``source`` once the
    commands are replayed (see :func:`~._compact.share_meshes`).

    Raises :class:`OutputError` if the page would still hold an absolute URL.
    """
    for command in commands:
        match = _URL_BYTES.search(command)
        if match:
            raise OutputError(
                "the HTML player would not be self-contained: a scene command holds the "
                f"absolute URL {command[match.start() : match.start() + 80]!r}"
            )
    lines = [f'    "{base64.b64encode(c).decode("ascii")}"' for c in commands]
    readout = readout_script = ""
    if time_origin is not None:
        origin = float(time_origin)
        if not math.isfinite(origin):
            raise OutputError(f"player_html: time_origin must be finite, got {time_origin!r}")
        readout = _READOUT.format(start=f"{origin:.2f}")
        readout_script = _READOUT_SCRIPT.format(origin=repr(origin))
    fields = {
        "title": html.escape(strip_urls(title)),
        "caption": html.escape(strip_urls(caption)),
        "shared": json.dumps([[str(a), str(b)] for a, b in shared]).replace("<", "\\u003c"),
        "readout": readout,
        "readout_script": readout_script,
    }
    # The page is checked without its two large blocks, which cannot hold what the
    # check looks for (searching 2 MB took 0.2 s a player): the viewer was checked
    # once, alone, and the commands are base64, whose letters (A-Z a-z 0-9 + / =)
    # hold neither the ":" of a URL nor the "." of a host name, each line between
    # spaces and quotes, which no match crosses. One short line stands for them all.
    check_self_contained(_TEMPLATE.format(viewer="", commands='    "AAAA"', **fields))
    return _TEMPLATE.format(viewer=viewer_javascript(), commands=",\n".join(lines), **fields)


def strip_urls(text: str) -> str:
    """``text`` with every absolute URL replaced by ``<link removed>`` (for labels
    taken from user data, which must not make the page refer to the network)."""
    return _URL.sub("<link removed>", text)


def check_self_contained(page: str) -> None:
    """Raise :class:`OutputError` if ``page`` holds an absolute URL or names a CDN."""
    for pattern, what in ((_URL, "an absolute URL"), (_CDN, "a CDN")):
        match = pattern.search(page)
        if match:
            start = max(match.start() - 40, 0)
            context = page[start : match.end() + 40].replace("\n", " ")
            raise OutputError(
                f"the HTML player would not be self-contained: it holds {what} "
                f"({match.group(0)!r} in ...{context}...)"
            )
