"""Trajectories (impedance.model.trajectory): cosine and callable
trajectories, their analytic derivatives and the Trajectory protocol.

The paper's Section 5 curves are in test_paper.py.

Central differences ``(p(t + h) - p(t - h)) / 2h`` have truncation error
``h^2/6 |p'''|`` and rounding error ``~2 eps |p| / h``; tolerances below are
those bounds times 10, computed from the trajectory's own amplitude and
frequency, so a wrong sign or factor (an error of order ``|p'|``) is many
orders of magnitude above them.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from impedance.errors import InvalidInputError
from impedance.model.trajectory import (
    CallableTrajectory,
    CosineTrajectory,
    Trajectory,
    TrajectoryPoint,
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


def test_callable_trajectory_evaluates_arrays_of_times_point_by_point(rng):
    p, v, a = _callable_parts()
    traj = CallableTrajectory(p, v, a)
    t = rng.uniform(0.0, 2.0, (3, 4))
    grid = traj.evaluate(t)
    assert isinstance(grid, TrajectoryPoint)
    assert grid.p.shape == grid.v.shape == grid.a.shape == (3, 4, 2)
    for idx in np.ndindex(3, 4):
        np.testing.assert_array_equal(grid.v[idx], v(t[idx]))


# ------------------------------------------------------------ description


def test_cosine_as_dict_describes_it(rng):
    """as_dict is JSON-friendly and rebuilds a trajectory with the same values."""
    traj = random_cosine(rng, 3)
    data = traj.as_dict()
    assert data["kind"] == "cosine"
    text = json.dumps(data)
    rebuilt = CosineTrajectory(**{k: v for k, v in json.loads(text).items() if k != "kind"})
    t = rng.uniform(0.0, 10.0, 25)
    for a, b in zip(rebuilt.evaluate(t), traj.evaluate(t), strict=True):
        np.testing.assert_array_equal(a, b)


def test_cosine_parameters_are_read_only_copies():
    offset = np.array([0.0, 0.35])
    traj = CosineTrajectory(offset=offset, amplitude=[-0.1, -0.1], omega=2.0)
    offset[0] = 5.0
    assert traj.offset[0] == 0.0
    with pytest.raises(ValueError, match="read-only"):
        traj.amplitude[0] = 1.0
