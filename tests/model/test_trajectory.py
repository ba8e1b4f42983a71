"""Trajectories (analytic derivatives, the paper's Section 5 curves) and the
environment (eq. 5 contact, disturbances).

Central differences ``(p(t + h) - p(t - h)) / 2h`` have truncation error
``h^2/6 |p'''|`` and rounding error ``~2 eps |p| / h``; tolerances below are
those bounds times 10, computed from the trajectory's own amplitude and
frequency, so a wrong sign or factor (an error of order ``|p'|``) is many
orders of magnitude above them.
"""

from __future__ import annotations

import numpy as np
import pytest

from impedance.environment import (
    BandLimitedDisturbance,
    Disturbance,
    LinearContact,
    NoDisturbance,
    RotatingDisturbance,
)
from impedance.errors import InvalidInputError
from impedance.trajectory import (
    CallableTrajectory,
    CosineTrajectory,
    Trajectory,
    paper_constraint,
    paper_desired,
    paper_desired_as_printed,
)

EPS = np.finfo(float).eps
H = 1e-5
"""Central-difference step [s]."""


def fd_tol(scale: float, d3: float, h: float = H) -> float:
    """10 x (truncation h^2/6 |f'''| + rounding 4 eps |f| / h)."""
    return 10.0 * (h * h / 6.0 * d3 + 4.0 * EPS * scale / h)


def random_cosine(rng: np.random.Generator, m: int, common: bool = False) -> CosineTrajectory:
    """Per-axis frequencies and phases, or (``common``) one of each for all axes,
    which CosineTrajectory evaluates at a scalar time by a separate code path."""
    size = None if common else m
    return CosineTrajectory(
        offset=rng.uniform(-1.0, 1.0, m),
        amplitude=rng.uniform(-0.5, 0.5, m),
        omega=rng.uniform(0.5, 5.0, size),
        phase=rng.uniform(-np.pi, np.pi, size),
    )


# ------------------------------------------------------------------ cosine


@pytest.mark.parametrize("m", [1, 2, 3])
def test_cosine_derivatives_match_central_differences(rng, m):
    for _ in range(5):
        traj = random_cosine(rng, m)
        A, w = np.abs(traj.amplitude), traj.omega
        t = rng.uniform(-3.0, 10.0, 50)
        plus, minus, mid = traj.evaluate(t + H), traj.evaluate(t - H), traj.evaluate(t)
        scale_p = np.abs(traj.offset) + A
        # t +- H is itself rounded (by eps |t|), which moves p by |p'| eps |t|.
        t_round = 10.0 * 2.0 * EPS * np.abs(t)[:, None] / H
        fd_v = (plus.p - minus.p) / (2 * H)
        fd_a = (plus.v - minus.v) / (2 * H)
        tol_v = fd_tol(scale_p, A * w**3) + t_round * A * w
        tol_a = fd_tol(A * w, A * w**4) + t_round * A * w * w
        assert np.all(np.abs(fd_v - mid.v) <= tol_v)
        assert np.all(np.abs(fd_a - mid.a) <= tol_a)
        # a derivative off by a sign or a factor of 2 would not pass
        assert np.max(np.abs(mid.v)) > 1e3 * np.max(tol_v)


@pytest.mark.parametrize("common", [False, True])
def test_cosine_closed_form(rng, common):
    """The formulas themselves, against the definition written out per axis."""
    traj = random_cosine(rng, 2, common)
    for t in rng.uniform(0.0, 10.0, 20):
        point = traj.evaluate(t)
        for i in range(2):
            o, a, w, ph = traj.offset[i], traj.amplitude[i], traj.omega[i], traj.phase[i]
            assert point.p[i] == pytest.approx(o + a * np.cos(w * t + ph), abs=1e-15)
            assert point.v[i] == pytest.approx(-a * w * np.sin(w * t + ph), abs=1e-14)
            assert point.a[i] == pytest.approx(-a * w * w * np.cos(w * t + ph), abs=1e-13)


@pytest.mark.parametrize("common", [False, True])
def test_cosine_vectorised_equals_scalar(rng, common):
    """Equal up to the rounding of cos and sin (libm's scalar against NumPy's
    vectorised ones differ by an ulp or so)."""
    traj = random_cosine(rng, 2, common)
    t = rng.uniform(0.0, 10.0, 40)
    batch = traj.evaluate(t)
    assert batch.p.shape == batch.v.shape == batch.a.shape == (40, 2)
    scale = np.abs(traj.offset) + np.abs(traj.amplitude) * (1.0 + traj.omega + traj.omega**2)
    for k, tk in enumerate(t):
        single = traj.evaluate(float(tk))
        assert single.p.shape == (2,)
        for field in range(3):
            assert np.all(np.abs(batch[field][k] - single[field]) <= 4 * EPS * scale)
    grid = traj.evaluate(t.reshape(8, 5))
    np.testing.assert_array_equal(grid.p.reshape(40, 2), batch.p)


def test_cosine_scalars_broadcast_and_is_a_trajectory():
    traj = CosineTrajectory(offset=[1.0, 2.0], amplitude=0.0)
    assert isinstance(traj, Trajectory)
    assert traj.dim == 2
    point = traj.evaluate(3.0)
    np.testing.assert_array_equal(point.p, [1.0, 2.0])
    np.testing.assert_array_equal(point.v, [0.0, 0.0])


@pytest.mark.parametrize(
    "kwargs",
    [
        {"offset": [0.0, 0.35], "amplitude": [0.1, 0.1, 0.1]},
        {"offset": [0.0, 0.35], "amplitude": [0.1, np.nan]},
        {"offset": [0.0, 0.35], "amplitude": [0.1, 0.1], "omega": [1.0, 2.0, 3.0]},
        {"offset": [0.0, np.inf], "amplitude": [0.1, 0.1]},
    ],
)
def test_cosine_rejects_bad_parameters(kwargs):
    with pytest.raises(InvalidInputError, match="trajectory"):
        CosineTrajectory(**kwargs)


# --------------------------------------------------------- Section 5 curves

T_SECTION5 = np.linspace(0.0, 20.0, 20001)


def test_paper_desired_on_its_line():
    """x_d - y_d + 0.35 = 0 at all t; the terms are O(0.35), so rounding ~1e-16."""
    point = paper_desired().evaluate(T_SECTION5)
    residual = point.p[:, 0] - point.p[:, 1] + 0.35
    np.testing.assert_allclose(residual, 0.0, atol=4 * EPS)
    # the velocity and acceleration keep it on the line
    np.testing.assert_allclose(point.v[:, 0] - point.v[:, 1], 0.0, atol=4 * EPS)
    np.testing.assert_allclose(point.a[:, 0] - point.a[:, 1], 0.0, atol=4 * EPS)
    # and the formulas are the adopted reading: x_d = -0.1 cos 2t, y_d = 0.35 - 0.1 cos 2t
    c = np.cos(2.0 * T_SECTION5)
    np.testing.assert_allclose(point.p, np.c_[-0.1 * c, 0.35 - 0.1 * c], atol=4 * EPS)


def test_paper_constraint_on_its_line():
    point = paper_constraint().evaluate(T_SECTION5)
    residual = point.p[:, 0] - point.p[:, 1] + 0.25
    np.testing.assert_allclose(residual, 0.0, atol=4 * EPS)
    c = np.cos(2.0 * T_SECTION5)
    np.testing.assert_allclose(point.p, np.c_[0.05 - 0.1 * c, 0.3 - 0.1 * c], atol=4 * EPS)


def test_constraint_is_the_projection_of_the_desired_point():
    """r_e - r_d = (0.05, -0.05) at all t: along the line's normal (1, -1)/sqrt 2,
    length 0.05 sqrt 2 = 0.0707 m, so r_e is the orthogonal projection of r_d."""
    r_d = paper_desired().evaluate(T_SECTION5).p
    r_e = paper_constraint().evaluate(T_SECTION5).p
    np.testing.assert_allclose(r_e - r_d, np.broadcast_to([0.05, -0.05], r_d.shape), atol=4 * EPS)
    # the offset is orthogonal to the line direction (1, 1)
    np.testing.assert_allclose((r_e - r_d) @ [1.0, 1.0], 0.0, atol=4 * EPS)
    np.testing.assert_allclose(np.linalg.norm(r_e - r_d, axis=1), 0.05 * np.sqrt(2.0), rtol=1e-14)


def test_as_printed_desired_is_off_its_line():
    """x_d = +0.1 cos 2t: x_d - y_d + 0.35 = 0.2 cos 2t, zero only where cos 2t = 0."""
    point = paper_desired_as_printed().evaluate(T_SECTION5)
    residual = point.p[:, 0] - point.p[:, 1] + 0.35
    np.testing.assert_allclose(residual, 0.2 * np.cos(2.0 * T_SECTION5), atol=4 * EPS)
    assert np.max(np.abs(residual)) > 0.19
    np.testing.assert_allclose(point.p[:, 1], paper_desired().evaluate(T_SECTION5).p[:, 1])


# ------------------------------------------------------------ callable


def _callable_parts(w: float = 3.0):
    def p(t):
        return np.array([np.sin(w * t), 0.2 * t**3])

    def v(t):
        return np.array([w * np.cos(w * t), 0.6 * t**2])

    def a(t):
        return np.array([-w * w * np.sin(w * t), 1.2 * t])

    return p, v, a


def test_callable_trajectory_accepts_correct_functions(rng):
    p, v, a = _callable_parts()
    traj = CallableTrajectory(p, v, a, name="wave")
    assert isinstance(traj, Trajectory)
    assert traj.dim == 2
    t = rng.uniform(0.0, 3.0, 7)
    batch = traj.evaluate(t)
    assert batch.p.shape == (7, 2)
    for k, tk in enumerate(t):
        np.testing.assert_array_equal(batch.p[k], p(tk))
        np.testing.assert_array_equal(batch.v[k], v(tk))
        np.testing.assert_array_equal(batch.a[k], a(tk))
    single = traj.evaluate(1.5)
    np.testing.assert_array_equal(single.a, a(1.5))


@pytest.mark.parametrize(
    ("which", "label"),
    [("v_sign", "velocity"), ("v_factor", "velocity"), ("a_factor", "acceleration")],
)
def test_callable_trajectory_rejects_a_wrong_derivative(which, label):
    p, v, a = _callable_parts()
    if which == "v_sign":
        v_bad, a_bad = (lambda t: -v(t)), a
    elif which == "v_factor":
        v_bad, a_bad = (lambda t: 0.5 * v(t)), a
    else:
        v_bad, a_bad = v, (lambda t: 2.0 * a(t))
    with pytest.raises(InvalidInputError, match=f"the {label} function disagrees"):
        CallableTrajectory(p, v_bad, a_bad, name="bad")


def test_callable_trajectory_rejects_wrong_length():
    p, v, a = _callable_parts()
    with pytest.raises(InvalidInputError, match="expected shape"):
        CallableTrajectory(p, v, lambda t: np.r_[a(t), 0.0])


# ------------------------------------------------------------ contact (5)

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


# ------------------------------------------------------------ disturbances


def test_rotating_disturbance_has_constant_norm(rng):
    dist = RotatingDisturbance(amplitude=0.25, omega=5.0)
    assert isinstance(dist, Disturbance)
    assert dist.bound == 0.25
    t = rng.uniform(0.0, 100.0, 10_000)
    f = dist.force(t)
    assert f.shape == (10_000, 2)
    # cos^2 + sin^2 = 1 to a couple of ulps: the norm is the amplitude to ~4 eps.
    np.testing.assert_allclose(np.linalg.norm(f, axis=1), 0.25, rtol=4 * EPS, atol=0.0)
    np.testing.assert_allclose(f, 0.25 * np.c_[np.cos(5 * t), np.sin(5 * t)], atol=1e-15)
    np.testing.assert_allclose(dist.force(0.3), 0.25 * np.array([np.cos(1.5), np.sin(1.5)]))


@pytest.mark.parametrize("kwargs", [{"amplitude": -0.1}, {"amplitude": np.nan}, {"omega": np.inf}])
def test_rotating_disturbance_rejects_bad_parameters(kwargs):
    with pytest.raises(InvalidInputError):
        RotatingDisturbance(**kwargs)


@pytest.mark.parametrize(("bound", "dim"), [(0.25, 2), (1.0, 3)])
def test_band_limited_disturbance_is_bounded(rng, bound, dim):
    dist = BandLimitedDisturbance(bound=bound, cutoff=2.0, seed=7, dim=dim)
    assert isinstance(dist, Disturbance)
    t = rng.uniform(0.0, 1e4, 100_000)
    norm = np.linalg.norm(dist.force(t), axis=1)
    # The bound holds by the triangle inequality; rounding can exceed it by ~ulps.
    assert np.max(norm) <= bound * (1.0 + 1e-12)
    # ... and it is not trivially small: the random force uses a good part of it.
    assert np.max(norm) > 0.3 * bound


def test_band_limited_disturbance_is_seeded():
    t = np.linspace(0.0, 50.0, 5001)
    a = BandLimitedDisturbance(seed=3).force(t)
    b = BandLimitedDisturbance(seed=3).force(t)
    c = BandLimitedDisturbance(seed=4).force(t)
    np.testing.assert_array_equal(a, b)
    assert np.max(np.abs(a - c)) > 0.01  # a different seed, a visibly different force
    # scalar evaluation: the same numbers (to rounding of t = 50 * 125 / 5000)
    np.testing.assert_allclose(BandLimitedDisturbance(seed=3).force(t[125]), a[125], atol=1e-16)
    assert BandLimitedDisturbance(seed=3).force(t[125]).shape == (2,)


@pytest.mark.parametrize("cutoff", [0.5, 2.0, 5.0])
def test_band_limited_disturbance_has_no_content_above_cutoff(cutoff):
    """Hann-windowed FFT of a long record: the window's sidelobes fall as 1/k^3 in
    amplitude, so the leakage of a tone 0.5 cutoff away (hundreds of bins) is far
    below 1e-6 of the energy; a frequency above the cutoff would put O(1/components)
    of the energy there."""
    dist = BandLimitedDisturbance(bound=0.25, cutoff=cutoff, seed=11, components=12)
    fs = 20.0 * cutoff
    n = 2**16
    t = np.arange(n) / fs
    f = dist.force(t) * np.hanning(n)[:, None]
    power = np.sum(np.abs(np.fft.rfft(f, axis=0)) ** 2, axis=1)
    freq = np.fft.rfftfreq(n, 1.0 / fs)
    total = power.sum()
    assert total > 0.0
    assert power[freq > 1.5 * cutoff].sum() < 1e-6 * total
    # and the content really is spread below the cutoff, not at DC only
    assert power[(freq > 0.05 * cutoff) & (freq <= cutoff)].sum() > 0.9 * total


@pytest.mark.parametrize(
    "kwargs",
    [{"bound": -1.0}, {"cutoff": 0.0}, {"cutoff": np.inf}, {"components": 0}, {"components": 2.5}],
)
def test_band_limited_disturbance_rejects_bad_parameters(kwargs):
    with pytest.raises(InvalidInputError):
        BandLimitedDisturbance(**kwargs)


def test_no_disturbance_is_zero():
    dist = NoDisturbance(dim=3)
    assert isinstance(dist, Disturbance)
    assert dist.bound == 0.0
    np.testing.assert_array_equal(dist.force(1.0), np.zeros(3))
    np.testing.assert_array_equal(dist.force(np.linspace(0, 1, 7)), np.zeros((7, 3)))
    for t in (1.0, 1, np.float64(1.0), np.array(1.0)):  # a float takes a shortcut; same shape
        assert dist.force(t).shape == (3,), type(t)
