"""The contact model of eq. (5) (impedance.environment.contact): LinearContact's
force, its validation, its description and the Contact protocol."""

from __future__ import annotations

import json

import numpy as np
import pytest

from impedance.environment.contact import Contact, LinearContact
from impedance.errors import InvalidInputError
from impedance.model.paper import paper_constraint
from impedance.model.trajectory import CallableTrajectory, CosineTrajectory

K_E = np.array([[150.0, 40.0], [40.0, 90.0]])
"""A non-diagonal symmetric positive definite stiffness (eigenvalues ~170, ~70)."""


def test_linear_contact_is_eq_5(rng):
    rest = paper_constraint()
    contact = LinearContact(K_E, rest)
    assert contact.dim == 2
    np.testing.assert_array_equal(contact.stiffness, K_E)
    t = rng.uniform(0.0, 10.0, 30)
    r = rng.uniform(-0.5, 0.5, (30, 2))
    batch = contact.force(t, r)
    for k in range(30):
        r_e = 0.05 - 0.1 * np.cos(2 * t[k]), 0.3 - 0.1 * np.cos(2 * t[k])
        expected = [sum(K_E[i, j] * (r_e[j] - r[k, j]) for j in range(2)) for i in range(2)]
        # terms ~150 N/m * 1 m; a few ulps of 200 N.
        np.testing.assert_allclose(batch[k], expected, rtol=0.0, atol=1e-12)
        np.testing.assert_allclose(contact.force(t[k], r[k]), expected, rtol=0.0, atol=1e-12)


def test_linear_contact_scalar_stiffness():
    contact = LinearContact(150.0, paper_constraint())
    np.testing.assert_array_equal(contact.stiffness, 150.0 * np.eye(2))
    # at t = 0, r_e = (-0.05, 0.2); on the desired point r_d(0) = (-0.1, 0.25)
    np.testing.assert_allclose(contact.force(0.0, [-0.1, 0.25]), [7.5, -7.5], atol=1e-13)


@pytest.mark.parametrize(
    "K_e",
    [[[150.0, 200.0], [200.0, 150.0]], -150.0, 0.0, [[150.0, 10.0], [0.0, 150.0]], np.eye(3)],
    ids=["indefinite", "negative", "zero", "nonsymmetric", "wrong-shape"],
)
def test_linear_contact_rejects_bad_stiffness(K_e):
    with pytest.raises(InvalidInputError, match="K_e"):
        LinearContact(K_e, paper_constraint())


def test_linear_contact_rejects_non_trajectory_rest():
    with pytest.raises(InvalidInputError, match="rest must be a Trajectory"):
        LinearContact(150.0, np.zeros(2))


def test_linear_contact_is_a_contact():
    contact = LinearContact(K_E, paper_constraint())
    assert isinstance(contact, Contact)
    assert not isinstance(np.zeros(2), Contact)


def test_linear_contact_as_dict():
    """JSON-friendly, and enough to rebuild the same contact (stiffness and rest)."""
    contact = LinearContact(K_E, paper_constraint())
    data = json.loads(json.dumps(contact.as_dict()))
    assert data["kind"] == "linear_spring"
    np.testing.assert_array_equal(data["stiffness"], K_E)
    assert data["rest"] == paper_constraint().as_dict()
    rest = CosineTrajectory(**{k: v for k, v in data["rest"].items() if k != "kind"})
    rebuilt = LinearContact(data["stiffness"], rest)
    t, r = np.linspace(0.0, 3.0, 7), np.full((7, 2), 0.1)
    np.testing.assert_array_equal(rebuilt.force(t, r), contact.force(t, r))


def test_linear_contact_as_dict_of_a_rest_without_description():
    """A rest trajectory with no as_dict (a CallableTrajectory) is named by its type."""

    def zero(t):
        return np.zeros(2)

    contact = LinearContact(150.0, CallableTrajectory(zero, zero, zero))
    assert contact.as_dict()["rest"] == {"kind": "CallableTrajectory"}
    json.dumps(contact.as_dict())


def test_linear_contact_stiffness_is_read_only():
    K = K_E.copy()
    contact = LinearContact(K, paper_constraint())
    K[0, 0] = -1.0  # the caller's array is not the stored one
    assert contact.stiffness[0, 0] == 150.0
    with pytest.raises(ValueError, match="read-only"):
        contact.stiffness[0, 0] = 1.0


def test_rest_position_is_r_e(rng):
    """rest_position(t) is the spring's rest point r_e(t) of eq. (5), written out
    here for the paper's constraint; the force is K_e (r_e - r) with it."""
    contact = LinearContact(K_E, paper_constraint())
    t = rng.uniform(0.0, 10.0, 9)
    r_e = np.c_[0.05 - 0.1 * np.cos(2 * t), 0.3 - 0.1 * np.cos(2 * t)]
    np.testing.assert_allclose(contact.rest_position(t), r_e, rtol=0, atol=1e-15)
    np.testing.assert_allclose(contact.rest_position(float(t[0])), r_e[0], rtol=0, atol=1e-15)
    r = rng.uniform(-0.5, 0.5, (9, 2))
    np.testing.assert_allclose(
        contact.force(t, r), (contact.rest_position(t) - r) @ K_E.T, rtol=0, atol=1e-13
    )
