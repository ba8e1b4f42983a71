"""The constants of the paper's Section 5 that are not gains: gravity and the
trajectories, with the readings of docs/paper-reading.md.

* desired, adopted: ``x_d = -0.1 cos 2t``, ``y_d = 0.35 - 0.1 cos 2t``
  (on its stated line ``x - y + 0.35 = 0``), :func:`paper_desired`;
* desired, as printed: ``x_d = +0.1 cos 2t`` (not on that line),
  :func:`paper_desired_as_printed`;
* constraint rest point: ``x_e = 0.05 - 0.1 cos 2t``, ``y_e = 0.3 - 0.1 cos 2t``
  (on ``x - y + 0.25 = 0``, eq. 25), :func:`paper_constraint`.
"""

from __future__ import annotations

import numpy as np

from .trajectory import CosineTrajectory

__all__ = [
    "PAPER_FRAME",
    "PAPER_GRAVITY",
    "paper_constraint",
    "paper_desired",
    "paper_desired_as_printed",
]

PAPER_GRAVITY = (0.0, -9.81, 0.0)
"""Gravity of the paper's Section 5 [m/s^2], world frame: 9.81 along -y."""

PAPER_FRAME = "tip"
"""The task point of the paper's arm: the tip of link 2 (``urdf/planar_2link.urdf``)."""


def paper_desired() -> CosineTrajectory:
    """Adopted desired trajectory: ``x_d = -0.1 cos 2t``,
    ``y_d = 0.35 - 0.1 cos 2t`` [m], on ``x_d - y_d + 0.35 = 0``."""
    return CosineTrajectory(
        offset=np.array([0.0, 0.35]), amplitude=np.array([-0.1, -0.1]), omega=2.0
    )


def paper_desired_as_printed() -> CosineTrajectory:
    """Desired trajectory as printed in Section 5: ``x_d = +0.1 cos 2t``,
    ``y_d = 0.35 - 0.1 cos 2t`` [m] (not on its stated line; a named variant)."""
    return CosineTrajectory(
        offset=np.array([0.0, 0.35]), amplitude=np.array([0.1, -0.1]), omega=2.0
    )


def paper_constraint() -> CosineTrajectory:
    """Rest point of the constraint, eq. (25): ``x_e = 0.05 - 0.1 cos 2t``,
    ``y_e = 0.3 - 0.1 cos 2t`` [m], on ``x_e - y_e + 0.25 = 0``."""
    return CosineTrajectory(
        offset=np.array([0.05, 0.3]), amplitude=np.array([-0.1, -0.1]), omega=2.0
    )
