"""Surface following (impedance.control.surface_following): the orientation
target from the measured force. Its blend is smooth and flat at both ends, it
falls back to the nominal target without force, it removes friction along a
tangent velocity and not along a normal one, and it refuses bad parameters
naming the scenario key."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from impedance.control.orientation import OrientationImpedance
from impedance.control.surface_following import SurfaceFollowing, blend_weight, tangent_gate
from impedance.errors import GainsError

DOWN = pin.rpy.rpyToMatrix(np.array([math.pi, 0.0, 0.0]))
"""The nominal target: the tool's z axis straight down."""


def _normal(polar_deg: float, azimuth_deg: float = 0.0) -> np.ndarray:
    p, a = np.radians(polar_deg), np.radians(azimuth_deg)
    return np.array([np.sin(p) * np.cos(a), np.sin(p) * np.sin(a), np.cos(p)])


def _angle_deg(a: np.ndarray, b: np.ndarray) -> float:
    return float(
        np.degrees(np.arccos(np.clip(a @ b / np.linalg.norm(a) / np.linalg.norm(b), -1, 1)))
    )


def test_without_force_the_target_is_the_nominal_one():
    follow = SurfaceFollowing()
    for dr in (np.zeros(3), np.array([0.1, -0.2, 0.05])):
        assert follow.target(DOWN, np.zeros(3), dr) is DOWN
    impedance = OrientationImpedance(DOWN, 400.0, 40.0, follow)
    assert np.array_equal(impedance.target_at(np.zeros(3), np.zeros(3)), DOWN)


@pytest.mark.parametrize("polar", [10.0, 30.0, 60.0])
def test_a_frictionless_press_turns_the_tool_axis_onto_minus_n(polar):
    """|f| >= force_scale: the tool axis of the target is -n to round-off, by the
    shortest rotation (the axis turns in the plane of the old axis and n)."""
    n = _normal(polar, 40.0)
    follow = SurfaceFollowing(force_scale=2.0)
    R = follow.target(DOWN, 20.0 * n, np.zeros(3))
    axis = R @ follow.tool_axis
    assert np.allclose(axis, -n, atol=1e-12)
    assert np.allclose(R.T @ R, np.eye(3), atol=1e-12)
    rotation = pin.log3(R @ DOWN.T)
    assert abs(rotation @ n) < 1e-12
    assert abs(rotation @ DOWN[:, 2]) < 1e-12  # shortest


def test_the_blend_is_smooth_and_flat_at_both_ends():
    """w(0) = 0, w(f_s) = 1, monotone, its slope bounded by 35/16 / f_s (the
    septic's peak) and zero at both ends: the target leaves R_0 and reaches the
    measured normal without a kink as the force grows."""
    f_s = 2.0
    f = np.linspace(0.0, 3.0, 30001)
    w = blend_weight(f, f_s)
    assert w[0] == 0.0
    assert np.all(w[f >= f_s] == 1.0)
    slope = np.diff(w) / np.diff(f)
    assert np.all(slope >= -1e-9)  # monotone up to round-off near w = 1
    assert slope.max() <= 35.0 / 16.0 / f_s * (1 + 1e-6)
    assert slope[0] < 1e-9
    assert abs(slope[np.searchsorted(f, f_s) - 1]) < 1e-6
    # the target's tilt follows w: half-way at the septic's midpoint
    n = _normal(30.0)
    follow = SurfaceFollowing(force_scale=f_s)
    tilt = [
        _angle_deg(follow.target(DOWN, x * n, np.zeros(3))[:, 2], DOWN[:, 2]) for x in f[::1000]
    ]
    assert np.allclose(tilt, 30.0 * w[::1000], atol=1e-9)


def test_the_target_is_lipschitz_in_the_force():
    """A small change of the measured force moves the target by a bounded angle
    (the target is a smooth function of f, no filter state): 1 mN at any force
    from 0 to 20 N moves it by < 0.05 deg."""
    follow = SurfaceFollowing(force_scale=2.0)
    rng = np.random.default_rng(0)
    n = _normal(30.0, 70.0)
    for size in np.linspace(0.0, 20.0, 41):
        f = size * n + rng.normal(scale=0.3, size=3) * size / 20.0
        df = rng.normal(size=3)
        df *= 1e-3 / np.linalg.norm(df)
        a = follow.target(DOWN, f, np.zeros(3))
        b = follow.target(DOWN, f + df, np.zeros(3))
        assert np.degrees(np.linalg.norm(pin.log3(a @ b.T))) < 0.05


def test_friction_along_a_tangent_velocity_is_removed():
    """Sliding on a still surface: f = f_n n - mu f_n v/|v|, v tangent. f/|f| is
    atan(mu) = 16.7 deg off n; with slip_speed the estimate is within
    atan(mu v_s^2 / (v^2 + v_s^2)) of n."""
    n, mu, f_n = _normal(30.0, 120.0), 0.3, 50.0
    tangent = np.cross(n, [0.0, 0.0, 1.0])
    v = 0.15 * tangent / np.linalg.norm(tangent)
    f = f_n * n - mu * f_n * v / np.linalg.norm(v)
    raw = SurfaceFollowing(slip_speed=0.0).target(DOWN, f, v)[:, 2]
    assert _angle_deg(raw, -n) == pytest.approx(np.degrees(np.arctan(mu)), abs=1e-9)
    v_s = 0.01
    compensated = SurfaceFollowing(slip_speed=v_s).target(DOWN, f, v)[:, 2]
    left = mu * v_s**2 / (0.15**2 + v_s**2)
    assert _angle_deg(compensated, -n) <= np.degrees(np.arctan(left)) * 1.01
    assert _angle_deg(compensated, -n) < 0.1


def test_a_velocity_along_the_force_is_not_taken_as_friction():
    """Pressing in along n (|cos(f, v)| >= 0.85): nothing is removed, the
    estimate is f/|f| (removing f along v would remove the normal force)."""
    n = _normal(30.0)
    f = 40.0 * n + np.array([2.0, -1.0, 0.0])  # a little friction of the slip there is
    v = -0.1 * n
    follow = SurfaceFollowing(slip_speed=0.01)
    assert np.array_equal(follow.normal(f, v), f)
    assert tangent_gate(0.85) == 0.0
    assert tangent_gate(0.6) == 1.0
    gates = [tangent_gate(c) for c in np.linspace(0.0, 1.0, 101)]
    assert np.all(np.diff(gates) <= 0.0)


@pytest.mark.parametrize(
    ("kwargs", "key"),
    [
        ({"force_scale": 0.0}, "orientation.force_scale"),
        ({"force_scale": -1.0}, "orientation.force_scale"),
        ({"force_scale": math.nan}, "orientation.force_scale"),
        ({"slip_speed": -0.1}, "orientation.slip_speed"),
        ({"slip_speed": math.inf}, "orientation.slip_speed"),
        ({"tool_axis": [0.0, 0.0, 0.0]}, "orientation.tool_axis"),
    ],
)
def test_bad_parameters_are_refused_naming_the_key(kwargs, key):
    with pytest.raises(GainsError, match=key.replace(".", r"\.")):
        SurfaceFollowing(**kwargs)


def test_the_orientation_impedance_refuses_a_follow_that_is_not_one():
    with pytest.raises(GainsError, match="SurfaceFollowing"):
        OrientationImpedance(DOWN, 400.0, 40.0, follow="yes")
