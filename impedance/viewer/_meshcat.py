"""meshcat 0.3.2, imported once without its pyzmq deprecation warning.

``import meshcat`` imports its ZeroMQ server module, which imports pyzmq's
deprecated ``zmq.eventloop.ioloop`` (a ``DeprecationWarning`` on every run).
"""

from __future__ import annotations

import warnings

with warnings.catch_warnings():
    warnings.filterwarnings(
        "ignore", message=r"zmq\.eventloop\.ioloop is deprecated", category=DeprecationWarning
    )
    import meshcat
    import meshcat.geometry as mg
    from meshcat.animation import Animation
    from meshcat.servers.tree import SceneTree, find_node, walk

__all__ = ["Animation", "SceneTree", "find_node", "meshcat", "mg", "walk"]
