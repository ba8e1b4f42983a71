"""The MuJoCo plant on a curved surface: the same sphere as a geom, the tool
as a sphere geom of the tool's radius, MuJoCo's soft contact tuned to the
package's Kelvin–Voigt law. On a frictionless sphere, the scenario's 1 kg
payload carried by both plants, the two engines agree (measured 2e-8 m in the
tool's position and 1e-4 of the largest force, the MuJoCo impedance floor's
share); what MuJoCo cannot carry is refused, naming the key."""

from __future__ import annotations

import numpy as np
import pytest

from impedance import load_scenario, simulate
from impedance.errors import ScenarioError, SimulationError
from tests.support.surfaces import PANDA_ON_A_SPHERE

pytest.importorskip("mujoco")

SPHERE = {
    **PANDA_ON_A_SPHERE,
    "environment.friction.mu": 0.0,
    "simulation.mode": "sampled",
}


@pytest.fixture(scope="module")
def both():
    scenario = load_scenario("panda_approach_press_slide").with_overrides(SPHERE)
    engine = simulate(scenario.with_overrides({"plant.engine": "mujoco"}))
    return scenario, simulate(scenario), engine


@pytest.mark.slow  # two 2.5 s sampled Panda runs, one on MuJoCo
@pytest.mark.numerics  # another engine
def test_the_engines_agree_on_a_frictionless_sphere(both):
    """Bounds: 1e-6 m on the tool (50 times the measured 2e-8 m); the contact
    force within 5e-4 of its largest value (MuJoCo's impedance floor, imp =
    1e-4, and its unconstrained-acceleration term: measured 1.0e-4); the touch
    within 1 ms (MuJoCo sees contacts at its 0.1 ms physics steps). The end of
    contact is not compared: the package's ends where the damped law's force
    reaches zero, MuJoCo's where the geometry separates (10 ms apart here)."""
    scenario, package, engine = both
    assert len(package.contact_intervals) == len(engine.contact_intervals) == 1
    assert abs(package.contact_intervals[0, 0] - engine.contact_intervals[0, 0]) < 1e-3
    assert np.max(np.abs(package.r - engine.r)) < 1e-6
    inside = package.contact_state & engine.contact_state
    assert inside.sum() > 100
    peak = np.max(np.linalg.norm(package.f, axis=1))
    assert peak > 10.0  # a real press (measured 15.8 N)
    assert np.max(np.abs(package.f[inside] - engine.f[inside])) < 5e-4 * peak
    normal = scenario.problem.contact.contact_point(engine.r[inside][-1]).normal
    assert engine.f[inside][-1] @ normal > 0.0  # MuJoCo's force points out of the sphere


@pytest.mark.parametrize(
    ("overrides", "key"),
    [
        ({"environment.law": "hunt_crossley"}, r"environment\.law"),
        ({"environment.friction.mu": 0.3}, r"environment\.friction\.mu"),
        ({"environment.shape.tool_radius": 0.0}, r"environment\.shape\.tool_radius"),
    ],
)
def test_what_mujoco_cannot_carry_is_refused(overrides, key):
    scenario = load_scenario("panda_approach_press_slide").with_overrides(
        {**SPHERE, **overrides, "plant.engine": "mujoco", "simulation.horizon": 0.01}
    )
    with pytest.raises((ScenarioError, SimulationError, ValueError), match=key):
        simulate(scenario)
