"""A plain NumPy + Pinocchio simulation of ``sims/panda_plane.toml`` (no package code).

Written for the benchmark as the yardstick a reader would write by hand: the
Panda from example-robot-data with its fingers locked, a 1 kg point mass on
the plant's tool, Khatib's operational-space terms from explicit inverses
(``Λ = inv(J M⁻¹ Jᵀ)``, ``J̄ = M⁻¹ Jᵀ Λ``, ``N = I - J̄ J``), the paper's
adaptive law (8), (21)-(23) on the translation rows, a fixed orientation
impedance on ``log3(R_d Rᵀ)``, a joint-space posture PD with ``C q̇ + G``
compensation in the null space, the bilateral spring (5), all in one
right-hand side integrated by ``scipy.integrate.solve_ivp``; outputs
computed sample by sample afterwards. Every constant is copied from the
scenario file. It doubles as an independent end-to-end check of the package's
redundant-arm path (``tests/test_arms_end_to_end.py``).
"""

from __future__ import annotations

from dataclasses import dataclass

import example_robot_data
import numpy as np
import pinocchio as pin
from scipy.integrate import solve_ivp

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
FRAME = "panda_hand_tcp"
TILT = np.radians(15.0)
NORMAL = np.array([0.0, -np.sin(TILT), np.cos(TILT)])
CENTRE = np.array([0.45, 0.0, 0.30])  # [m]
RADIUS = 0.05  # [m]
OMEGA = np.pi / 2  # [rad/s]
DEPTH = 0.005  # [m]
K_E = 3000.0 * np.outer(NORMAL, NORMAL) + 1.0 * (np.eye(3) - np.outer(NORMAL, NORMAL))
PAYLOAD = 1.0  # [kg]
# adaptive law, per axis (3 x 3 scalar matrices)
QA = QB = QC = 50.0
A_M, B_M = 20.0, 100.0
P1, P2 = 5.0, 2.75
A0, B0 = 20.0, 100.0
# orientation impedance, posture task
R_D = pin.rpy.rpyToMatrix(np.array([-2.8797932657906435, 0.0, 0.0]))
K_R, D_R = 400.0, 40.0
REST = np.array([0.0, -0.785398, 0.0, -2.35619, 0.0, 1.5707, 0.785398])
K_P, K_D = 10.0, 5.0
THRESHOLD = 0.05  # [m/rad]: damping starts below this smallest singular value of J


def models() -> tuple[pin.Model, pin.Model]:
    """The controller's Panda (fingers locked at the SRDF default) and the plant's
    (the same, with the payload at the tool centre point)."""
    robot = example_robot_data.load("panda")
    fingers = [robot.model.getJointId(f"panda_finger_joint{i}") for i in (1, 2)]
    model = pin.buildReducedModel(robot.model, fingers, robot.q0)
    model.gravity = pin.Motion(np.array([0.0, 0.0, -9.81]), np.zeros(3))
    plant = pin.Model(model)
    frame = plant.frames[plant.getFrameId(FRAME)]
    point = pin.Inertia(PAYLOAD, frame.placement.translation.copy(), np.zeros((3, 3)))
    plant.inertias[frame.parentJoint] = plant.inertias[frame.parentJoint] + point
    return model, plant


def desired(t):
    """r_d, dr_d, ddr_d: the circle c + R (cos wt x + sin wt v) on the tilted plane."""
    u, v = np.array([1.0, 0.0, 0.0]), np.array([0.0, np.cos(TILT), np.sin(TILT)])
    c, s = np.cos(OMEGA * t), np.sin(OMEGA * t)
    p = CENTRE + RADIUS * (c * u + s * v)
    dp = RADIUS * OMEGA * (-s * u + c * v)
    ddp = -(OMEGA**2) * RADIUS * (c * u + s * v)
    return p, dp, ddp


class Closed:
    """The closed loop: controller on the nominal model, plant with the payload."""

    def __init__(self) -> None:
        self.model, self.plant = models()
        self.data, self.plant_data = self.model.createData(), self.plant.createData()
        self.fid = self.model.getFrameId(FRAME)
        self.n = self.model.nv

    def kinematics(self, q, dq):
        model, data, fid = self.model, self.data, self.fid
        pin.forwardKinematics(model, data, q, dq, np.zeros(self.n))
        pin.updateFramePlacements(model, data)
        drift = pin.getFrameClassicalAcceleration(model, data, fid, LWA).vector
        J = pin.computeFrameJacobian(model, data, q, fid, LWA)
        oMf = data.oMf[fid]
        return oMf.translation.copy(), oMf.rotation.copy(), J, drift

    def control(self, t, q, dq, xc):
        """Joint torque, the contact force, the law's quantities and dx_c."""
        r, R, J, drift = self.kinematics(q, dq)
        dr, omega = J[:3] @ dq, J[3:] @ dq
        p, v, a = desired(t)
        f = K_E @ (p + DEPTH * NORMAL - r)
        e, de = p - r, v - dr
        e_m, de_m, iw = xc[0:3], xc[3:6], xc[6:9]
        iwde, iwe = xc[9:18].reshape(3, 3), xc[18:27].reshape(3, 3)
        varpi = P1 * (e - e_m) + P2 * (de - de_m)
        c_hat = -QC * (iw + varpi)
        A_hat = A0 * np.eye(3) + QA * (iwde + np.outer(varpi, de))
        B_hat = B0 * np.eye(3) + QB * (iwe + np.outer(varpi, e))
        u_trans = a + A_hat @ de + B_hat @ e - c_hat
        u_rot = K_R * pin.log3(R_D @ R.T) - D_R * omega
        u0 = np.concatenate([u_trans, u_rot])
        sigma = np.linalg.svd(J, compute_uv=False)
        assert sigma[-1] >= THRESHOLD, "the plain loop has no damped inverse"
        M = pin.crba(self.model, self.data, q)
        Minv = np.linalg.inv(M)
        h = pin.nonLinearEffects(self.model, self.data, q, dq)
        Lambda = np.linalg.inv(J @ Minv @ J.T)
        J_bar = Minv @ J.T @ Lambda
        N = np.eye(self.n) - J_bar @ J
        mu_p = Lambda @ (J @ Minv @ h - drift)  # mu + p
        tau0 = K_P * (REST - q) - K_D * dq + h
        wrench = np.concatenate([f, np.zeros(3)])
        tau = J.T @ (Lambda @ u0 + mu_p - wrench) + N.T @ tau0
        dxc = np.concatenate(
            [
                de_m,
                -A_M * de_m - B_M * e_m,
                varpi,
                np.outer(varpi, de).ravel(),
                np.outer(varpi, e).ravel(),
            ]
        )
        return tau, f, J, r, e, c_hat, dxc

    def rhs(self, t, y):
        n = self.n
        q, dq, xc = y[:n], y[n : 2 * n], y[2 * n :]
        tau, f, J, *_, dxc = self.control(t, q, dq, xc)
        ddq = pin.aba(self.plant, self.plant_data, q, dq, tau + J[:3].T @ f)
        return np.concatenate([dq, ddq, dxc])

    def initial_state(self) -> np.ndarray:
        """The arm at rest at r_d(0), R_d, its null space at rest: Newton steps with the
        joint-space null-space pull toward REST (pinv, (I - J⁺J)(REST - q) = 0)."""
        p0, v0, _ = desired(0.0)
        q = REST.copy()
        for _ in range(500):
            r, R, J, _ = self.kinematics(q, np.zeros(self.n))
            err = np.concatenate([p0 - r, pin.log3(R_D @ R.T)])
            J_pinv = np.linalg.pinv(J)
            null = (np.eye(self.n) - J_pinv @ J) @ (REST - q)
            if np.linalg.norm(err) < 1e-12 and np.linalg.norm(null) < 1e-9:
                break
            q = q + np.clip(J_pinv @ err + null, -0.5, 0.5)
        xc0 = np.concatenate([np.zeros(3), v0, np.zeros(21)])  # e_m(0) = e(0) = 0
        return np.concatenate([q, np.zeros(self.n), xc0])


@dataclass(frozen=True)
class PlainRun:
    t: np.ndarray
    q: np.ndarray
    tau: np.ndarray
    r: np.ndarray
    f: np.ndarray
    e: np.ndarray
    c_hat: np.ndarray
    nfev: int


def run(horizon=12.0, dt=5e-3, rtol=5e-8, atol=1e-10, method="LSODA") -> PlainRun:
    """Integrate, then compute the outputs sample by sample."""
    loop = Closed()
    grid = np.linspace(0.0, horizon, round(horizon / dt) + 1)
    y0 = loop.initial_state()
    sol = solve_ivp(loop.rhs, (0.0, horizon), y0, method, grid, rtol=rtol, atol=atol)
    Y = sol.y.T
    Y[0] = y0
    n = loop.n
    outputs = [
        loop.control(t, y[:n], y[n : 2 * n], y[2 * n :]) for t, y in zip(grid, Y, strict=True)
    ]
    tau, f, _, r, e, c_hat, _ = (np.array(column) for column in zip(*outputs, strict=True))
    return PlainRun(grid, Y[:, :n], tau, r, f, e, c_hat, int(sol.nfev))
