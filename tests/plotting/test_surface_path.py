"""The contact point's path on the surface (impedance.plotting.surface_path):
its data against the contact points, in each chart, and when it applies."""

from __future__ import annotations

import dataclasses

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest

from impedance import plotting
from impedance.errors import InvalidInputError
from impedance.plotting.contact import NO_CONTACT
from impedance.plotting.surface_path import SurfaceChart, surface_chart, surface_path_figure
from tests.support.result_factory import make_result
from tests.support.shared_runs import shared_run
from tests.support.tolerance import evaluated


def lines_by_label(ax):
    return {line.get_label(): line for line in ax.get_lines()}


@pytest.mark.slow  # a 6 s Panda run on a sphere
@pytest.mark.numerics  # the chart against the closed form, two arithmetics
def test_the_path_on_a_sphere_is_the_contact_point_in_polar_coordinates(sphere_run):
    run = sphere_run
    frame, limit = run.contact_frame(), run.equilibrium_contact_frame()
    (ax,) = surface_path_figure(run).axes
    lines = lines_by_label(ax)
    centre = np.array([0.5, 0.0, 0.1])

    def chart(points):  # the equidistant map about the pole, from θ = arccos(z / R)
        p = points - centre
        polar = np.arccos(np.clip(p[:, 2] / np.linalg.norm(p, axis=1), -1.0, 1.0))
        azimuth = np.arctan2(p[:, 1], p[:, 0])
        return 0.15 * polar[:, None] * np.column_stack([np.cos(azimuth), np.sin(azimuth)])

    inside = run.contact_state
    assert 10 < inside.sum() < len(inside)
    drawn = np.column_stack(
        [lines["contact point"].get_xdata(), lines["contact point"].get_ydata()]
    )
    assert np.array_equal(~np.isnan(drawn[:, 0]), inside)  # in contact only
    tol = evaluated(0.15)
    np.testing.assert_allclose(drawn[inside], chart(frame.point[inside]), atol=tol)
    wanted = limit.penetration > 0.0
    nominal = np.column_stack(
        [
            lines["desired $r_d$ on the surface"].get_xdata(),
            lines["desired $r_d$ on the surface"].get_ydata(),
        ]
    )
    np.testing.assert_allclose(nominal[wanted], chart(limit.point[wanted]), atol=tol)
    assert np.all(np.isnan(nominal[~wanted]))
    first, last = np.flatnonzero(inside)[[0, -1]]
    np.testing.assert_array_equal(lines["first contact"].get_xydata()[0], drawn[first])
    np.testing.assert_array_equal(lines["last contact"].get_xydata()[0], drawn[last])
    # the slide is 20 cm along y over the sphere's top: a path that long on the chart
    assert np.ptp(drawn[inside, 1]) > 0.1


@pytest.mark.slow  # a 6 s Panda run on a sphere
def test_the_force_on_a_sphere_is_along_its_normal_at_the_tool(sphere_run):
    """On a curved surface f_n is no world component of f: the line is the
    contact frame's."""
    frame = sphere_run.contact_frame()
    normal, tangential = plotting.force_figure(sphere_run).axes
    for ax, values in ((normal, frame.f_n), (tangential, frame.f_t_norm)):
        line = next(ln for ln in ax.get_lines() if ln.get_label().endswith("(run)"))
        k = np.searchsorted(sphere_run.t, line.get_xdata())
        np.testing.assert_array_equal(line.get_ydata(), values[k])
    inside = sphere_run.contact_state
    assert np.max(np.abs(frame.f_n[inside] - sphere_run.f[inside, 2])) > 0.1  # tilted normals


def test_the_charts():
    """Points placed by the chart's definition come back as their coordinates."""
    rotation = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])  # axis along x
    centre = np.array([0.3, -0.2, 0.5])
    # a cylinder of radius 0.1 around the world x axis, a path once around it
    cylinder = SurfaceChart("cylinder", ("", ""), "", rotation, centre, 0.1)
    angle = np.linspace(0.0, 2.5 * np.pi, 50)  # crosses +-180 deg: unwrapped
    along = np.linspace(-0.2, 0.2, 50)
    local = np.column_stack([0.1 * np.cos(angle), 0.1 * np.sin(angle), along])
    coordinates = cylinder.coordinates(local @ rotation.T + centre, None)
    np.testing.assert_allclose(coordinates, np.column_stack([along, 0.1 * angle]), atol=1e-12)
    # a sphere: the arc length from the pole
    sphere = SurfaceChart("sphere", ("", ""), "", np.eye(3), centre, 0.2)
    polar, azimuth = np.array([0.0, 0.3, 1.2]), np.array([0.0, 2.0, -1.0])
    unit = np.column_stack(
        [np.sin(polar) * np.cos(azimuth), np.sin(polar) * np.sin(azimuth), np.cos(polar)]
    )
    expected = 0.2 * polar[:, None] * np.column_stack([np.cos(azimuth), np.sin(azimuth)])
    np.testing.assert_allclose(sphere.coordinates(centre + 0.2 * unit, None), expected, atol=1e-12)


@pytest.mark.slow  # a 4 s Panda run on the table
def test_the_path_on_a_plane_is_in_the_planes_coordinates():
    # (test_contact_force_figure.py's adaptive run)
    run = shared_run("panda_approach_press_slide", {"simulation.horizon": 4.0})
    chart = surface_chart(run)
    assert chart.kind == "plane"
    # normal +z: u the world x (least aligned with n), v = n x u the world y
    np.testing.assert_array_equal(chart.rotation, np.eye(3))
    (ax,) = surface_path_figure(run).axes
    line = lines_by_label(ax)["contact point"]
    inside = run.contact_state
    point = run.contact_frame().point
    np.testing.assert_allclose(line.get_xdata()[inside], point[inside, 0] - run.r_e[inside, 0])
    np.testing.assert_allclose(line.get_ydata()[inside], point[inside, 1] - run.r_e[inside, 1])
    assert "surface_path" in plotting.applicable_kinds(run)


def test_it_applies_to_charted_surfaces_of_3d_tasks_only():
    plain = make_result(n_samples=30)
    assert surface_chart(plain) is None
    assert "surface_path" not in plotting.applicable_kinds(plain)
    with pytest.raises(InvalidInputError, match="no chart for its surface"):
        surface_path_figure(plain)
    box = {"kind": "surface", "shape": {"kind": "box"}, "pose": {}}
    assert surface_chart(dataclasses.replace(plain, environment=box)) is None


@pytest.mark.slow  # a 6 s Panda run on a sphere
def test_impedance_run_writes_it_for_a_surface(sphere_run, tmp_path):
    """The figures ``impedance run`` writes (cli.outputs.draw_figures) include
    the surface path of a run on a sphere, and the force in its frame."""
    from impedance.cli.outputs import draw_figures

    draw_figures(sphere_run, tmp_path, ("png",))
    assert (tmp_path / "surface_path.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (tmp_path / "force.png").stat().st_size > 1000


@pytest.mark.slow  # a 6 s Panda run on a sphere
def test_the_force_penetration_figure_of_a_sphere_is_in_its_frame(sphere_run):
    """A curved surface records no constant normal: the loop is drawn from the
    contact frame (the depth and the normal at the point nearest the tool)."""
    assert "contact" in plotting.applicable_kinds(sphere_run)
    frame = sphere_run.contact_frame()
    (ax,) = plotting.FIGURE_KINDS["contact"](sphere_run).axes
    run_line = ax.get_lines()[0]
    np.testing.assert_array_equal(run_line.get_xdata(), 1e3 * frame.penetration)
    np.testing.assert_array_equal(run_line.get_ydata(), frame.f_n)


def _plane_run(r_d):
    """A synthetic 3-D run pressing 1 mm into the floor z = 0, sliding 10 mm along x."""
    res = make_result(n_samples=40, n=3, m=3)
    t, n = res.t, len(res.t)
    r = np.column_stack([0.45 + 1e-3 * t, np.zeros(n), np.full(n, -1e-3)])
    law = {"kind": "kelvin_voigt", "stiffness": 1000.0, "damping": 0.0}
    return dataclasses.replace(
        res,
        r=r,
        r_d=r_d,
        r_e=np.zeros((n, 3)),
        f=np.tile([0.0, 0.0, 1.0], (n, 1)),
        environment={"kind": "plane", "normal": [0.0, 0.0, 1.0], "law": law},
        contact_state=np.ones(n, dtype=bool),
        contact_intervals=np.array([[t[0], t[-1]]]),
    )


def test_a_held_desired_point_is_a_disc_a_moving_one_a_band():
    """The Panda's stiff-wall impact holds r_d at one point in the table: a wide
    line through one point draws nothing (the legend named an invisible line);
    it is a wide light disc under the contact point's path, at that point."""
    n = 40
    held = _plane_run(np.tile([0.45, 0.0, -1e-3], (n, 1)))
    (ax,) = surface_path_figure(held).axes
    disc = lines_by_label(ax)["desired $r_d$ (held)"]
    assert disc.get_marker() == "o"
    np.testing.assert_allclose(disc.get_xydata(), [[0.45, 0.0]], atol=1e-15)
    assert disc.get_markersize() >= 3 * lines_by_label(ax)["first contact"].get_markersize() / 2
    assert disc.get_zorder() < lines_by_label(ax)["contact point"].get_zorder()
    moving = _plane_run(held.r.copy())
    (ax,) = surface_path_figure(moving).axes
    band = lines_by_label(ax)["desired $r_d$ on the surface"]
    assert band.get_marker() == "None"
    assert "desired $r_d$ (held)" not in lines_by_label(ax)


def test_a_run_that_never_touched_says_so_on_its_empty_chart():
    n = 40
    held = _plane_run(np.tile([0.45, 0.0, 0.05], (n, 1)))  # r_d 5 cm above the floor
    never = dataclasses.replace(
        held, contact_state=np.zeros(n, dtype=bool), contact_intervals=np.zeros((0, 2))
    )
    (ax,) = surface_path_figure(never).axes
    assert [text.get_text() for text in ax.texts] == [NO_CONTACT]
    assert not any(np.isfinite(line.get_xdata()).any() for line in ax.lines)
    (ax,) = surface_path_figure(held).axes
    assert not ax.texts
