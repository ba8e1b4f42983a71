"""AdaptiveGains validation and the Lyapunov design of Theorem 1 (eq. 11).

Eq. (11): ``P M_x + M_x^T P = -Q`` with ``M_x = [[0, I], [-B_m, -A_m]]``. The
reference values are worked out by hand from the block form (SPEC-NOTES):
with ``A_m = 20 I``, ``B_m = 400 I``, ``P_1 = 1.25 I``, ``P_2 = 6.56 I``,

* ``Q_11 = 2 P_1 B_m = 1000``,
* ``Q_22 = 2 P_2 A_m - 2 P_1 = 262.4 - 2.5 = 259.9``,
* ``P_0 = P_1 A_m + B_m P_2 = 25 + 2624 = 2649`` (the completion making ``Q_12 = 0``).

Independent checks here do not reuse the package's helpers: residuals are
formed directly from ``M_x`` built in the test, and the reference solution of
eq. (11) is the Kronecker-product linear system
``(I kron M_x^T + M_x^T kron I) vec(P) = -vec(Q)`` solved with numpy.
"""

from __future__ import annotations

import numpy as np
import pytest

from impedance.errors import GainsError, InvalidInputError
from impedance.gains import AdaptiveGains
from impedance.lyapunov import design_from_Q, error_state_matrix, recover_Q

EPS = np.finfo(float).eps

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


def M_x_of(A_m: np.ndarray, B_m: np.ndarray) -> np.ndarray:
    """``[[0, I], [-B_m, -A_m]]`` built here, independently of the package."""
    m = A_m.shape[0]
    return np.block([[np.zeros((m, m)), np.eye(m)], [-B_m, -A_m]])


def lyapunov_kron(M: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """Solve ``P M + M^T P = -Q`` by vectorisation (column-major vec)."""
    k = M.shape[0]
    eye = np.eye(k)
    # vec(P M) = (M^T kron I) vec(P); vec(M^T P) = (I kron M^T) vec(P).
    L = np.kron(M.T, eye) + np.kron(eye, M.T)
    return np.linalg.solve(L, -Q.reshape(-1, order="F")).reshape(k, k, order="F")


def random_spd(
    rng: np.random.Generator, k: int, floor: float = 0.5, scale: float = 1.0
) -> np.ndarray:
    X = scale * rng.normal(size=(k, k))
    return X @ X.T + floor * np.eye(k)


def is_pd(S: np.ndarray) -> bool:
    return bool(np.linalg.eigvalsh(0.5 * (S + S.T))[0] > 0.0)


def gains_with(**changes) -> AdaptiveGains:
    return AdaptiveGains.create(2, **{**PAPER, **changes})


# ------------------------------------------------------------ AdaptiveGains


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


def test_gains_accept_P_from_design_from_Q_with_a_full_Q(rng):
    """Gains designed by the package's own design_from_Q (eq. 11 with a positive
    definite Q, M_x Hurwitz) are, by construction, the blocks of a positive definite
    P solving eq. (11) with a positive definite Q: exactly what the AdaptiveGains
    docstring says it validates. They must be accepted for any PD Q, not only a
    block-diagonal one (40 seeded draws, m = 2 and 3, well-conditioned Q)."""
    rejected = []
    for k in range(40):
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
    assert not rejected, f"{len(rejected)} of 40 valid designs rejected, e.g. {rejected[0]}"


# --------------------------------------------------------------- recover_Q


def test_recover_Q_paper_values_m2():
    d = recover_Q(20.0, 400.0, 1.25, 6.56, dim=2)
    np.testing.assert_allclose(d.P_0, 2649.0 * np.eye(2), rtol=1e-14)
    np.testing.assert_array_equal(d.P_1, 1.25 * np.eye(2))
    np.testing.assert_array_equal(d.P_2, 6.56 * np.eye(2))
    # 259.9 = 262.4 - 2.5 is inexact in binary: a few ulps of 1000.
    np.testing.assert_allclose(
        d.Q, np.diag([1000.0, 1000.0, 259.9, 259.9]), rtol=0.0, atol=1e3 * 8 * EPS
    )
    assert is_pd(d.Q)
    assert is_pd(d.P)
    # Independent residual of eq. (11) with an M_x built here.
    M = M_x_of(20.0 * np.eye(2), 400.0 * np.eye(2))
    np.testing.assert_allclose(d.P @ M + M.T @ d.P, -d.Q, rtol=0.0, atol=1e-10)


def test_recover_Q_paper_values_per_axis_scalar():
    d = recover_Q(20.0, 400.0, 1.25, 6.56)
    assert d.dim == 1
    np.testing.assert_allclose(d.P, [[2649.0, 1.25], [1.25, 6.56]], rtol=1e-14)
    np.testing.assert_allclose(d.Q, np.diag([1000.0, 259.9]), rtol=1e-13)


def test_recover_Q_with_given_P_0():
    """With P_0 = 2600 I, Q_12 = P_1 A_m + B_m P_2 - P_0 = 49 I; compare with
    -(P M_x + M_x^T P) formed here."""
    P_0 = 2600.0
    d = recover_Q(20.0, 400.0, 1.25, 6.56, P_0=P_0, dim=2)
    I2 = np.eye(2)
    P = np.block([[P_0 * I2, 1.25 * I2], [1.25 * I2, 6.56 * I2]])
    M = M_x_of(20.0 * I2, 400.0 * I2)
    np.testing.assert_allclose(d.Q, -(P @ M + M.T @ P), rtol=0.0, atol=1e-10)
    np.testing.assert_allclose(d.Q[:2, 2:], 49.0 * I2, rtol=1e-12)
    # P_0 = 2000 I: Q = [[1000, 649], [649, 259.9]] per axis, det < 0: indefinite.
    with pytest.raises(GainsError, match="Q"):
        recover_Q(20.0, 400.0, 1.25, 6.56, P_0=2000.0, dim=2)


def test_recover_Q_rejects_indefinite_Q_with_pd_P():
    """P_2 = 0.05: P_0 = 25 + 20 = 45, det P = 45 * 0.05 - 1.25^2 = 0.6875 > 0 (P is
    positive definite) but Q_22 = 2 * 0.05 * 20 - 2.5 = -0.5 < 0."""
    P_0 = 1.25 * 20.0 + 400.0 * 0.05
    assert is_pd(np.array([[P_0, 1.25], [1.25, 0.05]]))
    with pytest.raises(GainsError, match="recovered Q") as info:
        recover_Q(20.0, 400.0, 1.25, 0.05, dim=2)
    assert "-0.5" in str(info.value)  # the smallest eigenvalue of Q


def test_recover_Q_P_2_half_is_still_valid():
    """The brief's example P_2 = 0.5 is in fact admissible: Q_22 = 2 * 0.5 * 20 - 2.5 = 17.5."""
    d = recover_Q(20.0, 400.0, 1.25, 0.5, dim=2)
    np.testing.assert_allclose(d.Q, np.diag([1000.0, 1000.0, 17.5, 17.5]), rtol=1e-13)


@pytest.mark.parametrize(
    ("P_1", "P_2", "what"),
    [
        (100.0, 0.1, "P = "),  # P_0 = 2040, det P = 204 - 10^4 < 0
        (1.25, -6.56, "P_2"),  # P_2 negative definite
        (1.25, [[6.56, 1.0], [0.0, 6.56]], "P_2"),  # P_2 not symmetric
    ],
)
def test_recover_Q_rejects_P_not_pd(P_1, P_2, what):
    with pytest.raises(GainsError, match=r"positive definite|symmetric") as info:
        recover_Q(20.0, 400.0, P_1, P_2, dim=2)
    assert what in str(info.value)


# ------------------------------------------------------------ design_from_Q


def test_error_state_matrix_matches_eq_10():
    A_m = np.array([[20.0, 1.0], [2.0, 30.0]])
    B_m = np.array([[400.0, 5.0], [6.0, 300.0]])
    np.testing.assert_array_equal(error_state_matrix(A_m, B_m), M_x_of(A_m, B_m))
    np.testing.assert_array_equal(
        error_state_matrix(20.0, 400.0, dim=3), M_x_of(20.0 * np.eye(3), 400.0 * np.eye(3))
    )


def test_design_from_Q_round_trip_paper():
    recovered = recover_Q(20.0, 400.0, 1.25, 6.56, dim=2)
    design = design_from_Q(20.0, 400.0, recovered.Q, dim=2)
    # P is ~2649 in size; scipy's Bartels-Stewart solve is backward stable, so the
    # blocks come back to ~1e-12 relative of |P|.
    tol = 1e-12 * 2649.0
    np.testing.assert_allclose(design.P_1, 1.25 * np.eye(2), rtol=0.0, atol=tol)
    np.testing.assert_allclose(design.P_2, 6.56 * np.eye(2), rtol=0.0, atol=tol)
    np.testing.assert_allclose(design.P_0, 2649.0 * np.eye(2), rtol=0.0, atol=tol)


def test_design_from_Q_scalar_A_B_with_vector_Q_infers_dim():
    design = design_from_Q(20.0, 400.0, [1000.0, 1000.0, 259.9, 259.9])
    assert design.dim == 2
    np.testing.assert_allclose(design.P_2, 6.56 * np.eye(2), rtol=1e-12)


@pytest.mark.parametrize("m", [1, 2, 3])
def test_design_from_Q_random(rng, m):
    """Seeded random PD Q, A_m, B_m (symmetric PD, so M_x is Hurwitz): P is
    symmetric PD, solves eq. (11) to ~1e-12 relative, and equals the Kronecker
    solution."""
    for _ in range(5):
        A_m = random_spd(rng, m, floor=1.0)
        B_m = random_spd(rng, m, floor=1.0)
        Q = random_spd(rng, 2 * m)
        design = design_from_Q(A_m, B_m, Q)
        P = design.P
        M = M_x_of(A_m, B_m)
        np.testing.assert_array_equal(P, P.T)
        assert is_pd(P)
        scale = np.linalg.norm(P) * np.linalg.norm(M) + np.linalg.norm(Q)
        # Backward-stable solver: residual ~ eps * cond-free scale; 1e-12 leaves ~5000 eps.
        assert np.linalg.norm(P @ M + M.T @ P + Q) <= 1e-12 * scale
        P_ref = lyapunov_kron(M, Q)
        # Forward error ~ cond(L) eps |P|; cond(L) of these small systems is < 1e4.
        np.testing.assert_allclose(P, P_ref, rtol=0.0, atol=1e-9 * np.abs(P_ref).max())
        np.testing.assert_array_equal(design.Q, Q)
        # recover_Q with the design's own P_0 gives Q back, whatever its off-diagonal block.
        back = recover_Q(A_m, B_m, design.P_1, design.P_2, P_0=design.P_0)
        np.testing.assert_allclose(back.Q, Q, rtol=0.0, atol=1e-9 * np.abs(Q).max())


@pytest.mark.parametrize(
    ("A_m", "B_m"),
    [
        (-20.0, 400.0),  # eigenvalues 10 +- 17.3i
        (20.0, -400.0),  # a real eigenvalue > 0
        (0.0, 400.0),  # undamped: on the imaginary axis
    ],
)
def test_design_from_Q_rejects_non_hurwitz(A_m, B_m):
    M = M_x_of(A_m * np.eye(2), B_m * np.eye(2))
    assert np.max(np.linalg.eigvals(M).real) >= -1e-12
    with pytest.raises(GainsError, match="not asymptotically stable"):
        design_from_Q(A_m, B_m, 1.0, dim=2)


@pytest.mark.parametrize(
    "Q",
    [-1.0, 0.0, [1.0, 1.0, 1.0, -1.0], np.ones((4, 4)), [[1.0, 0.5, 0, 0]] * 4],
    ids=["negative", "zero", "indefinite-diag", "singular", "nonsymmetric"],
)
def test_design_from_Q_rejects_bad_Q(Q):
    with pytest.raises(GainsError, match="Q"):
        design_from_Q(20.0, 400.0, Q, dim=2)


def test_design_from_Q_rejects_wrong_shape():
    with pytest.raises(GainsError, match="Q"):
        design_from_Q(20.0, 400.0, np.eye(3), dim=2)
    with pytest.raises(GainsError, match="A_m"):
        design_from_Q(np.eye(3), 400.0, np.eye(4), dim=2)
