"""meshcat 0.3.2 and Pinocchio's meshcat visualizer, imported once without
pyzmq's deprecation warning.

``import meshcat`` imports its ZeroMQ server module, which imports pyzmq's
deprecated ``zmq.eventloop.ioloop`` (a ``DeprecationWarning`` on every run);
``pinocchio.visualize`` imports meshcat.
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
    from pinocchio.visualize import MeshcatVisualizer

__all__ = ["Animation", "MeshcatVisualizer", "SceneTree", "find_node", "meshcat", "mg", "walk"]
