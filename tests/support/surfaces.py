"""Scenario overrides that put ``panda_approach_press_slide``'s table aside for
a curved surface, shared by the tests that run the Panda on one."""

from __future__ import annotations

PANDA_ON_A_SPHERE = {
    "environment.kind": "surface",
    "environment.rest.offset": [0.5, 0.0, 0.12],
    "environment.shape.kind": "sphere",
    "environment.shape.radius": 0.15,
    "environment.shape.tool_radius": 0.01,
    "simulation.horizon": 2.5,
}
"""A sphere of radius 0.15 m centred at (0.5, 0, 0.12) m under the press, the
tool a ball of 1 cm; 2.5 s: past the touch."""
