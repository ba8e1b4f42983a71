"""Waypoint trajectories (impedance.model.waypoints): at rest at every waypoint,
three times continuously differentiable, derivatives checked by differences."""

from __future__ import annotations

import numpy as np
import pytest

from impedance.errors import InvalidInputError
from impedance.model.waypoints import WaypointTrajectory

TIMES = [0.5, 2.0, 3.0, 7.0]
POINTS = [[-0.1, 0.35], [-0.1, 0.28], [-0.1, 0.28], [0.1, 0.28]]
PATH = WaypointTrajectory(TIMES, POINTS)


def test_at_rest_on_every_waypoint_and_outside():
    for t, p in zip(TIMES, POINTS, strict=True):
        point = PATH.evaluate(float(t))
        np.testing.assert_allclose(point.p, p, rtol=0, atol=1e-15)
        np.testing.assert_array_equal(point.v, 0.0)
        np.testing.assert_array_equal(point.a, 0.0)
    for t in (-1.0, 0.0, 9.0):
        point = PATH.evaluate(t)
        np.testing.assert_array_equal(point.p, POINTS[0] if t < 1 else POINTS[-1])
        np.testing.assert_array_equal(point.v, 0.0)


def test_derivatives_by_central_differences():
    """h = 1e-5: truncation ~h² |p'''| ~ 1e-9, rounding ~1e-16 / h ~ 1e-11."""
    h = 1e-5
    for t in np.linspace(0.4, 7.2, 97):
        p0, p1 = PATH.evaluate(t - h), PATH.evaluate(t + h)
        point = PATH.evaluate(float(t))
        np.testing.assert_allclose((p1.p - p0.p) / (2 * h), point.v, rtol=0, atol=1e-8)
        np.testing.assert_allclose((p1.v - p0.v) / (2 * h), point.a, rtol=0, atol=1e-7)


def test_the_jerk_is_continuous_at_the_waypoints():
    """The septic's jerk is zero at both ends of a move: the acceleration's
    one-sided difference quotients at a waypoint are O(h) (a tenth for h ten
    times smaller), where a quintic's would tend to its end jerk 60 Δp / T³."""
    for k in (1, 3):  # the ends of the approach and of the slide
        t = TIMES[k]
        quintic_jerk = (
            60
            * np.max(np.abs(np.subtract(POINTS[k], POINTS[k - 1])))
            / (TIMES[k] - TIMES[k - 1]) ** 3
        )
        for side in (-1.0, 1.0):
            quotient = [
                np.max(np.abs(PATH.evaluate(t + side * h).a - PATH.evaluate(t).a)) / h
                for h in (1e-3, 1e-4)
            ]
            assert quotient[0] < 0.05 * quintic_jerk
            assert quotient[1] < 0.15 * quotient[0] + 1e-12


def test_one_time_and_many_agree():
    times = np.linspace(-1.0, 9.0, 401)
    batch = PATH.evaluate(times)
    for k in range(0, 401, 7):
        one = PATH.evaluate(float(times[k]))
        for a, b in zip(one, batch, strict=True):
            np.testing.assert_allclose(a, b[k], rtol=0, atol=1e-14)
    assert batch.p.shape == (401, 2)


def test_peak_speed_is_35_16_of_the_mean():
    times = np.linspace(3.0, 7.0, 40001)
    speed = np.abs(PATH.evaluate(times).v[:, 0])
    assert speed.max() == pytest.approx(35 / 16 * 0.2 / 4.0, rel=1e-6)


@pytest.mark.parametrize(
    ("times", "points", "match"),
    [
        ([1.0, 1.0], [[0, 0], [1, 1]], "strictly increasing"),
        ([2.0, 1.0], [[0, 0], [1, 1]], "strictly increasing"),
        ([1.0, 2.0], [[0, 0]], "one point per time"),
        ([], [], "list of times"),
        ([1.0, np.nan], [[0, 0], [1, 1]], "finite"),
        ([1.0, 2.0], [["a", 0], [1, 1]], "numbers"),
    ],
)
def test_bad_waypoints(times, points, match):
    with pytest.raises(InvalidInputError, match=match):
        WaypointTrajectory(times, points)


def test_description():
    assert PATH.as_dict() == {"kind": "waypoints", "times": TIMES, "points": POINTS}
    assert PATH.dim == 2
