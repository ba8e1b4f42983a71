"""The plant's signals every :class:`~impedance.results.result.SimulationResult`
holds, whatever controller ran: name, unit, label and shape kind.

Symbols follow the paper (Huang, Ge & Lee): ``f = K_e (r_e - r)`` is the
contact force on the tip, eq. (5); ``e = r_d - r`` the position error, eq. (6).
Time derivatives are ``d<name>`` (``dr`` is ``ṙ``). A controller's own
quantities (``u0``, the adapted ``Â, B̂, ĉ``, a force integral ...) are its
diagnostics, described by the controller (``TaskSpaceController.DIAGNOSTICS``).
"""

from __future__ import annotations

from ..signals import SignalSpec

__all__ = ["CONTROLLER_STATE", "FIELDS"]

FIELDS: dict[str, SignalSpec] = {
    "t": SignalSpec("s", "time", "time"),
    "q": SignalSpec("rad", "joint position", "joint"),
    "dq": SignalSpec("rad/s", "joint velocity", "joint"),
    "tau": SignalSpec("N m", "joint torque (commanded)", "joint"),
    "r": SignalSpec("m", "tip position", "task"),
    "dr": SignalSpec("m/s", "tip velocity", "task"),
    "r_d": SignalSpec("m", "desired position", "task"),
    "dr_d": SignalSpec("m/s", "desired velocity", "task"),
    "r_e": SignalSpec("m", "constraint rest position", "task"),
    "f": SignalSpec("N", "contact force", "task"),
    "f_d": SignalSpec("N", "desired contact force", "task"),
    "f_dist": SignalSpec("N", "disturbance force (unmeasured)", "task"),
    "e": SignalSpec("m", "position error", "task"),
    "de": SignalSpec("m/s", "position error rate", "task"),
}
"""The plant's array fields, in storage and CSV order."""

CONTROLLER_STATE = SignalSpec("", "controller state (its own layout)", "vector")
"""The controller's raw flat state ``x_c`` over the run, (N, k)."""
