"""Every bundled scenario on both engines, with every plant-side and
controller-side mismatch key set: the MuJoCo plant simulates the same plant
as the package's (the payload and the scaled belief included) to 1e-6 m, or
refuses the scenario with a package error naming the key it cannot carry.
No key is silently ignored."""

from __future__ import annotations

import numpy as np
import pytest

from impedance import load_scenario, simulate
from impedance.errors import ImpedanceError
from impedance.resources import bundled_scenarios

pytest.importorskip("mujoco")

MISMATCH = {"mismatch.payload": 0.5, "mismatch.mass_scale": 1.1, "mismatch.inertia_scale": 0.9}
"""Every [mismatch] key: the payload is the plant's, the scales the controller's belief."""
SAMPLED = {
    "simulation.mode": "sampled",
    "simulation.horizon": 0.3,
    "simulation.hold_steps": 10,
    "plant.timestep": 1e-4,
}
"""Both plants step 0.1 ms with RK4 (the package's hold, MuJoCo's integrator)."""
REFUSED = {
    "approach_press_slide": r"environment\.friction\.mu",
    "panda_approach_press_slide": r"environment\.friction\.mu",
    "ur5_approach_press_slide": r"environment\.friction\.mu",
    "panda_sphere_wipe": r"environment\.friction\.mu",
    "ur5_cylinder_polish": r"environment\.friction\.mu",
}
"""The scenarios MuJoCo cannot carry, and the key it names (friction: MuJoCo's
cone is not the package's regularised Coulomb law)."""


@pytest.mark.slow  # two 0.3 s sampled runs a scenario, one on MuJoCo
@pytest.mark.numerics  # another engine
@pytest.mark.parametrize("name", bundled_scenarios())
def test_every_scenario_and_mismatch_key_on_both_engines(name):
    scenario = load_scenario(name).with_overrides({**SAMPLED, **MISMATCH})
    if name in REFUSED:
        with pytest.raises(ImpedanceError, match=REFUSED[name]):
            simulate(scenario.with_overrides({"plant.engine": "mujoco"}))
        return
    package = simulate(scenario)
    engine = simulate(scenario.with_overrides({"plant.engine": "mujoco"}))
    assert engine.stats["engine"] == "mujoco"
    assert np.max(np.abs(engine.r - package.r)) < 1e-6
    assert np.max(np.abs(engine.q - package.q)) < 1e-6
