"""Sampled mode: the controller runs every ``control_period`` seconds with a
zero-order hold on ``tau``; its state advances by a forward-Euler step (as a
digital implementation would), and the plant is integrated between samples.

Only this mode models an imperfect sensor (:mod:`impedance.environment.sensor`:
noise, bias, low-pass filter, measurement delay), advanced once per control
instant.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from ..environment.sensor import Reading
from ..errors import ImpedanceError
from .closed_loop import ClosedLoop
from .integration import Integration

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
        sensed = sensor.initial_state(q0, dq0, loop.contact(0.0, q0)[1])
    for k in range(steps + 1):
        t_k = k * T
        q, dq, xc = loop.split(x)
        _, f = loop.contact(t_k, q)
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
        if k == steps:
            break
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
            failure = f"the solver failed at t = {t_k:.6g} s: {sol.message}"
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
    Y = np.array(records).reshape(-1, len(y0))
    m = p.plant.task_dim
    measured = Reading(
        *(
            np.array([getattr(reading, name) for reading in readings]).reshape(-1, size)
            for name, size in (("q", n), ("dq", n), ("f", m))
        )
    )
    return Integration(t, Y, measured, stats, failure)
