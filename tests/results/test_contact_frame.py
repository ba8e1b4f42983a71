"""A run's contact force in the surface's frame: on every unilateral surface
the bundled scenarios have (planes, and a sphere), f = f_n n + f_t to
round-off with f_t in the tangent plane and f_n >= 0 (the surface only
pushes); the contact metrics of a curved surface use the normal at the
contact point; the paper's spring has no surface."""

from __future__ import annotations

import numpy as np
import pytest

from impedance import load_scenario, simulate
from tests.support.surfaces import PANDA_ON_A_SPHERE
from tests.support.tolerance import evaluated

UNILATERAL = {
    "approach_press_slide": 3.0,
    "stiff_wall_impact": 1.0,
    "panda_approach_press_slide": 3.0,
    "panda_stiff_wall_impact": 1.0,
    "ur5_approach_press_slide": 3.0,
}
"""The bundled unilateral scenarios, each over a horizon [s] past its touch."""
SPHERE = PANDA_ON_A_SPHERE


def _check(result):
    frame = result.contact_frame()
    assert frame is not None
    scale = max(1.0, float(np.max(np.abs(result.f))))
    rebuilt = frame.f_n[:, None] * frame.normal + frame.f_t
    np.testing.assert_allclose(rebuilt, result.f, rtol=0, atol=evaluated(scale, 10))
    np.testing.assert_allclose(
        np.einsum("ij,ij->i", frame.f_t, frame.normal), 0.0, atol=evaluated(scale, 10)
    )
    np.testing.assert_allclose(np.linalg.norm(frame.normal, axis=1), 1.0, atol=1e-12)
    assert np.all(frame.f_n >= -evaluated(scale, 10))  # the surface only pushes
    inside = result.contact_state
    assert inside.any()
    assert np.all(frame.f_n[inside] > 0.0)
    return frame


@pytest.mark.slow  # five short contact runs
@pytest.mark.parametrize("name", UNILATERAL)
def test_on_every_bundled_surface_the_force_splits_along_the_normal(name):
    result = simulate(load_scenario(name).with_overrides({"simulation.horizon": UNILATERAL[name]}))
    frame = _check(result)
    n = np.asarray(result.environment["normal"], dtype=float)
    np.testing.assert_allclose(
        frame.normal, np.broadcast_to(n / np.linalg.norm(n), frame.normal.shape)
    )


@pytest.mark.slow  # a 2.5 s Panda run on a sphere
def test_on_a_sphere_the_normal_is_the_spheres_at_the_contact_point():
    result = simulate(load_scenario("panda_approach_press_slide").with_overrides(SPHERE))
    frame = _check(result)
    centre, inside = np.array([0.5, 0.0, 0.12]), result.contact_state
    radial = result.r[inside] - centre
    radial /= np.linalg.norm(radial, axis=1, keepdims=True)
    np.testing.assert_allclose(frame.normal[inside], radial, atol=1e-12)
    np.testing.assert_allclose(frame.point[inside], centre + 0.15 * radial, atol=1e-12)
    contact = result.metrics().contact
    assert contact is not None  # a curved surface gets the contact metrics
    assert contact.penetration_max == pytest.approx(frame.penetration.max(), abs=1e-15)
    assert contact.contact_count == 1
    assert contact.tangential_force_max <= 0.3 * frame.f_n.max() * (1 + 1e-9)


def test_the_papers_spring_has_no_surface():
    result = simulate(load_scenario("paper").with_overrides({"simulation.horizon": 0.2}))
    assert result.contact_frame() is None
