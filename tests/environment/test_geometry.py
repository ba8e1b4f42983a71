"""Surfaces through coal: signed distance, contact point and normal against
closed forms (sphere, cylinder sides and caps, box faces, edges and corners,
capsule, half-space), the gradient of the signed distance is the normal
(finite differences), a convex mesh of a sphere within its resolution, and
bad input refused naming the key."""

from __future__ import annotations

import numpy as np
import pytest

from impedance.environment.geometry import (
    Box,
    Capsule,
    ConvexMesh,
    Cylinder,
    HalfSpace,
    Placement,
    Sphere,
    SurfaceGeometry,
    convex_hull,
    load_convex_mesh,
)
from impedance.errors import InvalidInputError
from tests.support.meshes import icosphere

CLOSED_FORM = 1e-12
"""[m] The queries of a ball against a primitive are coal's closed forms: they
agree with ours to round-off of numbers ~1 m (1e-16), this allows 1e4 times that."""

TOOL = 0.01  # [m] the tool ball's radius
RNG = np.random.default_rng(7)
PLACEMENT = Placement.from_axis([0.4, -0.2, 0.3], [1.0, 2.0, 2.0])
"""A placement that is neither the identity nor axis-aligned."""


# ------------------------------------------------------------- closed forms
# Each returns, for a point x of the shape's frame: the signed distance of the
# point (not the ball) to the surface, and the outward normal there.
def sphere_sdf(x, R):
    d = np.linalg.norm(x)
    return d - R, x / d


def box_sdf(x, size):
    b = np.asarray(size) / 2
    q = np.abs(x) - b
    if np.max(q) <= 0.0:  # inside: the nearest face
        i = int(np.argmax(q))
        n = np.zeros(3)
        n[i] = np.sign(x[i])
        return q[i], n
    outside = np.maximum(q, 0.0)
    n = np.sign(x) * outside
    return np.linalg.norm(outside), n / np.linalg.norm(n)


def cylinder_sdf(x, R, L):
    rho = np.hypot(x[0], x[1])
    radial = np.array([x[0], x[1], 0.0]) / rho
    axial = np.array([0.0, 0.0, np.sign(x[2])])
    dr, dz = rho - R, abs(x[2]) - L / 2
    if dr <= 0 and dz <= 0:
        return (dr, radial) if dr > dz else (dz, axial)
    if dz <= 0:
        return dr, radial
    if dr <= 0:
        return dz, axial
    n = dr * radial + dz * axial
    return np.hypot(dr, dz), n / np.linalg.norm(n)


def capsule_sdf(x, R, L):
    axis_point = np.array([0.0, 0.0, np.clip(x[2], -L / 2, L / 2)])
    d = x - axis_point
    return np.linalg.norm(d) - R, d / np.linalg.norm(d)


def check_against(geometry, sdf, points):
    """Every point (shape frame) against the closed form, in world axes."""
    placement = geometry.placement
    for x in points:
        distance, normal = sdf(np.asarray(x, dtype=float))
        p = placement.to_world(x)
        got = geometry.query(p)
        n_world = placement.rotation @ normal
        np.testing.assert_allclose(got.gap, distance - TOOL, rtol=0, atol=CLOSED_FORM)
        np.testing.assert_allclose(got.normal, n_world, rtol=0, atol=1e-9)
        np.testing.assert_allclose(got.point, p - distance * n_world, rtol=0, atol=CLOSED_FORM)


def test_sphere_outside_and_penetrating():
    g = SurfaceGeometry(Sphere(0.15), PLACEMENT, TOOL)
    directions = RNG.normal(size=(20, 3))
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    radii = np.r_[0.3, 0.2, 0.16, 0.155, 0.15, 0.145, 0.12]
    check_against(g, lambda x: sphere_sdf(x, 0.15), [r * d for r in radii for d in directions])


def test_cylinder_side_caps_and_rims():
    R, L = 0.1, 0.4
    g = SurfaceGeometry(Cylinder(R, L), PLACEMENT, TOOL)
    points = [
        [0.2, 0.0, 0.0],  # side
        [0.08, 0.09, -0.15],  # side, off axis
        [0.095, 0.0, 0.1],  # inside, nearest the side
        [0.02, 0.03, 0.25],  # top cap
        [0.01, -0.04, -0.3],  # bottom cap
        [0.0, 0.05, 0.19],  # inside, nearest the cap
        [0.15, 0.0, 0.25],  # the rim
        [-0.11, 0.12, -0.26],  # the bottom rim
    ]
    check_against(g, lambda x: cylinder_sdf(x, R, L), points)


def test_box_faces_edges_and_corners():
    size = (0.2, 0.4, 0.6)
    g = SurfaceGeometry(Box(size), PLACEMENT, TOOL)
    points = [
        [0.2, 0.0, 0.0],  # face +x
        [0.0, -0.25, 0.1],  # face -y
        [0.05, 0.1, -0.31],  # face -z, near
        [0.09, 0.0, 0.1],  # inside, nearest +x
        [0.0, 0.0, 0.295],  # inside, nearest +z
        [0.15, 0.25, 0.0],  # edge (x, y)
        [-0.12, 0.0, 0.35],  # edge (x, z)
        [0.2, 0.3, 0.4],  # corner
        [-0.11, -0.21, -0.31],  # corner, 1 cm out
    ]
    check_against(g, lambda x: box_sdf(x, size), points)


def test_capsule_side_and_caps():
    R, L = 0.05, 0.3
    g = SurfaceGeometry(Capsule(R, L), PLACEMENT, TOOL)
    points = [[0.1, 0.0, 0.0], [0.04, 0.02, 0.1], [0.0, 0.06, 0.2], [0.03, 0.0, -0.19]]
    points += [[0.02, 0.02, 0.16], [0.0, 0.0, 0.22]]
    check_against(g, lambda x: capsule_sdf(x, R, L), points)


def test_half_space_is_the_plane():
    g = SurfaceGeometry(HalfSpace(), PLACEMENT, TOOL)
    for z in (0.3, 0.01, 0.0, -0.004):
        x = np.array([0.7, -0.2, z])
        got = g.query(PLACEMENT.to_world(x))
        assert got.gap == pytest.approx(z - TOOL, abs=CLOSED_FORM)
        np.testing.assert_allclose(got.normal, PLACEMENT.rotation[:, 2], atol=1e-12)


def test_a_point_tool_is_a_ball_of_radius_zero():
    ball = SurfaceGeometry(Sphere(0.2), None, TOOL).query([0.5, 0.0, 0.0])
    point = SurfaceGeometry(Sphere(0.2), None, 0.0).query([0.5, 0.0, 0.0])
    assert point.gap == pytest.approx(ball.gap + TOOL, abs=CLOSED_FORM)
    np.testing.assert_allclose(point.point, ball.point, atol=CLOSED_FORM)


@pytest.mark.parametrize(
    "shape",
    [Sphere(0.15), Cylinder(0.1, 0.4), Box((0.2, 0.4, 0.6)), Capsule(0.05, 0.3), HalfSpace()],
    ids=lambda s: s.kind,
)
def test_the_gradient_of_the_gap_is_the_normal(shape):
    """Central differences of g(p) along each world axis give nᵀ: step 1e-6 m,
    so the truncation error (curvature × h² ≤ 1e-12 / 0.05 m) and round-off
    (1e-16 / 1e-6) stay below 1e-8."""
    g = SurfaceGeometry(shape, PLACEMENT, TOOL)
    h = 1e-6
    local = [[0.12, 0.05, 0.21], [0.3, 0.1, 0.0], [0.05, -0.02, 0.4]]  # off edges
    for x in local:
        p = PLACEMENT.to_world(np.asarray(x))
        grad = [(g.gap(p + h * e) - g.gap(p - h * e)) / (2 * h) for e in np.eye(3)]
        np.testing.assert_allclose(grad, g.query(p).normal, rtol=0, atol=1e-8)


def test_a_convex_mesh_of_a_sphere_agrees_with_the_sphere_within_its_resolution():
    """A mesh inscribed in the sphere lies inside it by at most its sagitta
    ``R (1 - cos θ)``, θ the largest angle from a face's centre to its corners:
    the gap is that much larger, never smaller, and the normals agree."""
    R = 0.15
    mesh = convex_hull(icosphere(R, 3))
    corners = mesh.vertices[mesh.triangles]
    centres = corners.mean(axis=1)
    centres /= np.linalg.norm(centres, axis=1, keepdims=True)
    cos = np.einsum("tij,tj->ti", corners / R, centres).min()
    sagitta = R * (1 - cos)
    exact = SurfaceGeometry(Sphere(R), PLACEMENT, TOOL)
    meshed = SurfaceGeometry(mesh, PLACEMENT, TOOL)
    directions = RNG.normal(size=(30, 3))
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    for d in directions:
        p = PLACEMENT.to_world(0.2 * d)
        a, b = exact.query(p), meshed.query(p)
        assert 0.0 <= b.gap - a.gap <= sagitta + 1e-9
        assert np.arccos(min(1.0, a.normal @ b.normal)) < 2 * np.arccos(cos)
    assert sagitta < 2e-3  # the resolution is what the test claims to check


def test_mesh_files(tmp_path):
    """A convex STL loads as its hull; a dented one, an empty, a missing and a
    non-mesh file are refused naming the file."""
    trimesh_like = icosphere(0.1, 1)
    hull = convex_hull(trimesh_like)
    good = tmp_path / "ball.stl"
    write_stl(good, hull.vertices, hull.triangles)
    loaded = load_convex_mesh(good)
    assert len(loaded.vertices) == len(hull.vertices)
    assert loaded.source == str(good)
    dented = tmp_path / "dented.stl"
    vertices = hull.vertices.copy()
    vertices[0] *= 0.7  # pushed 3 cm inwards: a dent
    write_stl(dented, vertices, hull.triangles)
    with pytest.raises(InvalidInputError, match=r"dented\.stl.*not convex"):
        load_convex_mesh(dented)
    empty = tmp_path / "empty.stl"
    empty.write_bytes(b"")
    with pytest.raises(InvalidInputError, match="empty"):
        load_convex_mesh(empty)
    with pytest.raises(InvalidInputError, match="no such file"):
        load_convex_mesh(tmp_path / "missing.stl")
    text = tmp_path / "notes.stl"
    text.write_text("these are not triangles\n")
    with pytest.raises(InvalidInputError, match=r"environment\.shape\.mesh"):
        load_convex_mesh(text)


def write_stl(path, vertices, triangles):
    lines = ["solid s"]
    for a, b, c in vertices[triangles]:
        n = np.cross(b - a, c - a)
        lines.append(f" facet normal {n[0]:.9e} {n[1]:.9e} {n[2]:.9e}\n  outer loop")
        lines += [f"   vertex {x:.12e} {y:.12e} {z:.12e}" for x, y, z in (a, b, c)]
        lines.append("  endloop\n endfacet")
    lines.append("endsolid s")
    path.write_text("\n".join(lines) + "\n")


@pytest.mark.parametrize(
    ("make", "match"),
    [
        (lambda: Sphere(0.0), r"environment\.shape\.radius"),
        (lambda: Sphere(float("nan")), r"environment\.shape\.radius"),
        (lambda: Cylinder(0.1, -1.0), r"environment\.shape\.length"),
        (lambda: Box((0.1, 0.0, 0.1)), r"environment\.shape\.size \(y\)"),
        (lambda: Box((0.1, 0.1)), r"environment\.shape\.size"),
        (lambda: Capsule(1e4, 0.1), r"environment\.shape\.radius"),
        (lambda: ConvexMesh(np.zeros((3, 3)), np.zeros((4, 3), int)), "4 or more vertices"),
        (lambda: convex_hull(np.c_[RNG.normal(size=(9, 2)), np.zeros(9)]), "span no volume"),
        (lambda: Placement(rotation=2 * np.eye(3)), "not a proper rotation"),
        (lambda: Placement(rotation=np.diag([1.0, 1.0, -1.0])), "not a proper rotation"),
        (lambda: Placement.from_axis([0, 0, 0], [0, 0, 0]), "zero vector"),
        (lambda: SurfaceGeometry("sphere"), "expected a Shape"),
        (lambda: SurfaceGeometry(Sphere(0.1), tool_radius=-0.01), "tool_radius"),
    ],
)
def test_bad_input_names_the_key(make, match):
    with pytest.raises(InvalidInputError, match=match):
        make()


def test_from_axis_turns_z_onto_the_axis():
    for axis in ([1.0, 2.0, 2.0], [0.0, 0.0, -3.0], [0.0, 0.0, 1.0], [1e-9, 0.0, -1.0]):
        placement = Placement.from_axis([0.0, 0.0, 0.0], axis)
        a = np.asarray(axis) / np.linalg.norm(axis)
        np.testing.assert_allclose(placement.rotation[:, 2], a, atol=1e-12)


@pytest.mark.parametrize(
    "shape",
    [Sphere(0.15), Cylinder(0.1, 0.4), Box((0.2, 0.4, 0.6)), Capsule(0.05, 0.3), HalfSpace()],
    ids=lambda s: s.kind,
)
def test_coal_agrees_where_the_ball_centre_is_outside(shape):
    """coal (Pinocchio's collision library) as a second, independent opinion:
    its closed forms for a ball against a primitive are exact while the ball's
    centre is outside the solid (shallow contact of a ball of radius r), which
    is where they are compared: gap, nearest point and normal."""
    import coal

    ours = SurfaceGeometry(shape, PLACEMENT, TOOL)
    geometry, tool = shape.coal(), coal.Sphere(TOOL)
    request = coal.DistanceRequest()
    request.enable_signed_distance = True
    result = coal.DistanceResult()
    compared = 0
    for x in RNG.uniform(-0.45, 0.45, size=(60, 3)):
        if shape.signed_distance(x)[0] <= 1e-3:
            continue  # the centre inside (or on) the solid: not coal's exact region
        p = PLACEMENT.to_world(x)
        result.clear()
        gap = coal.distance(
            geometry, PLACEMENT.transform(), tool, coal.Transform3s(np.eye(3), p), request, result
        )
        got = ours.query(p)
        assert got.gap == pytest.approx(gap, abs=CLOSED_FORM)
        np.testing.assert_allclose(got.point, result.getNearestPoint1(), atol=CLOSED_FORM)
        np.testing.assert_allclose(got.normal, result.normal, atol=1e-9)
        compared += 1
    assert compared >= 20


def test_a_convex_mesh_inside_and_outside():
    """A cube as a mesh against the box: inside (the deepest face plane) and
    outside (the nearest face, edge or corner) both give the box's closed form."""
    corners = np.array([[x, y, z] for x in (-0.1, 0.1) for y in (-0.2, 0.2) for z in (-0.3, 0.3)])
    mesh = SurfaceGeometry(convex_hull(corners), PLACEMENT, TOOL)
    box = SurfaceGeometry(Box((0.2, 0.4, 0.6)), PLACEMENT, TOOL)
    for x in RNG.uniform(-0.4, 0.4, size=(40, 3)):
        p = PLACEMENT.to_world(x)
        a, b = box.query(p), mesh.query(p)
        assert b.gap == pytest.approx(a.gap, abs=1e-9)
        np.testing.assert_allclose(b.point, a.point, atol=1e-9)
        if abs(a.gap + TOOL) > 1e-6:  # off the surface: the normal is defined
            np.testing.assert_allclose(b.normal, a.normal, atol=1e-6)


def test_a_robot_collision_mesh_is_not_convex():
    """The UR5's shoulder collision mesh (example-robot-data) has concave parts:
    refused, naming the file and how deep its dent is."""
    from pathlib import Path

    import example_robot_data

    root = Path(example_robot_data.getModelPath("ur_description/urdf/ur5_robot.urdf"))
    path = root / "ur_description" / "meshes" / "ur5" / "collision" / "shoulder.stl"
    with pytest.raises(InvalidInputError, match=r"shoulder\.stl.*not convex.*inside"):
        load_convex_mesh(path)
