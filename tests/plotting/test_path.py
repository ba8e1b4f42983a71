"""The tip's path in the task space (impedance.plotting.path): what it draws,
in 2-D and 3-D, and which runs it refuses."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import dataclasses

import numpy as np
import pytest

from impedance import plotting
from impedance.errors import InvalidInputError
from tests.support.result_factory import make_arrays, make_result


def lines_by_label(ax):
    return {line.get_label(): line for line in ax.get_lines()}


def test_path_in_the_plane():
    """Tip, desired path and the constraint's rest points, as x-y curves on
    equal axes; the tip above the desired path, which is a wide band beneath."""
    res = make_result(n_samples=80)
    fig = plotting.path_figure(res)
    (ax,) = fig.axes
    lines = lines_by_label(ax)
    tip, desired = lines["tip $r$"], lines["desired $r_d$"]
    rest = lines["constraint: rest point $r_e(t)$"]
    for line, arr in ((tip, res.r), (desired, res.r_d), (rest, res.r_e)):
        np.testing.assert_array_equal(line.get_xdata(), arr[:, 0])
        np.testing.assert_array_equal(line.get_ydata(), arr[:, 1])
    assert tip.get_zorder() > desired.get_zorder()
    assert desired.get_linewidth() > tip.get_linewidth()
    np.testing.assert_array_equal(lines["start"].get_xydata(), res.r[:1])
    np.testing.assert_array_equal(lines["end"].get_xydata(), res.r[-1:])
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("$x$ [m]", "$y$ [m]")
    assert ax.get_aspect() == 1.0
    assert "tip path" in fig.get_suptitle()
    fig.canvas.draw()


def test_the_constraint_line_through_rest_points_on_a_line():
    """result_factory's r_e moves along (1, 1) (both axes share one cosine but
    for their phases: here made equal): the dotted line lies along it."""
    arrays = make_arrays(n_samples=60)
    t = arrays["t"][:, None]
    r_e = 0.2 + 0.1 * np.cos(2 * t) * np.array([1.0, 1.0])
    (ax,) = plotting.path_figure(make_result(n_samples=60, r_e=r_e)).axes
    line = lines_by_label(ax)["constraint line"].get_xydata()
    direction = (line[1] - line[0]) / np.linalg.norm(line[1] - line[0])
    assert abs(direction @ np.array([1.0, -1.0])) < 1e-12  # along (1, 1)
    assert np.linalg.norm(line[0] - line[1]) >= np.linalg.norm(r_e.max(0) - r_e.min(0))


def test_no_constraint_line_for_a_still_or_curved_rest_point():
    still = make_result(n_samples=30, r_e=np.full((30, 2), 0.3))
    assert "constraint line" not in lines_by_label(plotting.path_figure(still).axes[0])
    t = np.linspace(0.0, 10.0, 30)
    circle = np.column_stack([np.cos(t), np.sin(t)])
    curved = make_result(n_samples=30, r_e=circle)
    assert "constraint line" not in lines_by_label(plotting.path_figure(curved).axes[0])


def test_path_in_space():
    res = make_result(n_samples=40, n=3, m=3)
    fig = plotting.path_figure(res)
    (ax,) = fig.axes
    assert ax.name == "3d"
    assert ax.get_zlabel() == "$z$ [m]"
    tip = lines_by_label(ax)["tip $r$"]
    xs, ys, zs = tip.get_data_3d()
    np.testing.assert_array_equal(np.column_stack([xs, ys, zs]), res.r)
    fig.canvas.draw()


@pytest.mark.parametrize("m", [1, 4])
def test_path_needs_two_or_three_axes(m):
    res = make_result(n_samples=20, n=m, m=m)
    assert "path" not in plotting.applicable_kinds(res)
    with pytest.raises(InvalidInputError, match=f"2 or 3 axes, 'synthetic' has {m}"):
        plotting.path_figure(res)
    with pytest.raises(InvalidInputError, match="path_figure: expected a SimulationResult"):
        plotting.path_figure(None)


def _limits(ax):
    return np.array([ax.get_xlim(), ax.get_ylim(), ax.get_zlim()])


def test_a_fixed_rest_point_is_marked_and_a_surfaces_sets_no_limits():
    """A rest point that never moves is a marker (a wide line through one
    point draws nothing, yet had a legend entry). A unilateral surface's fixed
    r_e is a point of its frame (the UR5 singular passage's plane point at the
    origin, 0.4 m from the tip's path): it does not stretch the limits, which
    hold r and r_d only, and is not marked when outside them."""
    far = np.zeros((40, 3))
    spring = make_result(n_samples=40, n=3, m=3, r_e=far)
    (ax,) = plotting.path_figure(spring).axes
    lines = lines_by_label(ax)
    assert "constraint: rest point $r_e(t)$" not in lines
    marker = lines["constraint: rest point $r_e$ (fixed)"]
    assert marker.get_marker() == "x"
    np.testing.assert_array_equal(np.ravel(marker.get_data_3d()), far[0])
    assert np.all(_limits(ax)[:, 0] <= 0.0)  # a spring's rest point: in the view
    plane = {"kind": "plane", "normal": [0.0, 0.0, 1.0]}
    surface = dataclasses.replace(
        spring,
        environment=plane,
        contact_state=np.zeros(40, bool),
        contact_intervals=np.zeros((0, 2)),
    )
    (ax,) = plotting.path_figure(surface).axes
    assert "constraint: rest point $r_e$ (fixed)" not in lines_by_label(ax)
    together = np.vstack([surface.r, surface.r_d])
    low, high = _limits(ax)[:, 0], _limits(ax)[:, 1]
    assert np.all(low <= together.min(axis=0))
    assert np.all(high >= together.max(axis=0))
    half = 0.5 * (high - low)
    span = float(np.max(np.ptp(together, axis=0)))
    assert np.allclose(half, span / 2 + 0.08 * max(span, 1e-3))  # r and r_d only, padded
    assert np.any(low > 0.0)  # the origin is out of the view
