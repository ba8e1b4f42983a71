"""One closed-loop simulation of a :class:`~impedance.sim.problem.Problem`: :func:`run`."""

from __future__ import annotations

import time

import numpy as np

from ..errors import InvalidInputError, SimulationError, SingularRunError
from ..results.result import SimulationResult
from .actuators import saturation_failure
from .closed_loop import ClosedLoop
from .continuous import run_continuous
from .integration import Integration
from .limits import first_limit_crossing
from .mujoco_plant import MujocoPlant
from .outputs import assemble
from .path_check import check_trajectory
from .problem import Problem
from .sampled import run_sampled

__all__ = ["PATH_CHECK_PERIOD", "run"]

PATH_CHECK_PERIOD = 0.05
"""Spacing [s] of the path check's points (the first bad time is refined to 1 ms)."""


def run(problem: Problem, *, check_path: bool = True) -> SimulationResult:
    """Simulate ``problem`` (continuous or sampled mode, by its options).

    With ``check_path`` the desired trajectory is first checked for
    reachability and, when the controller's law is undamped, singularities
    (:func:`check_trajectory`; with the damped inverse on a reference may pass
    through one). Raises :class:`SimulationError` when the solver fails, the
    state becomes non-finite, the undamped law meets a singularity mid-run
    (then a :class:`SingularRunError`, also a
    :class:`~impedance.errors.SingularConfigurationError`, naming the time) or
    a joint leaves its limits (checked at every sample,
    :mod:`impedance.sim.limits`); its ``result`` is the run up to the last
    good sample, marked incomplete. (To simulate a scenario by name or file,
    use :func:`impedance.simulate`.)
    """
    if not isinstance(problem, Problem):
        raise InvalidInputError(
            f"impedance.sim.run: expected a Problem, got {type(problem).__name__}; "
            "impedance.simulate also takes a scenario, its name or its file"
        )
    start = time.perf_counter()
    opts = problem.options
    if check_path:
        step = max(PATH_CHECK_PERIOD, opts.sample_period)
        check_times = np.arange(0.0, opts.horizon + 1e-12, step)
        if check_times[-1] < opts.horizon:  # the run ends between two check times
            check_times = np.append(check_times, opts.horizon)
        check_trajectory(
            problem.plant,
            problem.desired,
            check_times,
            problem.elbow,
            **problem.ik_options(),
            conditioning=not problem.controller.damping.enabled,
        )
    loop = ClosedLoop(problem)
    y0 = problem.initial_state()
    if opts.mode == "continuous":
        out = run_continuous(loop, y0)
    else:
        plant = MujocoPlant(loop) if opts.engine == "mujoco" else None
        out = run_sampled(loop, y0, plant)
    stopped = out.failure
    out = _within_limits(problem, _truncated(out, loop.force_failure))
    result = assemble(loop, out, start)
    cut = _first_saturation(problem, result) if opts.mode == "continuous" else None
    if cut is not None:  # on_saturation = "error": the run up to that sample
        out = out.until(cut[0] + 1, cut[1])
        result = assemble(loop, out, start)
    if out.failure is not None:
        t_fail = float(out.t[-1]) if len(out.t) else 0.0
        singular = loop.singular_at is not None and out.failure == stopped
        raise (SingularRunError if singular else SimulationError)(
            f"simulation of {problem.name!r} stopped after t = {t_fail:.6g} s: {out.failure}",
            t_fail=t_fail,
            result=result,
        )
    return result


def _first_saturation(problem: Problem, result: SimulationResult) -> tuple[int, str] | None:
    """With ``limits.on_saturation = "error"`` in continuous mode: the first sample
    whose command exceeds an effort limit, and the failure to stop with there
    (the sampled loop stops at the control instant itself)."""
    saturated = result.diagnostics.get("saturated")
    if problem.actuators.on_saturation != "error" or saturated is None:
        return None
    k = int(np.argmax(np.any(saturated > 0.0, axis=1)))
    tau = result.diagnostics["tau_commanded"][k]
    effort = problem.actuators.effort
    assert effort is not None
    return k, saturation_failure(problem.plant.joint_names, float(result.t[k]), tau, effort)


def _truncated(run: Integration, cause: str | None = None) -> Integration:
    """``run`` up to its last finite state, with a failure when any state is not
    finite (``cause``, if known: a non-finite contact force)."""
    failure = run.failure
    if failure is None and not np.all(np.isfinite(run.Y)):
        failure = cause or "the state became non-finite"
    if failure is None:
        return run
    good = np.all(np.isfinite(run.Y), axis=1)
    last = int(np.argmin(good)) if not good.all() else len(run.t)
    return run.until(last, failure)


def _within_limits(problem: Problem, run: Integration) -> Integration:
    """``run`` up to its last sample within the joint limits, with a failure
    naming the joint when a later one is outside them."""
    crossing = first_limit_crossing(problem.plant, run.t, run.Y[:, : problem.plant.nq])
    if crossing is None:
        return run
    k, failure = crossing
    return run.until(k, failure)
