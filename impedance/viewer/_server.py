"""A meshcat server that listens on 127.0.0.1 only.

Run as a script (``python _server.py [--port N] [--parent-pid PID]``) by
:func:`impedance.viewer.live_server`; it imports only meshcat, tornado and
pyzmq. meshcat's own ``meshcat-server`` binds its web server to every
interface (tornado's ``listen(port)``); here both the web server and the ZeroMQ
socket are bound to the loopback address, to free ports chosen by the system
unless ``--port`` fixes the web port. Once listening it prints
``zmq_url=...`` and ``web_url=...`` (one line each) and serves until SIGTERM,
SIGINT, or the parent process ``--parent-pid`` going away.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import os
import signal
import sys
from typing import Any

HOST = "127.0.0.1"
PARENT_POLL_S = 0.5


def _make_bridge(web_port: int):
    """A ``ZMQWebSocketBridge`` whose sockets are bound to :data:`HOST` only."""
    import tornado.httpserver
    import tornado.ioloop
    import tornado.netutil
    import zmq
    from meshcat.servers.tree import SceneTree
    from meshcat.servers.zmqserver import ZMQWebSocketBridge
    from zmq.eventloop.zmqstream import ZMQStream

    class LoopbackBridge(ZMQWebSocketBridge):
        """meshcat's bridge (scene tree, websocket and ZeroMQ handling unchanged),
        set up with loopback-only sockets instead of its own ``__init__``."""

        def __init__(self, port: int) -> None:
            self.host = HOST
            self.websocket_pool: set[Any] = set()
            self.app = self.make_app()
            self.ioloop = tornado.ioloop.IOLoop.current()
            socket = self.context.socket(zmq.REP)
            socket.setsockopt(zmq.LINGER, 0)
            zmq_port = socket.bind_to_random_port(f"tcp://{HOST}")
            self.zmq_socket = socket
            self.zmq_stream = ZMQStream(socket)
            self.zmq_stream.on_recv(self.handle_zmq)
            self.zmq_url = f"tcp://{HOST}:{zmq_port}"
            sockets = tornado.netutil.bind_sockets(port, address=HOST)
            self.http_server = tornado.httpserver.HTTPServer(self.app)
            self.http_server.add_sockets(sockets)
            self.fileserver_port = sockets[0].getsockname()[1]
            self.web_url = f"http://{HOST}:{self.fileserver_port}/static/"
            self.tree = SceneTree()

        def close(self) -> None:
            self.http_server.stop()
            self.zmq_stream.close()

    return LoopbackBridge(web_port)


async def _serve(port: int, parent_pid: int | None) -> int:
    try:
        bridge = _make_bridge(port)
    except OSError as exc:
        print(f"error=cannot listen on {HOST}:{port}: {exc.strerror or exc}", flush=True)
        return 2
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)
    stop = asyncio.Event()
    loop = asyncio.get_running_loop()
    for signum in (signal.SIGTERM, signal.SIGINT):
        with contextlib.suppress(NotImplementedError, RuntimeError):  # Windows
            loop.add_signal_handler(signum, stop.set)

    async def watch_parent() -> None:
        while parent_pid is not None and os.getppid() == parent_pid:
            await asyncio.sleep(PARENT_POLL_S)
        if parent_pid is not None:
            stop.set()

    watcher = asyncio.create_task(watch_parent())
    try:
        await stop.wait()
    finally:
        watcher.cancel()
        bridge.close()
    return 0


def main(argv: list[str] | None = None) -> int:
    """Parse the arguments and serve until told to stop; the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--port", type=int, default=0, help="web port (0: any free port)")
    parser.add_argument("--parent-pid", type=int, default=None, help="stop when it exits")
    args = parser.parse_args(argv)
    return asyncio.run(_serve(args.port, args.parent_pid))


if __name__ == "__main__":
    sys.exit(main())
