"""The unilateral normal laws (impedance.environment.normal_law): zero out of
contact, never negative, continuous where the model says so, the work over a
closed penetration cycle, and the switching function the simulator's events use."""

from __future__ import annotations

import numpy as np
import pytest

from impedance.environment.normal_law import HuntCrossley, KelvinVoigt
from impedance.errors import InvalidInputError

K = 5000.0
LAWS = {
    "kelvin_voigt": KelvinVoigt(K),
    "kelvin_voigt_damped": KelvinVoigt(K, 50.0),
    "hunt_crossley": HuntCrossley(2e5, 1.5),
    "hunt_crossley_damped": HuntCrossley(2e5, 1.5, 0.8),
    "hunt_crossley_soft": HuntCrossley(300.0, 0.5, 0.8),  # nu < 1
}
LOSSLESS = ("kelvin_voigt", "hunt_crossley")


@pytest.fixture(params=list(LAWS))
def law(request):
    return LAWS[request.param]


def _grid(rng, n=4000):
    """Penetrations across the surface [m] and rates [m/s], as arrays and as floats."""
    delta = rng.uniform(-0.03, 0.03, n)
    ddelta = rng.uniform(-3.0, 3.0, n)
    return delta, ddelta


def test_zero_out_of_contact(law, rng):
    delta, ddelta = _grid(rng)
    out = delta <= 0.0
    np.testing.assert_array_equal(law.force(delta[out], ddelta[out]), 0.0)
    for d, dd in zip(delta[out][:50], ddelta[out][:50], strict=True):
        assert law.force(float(d), float(dd)) == 0.0
    # on the surface itself, moving in or out
    for dd in (-1.0, 0.0, 1.0):
        assert law.force(0.0, dd) == 0.0


def test_never_negative(law, rng):
    delta, ddelta = _grid(rng)
    forces = law.force(delta, ddelta)
    assert np.all(forces >= 0.0)
    assert np.any(forces > 0.0)  # the grid does reach the pushing region
    # the unclamped branch does pull somewhere: the clamp is what prevents it
    assert np.any(law.branch(delta, ddelta) < 0.0)


def test_floats_and_arrays_agree(law, rng):
    delta, ddelta = _grid(rng, 300)
    for fn in (law.force, law.branch, law.contact):
        batch = fn(delta, ddelta)
        one = np.array([fn(float(d), float(dd)) for d, dd in zip(delta, ddelta, strict=True)])
        np.testing.assert_allclose(one, batch, rtol=1e-14, atol=1e-12)


def test_contact_function_is_positive_exactly_where_the_law_pushes(law, rng):
    """Its sign is the contact state the simulator integrates; in contact the
    smooth branch is the force itself."""
    delta, ddelta = _grid(rng)
    inside = law.contact(delta, ddelta) > 0.0
    forces = law.force(delta, ddelta)
    np.testing.assert_array_equal(inside, forces > 0.0)
    np.testing.assert_allclose(law.branch(delta, ddelta)[inside], forces[inside], rtol=1e-14)


@pytest.mark.parametrize("name", ["kelvin_voigt", "hunt_crossley", "hunt_crossley_damped"])
def test_continuous_at_the_surface(name):
    """Without damping (and for Hunt–Crossley with it) the force tends to 0 as
    the penetration does, whatever the rate: no jump at impact."""
    law = LAWS[name]
    for rate in (-0.5, 0.0, 0.5):
        small = [float(law.force(h, rate)) for h in (1e-6, 1e-9, 1e-12)]
        assert small[0] < 10.0  # [N] at a micrometre
        assert small[-1] <= 1e-6 * max(small[0], 1e-12) + 1e-7
        assert law.force(-1e-12, rate) == 0.0


def test_damped_kelvin_voigt_jumps_at_impact_as_the_model_says():
    """Kelvin–Voigt with damping: at δ = 0⁺ moving in at δ̇ it pushes D_e δ̇
    (the jump the model has), moving out it gives nothing."""
    law = LAWS["kelvin_voigt_damped"]
    for rate in (0.01, 0.2, 1.0):
        assert law.force(1e-15, rate) == pytest.approx(law.damping * rate, rel=1e-9)
        assert law.force(-1e-15, rate) == 0.0
    assert law.force(1e-15, -0.2) == 0.0


@pytest.mark.parametrize("name", ["kelvin_voigt_damped", "hunt_crossley_damped"])
def test_continuous_where_the_clamp_opens(name):
    """Leaving fast, the unclamped force crosses zero inside the material: the
    clamp opens there continuously (the force tends to 0 from above)."""
    law = LAWS[name]
    delta = 0.01
    if isinstance(law, KelvinVoigt):
        release = -law.stiffness * delta / law.damping  # K d + D dd = 0
    else:
        release = -1.0 / (1.5 * law.damping)  # 1 + 3/2 d dd = 0
    for h in (1e-3, 1e-6, 1e-9):
        assert law.force(delta, release + h) > 0.0
        assert law.force(delta, release - h) == 0.0
    assert law.force(delta, release + 1e-9) < 1e-5


def _cycle_work(law, depth=0.02, period=0.5, samples=200_001):
    """Work [J] of the surface's force on the tip over one penetration cycle
    δ(t) = depth sin²(π t / period) (in and out again): -∫ f_n δ̇ dt."""
    t = np.linspace(0.0, period, samples)
    delta = depth * np.sin(np.pi * t / period) ** 2
    ddelta = depth * (np.pi / period) * np.sin(2.0 * np.pi * t / period)
    power = -law.force(delta, ddelta) * ddelta
    return float(np.trapezoid(power, t)), t, delta, ddelta


@pytest.mark.parametrize("name", LOSSLESS)
def test_lossless_laws_return_all_the_work(name):
    """Without damping the force is a function of δ alone: a potential, so the
    work over a closed cycle is zero (to the quadrature's error, ~1e-10 of the
    stored energy here)."""
    law = LAWS[name]
    work, *_ = _cycle_work(law)
    scale = float(law.force(0.02, 0.0)) * 0.02  # [J], above the energy stored at 2 cm
    assert abs(work) <= 1e-8 * scale, (work, scale)


def test_damped_kelvin_voigt_dissipates_at_most_its_viscous_work():
    """-D_e ∫ δ̇² dt <= W <= 0: the clamp only removes the pulling part."""
    law = LAWS["kelvin_voigt_damped"]
    work, t, _, ddelta = _cycle_work(law)
    viscous = law.damping * float(np.trapezoid(ddelta**2, t))
    assert work < -0.5 * viscous < 0.0
    assert work >= -viscous * (1 + 1e-9)


def test_damped_hunt_crossley_dissipates_its_viscous_work():
    """W = -3/2 d K ∫ δ^ν δ̇² dt when the clamp never opens (a slow cycle)."""
    law = LAWS["hunt_crossley_damped"]
    work, t, delta, ddelta = _cycle_work(law, period=2.0)
    assert np.all(1.0 + 1.5 * law.damping * ddelta > 0.0)  # the clamp stays shut
    expected = -1.5 * law.damping * law.stiffness * np.trapezoid(delta**1.5 * ddelta**2, t)
    assert work < 0.0
    assert work == pytest.approx(expected, rel=1e-6)


@pytest.mark.parametrize(
    ("make", "key"),
    [
        (lambda: KelvinVoigt(-5000.0), "environment.stiffness"),
        (lambda: KelvinVoigt(0.0), "environment.stiffness"),
        (lambda: KelvinVoigt(5000.0, -1.0), "environment.damping"),
        (lambda: HuntCrossley(-1.0), "environment.stiffness"),
        (lambda: HuntCrossley(1e5, 0.0), "environment.exponent"),
        (lambda: HuntCrossley(1e5, -1.5), "environment.exponent"),
        (lambda: HuntCrossley(1e5, 1.5, -0.1), "environment.damping"),
        (lambda: KelvinVoigt(float("nan")), "environment.stiffness"),
        (lambda: KelvinVoigt("5000"), "environment.stiffness"),
    ],
)
def test_bad_parameters_name_the_key(make, key):
    with pytest.raises(InvalidInputError, match=key.replace(".", r"\.")):
        make()


def test_descriptions():
    assert LAWS["kelvin_voigt_damped"].as_dict() == {
        "kind": "kelvin_voigt",
        "stiffness": 5000.0,
        "damping": 50.0,
    }
    assert LAWS["hunt_crossley_damped"].as_dict() == {
        "kind": "hunt_crossley",
        "stiffness": 2e5,
        "exponent": 1.5,
        "damping": 0.8,
    }
