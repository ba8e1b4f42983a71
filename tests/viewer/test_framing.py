"""How a run is framed (impedance.viewer._framing): the face-on view, the
wall's direction from the result's environment, the scene's size and scales."""

from __future__ import annotations

import math

import numpy as np
import pytest

import impedance.viewer as viewer
from impedance.viewer._framing import (
    CAMERA_FOV_DEG,
    ViewFrame,
    frame_scene,
    legend_text,
    nice_scale,
)

PAPER_VIEW = (np.array([1.0, 0, 0]), np.array([0, 1.0, 0]), np.array([0, 0, 1.0]))
"""right, up, normal of the paper's x-y plane with gravity -y."""


def embed(v):
    """A 2-D task vector in the world (x, y, 0)."""
    return np.r_[np.asarray(v, dtype=float), 0.0]


def environment(amplitude, stiffness):
    return {
        "kind": "linear_spring",
        "stiffness": stiffness,
        "rest": {"kind": "cosine", "amplitude": amplitude},
    }


def test_view_faces_the_task_plane_with_gravity_down(scene):
    view = scene.view
    np.testing.assert_allclose(view.right, [1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(view.up, [0, 1, 0], atol=1e-12)
    np.testing.assert_allclose(view.normal, [0, 0, 1], atol=1e-12)
    # /meshcat is placed so world x -> viewer x (screen right), world y -> viewer z
    # (meshcat's camera up), world z -> viewer -y (towards the camera on the -y axis).
    T = np.array(scene.window.decoded("/meshcat")["transform"]["matrix"]).reshape(4, 4).T
    np.testing.assert_allclose(T[:3, :3], [[1, 0, 0], [0, 0, -1], [0, 1, 0]], atol=1e-12)
    camera = scene.window.decoded("/Cameras/default/rotated/<object>")["properties"]
    values = {p["property"]: p["value"] for p in camera}
    assert values["position"][:2] == [0.0, 0.0]
    assert values["position"][2] == view.distance > 0
    assert values["fov"] == CAMERA_FOV_DEG


def test_view_of_other_planes():
    right, up, normal = viewer.view_frame(("y", "z"), np.array([0.0, 0.0, -9.81]))
    np.testing.assert_allclose([right, up, normal], [[0, 1, 0], [0, 0, 1], [1, 0, 0]], atol=1e-12)
    # No gravity in the plane: the second task axis is up.
    right, up, _ = viewer.view_frame(("x", "y"), np.array([0.0, 0.0, -9.81]))
    np.testing.assert_allclose([right, up], [[1, 0, 0], [0, 1, 0]], atol=1e-12)
    right, up, normal = viewer.view_frame(("x", "y", "z"), np.array([0.0, 0.0, -9.81]))
    np.testing.assert_allclose([right, up, normal], [[1, 0, 0], [0, 0, 1], [0, -1, 0]], atol=1e-12)
    # No gravity at all: world z is up.
    right, up, normal = viewer.view_frame(("x", "y", "z"), np.zeros(3))
    np.testing.assert_allclose(up, [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(np.cross(right, up), normal, atol=1e-12)


def test_wall_direction_rules():
    axes = ("x", "y")
    d = viewer.wall_direction(environment([-0.1, -0.1], 150.0), axes, embed, PAPER_VIEW)
    np.testing.assert_allclose(np.abs(d), [math.sqrt(0.5), math.sqrt(0.5), 0], atol=1e-12)
    # A still constraint: across the stiffest direction (here y), i.e. along x.
    d = viewer.wall_direction(environment([0.0, 0.0], [10.0, 1000.0]), axes, embed, PAPER_VIEW)
    np.testing.assert_allclose(np.abs(d), [1, 0, 0], atol=1e-12)
    d = viewer.wall_direction(environment([0.0, 0.0], [1000.0, 10.0]), axes, embed, PAPER_VIEW)
    np.testing.assert_allclose(np.abs(d), [0, 1, 0], atol=1e-12)
    # A full stiffness matrix: its softest eigenvector, here (1, 1)/√2.
    K = [[505.0, -495.0], [-495.0, 505.0]]  # eigenvalues 10 along (1, 1), 1000 along (1, -1)
    d = viewer.wall_direction(environment([0.0, 0.0], K), axes, embed, PAPER_VIEW)
    np.testing.assert_allclose(np.abs(d), [math.sqrt(0.5), math.sqrt(0.5), 0], atol=1e-12)
    # Isotropic and still: screen right.
    d = viewer.wall_direction(environment([0.0, 0.0], 150.0), axes, embed, PAPER_VIEW)
    np.testing.assert_allclose(d, [1, 0, 0], atol=1e-12)


@pytest.mark.parametrize(
    "env",
    [
        {},
        {"kind": "unknown"},
        {"rest": {"kind": "constant"}, "stiffness": "stiff"},
        {"rest": "nothing", "stiffness": [[1.0, 2.0]]},
        {"rest": {"amplitude": ["a", "b"]}},
        "not a table",
    ],
    ids=["empty", "no-data", "bad-stiffness", "bad-rest", "text-amplitude", "not-a-dict"],
)
def test_wall_direction_without_usable_data_is_screen_right(env):
    d = viewer.wall_direction(env, ("x", "y"), embed, PAPER_VIEW)
    np.testing.assert_array_equal(d, PAPER_VIEW[0])


def test_wall_direction_with_one_task_axis_is_across_it():
    def embed_x(v):
        return np.r_[np.asarray(v, dtype=float), 0.0, 0.0]

    env = environment([0.3], 150.0)  # the amplitude along the only axis does not count
    d = viewer.wall_direction(env, ("x",), embed_x, PAPER_VIEW)
    np.testing.assert_array_equal(d, PAPER_VIEW[1])  # across x: screen up (y)
    d = viewer.wall_direction(env, ("y",), embed_x, PAPER_VIEW)
    np.testing.assert_array_equal(d, PAPER_VIEW[0])


def test_root_transform_puts_the_centre_at_the_origin():
    view = ViewFrame(
        right=np.array([0.0, 1.0, 0.0]),
        up=np.array([0.0, 0.0, 1.0]),
        normal=np.array([1.0, 0.0, 0.0]),
        center=np.array([0.4, -0.2, 0.7]),
        half_width=0.5,
        half_height=0.25,
    )
    T = view.root_transform()
    np.testing.assert_allclose(T[:3, :3] @ view.center + T[:3, 3], 0.0, atol=1e-12)
    np.testing.assert_allclose(T[:3, :3] @ view.right, [1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(T[:3, :3] @ view.up, [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(T[:3, :3] @ view.normal, [0, -1, 0], atol=1e-12)
    assert view.distance == pytest.approx(0.5 / math.tan(math.radians(CAMERA_FOV_DEG) / 2))


@pytest.mark.parametrize(
    ("raw", "nice"),
    [
        (0.0123, 0.01),
        (0.025, 0.02),
        (0.05, 0.05),
        (0.099, 0.05),
        (7.0, 5.0),
        (1.0, 1.0),
        (3e-4, 2e-4),
    ],
)
def test_nice_scale(raw, nice):
    assert nice_scale(raw) == pytest.approx(nice, rel=1e-12)
    assert nice_scale(raw) <= raw * (1 + 1e-12)


def test_legend_text():
    assert legend_text(0.01) == "force arrow: 0.01 m per N"
    assert legend_text(2e-4) == "force arrow: 0.0002 m per N"


def test_frame_scene_scales_the_largest_force_to_a_third_of_the_scene():
    points = np.array([[0.0, 0.0, 0.0], [0.6, 0.3, 0.0]])  # 0.6 m wide
    base = np.zeros((1, 3))
    forces = np.array([[0.0, 10.0, 0.0]])  # 10 N
    framing = frame_scene(points, base, forces, PAPER_VIEW, None)
    assert framing.reach == pytest.approx(0.6)
    # 0.6 m / 3 / 10 N = 0.02 m/N, a 1-2-5 value already
    assert framing.force_scale == pytest.approx(0.02)
    given = frame_scene(points, base, forces, PAPER_VIEW, 0.05)
    assert given.force_scale == 0.05
    # the framed region holds every point and the arrow's tip (0, 0.5)
    view = given.view
    for p in (*points, base[0] + 0.05 * forces[0]):
        offset = p - view.center
        assert abs(offset @ view.right) <= view.half_width
        assert abs(offset @ view.up) <= view.half_height
    no_force = frame_scene(points, base, np.zeros((1, 3)), PAPER_VIEW, None)
    assert no_force.force_scale == 0.01
