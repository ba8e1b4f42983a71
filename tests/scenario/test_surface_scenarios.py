"""``[environment] kind = "surface"``: a half-space placed like the table is
the table (the Panda's press-and-slide run reproduced through the geometry
path); a sphere is pressed on; bad shapes refused naming the key, before any
simulation."""

from __future__ import annotations

import numpy as np
import pytest

from impedance import load_scenario, simulate
from impedance.environment.surface_contact import UnilateralSurface
from impedance.errors import ScenarioError
from tests.support.shared_runs import PANDA_OVER_A_SPHERE, panda_over_a_sphere
from tests.support.tolerance import assert_integrated_close

TABLE = {
    "environment.kind": "surface",
    "environment.shape.kind": "halfspace",
    "environment.shape.axis": [0.0, 0.0, 1.0],
}
"""The table of panda_approach_press_slide (the plane z = 0.25 m, normal +z, its
rest point the half-space's origin) as a surface."""
SPHERE = {
    "environment.kind": "surface",
    "environment.rest.offset": [0.5, 0.0, 0.1],
    "environment.shape.kind": "sphere",
    "environment.shape.radius": 0.15,
}


@pytest.mark.slow  # two 6 s Panda contact runs
@pytest.mark.numerics  # two arithmetics of the same contact, integrated
def test_a_half_space_surface_is_todays_table():
    """panda_approach_press_slide over its touch, slide and the start of its
    release (6 s): through the geometry path the tool, joints and force are the
    plane's to the integrator's tolerance (the two compute the penetration by
    different arithmetic, which may separate the runs at round-off: compared at
    the tolerance rule's bound; measured here identical to the bit, the
    half-space's rotation being the identity)."""
    plane = load_scenario("panda_approach_press_slide").with_overrides({"simulation.horizon": 6.0})
    surface = plane.with_overrides(TABLE)
    assert isinstance(surface.problem.contact, UnilateralSurface)
    a, b = simulate(plane), simulate(surface)
    assert len(a.contact_intervals) >= 1
    rtol, atol = plane["simulation.rtol"], plane["simulation.atol"]
    assert_integrated_close(b.r, a.r, rtol, atol, name="r [m]")
    assert_integrated_close(b.q, a.q, rtol, atol, name="q [rad]")
    np.testing.assert_allclose(b.contact_intervals, a.contact_intervals, atol=1e-6)
    assert_integrated_close(b.f, a.f, rtol, atol, name="f [N]", factor=1e4)  # K_e 5e3 N/m on r


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_a_sphere_is_pressed_on():
    """The Panda's press on a sphere whose top is where the table was: in
    contact, the force points along the sphere's normal at the tool."""
    scenario = load_scenario("panda_approach_press_slide").with_overrides(PANDA_OVER_A_SPHERE)
    assert all(scenario[key] == value for key, value in SPHERE.items())
    result = panda_over_a_sphere()  # that scenario's run (6 s), shared with other modules
    assert len(result.contact_intervals) == 1
    contact = scenario.problem.contact
    inside = np.flatnonzero(result.contact_state)
    assert len(inside) > 10
    for k in inside[:: max(1, len(inside) // 10)]:
        normal = contact.contact_point(result.r[k]).normal
        f_n = result.f[k] @ normal
        assert f_n > 0.0
        tangential = result.f[k] - f_n * normal
        assert np.linalg.norm(tangential) <= 0.3 * f_n * (1 + 1e-9)  # Coulomb's cone, mu 0.3


@pytest.mark.parametrize(
    ("overrides", "match"),
    [
        ({"environment.shape.radius": 0.0}, r"environment\.shape\.radius"),
        ({"environment.shape.radius": -0.1}, r"environment\.shape\.radius"),
        ({"environment.shape.kind": "torus"}, r"environment\.shape\.kind"),
        ({"environment.shape.kind": ""}, r"environment\.shape\.kind"),
        ({"environment.shape.kind": "box", "environment.shape.size": [0.1, 0.2]}, "size"),
        ({"environment.shape.kind": "mesh"}, r"environment\.shape\.mesh"),
        (
            {"environment.shape.kind": "mesh", "environment.shape.mesh": "/no/such/file.stl"},
            "no such file",
        ),
        (
            {"environment.rest.amplitude": [0.0, 0.0, 0.01], "environment.rest.omega": 1.0},
            r"environment\.rest",
        ),
        ({"environment.shape.axis": [0.0, 0.0, 0.0]}, r"environment\.pose\.axis"),
        ({"environment.shape.tool_radius": -0.01}, r"environment\.shape\.tool_radius"),
    ],
)
def test_bad_surfaces_are_refused_naming_the_key(overrides, match):
    base = load_scenario("panda_approach_press_slide")
    with pytest.raises(ScenarioError, match=match):
        base.with_overrides({**SPHERE, **overrides})


def test_a_planar_task_cannot_have_a_surface():
    with pytest.raises(ScenarioError, match=r"environment"):
        load_scenario("approach_press_slide").with_overrides(
            {**SPHERE, "environment.rest.offset": [0.5, 0.1]}
        )


def test_a_tool_that_starts_inside_the_surface_is_refused():
    """The tool starts at (0.45, -0.1, 0.3) m: a sphere of 0.15 m centred 0.1 m
    below it holds it 5 cm deep."""
    with pytest.raises(ScenarioError, match=r"environment\.shape: the tool starts 50 mm inside"):
        load_scenario("panda_approach_press_slide").with_overrides(
            {**SPHERE, "environment.rest.offset": [0.45, -0.1, 0.2]}
        )
