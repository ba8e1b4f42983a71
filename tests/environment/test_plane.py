"""The unilateral plane (impedance.environment.plane): the force it exerts on
the tip, of any task dimension, fixed or moving; its gap and branches as the
simulator uses them; bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest

from impedance.environment import (
    Contact,
    HuntCrossley,
    KelvinVoigt,
    RegularisedCoulomb,
    UnilateralPlane,
)
from impedance.errors import InvalidInputError
from impedance.model.trajectory import CallableTrajectory, CosineTrajectory, TrajectoryPoint

NORMAL = np.array([0.6, 0.8])
POINT = np.array([0.1, 0.3])


def plane(law=None, mu=0.3, rest=POINT, normal=NORMAL):
    law = KelvinVoigt(5000.0, 50.0) if law is None else law
    friction = RegularisedCoulomb(mu, 5e-3) if mu > 0 else None
    return UnilateralPlane(rest, normal, law, friction)


def _states(rng, n=400, dim=2):
    return rng.uniform(0.0, 5.0, n), rng.uniform(-0.2, 0.6, (n, dim)), rng.normal(0, 0.1, (n, dim))


def test_is_a_contact_of_the_task_dimension():
    surface = plane()
    assert isinstance(surface, Contact)
    assert surface.unilateral is True
    assert surface.dim == 2
    np.testing.assert_allclose(np.linalg.norm(surface.normal), 1.0, rtol=1e-15)
    np.testing.assert_array_equal(surface.rest_position(2.0), POINT)


def test_force_is_the_normal_law_plus_friction(rng):
    """f = f_n n + f_t with f_n the law's force of δ = -nᵀ(r - p₀), δ̇ = -nᵀ ṙ,
    and f_t the friction of the slip (I - n nᵀ) ṙ."""
    surface = plane()
    law, friction, n = surface.law, surface.friction, surface.normal
    t, r, dr = _states(rng)
    f = surface.force(t, r, dr)
    delta = -(r - POINT) @ n
    ddelta = -(dr @ n)
    f_n = law.force(delta, ddelta)
    slip = dr - np.outer(dr @ n, n)
    expected = np.outer(f_n, n) + friction.force(f_n, slip)
    np.testing.assert_allclose(f, expected, rtol=1e-13, atol=1e-12)
    assert np.any(f_n > 0.0)  # both sides of the surface sampled
    assert np.any(f_n == 0.0)
    # never pulls: the normal component is the law's, >= 0; friction is tangential
    np.testing.assert_allclose(f @ n, f_n, rtol=1e-12, atol=1e-10)
    assert np.all(f @ n >= -1e-10)
    # one sample at a time gives the same numbers (the simulator's float path)
    for k in range(0, 400, 37):
        np.testing.assert_allclose(surface.force(t[k], r[k], dr[k]), f[k], rtol=1e-13, atol=1e-12)


def test_out_of_contact_no_force_at_all(rng):
    surface = plane()
    t, r, dr = _states(rng)
    apart = (r - POINT) @ surface.normal > 0.0
    np.testing.assert_array_equal(surface.force(t, r, dr)[apart], 0.0)


def test_gap_and_branches(rng):
    """The gap is negative exactly where the surface pushes; on the branch of
    its own sign the force is the physical one (touching: the unclamped law,
    else zero); without damping the gap is the signed distance nᵀ(r - p₀)."""
    surface = plane()
    t, r, dr = _states(rng)
    gap = surface.gap(t, r, dr)
    f = surface.force(t, r, dr)
    touching = gap < 0.0
    np.testing.assert_array_equal(touching, f @ surface.normal > 0.0)
    np.testing.assert_allclose(surface.force(t, r, dr, touching), f, rtol=1e-13, atol=1e-12)
    np.testing.assert_array_equal(surface.force(t, r, dr, False), 0.0)
    lossless = plane(KelvinVoigt(5000.0), mu=0.0)
    np.testing.assert_allclose(lossless.gap(t, r, dr), (r - POINT) @ lossless.normal, rtol=1e-14)
    for k in range(0, 400, 41):
        assert lossless.gap(t[k], r[k], dr[k]) == pytest.approx(float(lossless.gap(t, r, dr)[k]))
    assert surface.penetration(t, r) == pytest.approx(np.maximum(-((r - POINT) @ NORMAL), 0.0))


def test_moving_plane_uses_the_relative_velocity(rng):
    """A plane translating with p₀(t): penetration from p₀(t), rates relative to ṗ₀(t)."""
    rest = CosineTrajectory(offset=POINT, amplitude=[0.0, 0.02], omega=3.0)
    surface = plane(rest=rest)
    t, r, dr = _states(rng)
    point = rest.evaluate(t)
    relative = dr - point.v
    fixed = plane()  # the same plane, fixed: shift the tip instead
    expected = fixed.force(t, r - point.p + POINT, relative)
    np.testing.assert_allclose(surface.force(t, r, dr), expected, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(
        surface.gap(t, r, dr), fixed.gap(t, r - point.p + POINT, relative), rtol=1e-12
    )
    for k in range(0, 400, 53):  # one sample at a time (the simulator's float path)
        np.testing.assert_allclose(
            surface.force(float(t[k]), r[k], dr[k]), expected[k], rtol=1e-12, atol=1e-12
        )


def test_three_dimensional_task(rng):
    """A tilted plane for a 3-D task (the Panda's, when it lands): the same law."""
    n = np.array([0.0, -0.6, 0.8])
    surface = UnilateralPlane([0.4, 0.0, 0.2], n, HuntCrossley(1e6, 1.5, 0.5))
    t, r, dr = _states(rng, dim=3)
    f = surface.force(t, r, dr)
    assert f.shape == (400, 3)
    delta = -(r - [0.4, 0.0, 0.2]) @ n
    np.testing.assert_allclose(f, np.outer(surface.law.force(delta, -(dr @ n)), n), atol=1e-12)


def test_description_is_json():
    rest = CosineTrajectory(offset=POINT, amplitude=[0.0, 0.02], omega=3.0)
    described = plane(rest=rest).as_dict()
    assert json.loads(json.dumps(described)) == described
    assert described["kind"] == "plane"
    assert described["normal"] == pytest.approx(NORMAL.tolist())
    assert described["law"]["kind"] == "kelvin_voigt"
    assert described["friction"] == {"kind": "regularised_coulomb", "mu": 0.3, "speed": 5e-3}
    assert described["rest"]["amplitude"] == [0.0, 0.02]
    assert plane(mu=0.0).as_dict()["friction"] is None


@pytest.mark.parametrize(
    ("normal", "match"),
    [
        ([0.0, 0.0], "nonzero"),
        ([1e-15, 0.0], "nonzero"),
        ([1.0, 0.0, 0.0], r"expected shape \(2,\)"),
        ([float("nan"), 1.0], "finite"),
        (CosineTrajectory(offset=[0.0, 1.0], amplitude=[0.1, 0.0], omega=1.0), "constant"),
        (
            CallableTrajectory(
                lambda t: np.array([np.sin(t), np.cos(t)]),
                lambda t: np.array([np.cos(t), -np.sin(t)]),
                lambda t: np.array([-np.sin(t), -np.cos(t)]),
            ),
            "constant",
        ),
    ],
    ids=["zero", "tiny", "wrong-size", "nan", "rotating-cosine", "rotating-callable"],
)
def test_bad_normal_names_the_key(normal, match):
    with pytest.raises(InvalidInputError, match=rf"environment\.normal.*{match}"):
        plane(normal=normal)


def test_a_constant_normal_trajectory_is_accepted():
    """A normal given as a trajectory that does not change (zero amplitude) is a normal."""
    constant = CosineTrajectory(offset=[0.0, 2.0], amplitude=[0.0, 0.0], omega=1.0)
    np.testing.assert_array_equal(plane(normal=constant).normal, [0.0, 1.0])


def test_bad_parts_are_refused():
    with pytest.raises(InvalidInputError, match=r"environment\.law"):
        UnilateralPlane(POINT, NORMAL, law="kelvin_voigt")  # type: ignore[arg-type]
    with pytest.raises(InvalidInputError, match=r"environment\.friction"):
        UnilateralPlane(POINT, NORMAL, KelvinVoigt(1.0), friction=0.3)  # type: ignore[arg-type]


class _Escaping:
    """A surface point that leaves for infinity at t = 2 s (a user trajectory
    that does not check its values)."""

    dim = 2

    def evaluate(self, t):
        p = np.where(np.asarray(t)[..., None] < 2.0, POINT, np.inf)
        return TrajectoryPoint(p, np.zeros_like(p), np.zeros_like(p))


def test_a_non_finite_surface_gives_a_non_finite_force():
    """The simulator stops on it (tests/sim/test_events.py); the model does not hide it."""
    surface = plane(rest=_Escaping())
    assert np.all(np.isfinite(surface.force(1.0, np.array([0.0, 0.29]), np.zeros(2))))
    assert not np.all(np.isfinite(surface.force(3.0, np.array([0.0, 0.29]), np.zeros(2))))


def test_a_plane_knows_whether_it_moves():
    """``fixed``: a vector point, or a cosine point of zero amplitude or frequency;
    a point with an amplitude and a frequency moves."""
    law = KelvinVoigt(1000.0)
    assert UnilateralPlane([0.0, 0.3], [0.0, 1.0], law).fixed
    still = CosineTrajectory(offset=[0.0, 0.3], amplitude=[0.0, 0.01], omega=0.0)
    assert UnilateralPlane(still, [0.0, 1.0], law).fixed
    moving = CosineTrajectory(offset=[0.0, 0.3], amplitude=[0.0, 0.01], omega=1.0)
    assert not UnilateralPlane(moving, [0.0, 1.0], law).fixed
