"""AdaptiveGains (impedance.control.adaptive.gains): broadcasting, validation of
what Theorem 1 requires, the paper's gains, and bad values refused with a
GainsError (through impedance._validate), never a bare TypeError or ValueError.

The Lyapunov design itself (eq. 11) is in test_lyapunov.py; the reference
values are worked out there.
"""

from __future__ import annotations

import numpy as np
import pytest

from impedance.control.adaptive.gains import AdaptiveGains
from impedance.control.adaptive.lyapunov import design_from_Q
from impedance.errors import GainsError, InvalidInputError

PAPER = dict(
    Q_a=1.5,
    Q_b=1.5,
    Q_c=1.5,
    A_m=20.0,
    B_m=400.0,
    P_1=1.25,
    P_2=6.56,
    A_hat0=45.0,
    B_hat0=30.0,
    c_hat0=[1.0, 1.0],
)
"""The paper's Section 5 gains, as keyword arguments of AdaptiveGains.create(2, ...)."""


def random_spd(
    rng: np.random.Generator, k: int, floor: float = 0.5, scale: float = 1.0
) -> np.ndarray:
    X = scale * rng.normal(size=(k, k))
    return X @ X.T + floor * np.eye(k)


def is_pd(S: np.ndarray) -> bool:
    return bool(np.linalg.eigvalsh(0.5 * (S + S.T))[0] > 0.0)


def gains_with(**changes) -> AdaptiveGains:
    return AdaptiveGains.create(2, **{**PAPER, **changes})


def test_paper_gains_broadcast_scalars_to_identity():
    g = AdaptiveGains.paper()
    eye = np.eye(2)
    expected = {
        "Q_a": 1.5 * eye,
        "Q_b": 1.5 * eye,
        "Q_c": 1.5 * eye,
        "A_m": 20.0 * eye,
        "B_m": 400.0 * eye,
        "P_1": 1.25 * eye,
        "P_2": 6.56 * eye,
        "A_hat0": 45.0 * eye,
        "B_hat0": 30.0 * eye,
    }
    for name, value in expected.items():
        np.testing.assert_array_equal(getattr(g, name), value, err_msg=name)
    np.testing.assert_array_equal(g.c_hat0, [1.0, 1.0])
    assert g.dim == 2


def test_scalar_c_hat0_broadcasts_to_vector():
    g = gains_with(c_hat0=0.5)
    np.testing.assert_array_equal(g.c_hat0, [0.5, 0.5])


def test_diagonal_and_matrix_gains_are_kept():
    Q_a = np.array([[2.0, 0.3], [0.3, 1.0]])
    g = gains_with(Q_b=[1.0, 3.0], Q_a=Q_a, A_hat0=[[45.0, 1.0], [-2.0, 40.0]])
    np.testing.assert_array_equal(g.Q_b, np.diag([1.0, 3.0]))
    np.testing.assert_array_equal(g.Q_a, Q_a)
    np.testing.assert_array_equal(g.A_hat0, [[45.0, 1.0], [-2.0, 40.0]])


def test_gains_are_read_only_copies():
    Q_a = np.array([[2.0, 0.3], [0.3, 1.0]])
    g = gains_with(Q_a=Q_a)
    Q_a[0, 0] = -100.0  # the caller's array is not the stored one
    assert g.Q_a[0, 0] == 2.0
    with pytest.raises(ValueError, match="read-only"):
        g.Q_a[0, 0] = 1.0


@pytest.mark.parametrize("name", ["Q_a", "Q_b", "Q_c"])
@pytest.mark.parametrize(
    "value",
    [
        -1.5,  # negative definite
        0.0,  # semi-definite
        [[1.0, 2.0], [2.0, 1.0]],  # symmetric, eigenvalues 3 and -1
        [[1.0, 0.5], [0.0, 1.0]],  # positive definite symmetric part, but not symmetric
    ],
    ids=["negative", "zero", "indefinite", "nonsymmetric"],
)
def test_adaptation_rates_must_be_symmetric_pd(name, value):
    with pytest.raises(GainsError, match=name):
        gains_with(**{name: value})


@pytest.mark.parametrize("name", ["A_m", "B_m"])
@pytest.mark.parametrize(
    "value",
    [-20.0, 0.0, [[1.0, 2.0], [2.0, 1.0]]],
    ids=["negative", "zero", "indefinite"],
)
def test_reference_model_gains_must_be_pd(name, value):
    with pytest.raises(GainsError, match=name):
        gains_with(**{name: value})


def test_nonsymmetric_A_m_with_pd_symmetric_part_is_accepted_with_a_matching_P():
    """A_m, B_m need only a positive definite symmetric part; with P_1, P_2 designed
    from a block-diagonal Q (so P_0 = P_1 A_m + B_m^T P_2 is the design's own P_0),
    the gains validate."""
    A_m = np.array([[20.0, 4.0], [-4.0, 20.0]])
    B_m = 400.0 * np.eye(2)
    design = design_from_Q(A_m, B_m, np.diag([1000.0, 1000.0, 200.0, 200.0]))
    g = gains_with(A_m=A_m, B_m=B_m, P_1=design.P_1, P_2=design.P_2)
    np.testing.assert_array_equal(g.A_m, A_m)


@pytest.mark.parametrize(
    ("name", "value"),
    [
        ("Q_a", np.eye(3)),
        ("B_m", [1.0, 2.0, 3.0]),
        ("P_1", np.ones((2, 3))),
        ("A_hat0", np.ones((2, 2, 2))),
        ("c_hat0", [1.0, 1.0, 1.0]),
        ("c_hat0", [[1.0, 1.0]]),
    ],
)
def test_wrong_shapes_are_rejected(name, value):
    with pytest.raises(GainsError, match=name):
        gains_with(**{name: value})


@pytest.mark.parametrize("name", ["Q_a", "P_2", "A_hat0", "B_hat0", "c_hat0"])
def test_nan_is_rejected(name):
    value = [1.0, np.nan] if name == "c_hat0" else [[1.0, 0.0], [0.0, np.nan]]
    with pytest.raises(GainsError, match=name):
        gains_with(**{name: value})
    with pytest.raises(GainsError, match=name):
        gains_with(**{name: np.nan})


@pytest.mark.parametrize("name", ["Q_a", "P_2", "A_hat0", "B_hat0", "c_hat0"])
def test_infinite_scalar_is_rejected_cleanly(name):
    """An infinite scalar gain is bad input: a GainsError naming it, and no
    RuntimeWarning from the package on the way (the project's pytest config turns
    impedance RuntimeWarnings into errors; ``inf * eye`` computes ``0 * inf``)."""
    with pytest.raises(GainsError, match=name):
        gains_with(**{name: np.inf})


def test_gains_errors_are_invalid_input_and_value_errors():
    with pytest.raises(InvalidInputError):
        gains_with(Q_a=-1.0)
    with pytest.raises(ValueError, match="Q_a"):
        gains_with(Q_a=-1.0)


def test_create_names_missing_and_unknown_fields():
    values = dict(PAPER)
    del values["Q_c"]
    with pytest.raises(GainsError, match=r"missing \['Q_c'\]"):
        AdaptiveGains.create(2, **values)
    with pytest.raises(GainsError, match=r"unknown \['Q_d'\]"):
        AdaptiveGains.create(2, **PAPER, Q_d=1.0)


@pytest.mark.parametrize("dim", [0, -1, 2.0, "2"])
def test_create_rejects_a_bad_dimension(dim):
    with pytest.raises(GainsError, match="dim"):
        AdaptiveGains.create(dim, **PAPER)


def test_direct_construction_needs_a_vector_c_hat0():
    g = AdaptiveGains.paper()
    fields = {name: getattr(g, name) for name in PAPER}
    fields["c_hat0"] = 1.0
    with pytest.raises(GainsError, match="c_hat0"):
        AdaptiveGains(**fields)


def test_gains_reject_printed_P_that_fails_theorem_1():
    with pytest.raises(GainsError, match="P_1") as info:
        gains_with(P_2=0.05)
    assert "design_from_Q" in str(info.value)


def test_gains_lyapunov_is_the_paper_design():
    design = AdaptiveGains.paper().lyapunov()
    np.testing.assert_allclose(design.Q, np.diag([1000.0, 1000.0, 259.9, 259.9]), rtol=1e-13)
    np.testing.assert_allclose(design.P_0, 2649.0 * np.eye(2), rtol=1e-14)


@pytest.mark.slow  # 16 designs, each up to a second of P_0 search
def test_gains_accept_P_from_design_from_Q_with_a_full_Q(rng):
    """Gains designed by the package's own design_from_Q (eq. 11 with a positive
    definite Q, M_x Hurwitz) are, by construction, the blocks of a positive definite
    P solving eq. (11) with a positive definite Q: exactly what the AdaptiveGains
    docstring says it validates. They must be accepted for any PD Q, not only a
    block-diagonal one (16 seeded draws, m = 2 and 3, well-conditioned Q; each
    costs up to a second, the validation's search for a P_0)."""
    rejected = []
    for k in range(16):
        m = 2 + k % 2
        A_m = random_spd(rng, m, floor=1.0, scale=2.0)
        B_m = random_spd(rng, m, floor=1.0, scale=5.0)
        Q = random_spd(rng, 2 * m, floor=0.01)
        design = design_from_Q(A_m, B_m, Q)
        assert is_pd(design.P)
        assert is_pd(Q)
        try:
            values = {**PAPER, "c_hat0": 0.0, "A_m": A_m, "B_m": B_m}
            values.update(P_1=design.P_1, P_2=design.P_2)
            AdaptiveGains.create(m, **values)
        except GainsError as exc:
            rejected.append((k, m, str(exc)[:120]))
    assert not rejected, f"{len(rejected)} of 16 valid designs rejected, e.g. {rejected[0]}"


@pytest.mark.parametrize("name", [*PAPER, "P_0"])
@pytest.mark.parametrize("value", [None, "x", [1.0, "a"], True], ids=repr)
def test_create_refuses_non_numbers_with_a_gains_error(name, value):
    """None, strings and bools are bad gains: a GainsError naming the field (the
    validators of impedance._validate), not a TypeError or ValueError from NumPy.
    (P_0 = None means "complete it" and is accepted.)"""
    if name == "P_0" and value is None:
        assert gains_with(P_0=None).P_0.shape == (2, 2)
        return
    with pytest.raises(GainsError, match=name):
        gains_with(**{name: value})


@pytest.mark.parametrize("name", ["Q_a", "c_hat0"])
def test_create_refuses_a_numeric_string(name):
    """'1.5' is text, not a number: refused like as_number refuses it."""
    with pytest.raises(GainsError, match=name):
        gains_with(**{name: "1.5"})


@pytest.mark.parametrize("value", [None, "x", True])
def test_direct_construction_refuses_non_numbers(value):
    g = AdaptiveGains.paper()
    fields = {name: getattr(g, name) for name in PAPER}
    for name in ("Q_a", "c_hat0"):
        with pytest.raises(GainsError, match=name):
            AdaptiveGains(**{**fields, name: value})


def test_paper_gains_as_dict_round_trip():
    g = AdaptiveGains.paper()
    data = g.as_dict()
    assert set(data) == {*PAPER, "P_0"}
    again = AdaptiveGains.create(2, **data)
    for name in data:
        np.testing.assert_array_equal(getattr(again, name), getattr(g, name), err_msg=name)


def test_law_parameters_stack_the_matrices_in_the_kernels_order():
    g = gains_with(Q_a=[[2.0, 0.3], [0.3, 1.0]], A_hat0=[[45.0, 1.0], [-2.0, 40.0]])
    stack, c_hat0 = g.law_parameters
    order = ("P_1", "P_2", "Q_a", "Q_b", "Q_c", "A_m", "B_m", "A_hat0", "B_hat0")
    assert stack.shape == (9, 2, 2)
    for k, name in enumerate(order):
        np.testing.assert_array_equal(stack[k], getattr(g, name), err_msg=name)
    np.testing.assert_array_equal(c_hat0, g.c_hat0)
    assert not stack.flags.writeable
