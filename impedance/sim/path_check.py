"""Is the desired trajectory feasible? Inverse kinematics along it, with continuation.

:func:`check_trajectory` runs before a simulation (every 50 ms, the first bad
time refined by bisection) so that an unreachable or singular trajectory fails
with a message naming the time and the point, not mid-run.

A singular posture on the path is refused only when the law needs ``J``
inverted (damping off): with the controller's damped inverse on, the driver
passes ``conditioning=False`` and a reference through a singularity is
accepted (reach and joint limits are still checked). Two signs of one: cond(J)
above the model's ``max_condition`` at a check point, or, for a square ``J``,
``det(J)`` changing sign between two check points (followed by continuation):
a singularity inside the workspace (the UR5's wrist, wrist_2 = 0) is crossed
with the smallest singular value going linearly through 0, between the check
points, where cond(J) stays moderate (794 at the nearest one, 5 ms from the
crossing, on ``sims/ur5_wrist_singularity.toml``; the model's limit is 1e6).
"""

from __future__ import annotations

import contextlib

import numpy as np

from ..errors import SingularConfigurationError, WorkspaceError
from ..model.robot import RobotModel
from ..model.trajectory import Trajectory

__all__ = ["PATH_POSTURE_TOLERANCE", "check_trajectory"]

PATH_POSTURE_TOLERANCE = 1e-4
"""How closely [rad] the path check resolves a redundant task's null space towards the
rest posture: it needs the postures only to test reach, joint limits and conditioning
(the initial state resolves it to 1e-9 rad)."""


def check_trajectory(
    model: RobotModel,
    trajectory: Trajectory,
    times: np.ndarray,
    elbow: int = 1,
    *,
    resolution: float = 1e-3,
    rest: np.ndarray | None = None,
    orientation: np.ndarray | None = None,
    inertia_weighted: bool = False,
    conditioning: bool = True,
) -> np.ndarray:
    """Joint path along ``trajectory`` at ``times`` by inverse kinematics with
    continuation.

    ``rest``, ``orientation`` and ``inertia_weighted`` are passed to
    :meth:`~impedance.model.robot.RobotModel.inverse_kinematics` for redundant
    and pose tasks (:meth:`Problem.ik_options <impedance.sim.problem.Problem.ik_options>`):
    the path's postures are then those the posture task would hold, and must
    lie within the joint limits. ``conditioning``: check that ``J`` is
    invertible along the path (``model.check_invertible`` at every posture,
    and for a square ``J`` the sign of ``det(J)`` between continued
    postures), what an undamped law needs; ``False`` (a damped law) checks
    reach and joint limits only.

    Raises :class:`WorkspaceError` at the first time the point cannot be
    reached with the given elbow, and (with ``conditioning``)
    :class:`SingularConfigurationError` at the first time ``J`` is too
    ill-conditioned to invert or has changed the sign of its determinant.
    Between the last good sample and the first bad one the time is found by
    bisection to ``resolution`` [s]; the message names it.
    """
    times = np.asarray(times, dtype=float)
    options: dict = {}
    if rest is not None or orientation is not None:
        options = {
            "rest": rest,
            "orientation": orientation,
            "inertia_weighted": inertia_weighted,
            "posture_tol": PATH_POSTURE_TOLERANCE,
        }
    path = np.empty((len(times), model.nq))
    q = None
    side = 0.0  # the sign of det(J) at the last good posture (0: none to compare)
    for k, t in enumerate(times):
        guess = q
        if k > 1:  # linear extrapolation (angles wrapped): Newton then needs fewer steps
            guess = q + (np.mod(q - path[k - 2] + np.pi, 2.0 * np.pi) - np.pi)
        q_next, problem = _path_point(
            model, trajectory, float(t), elbow, guess, options, conditioning, side
        )
        if problem is not None:
            if k > 0:  # bisect (t_good, t_bad] with continuation from the good side
                good, bad = float(times[k - 1]), float(t)
                while bad - good > resolution:
                    middle = 0.5 * (good + bad)
                    q_mid, problem_mid = _path_point(
                        model, trajectory, middle, elbow, q, options, conditioning, side
                    )
                    if problem_mid is None:
                        good, q = middle, q_mid
                    else:
                        bad, problem = middle, problem_mid
                t = bad
            kind, what, detail = problem
            p = trajectory.evaluate(float(t)).p
            raise kind(f"the trajectory {what} at t = {t:.6g} s, r = {p.tolist()} [m]: {detail}")
        q = path[k] = q_next
        if conditioning:
            side = _det_sign(model, q)
    return path


def _path_point(
    model: RobotModel,
    trajectory: Trajectory,
    t: float,
    elbow: int,
    q_guess,
    options,
    conditioning: bool = True,
    side: float = 0.0,
):
    """``(q, None)`` at time ``t``, or ``(None, (error class, what, detail))``;
    ``J``'s conditioning is checked only with ``conditioning``, and, when ``q``
    was continued from ``q_guess``, the sign of ``det(J)`` against ``side``
    (that of the posture it was continued from; 0: no comparison)."""
    p = trajectory.evaluate(t).p
    q = None
    continued = False
    if q_guess is not None:
        with contextlib.suppress(WorkspaceError):
            q = model.inverse_kinematics(p, elbow, q_guess=q_guess, **options)
            continued = True
    if q is None:
        try:
            q = model.inverse_kinematics(p, elbow, **options)
        except WorkspaceError as exc:
            return None, (WorkspaceError, "leaves the workspace", exc)
    if not conditioning:
        return q, None
    try:
        model.check_invertible(q)
    except SingularConfigurationError as exc:
        return None, (SingularConfigurationError, "crosses a singularity", exc)
    if continued and side and _det_sign(model, q) != side:
        return None, (SingularConfigurationError, "crosses a singularity", _SIGN_CHANGE)
    return q, None


_SIGN_CHANGE = (
    "det(J) changed sign on the way here: J lost rank (its smallest singular value "
    "went through 0), where the undamped law cannot invert it. Damp the inverse "
    "([controller.singularity] threshold, max_damping) or keep the trajectory away "
    "from the singularity"
)


def _det_sign(model: RobotModel, q: np.ndarray) -> float:
    """The sign of ``det(J(q))`` for a square ``J``; 0 for a redundant task (no sign)."""
    J = model.jacobian(q)
    if J.shape[0] != J.shape[1]:
        return 0.0
    return float(np.sign(np.linalg.det(J)))
