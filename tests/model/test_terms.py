"""The dynamic terms and the conditioning of J (impedance.model.terms):
operational_space's preconditions, singular_values, condition, check_invertible,
and the singular configurations as RobotModel reports them.

The identities the terms satisfy are in test_robot_dynamics.py and, against
the closed form, in test_closed_form.py.
"""

from __future__ import annotations

import dataclasses
import math
import re

import numpy as np
import pytest

import tests.support.closed_form as cf
from impedance.errors import InvalidInputError, SingularConfigurationError
from impedance.model.robot import RobotModel
from impedance.model.terms import (
    JointSpaceTerms,
    OperationalSpaceTerms,
    check_invertible,
    condition,
    condition_number,
    operational_space,
    singular_values,
)
from impedance.resources import PAPER_URDF, urdf_dir

Q = np.array([0.3, 1.2])
Z = np.zeros(2)


def test_time_derivatives_are_named_d():
    """The package writes time derivatives ``d<name>``: ``dJ``, ``dr`` (not J_dot, r_dot)."""
    joint = [f.name for f in dataclasses.fields(JointSpaceTerms)]
    assert joint == ["q", "dq", "M", "C", "G", "J", "dJ", "r", "dr"]
    operational = [f.name for f in dataclasses.fields(OperationalSpaceTerms)]
    assert operational == ["J_inv", "M_r", "C_r", "G_r", "condition"]


def test_operational_space_needs_square_jacobian():
    one_axis = RobotModel.from_urdf(urdf_dir() / PAPER_URDF, "tip", ("x",))
    with pytest.raises(InvalidInputError, match="square"):
        one_axis.operational_terms(Q, Z)
    with pytest.raises(InvalidInputError, match=r"shape \(1, 2\)"):
        operational_space(one_axis.terms(Q, Z))


def test_operational_space_of_terms_is_operational_terms(paper_arm, rng):
    """The function on a robot's terms and the robot's method give the same values."""
    q, dq = Q, rng.uniform(-2.0, 2.0, 2)
    by_function = operational_space(paper_arm.terms(q, dq))
    by_method = paper_arm.operational_terms(q, dq)
    for field in dataclasses.fields(OperationalSpaceTerms):
        np.testing.assert_array_equal(
            getattr(by_function, field.name), getattr(by_method, field.name), err_msg=field.name
        )


# -------------------------------------------------------------- conditioning
def test_singular_values_and_condition_of_known_matrices():
    # diag(3, 0.5) rotated: singular values 3, 0.5 whatever the rotation.
    c, s = np.cos(0.7), np.sin(0.7)
    R = np.array([[c, -s], [s, c]])
    A = R @ np.diag([3.0, 0.5]) @ R.T
    np.testing.assert_allclose(singular_values(A), [3.0, 0.5], rtol=1e-14)
    assert condition(singular_values(A)) == pytest.approx(6.0, rel=1e-14)
    # Rank one: the smallest singular value is zero (or a rounding residue) and the
    # condition number is inf or astronomically large.
    rank_one = np.outer([1.0, 2.0], [3.0, -1.0])
    sigma = singular_values(rank_one)
    assert sigma[0] == pytest.approx(np.sqrt(5.0) * np.sqrt(10.0), rel=1e-14)
    assert sigma[1] <= 1e-15 * sigma[0]
    assert condition(np.array([2.0, 0.0])) == float("inf")
    # Rectangular: min(m, n) values, descending.
    assert singular_values(np.array([[1.0, 0.0, 0.0], [0.0, 2.0, 0.0]])).tolist() == [2.0, 1.0]


def test_check_invertible_thresholds_on_max_condition():
    J = np.diag([1.0, 1e-3])  # condition number 1e3
    assert check_invertible(J, Z, max_condition=1e3) == pytest.approx(1e3, rel=1e-14)
    with pytest.raises(SingularConfigurationError, match=r"condition number 1e\+03 > 999"):
        check_invertible(J, Z, max_condition=999.0)
    with pytest.raises(SingularConfigurationError, match="inf"):
        check_invertible(np.zeros((2, 2)), Z)


# -------------------------------------------------------------- singularity
def test_stretched_arm_is_singular(paper_arm):
    q = [0.3, 0.0]  # q2 = 0: the arm is stretched out, J has rank 1
    with pytest.raises(SingularConfigurationError) as info:
        paper_arm.operational_terms(q, [0.5, -0.5])
    message = str(info.value)
    assert "[0.3, 0.0]" in message
    match = re.search(r"condition number (\S+) >", message)
    assert match, message
    assert float(match.group(1)) > paper_arm.max_condition
    with pytest.raises(SingularConfigurationError):
        paper_arm.check_invertible(q)
    with pytest.raises(SingularConfigurationError):
        operational_space(paper_arm.terms(q, Z))
    assert paper_arm.manipulability(q) == pytest.approx(0.0, abs=1e-15)


def test_nearly_singular_message_has_the_condition_number(paper_arm):
    q = np.array([0.123456, 1e-8])
    # Independent: cond of the closed-form J, ~ 1/q2 (well above max_condition = 1e6).
    # sigma_min ~ 1e-9 is computed to ~1e-8 relative, so 3 digits are exact.
    expected = np.linalg.cond(cf.J(q))
    assert expected > 1e8
    with pytest.raises(SingularConfigurationError) as info:
        paper_arm.operational_terms(q, Z)
    message = str(info.value)
    assert f"{expected:.3g}" in message
    assert "0.123456" in message
    # A looser threshold accepts the same state.
    loose = RobotModel.paper_arm(max_condition=1e10)
    assert loose.operational_terms(q, Z).condition == pytest.approx(expected, rel=1e-6)


def test_regular_state_is_accepted(paper_arm):
    q = np.array([0.3, 1.2])
    assert paper_arm.check_invertible(q) == pytest.approx(np.linalg.cond(cf.J(q)), rel=1e-12)
    # The condition number and the manipulability, against the closed-form J.
    assert paper_arm.condition_number(q) == pytest.approx(np.linalg.cond(cf.J(q)), rel=1e-12)
    assert paper_arm.manipulability(q) == pytest.approx(abs(np.linalg.det(cf.J(q))), rel=1e-12)


def test_condition_number_closed_form_matches_the_svd():
    """condition_number's 2 x 2 closed form equals the SVD's ratio to a few
    roundings from cond 1 to 1e12, and is inf at an exact singularity, NaN for
    a NaN entry; other shapes go through the SVD."""
    rng = np.random.default_rng(3)
    for target in (1.0, 2.0, 1e3, 1e6, 1e9, 1e12):
        for _ in range(20):
            U, _ = np.linalg.qr(rng.normal(size=(2, 2)))
            V, _ = np.linalg.qr(rng.normal(size=(2, 2)))
            scale = 10.0 ** rng.uniform(-3, 3)
            J = U @ np.diag([scale * target, scale]) @ V.T
            expected = condition(singular_values(J))
            # the SVD's own error grows like eps * cond; the closed form's does not
            assert condition_number(J) == pytest.approx(expected, rel=1e-13 * max(1.0, target))
    assert condition_number(np.array([[1.0, 2.0], [2.0, 4.0]])) == math.inf
    assert math.isnan(condition_number(np.array([[1.0, math.nan], [0.0, 1.0]])))
    J = rng.normal(size=(3, 4))
    assert condition_number(J) == condition(singular_values(J))
