"""The Lyapunov design of Theorem 1, eq. (11) (impedance.control.adaptive.lyapunov).

Eq. (11): ``P M_x + M_x^T P = -Q`` with ``M_x = [[0, I], [-B_m, -A_m]]``. The
reference values are worked out by hand from the block form
(docs/paper-reading.md): with ``A_m = 20 I``, ``B_m = 400 I``, ``P_1 = 1.25 I``,
``P_2 = 6.56 I``,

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

from impedance.control.adaptive.lyapunov import (
    LyapunovDesign,
    design_from_Q,
    error_state_matrix,
    recover_Q,
)
from impedance.errors import GainsError

EPS = np.finfo(float).eps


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


def test_design_blocks_and_residual():
    """LyapunovDesign's blocks are P's quarters, and residual() is eq. (11)'s."""
    d = recover_Q(20.0, 400.0, 1.25, 6.56, dim=2)
    assert isinstance(d, LyapunovDesign)
    assert d.dim == 2
    np.testing.assert_array_equal(d.P_0, d.P[:2, :2])
    np.testing.assert_array_equal(d.P_1, d.P[:2, 2:])
    np.testing.assert_array_equal(d.P_2, d.P[2:, 2:])
    assert d.residual() == pytest.approx(np.max(np.abs(d.P @ d.M_x + d.M_x.T @ d.P + d.Q)), abs=0.0)
    assert d.residual() <= 1e-12 * 2649.0
    # A design whose Q is not P's: the residual shows it.
    wrong = LyapunovDesign(P=d.P, Q=2.0 * d.Q, M_x=d.M_x)
    assert wrong.residual() == pytest.approx(1000.0, rel=1e-12)


@pytest.mark.parametrize("value", [None, "x", True])
def test_lyapunov_refuses_non_numbers_with_a_gains_error(value):
    with pytest.raises(GainsError, match="A_m"):
        design_from_Q(value, 400.0, 1.0, dim=2)
    with pytest.raises(GainsError, match="Q"):
        design_from_Q(20.0, 400.0, value, dim=2)
    with pytest.raises(GainsError, match="P_1"):
        recover_Q(20.0, 400.0, value, 6.56, dim=2)
