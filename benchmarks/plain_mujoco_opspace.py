"""A MuJoCo operational-space controller on ``sims/panda_plane.toml``: the
peer the package's sampled mode is timed against (``bench_step.py``).

Written in the style of mjctrl's ``opspace.py`` (Kevin Zakka's MuJoCo
controllers), with nothing of the package in the loop: per 1 ms control
period one MuJoCo physics step split in two, and the controller between them::

    mj_step1                      positions, velocities, M, qfrc_bias at q, dq
    mj_jacBody                    the tool centre point's 6 x n Jacobian
    mj_solveM                     M⁻¹
    Λ = (J M⁻¹ Jᵀ)⁻¹              the task-space inertia
    u = a_d + D (v_d - v) + K (x_d - x)        a fixed task-space impedance
                                               (orientation: quaternion error)
    tau = Jᵀ Λ u + (I - Jᵀ J̄ᵀ) tau_0 + qfrc_bias - J_tᵀ f
    mj_step2                      the plant under tau + J_tᵀ f (qfrc_applied)

with ``tau_0`` a joint-space PD to the rest posture in the null space
(``J̄ = M⁻¹ Jᵀ Λ``, as ``opspace.py``), the measured contact force ``f``
cancelled as the package's law does, and the plant the scenario's: the
Panda of example-robot-data with the 1 kg payload at the tool centre point
(MuJoCo's model from the package's builder,
:func:`impedance.sim.mujoco_plant.mujoco_model`, whose bodies take the
plant's inertias, the payload's included), the bilateral spring of eq. (5) to the moving rest point
``f = K_e (r_e(t) - r)`` applied at the tip, the scenario's circle as the
reference (evaluated for the whole run at once, like the rest point), the
impedance of the scenario's ``[controller.impedance]`` (``K_m = 100``, ``D_m =
20`` per unit mass), its orientation (``K_R = 400``, ``D_R = 40``) and
posture (``K_p = 10``, ``K_d = 5``) gains. MuJoCo's Euler step (the
split ``mj_step1``/``mj_step2`` needs Euler or implicit integration) at the
control period: one physics step per control step.

It is a yardstick of cost, not of the package's law (no adaptation, no
``dJ dq`` drift term, as ``opspace.py``). :func:`plain_mujoco_opspace`
returns the tool centre point at the record instants.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin

from impedance.sim.mujoco_plant import mujoco_model
from impedance.sim.problem import Problem

GAINS = {"K": 100.0, "D": 20.0, "K_R": 400.0, "D_R": 40.0, "K_p": 10.0, "D_p": 5.0}
"""Task-space impedance per unit mass [1/s^2, 1/s], orientation [1/s^2, 1/s] and
null-space posture [N m/rad, N m s/rad]: ``sims/panda_plane.toml``'s."""


def opspace_model(problem: Problem, timestep: float) -> tuple[object, np.ndarray, int]:
    """MuJoCo's model of ``problem``'s plant (the payload included) at ``timestep``
    [s], Euler: ``(model, qpos index of the package's joints, tip body id)``."""
    built = mujoco_model(problem.plant, timestep=timestep, integrator="Euler")  # payload carried
    return built.model, built.qpos, built.tip


def plain_mujoco_opspace(
    problem: Problem, posture: np.ndarray, orientation: np.ndarray
) -> np.ndarray:
    """The tool centre point [m] at the record instants of ``problem`` (the
    Panda's plane, a pose task), from the operational-space loop on MuJoCo;
    ``posture`` [rad] the null space's rest posture, ``orientation`` the target
    rotation (3, 3), world axes."""
    options = problem.options
    T = options.control_period
    steps = round(options.horizon / T)
    stride = round(options.sample_period / T)
    model, index, tip = opspace_model(problem, T)
    data = mujoco.MjData(model)
    nv = model.nv
    if not np.array_equal(index, np.arange(nv)):
        raise ValueError("the peer assumes MuJoCo's joints in the package's order")
    times = np.arange(steps + 1) * T
    reference = problem.desired.evaluate(times)
    P, V, A = (np.asarray(a) for a in reference)
    rest = problem.contact.rest.evaluate(times).p
    K_e = np.asarray(problem.contact.stiffness)
    K, D, K_R, D_R = GAINS["K"], GAINS["D"], GAINS["K_R"], GAINS["D_R"]
    K_p, D_p = GAINS["K_p"], GAINS["D_p"]
    target = np.empty(4)
    mujoco.mju_mat2Quat(target, np.ascontiguousarray(orientation).ravel())
    jac = np.zeros((6, nv))
    M_inv = np.zeros((nv, nv))
    eye = np.eye(nv)
    quat, conjugate, error = np.empty(4), np.empty(4), np.empty(4)
    twist = np.empty(6)
    u = np.empty(6)
    y0 = problem.initial_state()
    data.qpos[:] = y0[:nv]
    data.qvel[:] = y0[nv : 2 * nv]
    tips = []
    for k in range(steps + 1):
        mujoco.mj_step1(model, data)
        r = data.xpos[tip]
        if k % stride == 0:
            tips.append(r.copy())
        if k == steps:
            break
        mujoco.mj_jacBody(model, data, jac[:3], jac[3:], tip)
        mujoco.mj_solveM(model, data, M_inv, eye)
        Lambda = np.linalg.inv(jac @ M_inv @ jac.T)
        dq = data.qvel
        v = jac @ dq
        mujoco.mju_mat2Quat(quat, data.xmat[tip])
        mujoco.mju_negQuat(conjugate, quat)
        mujoco.mju_mulQuat(error, target, conjugate)
        mujoco.mju_quat2Vel(twist[3:], error, 1.0)
        u[:3] = A[k] + D * (V[k] - v[:3]) + K * (P[k] - r)
        u[3:] = K_R * twist[3:] - D_R * v[3:]
        J_bar = M_inv @ jac.T @ Lambda
        tau_0 = K_p * (posture - data.qpos) - D_p * dq
        f = K_e @ (rest[k] - r)  # the spring, measured by an ideal sensor
        J_t = jac[:3]
        tau = jac.T @ (Lambda @ u) + (eye - jac.T @ J_bar.T) @ tau_0 + data.qfrc_bias - J_t.T @ f
        data.qfrc_applied[:] = tau + J_t.T @ f  # the plant: the held torque and the spring
        mujoco.mj_step2(model, data)
    return np.array(tips)


def check_model(problem: Problem) -> float:
    """The largest relative difference between MuJoCo's ``M`` (the payload
    added) and Pinocchio's of the plant at the initial posture."""
    model, _, _ = opspace_model(problem, problem.options.control_period)
    data = mujoco.MjData(model)
    q = problem.initial_state()[: model.nv]
    data.qpos[:] = q
    mujoco.mj_forward(model, data)
    M = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, M)
    reference = pin.crba(problem.plant.pin_model, problem.plant.pin_model.createData(), q)
    return float(np.abs(M - reference).max() / np.abs(reference).max())
