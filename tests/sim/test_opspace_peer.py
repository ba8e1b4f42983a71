"""The MuJoCo operational-space peer of the benchmark (benchmarks/plain_mujoco_opspace.py):
its plant is the scenario's (the payload included) and its loop tracks the
reference, so that its time per step is a fair yardstick for the package's."""

from __future__ import annotations

import numpy as np
import pytest

from impedance.scenario import load_scenario
from tests.support.tolerance import evaluated

pytest.importorskip("mujoco")  # the extra impedance[mujoco]; `make install` has it

from benchmarks.plain_mujoco_opspace import check_model, opspace_model, plain_mujoco_opspace


@pytest.fixture(scope="module")
def panda():
    scenario = load_scenario("panda_plane").with_overrides(
        {"simulation.mode": "sampled", "simulation.horizon": 1.5}
    )
    return scenario, scenario.build()


@pytest.mark.numerics  # case 2: MuJoCo's M against Pinocchio's
def test_the_peer_plant_carries_the_payload(panda):
    """MuJoCo's M of the peer is the plant's (1 kg payload at the tool centre
    point included): within a hundred round-offs of its scale (measured 6e-16
    relative); without the payload it differs by 0.16."""
    _, problem = panda
    assert check_model(problem) < evaluated(1.0)
    model, _, _ = opspace_model(problem, 1e-3)
    plant_mass = sum(inertia.mass for inertia in problem.plant.pin_model.inertias)
    assert float(model.body_mass.sum()) == pytest.approx(plant_mass, rel=1e-12)
    nominal = sum(i.mass for i in problem.controller.model.pin_model.inertias)
    assert plant_mass - nominal == pytest.approx(1.0)  # the payload is in it


def test_the_peer_tracks_the_circle(panda):
    """After its 1 s transient the peer's tool centre point is within 1 mm of r_d
    (measured 0.19 mm: the spring's 15 N against a fixed impedance)."""
    scenario, problem = panda
    tips = plain_mujoco_opspace(
        problem,
        np.array(scenario["posture.rest"], dtype=float),
        problem.controller.orientation.target,
    )
    times = np.arange(len(tips)) * problem.options.sample_period
    error = np.abs(tips - problem.desired.evaluate(times).p)
    assert np.all(np.isfinite(tips))
    assert error[times >= 1.0].max() < 1e-3
