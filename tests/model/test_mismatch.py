"""Model mismatch: impedance.model.mismatch.perturbed_model and Mismatch, the
[mismatch] table. (How a scenario's [mismatch] table wires it to the plant and
the controller: tests/scenario/test_builder.py; its keys are Mismatch's
fields: tests/scenario/test_schema_sources.py.)"""

from __future__ import annotations

import math

import numpy as np
import pytest

from impedance import RobotModel
from impedance.errors import InvalidInputError
from impedance.model.mismatch import Mismatch, perturbed_model


@pytest.fixture(scope="module")
def arm() -> RobotModel:
    return RobotModel.paper_arm()


def test_the_identity_perturbation_is_the_same_robot(arm):
    same = perturbed_model(arm)
    assert same is not arm
    assert same.same_robot(arm)
    assert same.name == arm.name
    assert same.spec == arm.spec


def test_scaled_masses_and_inertias_scale_m_and_g(arm, rng):
    """Scaling every link's mass and rotational inertia (about its centre of
    mass) by s scales every spatial inertia, so M(q) and G(q) scale by s; the
    kinematics are unchanged."""
    scale = 1.7
    belief = perturbed_model(arm, mass_scale=scale, inertia_scale=scale)
    assert not belief.same_robot(arm)
    assert "mass x1.7, inertia x1.7, payload 0 kg" in belief.name
    assert belief.spec == arm.spec  # the same robot's kinematics and geometry
    for q in rng.uniform(-2.5, 2.5, size=(5, 2)):
        dq = np.zeros(2)
        np.testing.assert_allclose(
            belief.terms(q, dq).M, scale * arm.terms(q, dq).M, rtol=1e-12, atol=1e-14
        )
        np.testing.assert_allclose(
            belief.terms(q, dq).G, scale * arm.terms(q, dq).G, rtol=1e-12, atol=1e-14
        )
        np.testing.assert_array_equal(belief.forward_kinematics(q), arm.forward_kinematics(q))


def test_mass_and_inertia_scale_separately(arm):
    """Only the mass: the inertia about the centre of mass keeps its value, so M
    is not simply scaled (the rotational part of each link's inertia is not)."""
    q, dq = np.array([0.4, 1.1]), np.zeros(2)
    heavier = perturbed_model(arm, mass_scale=2.0)
    M, M2 = arm.terms(q, dq).M, heavier.terms(q, dq).M
    assert not np.allclose(M2, 2.0 * M)
    assert np.all(np.diag(M2) > np.diag(M))
    np.testing.assert_allclose(heavier.terms(q, dq).G, 2.0 * arm.terms(q, dq).G, rtol=1e-12)


def test_a_payload_adds_a_point_mass_at_the_tip(arm, rng):
    """A point mass p at the tip adds p J^T J to M (J the tip's linear Jacobian,
    the task Jacobian here: the arm moves in the x-y plane) and its weight to G."""
    payload = 0.25
    loaded = perturbed_model(arm, payload=payload)
    gravity = np.array([0.0, -9.81])
    for q in rng.uniform(-2.5, 2.5, size=(5, 2)):
        dq = np.zeros(2)
        J = arm.jacobian(q)
        np.testing.assert_allclose(
            loaded.terms(q, dq).M, arm.terms(q, dq).M + payload * J.T @ J, rtol=1e-12, atol=1e-14
        )
        np.testing.assert_allclose(
            loaded.terms(q, dq).G,
            arm.terms(q, dq).G - payload * J.T @ gravity,
            rtol=1e-12,
            atol=1e-12,
        )


def test_the_original_model_is_not_changed(arm):
    q, dq = np.array([0.3, 0.9]), np.zeros(2)
    before = arm.terms(q, dq).M.copy()
    perturbed_model(arm, mass_scale=3.0, inertia_scale=0.5, payload=1.0)
    np.testing.assert_array_equal(arm.terms(q, dq).M, before)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"mass_scale": 0.0}, r"mass_scale: must be finite and > 0, got 0\.0"),
        ({"inertia_scale": math.nan}, "inertia_scale: must be finite"),
        ({"payload": -0.1}, r"payload: must be finite and >= 0 \[kg\]"),
        ({"mass_scale": True}, "mass_scale: expected a number"),
        ({"payload": "1"}, "payload: expected a number"),
    ],
)
def test_bad_perturbations_are_rejected(kwargs, match):
    with pytest.raises(InvalidInputError, match=match):
        perturbed_model(RobotModel.paper_arm(), **kwargs)


def test_no_mismatch_gives_the_same_robot_twice(arm):
    none = Mismatch()
    assert none.plant_model(arm).same_robot(arm)
    assert none.controller_model(arm).same_robot(arm)


def test_the_plant_carries_the_payload_and_the_controller_the_scales(arm):
    """Each model gets its part of the mismatch only: the payload is unmodelled
    (the plant's), the scales are the controller's belief."""
    mismatch = Mismatch(mass_scale=1.5, inertia_scale=0.5, payload=0.2)
    plant, belief = mismatch.plant_model(arm), mismatch.controller_model(arm)
    assert plant.same_robot(perturbed_model(arm, payload=0.2))
    assert belief.same_robot(perturbed_model(arm, mass_scale=1.5, inertia_scale=0.5))
    assert not plant.same_robot(belief)
    assert "mass x1, inertia x1, payload 0.2 kg" in plant.name
    assert "mass x1.5, inertia x0.5, payload 0 kg" in belief.name


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"mass_scale": 1e-4}, r"mismatch\.mass_scale: must be finite and >= 0\.001 and <= 1000"),
        ({"inertia_scale": math.inf}, r"mismatch\.inertia_scale: must be finite"),
        ({"payload": -0.1}, r"mismatch\.payload: must be finite and >= 0 and <= 1000 \[kg\]"),
    ],
)
def test_a_bad_mismatch_names_its_key_and_unit(kwargs, match):
    with pytest.raises(InvalidInputError, match=match):
        Mismatch(**kwargs)


def test_a_mismatch_converts_an_integer_to_a_float():
    assert isinstance(Mismatch(mass_scale=2).mass_scale, float)
