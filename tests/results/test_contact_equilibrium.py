"""The contact force on the desired motion (impedance.results.contact_equilibrium):
the surface's own force at (r_d, ṙ_d), and where a long adaptive run at rest
in contact ends."""

from __future__ import annotations

import numpy as np
import pytest

from impedance import load_scenario, simulate
from impedance.environment.friction import RegularisedCoulomb
from impedance.environment.geometry import Placement, SurfaceGeometry, make_shape
from impedance.environment.normal_law import HuntCrossley, KelvinVoigt
from impedance.environment.plane import UnilateralPlane
from impedance.environment.surface_contact import UnilateralSurface
from impedance.model.trajectory import CosineTrajectory
from impedance.results.contact_equilibrium import equilibrium_contact_frame
from tests.support.tolerance import evaluated, integrated

REST = {
    "desired.times": [0.5, 2.0],
    "desired.points": [[0.45, -0.1, 0.30], [0.45, -0.1, 0.23]],  # 2 cm into the table
    "simulation.horizon": 25.0,
}
"""panda_approach_press_slide's press, held: the tool at rest 2 cm into the
5000 N/m table from 2 s on, with the 1 kg payload the controller does not know."""


def _motion(seed: int, n: int = 40):
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 2.0, n)
    r = np.column_stack([0.4 + 0.1 * np.sin(t), 0.05 * t, 0.25 + 0.01 * np.cos(3 * t)])
    dr = rng.normal(scale=0.05, size=(n, 3))
    return t, r, dr


@pytest.mark.numerics  # two arithmetics of the same force
@pytest.mark.parametrize(
    "law",
    [KelvinVoigt(5000.0, 50.0), HuntCrossley(2e5, 1.5, 0.3)],
    ids=["kelvin_voigt", "hunt_crossley"],
)
def test_on_a_plane_it_is_the_planes_own_force(law):
    """Rebuilt from the result's record, with damping and friction, in and out
    of the material."""
    rest = CosineTrajectory(offset=[0.0, 0.0, 0.25], amplitude=[0.0, 0.0, 0.0], omega=0.0)
    plane = UnilateralPlane(rest, [0.0, 0.0, 1.0], law, RegularisedCoulomb(mu=0.3, speed=0.005))
    t, r, dr = _motion(1)
    r_e = plane.rest_position(t)
    frame = equilibrium_contact_frame(t, r, dr, r_e, plane.as_dict())
    force = plane.force(t, r, dr)
    assert np.any(frame.f_n > 0.0)  # in the material
    assert np.any(frame.f_n == 0.0)  # and out of it
    tol = evaluated(float(np.max(np.abs(force))))
    np.testing.assert_allclose(frame.f_n[:, None] * frame.normal + frame.f_t, force, atol=tol)
    np.testing.assert_allclose(frame.penetration, plane.penetration(t, r), atol=1e-15)
    assert np.max(frame.f_t) > 1.0  # friction is in it


@pytest.mark.numerics  # two arithmetics of the same force
def test_on_a_sphere_it_is_the_surfaces_own_force():
    geometry = SurfaceGeometry(
        make_shape("sphere", radius=0.15), Placement([0.45, 0.0, 0.1], np.eye(3)), 0.01
    )
    sphere = UnilateralSurface(
        geometry, KelvinVoigt(5000.0, 50.0), RegularisedCoulomb(mu=0.3, speed=0.005)
    )
    t, r, dr = _motion(2)
    frame = equilibrium_contact_frame(t, r, dr, sphere.rest_position(t), sphere.as_dict())
    force = sphere.force(t, r, dr)
    assert np.any(frame.f_n > 0.0)
    assert np.any(frame.f_n == 0.0)
    tol = evaluated(float(np.max(np.abs(force))))
    np.testing.assert_allclose(frame.f_n[:, None] * frame.normal + frame.f_t, force, atol=tol)


def test_no_surface_no_equilibrium():
    t, r, dr = _motion(3)
    assert equilibrium_contact_frame(t, r, dr, r, {"kind": "linear_spring"}) is None
    unknown = {"kind": "plane", "normal": [0, 0, 1], "law": {"kind": "other"}}
    assert equilibrium_contact_frame(t, r, dr, r, unknown) is None


@pytest.mark.slow  # a 25 s Panda run (about 2 s)
@pytest.mark.numerics  # an integrated run against a closed form
def test_a_long_adaptive_run_at_rest_ends_at_the_equilibrium():
    """At rest the equilibrium is K_e δ_d along n, 5000 N/m x 2 cm = 100 N, no
    friction; the adaptive law reaches it (e -> 0, ĉ learning the payload's
    weight) with a time constant of ~1.5 s: 2.3 N off at 4 s, within the
    integrator's accuracy on the tip (times K_e) at 25 s."""
    scenario = load_scenario("panda_approach_press_slide").with_overrides(REST)
    result = simulate(scenario)
    frame, limit = result.contact_frame(), result.equilibrium_contact_frame()
    end = len(result.t) - 1
    assert limit.f_n[end] == pytest.approx(5000.0 * 0.02, rel=1e-12)  # the closed form
    assert limit.f_t_norm[end] == 0.0
    rtol, atol = scenario["simulation.rtol"], scenario["simulation.atol"]
    tol = 5000.0 * integrated(result.r[end], rtol, atol)  # K_e times the tip's accuracy
    assert abs(frame.f_n[end] - limit.f_n[end]) <= tol, (frame.f_n[end], tol)
    assert frame.f_t_norm[end] <= tol  # friction at rest: the tip has stopped
    # the test can fail: before the law has converged the force is off by far more
    early = result.sample(4.0)
    assert abs(frame.f_n[early] - limit.f_n[early]) > 100 * tol
