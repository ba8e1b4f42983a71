"""Live viewing: a loopback-only meshcat server in a child process, and a client
window that talks to it with timeouts.

:func:`live_server` starts ``_server.py`` (see there) with the same Python,
reads the two URLs it prints, and yields a ``meshcat.Visualizer`` connected to
it plus the web URL. Leaving the ``with`` block (normally, on an exception or
on Ctrl-C) closes the client socket and terminates the child (SIGTERM, then
SIGKILL after a grace period) and waits for it, so no server process remains.
The child also stops by itself when this process dies.
"""

from __future__ import annotations

import contextlib
import os
import queue
import subprocess
import sys
import tempfile
import threading
import time
import webbrowser
from collections.abc import Iterator
from pathlib import Path
from typing import IO, Any

import umsgpack
import zmq

from ..errors import InvalidInputError, OutputError
from ._meshcat import meshcat

__all__ = ["LiveWindow", "live_server"]

SERVER_SCRIPT = Path(__file__).with_name("_server.py")
START_TIMEOUT_S = 30.0
"""How long to wait for the server to report its URLs [s]."""
REPLY_TIMEOUT_MS = 15_000
"""How long to wait for the server to acknowledge a command [ms]."""
STOP_GRACE_S = 5.0
"""How long the server has to exit after SIGTERM before it is killed [s]."""


class LiveWindow:
    """A meshcat window (``Visualizer(window=...)``) talking to a running server
    over ZeroMQ, like meshcat's ``ViewerWindow`` but with timeouts: a server that
    stops answering raises :class:`OutputError` instead of hanging."""

    def __init__(
        self,
        zmq_url: str,
        web_url: str,
        *,
        timeout_ms: int = REPLY_TIMEOUT_MS,
        process: subprocess.Popen[bytes] | None = None,
    ) -> None:
        self.zmq_url = zmq_url
        self.web_url = web_url
        self.process = process
        """The server's process, when :func:`live_server` started it."""
        self._timeout_ms = timeout_ms
        self._socket: Any = None
        self._connect()

    def __repr__(self) -> str:
        return f"<LiveWindow {self.web_url} (zmq {self.zmq_url})>"

    def _connect(self) -> None:
        socket: Any = zmq.Context.instance().socket(zmq.REQ)
        socket.setsockopt(zmq.LINGER, 0)
        socket.setsockopt(zmq.RCVTIMEO, self._timeout_ms)
        socket.setsockopt(zmq.SNDTIMEO, self._timeout_ms)
        socket.connect(self.zmq_url)
        self._socket = socket

    def _request(self, frames: list[bytes]) -> bytes:
        if self._socket is None:
            raise OutputError("the meshcat window is closed")
        try:
            self._socket.send_multipart(frames)
            return self._socket.recv()
        except zmq.Again:
            # A REQ socket that missed its reply cannot send again: reconnect.
            self._socket.close()
            self._connect()
            raise OutputError(
                f"the meshcat server at {self.zmq_url} did not answer within "
                f"{self._timeout_ms / 1000:g} s"
            ) from None

    def send(self, command: Any) -> None:
        """Send one meshcat command; raise :class:`OutputError` unless acknowledged."""
        data = command.lower()
        reply = self._request(
            [data["type"].encode("utf-8"), data["path"].encode("utf-8"), umsgpack.packb(data)]
        )
        if reply != b"ok":
            raise OutputError(f"the meshcat server refused a {data['type']} command: {reply!r}")

    def get_scene(self) -> str:
        """meshcat's static HTML of the server's scene (``Visualizer.static_html``)."""
        return self._request([b"get_scene"]).decode("utf-8")

    def open(self) -> LiveWindow:
        """Open the viewer in the system's web browser."""
        webbrowser.open(self.web_url, new=2)
        return self

    def wait(self) -> str:
        """Block until a browser has connected (or the reply timeout passes)."""
        return self._request([b"wait"]).decode("utf-8")

    def close(self) -> None:
        """Close the ZeroMQ socket (the server keeps running)."""
        if self._socket is not None:
            self._socket.close()
            self._socket = None


def _check_port(port: Any) -> int:
    if port is None:
        return 0
    if isinstance(port, bool) or not isinstance(port, int) or not 0 <= port <= 65535:
        raise InvalidInputError(
            f"port: expected an integer in 0..65535 (0 or None: a free port), got {port!r}"
        )
    return port


def _read_lines(stream: IO[bytes], lines: queue.Queue[str | None]) -> None:
    for raw in stream:
        lines.put(raw.decode("utf-8", "replace").strip())
    lines.put(None)


def _stop(proc: subprocess.Popen[bytes]) -> None:
    """Terminate the server and wait for it; kill it if it does not exit in time."""
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(STOP_GRACE_S)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    if proc.stdout is not None:
        proc.stdout.close()


@contextlib.contextmanager
def live_server(
    port: int | None = None, *, timeout: float = START_TIMEOUT_S
) -> Iterator[tuple[meshcat.Visualizer, str]]:
    """Run a meshcat server on 127.0.0.1 for the ``with`` block.

    Yields ``(visualizer, url)``: a ``meshcat.Visualizer`` whose commands go to the
    server, and the page to open (``http://127.0.0.1:PORT/static/``). ``port`` is
    the web port (``None``: a free one); the ZeroMQ port is always a free one.
    The server process is ``visualizer.window.process`` (a ``subprocess.Popen``).

    Raises :class:`OutputError` when the server cannot start (port taken, no
    answer within ``timeout`` seconds).
    """
    web_port = _check_port(port)
    with tempfile.TemporaryFile() as stderr:
        proc = subprocess.Popen(
            [
                sys.executable,
                "-u",
                str(SERVER_SCRIPT),
                "--port",
                str(web_port),
                "--parent-pid",
                str(os.getpid()),
            ],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=stderr,
            # Its own session: Ctrl-C in a terminal reaches only this process,
            # which then stops the server in order (below).
            start_new_session=True,
        )
        window: LiveWindow | None = None
        try:
            assert proc.stdout is not None
            lines: queue.Queue[str | None] = queue.Queue()
            threading.Thread(target=_read_lines, args=(proc.stdout, lines), daemon=True).start()
            urls: dict[str, str] = {}
            deadline = time.monotonic() + timeout
            while len(urls) < 2:
                try:
                    line = lines.get(timeout=max(deadline - time.monotonic(), 0.0))
                except queue.Empty:
                    raise OutputError(
                        f"the meshcat server did not start within {timeout:g} s"
                    ) from None
                if line is None or line.startswith("error="):
                    stderr.seek(0)
                    detail = stderr.read().decode("utf-8", "replace")[-2000:].strip()
                    reason = line[len("error=") :] if line else f"exit status {proc.wait()}"
                    raise OutputError(
                        f"the meshcat server did not start: {reason}"
                        + (f"\n{detail}" if detail else "")
                    )
                key, _, value = line.partition("=")
                if key in ("zmq_url", "web_url"):
                    urls[key] = value
            window = LiveWindow(urls["zmq_url"], urls["web_url"], process=proc)
            yield meshcat.Visualizer(window=window), urls["web_url"]
        finally:
            if window is not None:
                window.close()
            _stop(proc)
