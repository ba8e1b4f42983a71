"""The unilateral contact on coal geometry: on a half-space it is the plane
(force, gap, penetration to round-off, both normal laws, with friction, both
smooth branches); on a sphere the force is along the normal at the contact
point and friction lies in its tangent plane; bad input named."""

from __future__ import annotations

import numpy as np
import pytest

from impedance.environment import HuntCrossley, KelvinVoigt, RegularisedCoulomb, UnilateralPlane
from impedance.environment.geometry import HalfSpace, Placement, Sphere, SurfaceGeometry
from impedance.environment.surface_contact import UnilateralSurface
from impedance.errors import InvalidInputError
from tests.support.tolerance import evaluated

RNG = np.random.default_rng(11)
POINT = np.array([0.4, -0.1, 0.25])
NORMAL = np.array([0.2, -0.3, 1.0]) / np.linalg.norm([0.2, -0.3, 1.0])
SLOPE = 6e4
"""[N/m] A bound on ∂f_n/∂δ of the two laws below within 2 cm of penetration."""
LAWS = {
    "kelvin-voigt": KelvinVoigt(stiffness=5e4, damping=30.0),
    "hunt-crossley": HuntCrossley(stiffness=2e5, exponent=1.5, damping=0.4),
}


@pytest.mark.parametrize("law", LAWS.values(), ids=LAWS.keys())
@pytest.mark.parametrize("friction", [None, RegularisedCoulomb(mu=0.4, speed=1e-3)])
def test_a_half_space_is_todays_plane(law, friction):
    """Random tip states within 2 cm of the plane, moving at up to 0.3 m/s: the
    same force, gap and penetration as UnilateralPlane, in every contact state.
    The two compute δ from coordinates ~L = 1 m by different arithmetic (a
    projection on n; a rotation into the shape's frame), each to a few eps·L;
    the law turns that into force through its slope ∂f_n/∂δ (≤ K_e for
    Kelvin–Voigt, 1.5 K_e √δ (1 + D δ̇) ≤ 5e4 N/m for this Hunt–Crossley up to
    2 cm): the tolerance is `evaluated` of |f| plus that slope times L."""
    plane = UnilateralPlane(rest=POINT, normal=NORMAL, law=law, friction=friction)
    surface = UnilateralSurface(
        SurfaceGeometry(HalfSpace(), Placement.from_axis(POINT, NORMAL)), law, friction
    )
    for _ in range(200):
        r = POINT + RNG.uniform(-0.3, 0.3, 3)
        r += (RNG.uniform(-0.02, 0.02) - NORMAL @ (r - POINT)) * NORMAL  # within 2 cm
        dr = RNG.uniform(-0.3, 0.3, 3)
        for touching in (None, True, False):
            expected = plane.force(0.0, r, dr, touching)
            scale = float(np.max(np.abs(expected))) + SLOPE * 1.0
            np.testing.assert_allclose(
                surface.force(0.0, r, dr, touching),
                expected,
                rtol=0,
                atol=evaluated(scale, operations=20),
            )
        assert surface.gap(0.0, r, dr) == pytest.approx(plane.gap(0.0, r, dr), abs=1e-12)
        assert surface.penetration(0.0, r) == pytest.approx(
            float(plane.penetration(0.0, r)), abs=1e-15
        )


def test_batches_are_the_samples():
    surface = UnilateralSurface(
        SurfaceGeometry(Sphere(0.15), Placement([0.5, 0.0, 0.3]), tool_radius=0.01),
        LAWS["kelvin-voigt"],
        RegularisedCoulomb(mu=0.3),
    )
    r = np.array([0.5, 0.0, 0.3]) + 0.159 * np.array([[0.0, 0.0, 1.0], [0.6, 0.0, 0.8]])
    dr = np.array([[0.1, 0.0, -0.05], [0.0, 0.2, 0.0]])
    batch = surface.force(np.zeros(2), r, dr)
    for i in range(2):
        np.testing.assert_array_equal(batch[i], surface.force(0.0, r[i], dr[i]))
    np.testing.assert_array_equal(
        surface.gap(np.zeros(2), r, dr), [surface.gap(0.0, r[i], dr[i]) for i in range(2)]
    )
    assert surface.rest_position(np.zeros(2)).shape == (2, 3)


def test_on_a_sphere_the_force_is_along_the_normal_and_friction_tangent():
    centre = np.array([0.5, 0.0, 0.3])
    law = KelvinVoigt(stiffness=1e4)
    geometry = SurfaceGeometry(Sphere(0.15), Placement(centre), tool_radius=0.01)
    frictionless = UnilateralSurface(geometry, law)
    rough = UnilateralSurface(geometry, law, RegularisedCoulomb(mu=0.5, speed=1e-3))
    direction = np.array([0.3, -0.4, 0.866])
    direction /= np.linalg.norm(direction)
    r = centre + (0.15 + 0.01 - 0.002) * direction  # 2 mm in
    dr = np.cross(direction, [0.0, 0.0, 1.0]) * 0.2  # sliding along the surface
    f = frictionless.force(0.0, r, dr)
    np.testing.assert_allclose(f, 1e4 * 0.002 * direction, atol=1e-12)
    friction = rough.force(0.0, r, dr) - f
    assert abs(friction @ direction) < 1e-12  # in the tangent plane
    assert friction @ dr < 0  # against the slip
    assert np.linalg.norm(friction) == pytest.approx(0.5 * 20.0, rel=1e-4)  # mu f_n at 0.2 m/s
    point = rough.contact_point(r)
    np.testing.assert_allclose(point.point, centre + 0.15 * direction, atol=1e-12)
    assert frictionless.force(0.0, centre + 0.2 * direction, dr) @ direction == 0.0  # apart


def test_bad_input_is_named():
    with pytest.raises(InvalidInputError, match=r"environment\.shape"):
        UnilateralSurface(Sphere(0.1), KelvinVoigt(stiffness=1.0))  # not placed
    geometry = SurfaceGeometry(Sphere(0.1))
    with pytest.raises(InvalidInputError, match=r"environment\.law"):
        UnilateralSurface(geometry, 1e4)
    with pytest.raises(InvalidInputError, match=r"environment\.friction"):
        UnilateralSurface(geometry, KelvinVoigt(stiffness=1.0), friction=0.3)
