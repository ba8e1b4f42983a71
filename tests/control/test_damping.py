"""The damped inverse near singularities (impedance.control.operational,
SingularityDamping, and its use by every controller).

* the schedule: zero at and above the threshold, continuous there, the maximum
  at a singularity, monotone in between;
* exact away from singularities: with the smallest singular value above the
  threshold the damped controller's torque is the undamped one, bit for bit
  (damping 0 takes the same arithmetic);
* bounded through a singularity: the UR5 driven through its wrist singularity
  (wrist_2 = 0: the axes of wrist_1 and wrist_3 align; the middle sample is
  exactly singular, smallest singular value 6e-17) at up to 0.5 rad/s per
  joint, the tool 5 mm and 0.01 rad behind its target: the damped torque stays
  within the documented bound (**) of impedance.control.operational at every
  sample, and under 100 N m over the whole pass (measured: 63 N m, no more
  than away from the singularity), where the undamped law's blows up (over
  1e4 N m, or refused, at the singular sample).
"""

from __future__ import annotations

import itertools

import numpy as np
import pinocchio as pin
import pytest

from impedance.control.baselines.classical import ClassicalImpedanceController
from impedance.control.operational import SingularityDamping, torque_bound
from impedance.control.orientation import OrientationImpedance
from impedance.control.posture import PostureTask
from impedance.errors import GainsError, SingularConfigurationError
from impedance.model.trajectory import TrajectoryPoint
from tests.support.arm_cases import UR5_HOME, mass_matrix, panda, random_state, ur5

DAMPING = SingularityDamping(threshold=0.05, max_damping=0.1)
PASS_BOUND = 100.0
"""[N m]: the largest damped torque norm allowed over the pass (63 N m measured)."""


def test_schedule():
    d = DAMPING
    assert d.enabled
    assert not SingularityDamping().enabled
    for sigma in (0.05, 0.0500001, 1.0):
        assert d.at(sigma) == 0.0
    assert d.at(0.0) == pytest.approx(0.1)
    assert d.at(0.025) == pytest.approx(0.1 * (1.0 - 0.5**2))  # λ²_max (1 - (σ/ε)²)
    assert d.at(0.05 * (1 - 1e-9)) == pytest.approx(0.0, abs=1e-9)  # continuous at ε
    sigmas = np.linspace(0.0, 0.05, 50)
    values = [d.at(s) for s in sigmas]
    assert all(a >= b for a, b in itertools.pairwise(values))  # monotone
    assert SingularityDamping().at(0.0) == 0.0
    assert d.as_dict() == {"threshold": 0.05, "max_damping": 0.1}


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"threshold": 0.05}, "both be positive"),
        ({"max_damping": 0.1}, "both be positive"),
        ({"threshold": -1.0, "max_damping": 0.1}, "threshold"),
        ({"threshold": 0.05, "max_damping": np.inf}, "max_damping"),
    ],
)
def test_bad_schedules(kwargs, match):
    with pytest.raises(GainsError, match=match):
        SingularityDamping(**kwargs)


def _classical(model, damping=None, target=None):
    """Classical impedance (eq. 4) on ``model``, the orientation held at ``target``
    (default: the reference posture's; the UR5's home)."""
    rest = UR5_HOME if model.nq == 6 else model.reference_posture
    kwargs = {"posture": PostureTask.create(model, rest=rest)}
    if model.task.is_pose:
        R = model.frame_rotation(rest) if target is None else target
        kwargs["orientation"] = OrientationImpedance(R, 400.0, 40.0)
    return ClassicalImpedanceController(
        model, 1.0, 20.0, 100.0, f_d=np.zeros(model.task_dim), damping=damping, **kwargs
    )


@pytest.mark.parametrize(
    "robot",
    [lambda: ur5("pose"), lambda: panda("pose"), lambda: panda("position")],
    ids=["ur5-pose", "panda-pose", "panda-position"],
)
def test_exact_away_from_singularities(robot, rng):
    model = robot()
    damped, exact = _classical(model, DAMPING), _classical(model)
    for _ in range(6):
        q, dq = random_state(rng, model)
        assert np.linalg.svd(model.jacobian(q), compute_uv=False)[-1] > DAMPING.threshold
        ref = TrajectoryPoint(*(rng.normal(scale=s, size=model.task_dim) for s in (0.5, 0.1, 0.1)))
        f = rng.normal(size=model.task_dim)
        a = damped.compute(0.0, q, dq, f, ref, np.zeros(0))
        b = exact.compute(0.0, q, dq, f, ref, np.zeros(0))
        np.testing.assert_array_equal(a.tau, b.tau)
    kin = damped.kinematics_batch(np.array([q]), np.array([dq]))
    assert damped.task_diagnostics(kin)["damping"].tolist() == [0.0]


def _wrist_pass(samples: int = 201):
    """The UR5 from wrist_2 = -0.5 to +0.5 rad (singular at 0) at 0.5 rad/s on every
    joint, the other joints moving with it, the sample nearest the singularity in
    the middle."""
    s = np.linspace(-1.0, 1.0, samples)
    direction = np.array([0.3, -0.2, 0.25, 0.2, 0.5, 0.4])
    q = UR5_HOME + s[:, None] * direction
    q[:, 4] = 0.5 * s  # wrist_2 through 0
    dq = np.broadcast_to(direction / np.abs(direction).max() * 0.5, q.shape)
    return q, dq


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_bounded_torque_through_the_wrist_singularity():
    model = ur5("pose")
    q_path, dq_path = _wrist_pass()
    f = np.array([0.0, 0.0, 15.0])
    norms, smallest, undamped = [], [], []
    for q, dq in zip(q_path, dq_path, strict=True):
        r, dr, J, drift, R = model.kinematics(q, dq)
        # the tool 5 mm and 0.01 rad behind a target moving with it
        ref = TrajectoryPoint(r + np.array([0.005, 0.0, 0.0]), dr, np.zeros(3))
        target = pin.exp3(np.array([0.01, 0.0, 0.0])) @ R
        damped, exact = _classical(model, DAMPING, target), _classical(model, None, target)
        sigma = np.linalg.svd(J, compute_uv=False)[-1]
        out = damped.compute(0.0, q, dq, f, ref, np.zeros(0))
        lam2 = DAMPING.at(sigma)
        if lam2 > 0.0:
            u_omega, _ = damped.orientation.acceleration(R, J[3:] @ dq)
            u0 = np.concatenate([out.law.u0, u_omega])
            h = model.nonlinear_effects(q, dq)
            bound = torque_bound(mass_matrix(model, q), J, drift, u0, h, f, None, lam2)
            assert np.linalg.norm(out.tau) <= bound
        norms.append(np.linalg.norm(out.tau))
        smallest.append(sigma)
        try:
            undamped.append(np.linalg.norm(exact.compute(0.0, q, dq, f, ref, np.zeros(0)).tau))
        except SingularConfigurationError:
            undamped.append(np.inf)
    middle = int(np.argmin(smallest))
    assert smallest[middle] < 1e-3  # the pass goes (nearly) through the singularity
    assert max(norms) < PASS_BOUND, max(norms)
    assert undamped[middle] > 1e4, undamped[middle]
    # away from the band both laws agree (the damping is zero there)
    far = np.array(smallest) > DAMPING.threshold
    np.testing.assert_allclose(np.array(norms)[far], np.array(undamped)[far], rtol=1e-9)
