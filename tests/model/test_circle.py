"""The trajectory kind ``circle`` (impedance.model.circle): its derivatives are
those of its position, it is C² through its phase changes (approach, spin-up,
cruise, spin-down, leave), it turns the laps it is given, and it refuses what
does not make a circle, naming the key."""

from __future__ import annotations

import math

import numpy as np
import pytest

from impedance.errors import InvalidInputError
from impedance.model.circle import CircleTrajectory

WIPE = {
    "times": [0.5, 2.0, 8.5, 9.5],
    "points": [[0.555, 0.0, 0.53], [0.555, 0.0, 0.53]],
    "centre": [0.45, 0.0, 0.47],
    "radius": 0.07,
    "axis": [0.0, 0.0, 1.0],
    "start_direction": [1.0, 0.0, 0.0],
    "laps": 2.0,
    "ramp": 0.5,
}
HELIX = {
    **WIPE,
    "axis": [0.0, 1.0, 0.0],
    "start_direction": [-0.5, 0.0, 0.866],
    "laps": 1 / 6,
    "pitch": 0.19,
}


@pytest.mark.parametrize("spec", [WIPE, HELIX], ids=["circle", "helix"])
def test_the_derivatives_are_the_positions(spec):
    c = CircleTrajectory(**spec)
    t = np.linspace(0.0, 10.0, 100001)
    point = c.evaluate(t)
    h = t[1] - t[0]
    assert np.max(np.abs(np.gradient(point.p, h, axis=0) - point.v)) < 1e-6
    assert np.max(np.abs(np.gradient(point.v, h, axis=0) - point.a)) < 1e-5
    for k in (0, 15000, 20000, 22000, 50000, 82000, 85000, 90000, 99000):  # scalar = array
        one = c.evaluate(float(t[k]))
        for a, b in zip(one, point, strict=True):
            assert np.allclose(a, b[k], rtol=0.0, atol=1e-14)


def test_it_turns_its_laps_on_its_circle_and_rests_at_its_points():
    c = CircleTrajectory(**WIPE)
    phi = c.angle(8.5)[0]
    assert phi == pytest.approx(2 * 2 * math.pi, abs=1e-12)
    assert c.rate == pytest.approx(4 * math.pi / 6.0)
    t = np.linspace(2.0, 8.5, 2001)
    p = c.evaluate(t).p
    assert np.allclose(np.linalg.norm(p - WIPE["centre"], axis=1), 0.07, atol=1e-12)
    for when, where in ((0.0, 0), (0.5, 0), (9.5, 1), (12.0, 1)):
        point = c.evaluate(when)
        assert np.allclose(point.p, WIPE["points"][where])
        assert not point.v.any()
    # continuous acceleration through every phase change (C2; the septics are C3)
    for when in (2.0, 2.5, 8.0, 8.5):
        jump = c.evaluate(when + 1e-9).a - c.evaluate(when - 1e-9).a
        assert np.max(np.abs(jump)) < 1e-6


@pytest.mark.parametrize(
    ("change", "key"),
    [
        ({"times": [0.5, 2.0, 1.0, 9.5]}, "circle times"),
        ({"points": [[0.0, 0.0, 0.0]]}, "circle points"),
        ({"radius": 0.0}, "circle radius"),
        ({"radius": math.nan}, "circle radius"),
        ({"axis": [0.0, 0.0, 0.0]}, "circle axis"),
        ({"start_direction": [0.0, 0.0, 2.0]}, "circle start_direction"),
        ({"laps": 0.0}, "circle laps"),
        ({"ramp": 0.0}, "circle ramp"),
        ({"ramp": 4.0}, "circle ramp"),
        ({"laps": 1e4}, "circle:"),
    ],
)
def test_what_is_not_a_circle_is_refused(change, key):
    with pytest.raises(InvalidInputError, match=key):
        CircleTrajectory(**{**WIPE, **change})
