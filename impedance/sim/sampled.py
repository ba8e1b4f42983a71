"""Sampled mode: the controller runs every ``control_period`` seconds with a
zero-order hold on ``tau``; its state advances by a forward-Euler step (as a
digital implementation would), and the plant is integrated between samples.

Only this mode models an imperfect sensor (:mod:`impedance.environment.sensor`:
noise, bias, low-pass filter, measurement delay), advanced once per control
instant. With a unilateral contact each hold interval is integrated piecewise
between contact events (:func:`impedance.sim.events.integrate`), so a contact
shorter than one control period is located like any other.
"""

from __future__ import annotations

import functools

import numpy as np
from scipy.integrate import solve_ivp

from ..environment.sensor import Reading
from ..errors import ImpedanceError
from .closed_loop import ClosedLoop
from .events import integrate
from .integration import ContactTrace, Integration

__all__ = ["run_sampled"]


def run_sampled(loop: ClosedLoop, y0: np.ndarray) -> Integration:
    """The sampled-data loop. At each control instant ``t_k = k T`` the sensor
    (its state, :class:`~impedance.environment.sensor.SensorState`, advanced here) reads the
    plant, the controller computes ``tau``, held over ``[t_k, t_k + T]`` while
    the plant is integrated, and its state takes a forward-Euler step. Returns
    the states and the controller's readings at the record instants."""
    p = loop.p
    opts = p.options
    method = opts.solver()
    T = opts.control_period
    steps = round(opts.horizon / T)
    stride = round(opts.sample_period / T)
    n = loop.n
    x = y0.copy()
    records: list[np.ndarray] = []
    readings: list[Reading] = []
    nfev = 0
    failure = None
    sensor = p.sensor
    if sensor is not None:
        noise = sensor.noise(steps + 1)
        q0, dq0, _ = loop.split(y0)
        sensed = sensor.initial_state(q0, dq0, loop.contact(0.0, q0, dq0)[1])
    touching = bool(loop.unilateral and loop.gap(0.0, y0) < 0.0)
    touching0, states, switches = touching, [], []
    for k in range(steps + 1):
        t_k = k * T
        q, dq, xc = loop.split(x)
        try:
            _, f = loop.contact(t_k, q, dq)
        except ImpedanceError as exc:
            failure = f"at t = {t_k:.6g} s the contact model failed: {exc}"
            break
        if not np.all(np.isfinite(f)):
            failure = f"at t = {t_k:.6g} s {loop.force_problem(t_k, f)}"
            break
        if sensor is None:
            reading = Reading(q, dq, f)
        else:
            reading, sensed = sensor.step(sensed, T, q, dq, f, noise[k])
        try:
            out = p.controller.compute(t_k, *reading, p.desired.evaluate(t_k), xc)
        except ImpedanceError as exc:
            failure = f"at t = {t_k:.6g} s: {exc}"
            break
        if not (np.all(np.isfinite(out.tau)) and np.all(np.isfinite(out.dstate))):
            failure = f"the controller's output became non-finite at t = {t_k:.6g} s"
            break  # integrating a NaN torque would not return
        if k % stride == 0:
            records.append(x.copy())
            readings.append(reading)
            states.append(touching)
        if k == steps:
            break
        if loop.unilateral:
            hold = integrate(
                functools.partial(loop.plant_rhs, out.tau),
                loop.gap,
                t_k,
                x[: 2 * n],
                t_k + T,
                touching,
                method=method,
                rtol=opts.rtol,
                atol=opts.atol,
                first_step=T,
            )
            nfev += hold.nfev
            switches.extend(hold.switches)
            touching = hold.state
            if hold.failure is not None or not np.all(np.isfinite(hold.y_end)):
                failure = _hold_failure(loop, t_k, hold.failure or "non-finite state")
                break
            x = np.concatenate((hold.y_end, xc + T * out.dstate))
            continue
        sol = solve_ivp(
            loop.plant_rhs(out.tau),
            (t_k, t_k + T),
            x[: 2 * n],
            method=method,
            rtol=opts.rtol,
            atol=opts.atol,
            first_step=(t_k + T) - t_k,  # the hold: no initial-step search (still error-controlled)
        )
        nfev += sol.nfev
        if sol.status != 0 or not np.all(np.isfinite(sol.y[:, -1])):
            failure = _hold_failure(loop, t_k, str(sol.message))
            break
        x = np.concatenate((sol.y[:, -1], xc + T * out.dstate))
    t = np.arange(len(records)) * opts.sample_period
    stats = {
        "mode": "sampled",
        "method": method,
        "rtol": opts.rtol,
        "atol": opts.atol,
        "control_period": T,
        "nfev": int(nfev),
        "status": 0 if failure is None else -1,
        "solver_message": failure or "ok",
    }
    trace = None
    if loop.unilateral:
        stats["contact_events"] = len(switches)
        events = np.array([(ts, float(state)) for ts, state in switches]).reshape(-1, 2)
        trace = ContactTrace(np.array(states, dtype=bool), events, touching0)
    Y = np.array(records).reshape(-1, len(y0))
    m = p.plant.task_dim
    measured = Reading(
        *(
            np.array([getattr(reading, name) for reading in readings]).reshape(-1, size)
            for name, size in (("q", n), ("dq", n), ("f", m))
        )
    )
    return Integration(t, Y, measured, stats, failure, trace)


def _hold_failure(loop: ClosedLoop, t_k: float, message: str) -> str:
    """Why the plant's integration over the hold from ``t_k`` [s] failed."""
    if loop.force_failure is not None:
        return loop.force_failure
    return f"the solver failed at t = {t_k:.6g} s: {message}"
