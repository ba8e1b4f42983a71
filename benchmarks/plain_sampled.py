"""The sampled paper run as one hand-inlined loop: the floor of a 1 kHz loop in
Python over Pinocchio's calls.

Written for the benchmark (``bench_step.py``) as the yardstick of the sampled
mode's speed: the package's compiled adaptive law
(:func:`~impedance.control.adaptive.kernel.law_kernel`) and the scenario's
contact and reference, everything else inlined, with nothing the package adds
around it: no input or conditioning check, no finiteness check, no named
results (:class:`~impedance.control.step.Command`, the law's output views),
no contact guard, no stiffness estimate, no records of what the controller
measured, the reference evaluated for the whole run at once. The control law
is the paper's torque map (RNEA at ``J⁻¹ (u_0 - dJ dq)``, minus ``Jᵀ f``), the
controller state takes a forward-Euler step, and the plant a Heun step per
hold whose last stage is the next instant's kinematics: the arithmetic of
``simulation.hold = "heun"``, so the two runs agree to rounding (checked by
the benchmark). It works for the paper's arm (a planar task on a square J).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from scipy.linalg.lapack import dgesv

from impedance.control.adaptive.kernel import law_kernel
from impedance.control.adaptive.layout import output_layout
from impedance.sim.problem import Problem

LWA = pin.LOCAL_WORLD_ALIGNED


def plain_sampled(problem: Problem) -> np.ndarray:
    """The tip positions [m] at the record instants of ``problem`` (the paper
    scenario in sampled mode), from the hand-inlined loop."""
    robot, options = problem.plant, problem.options
    model = robot.pin_model
    data = model.createData()
    frame = model.getFrameId(robot.frame)
    rows = list(robot.task.translation_rows)
    n, m = robot.nq, robot.task_dim
    mats, c_hat0 = problem.controller.gains.law_parameters
    o_dx, o_end = output_layout(m)[7:]
    size = o_end
    force, zero = problem.contact.force, np.zeros(n)
    T = options.control_period
    steps = round(options.horizon / T)
    stride = round(options.sample_period / T)
    reference = problem.desired.evaluate(np.arange(steps + 1) * T)
    P, V, A = reference.p, reference.v, reference.a

    def kinematics(q, dq):
        pin.forwardKinematics(model, data, q, dq, zero)
        placement = pin.updateFramePlacement(model, data, frame)
        drift = pin.getFrameClassicalAcceleration(model, data, frame, LWA).linear[rows]
        J = pin.computeFrameJacobian(model, data, q, frame, LWA)[rows]
        return placement.translation[rows], J @ dq, J, drift

    y0 = problem.initial_state()
    y, x = y0[: 2 * n].copy(), y0[2 * n :].copy()
    q, dq = y[:n], y[n:]
    r, dr, J, drift = kinematics(q, dq)
    f = force(0.0, r, dr)
    tips = []
    for k in range(steps + 1):
        t = k * T
        if k % stride == 0:
            tips.append(r)
        if k == steps:
            break
        out = np.empty(size)  # the law (8), (21)-(23): u_0 and the state's rate
        law_kernel(mats, c_hat0, P[k], V[k], A[k], r, dr, x, out)
        tau = pin.rnea(model, data, q, dq, dgesv(J, out[:m] - drift)[2]) - J.T @ f
        x = x + T * out[o_dx:o_end]
        a1 = pin.aba(model, data, q, dq, tau + J.T @ f).copy()  # Heun: k1, predictor, k2
        q2, dq2 = q + T * dq, dq + T * a1
        J2 = pin.computeFrameJacobian(model, data, q2, frame, LWA)[rows]
        f2 = force(t + T, data.oMf[frame].translation[rows], J2 @ dq2)
        a2 = pin.aba(model, data, q2, dq2, tau + J2.T @ f2)
        q, dq = q + (0.5 * T) * (dq + dq2), dq + (0.5 * T) * (a1 + a2)
        r, dr, J, drift = kinematics(q, dq)  # the next instant's, as the hold's last stage
        f = force(t + T, r, dr)
    return np.array(tips)
