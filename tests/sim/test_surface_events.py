"""Contact events on a curved surface: the Panda with its controller off falls
onto a sphere; the first touch agrees with a bisection reference to 1e-6 s,
and on a lossless sphere the energy is kept through the bounces to the
integrator's tolerance (the events are located on the signed distance to
coal geometry as on the plane)."""

from __future__ import annotations

import numpy as np
import pytest

from impedance import RobotModel
from impedance.environment import KelvinVoigt
from impedance.environment.geometry import Placement, Sphere, SurfaceGeometry
from impedance.environment.surface_contact import UnilateralSurface
from impedance.model.trajectory import CosineTrajectory
from impedance.sim.closed_loop import ClosedLoop
from impedance.sim.driver import run
from impedance.sim.options import SimulationOptions
from impedance.sim.problem import Problem
from tests.sim.test_events import bisected_crossings
from tests.support.contact_cases import Passive

RADIUS = 0.15  # [m]
TOOL = 0.01  # [m] the tool ball's radius
DROP = 0.03  # [m] from the tool's lowest point to the sphere's top at release


def _panda() -> RobotModel:
    return RobotModel.from_example_robot_data(
        "panda",
        "panda_hand_tcp",
        ["x", "y", "z"],
        locked_joints=["panda_finger_joint1", "panda_finger_joint2"],
    )


def falling_panda(law, **options) -> Problem:
    """The passive Panda released at rest at its reference posture, over a sphere
    whose top is DROP below the tool ball, 2 cm off its centre line (so it
    slides off the curved side, not straight down)."""
    arm = _panda()
    q0 = arm.reference_posture
    r0 = arm.forward_kinematics(q0)
    centre = r0 - np.array([0.02, 0.0, TOOL + DROP + RADIUS])
    surface = UnilateralSurface(SurfaceGeometry(Sphere(RADIUS), Placement(centre), TOOL), law)
    still = CosineTrajectory(offset=r0, amplitude=np.zeros(3))
    settings = {"horizon": 0.2, "sample_period": 1e-3, **options}
    return Problem(
        plant=arm,
        controller=Passive(arm),
        desired=still,
        contact=surface,
        f_d=np.zeros(3),
        options=SimulationOptions(**settings),
        scenario={"name": "falling panda"},
    )


@pytest.mark.numerics  # against the DOP853 reference
def test_first_touch_on_a_sphere_to_a_microsecond():
    """The tool falls 3 cm onto the sphere (~0.08 s); the event's time agrees
    with a DOP853 run bisected on the signed distance to 1e-6 s."""
    problem = falling_panda(KelvinVoigt(5e3), horizon=0.12)
    result = run(problem, check_path=False)
    loop = ClosedLoop(problem)
    start = bisected_crossings(loop.rhs, loop.gap, problem.initial_state(), 0.12)[0]
    assert 0.05 < start < 0.11
    assert result.contact_intervals[0, 0] == pytest.approx(start, abs=1e-6)
    assert not result.contact_state[result.t < start].any()


@pytest.mark.numerics
def test_energy_of_a_lossless_bounce_on_a_sphere_is_kept():
    """Controller off, a lossless 5e3 N/m sphere, no friction: kinetic plus
    gravity plus the spring's K δ²/2 (δ the ball's penetration into the
    sphere) stays constant through the contact to the integrator's tolerance
    (bound: 100 rtol of the largest kinetic energy, as on the plane; measured
    8e-11 of it at rtol 1e-10). One contact, 0.078 to 0.137 s: the free fall
    after it would take joint 4 past its limit at 0.21 s."""
    rtol = 1e-10
    problem = falling_panda(KelvinVoigt(5e3), horizon=0.2, rtol=rtol, atol=1e-12)
    result = run(problem, check_path=False)
    plant, contact = problem.plant, problem.contact
    kinetic = np.array(
        [plant.kinetic_energy(q, dq) for q, dq in zip(result.q, result.dq, strict=True)]
    )
    gravity = np.array([plant.potential_energy(q) for q in result.q])
    spring = 0.5 * contact.law.stiffness * contact.penetration(result.t, result.r) ** 2
    energy = kinetic + gravity + spring
    assert len(result.contact_intervals) >= 1
    assert spring.max() > 0.05 * kinetic.max()  # the sphere stores energy (measured 0.11)
    assert np.ptp(energy) <= 100 * rtol * kinetic.max()
