"""The convex mesh's own exact query against coal's (GJK outside, the deepest
face plane inside: ``CoalPointQuery``, the query before) at seeded points
around several meshes: faces, edges, corners, inside, far away, on the
surface, along paths (the cached feature and the walk) and cold; the
exhaustive search alone; the cache used along a path; open meshes refused."""

from __future__ import annotations

import numpy as np
import pytest

from impedance.environment.geometry import ConvexMesh, convex_hull
from impedance.environment.geometry.convex_mesh import CoalPointQuery, PointQuery
from impedance.errors import InvalidInputError
from tests.support.meshes import icosphere
from tests.support.tolerance import EPS

pytestmark = pytest.mark.numerics

ANSWER = 1e-12
"""[m] Two implementations of one evaluation on numbers ~1 m (case 2 of the
tolerance rule): measured 1e-15 between them, this allows a thousand times that."""


def sphere_mesh(count: int, radius: float = 0.15) -> ConvexMesh:
    """The hull of ``count`` points spread on a sphere (2 count - 4 triangles)."""
    k = np.arange(count) + 0.5
    z = 1.0 - 2.0 * k / count
    phi = np.pi * (1.0 + 5**0.5) * k
    rho = np.sqrt(1.0 - z * z)
    return convex_hull(radius * np.c_[rho * np.cos(phi), rho * np.sin(phi), z])


def box_mesh(a: float, b: float, c: float) -> ConvexMesh:
    """A box's 8 corners: 12 triangles, each face two coplanar ones."""
    return convex_hull(np.array([[x, y, z] for x in (-a, a) for y in (-b, b) for z in (-c, c)]))


MESHES = {
    "tetrahedron": lambda: convex_hull(np.r_[np.zeros((1, 3)), 0.2 * np.eye(3)]),  # all near
    "box": lambda: box_mesh(0.1, 0.2, 0.3),
    "slab": lambda: box_mesh(0.5, 0.4, 0.005),  # inside, the nearest plane may be the far side
    "sphere80": lambda: sphere_mesh(42),
    "icosphere320": lambda: convex_hull(icosphere(0.15, 2)),  # ties: equal edges and faces
    "random": lambda: convex_hull(np.random.default_rng(3).normal(size=(40, 3)) * [0.2, 0.1, 0.05]),
}


def points_around(mesh: ConvexMesh, rng: np.random.Generator) -> np.ndarray:
    """Points near every kind of feature, inside and out, far and on the surface."""
    v = mesh.vertices
    corners = v[mesh.triangles]
    centres = corners.mean(axis=1)
    middles = (corners + np.roll(corners, 1, axis=1)).reshape(-1, 3) / 2
    size = float(np.ptp(v, axis=0).max())
    w = rng.dirichlet(np.ones(3), size=len(corners))
    on = np.einsum("tk,tkj->tj", w, corners)  # on the surface
    some = rng.permutation(len(centres))[:100]  # of each kind of point
    return np.concatenate(
        [
            rng.uniform(-0.8 * size, 0.8 * size, size=(300, 3)),
            v + rng.normal(scale=0.02 * size, size=v.shape),
            middles[some] + rng.normal(scale=0.02 * size, size=(len(some), 3)),
            centres[some] * rng.uniform(0.9, 1.1, size=(len(some), 1)),
            on[some],
            v,  # exactly on the corners and the edges' middles: on the surface
            middles[some],
            10.0 * rng.normal(scale=size, size=(30, 3)),  # far away
        ]
    )


def path_through(mesh: ConvexMesh, rng: np.random.Generator) -> np.ndarray:
    """A random walk of 1 mm steps in and out of the mesh, over its features."""
    size = float(np.ptp(mesh.vertices, axis=0).max())
    steps = rng.normal(scale=1e-3, size=(600, 3))
    steps += 2e-3 * np.sin(np.arange(600) / 40.0)[:, None] * [1.0, -0.7, 0.4]  # a drift
    return mesh.vertices[0] * 0.9 + np.cumsum(steps, axis=0) * size / 0.3


def check_same(answers, references, points) -> None:
    """Distances and nearest points to :data:`ANSWER`; the normals where they
    are defined (off the surface), to coal's round-off of ``(x - y)/d``
    (``~eps/d``) or :data:`ANSWER`."""
    d, n = np.array([a[0] for a in answers]), np.array([a[1] for a in answers])
    d_ref = np.array([r[0] for r in references])
    n_ref = np.array([r[1] for r in references])
    np.testing.assert_allclose(d, d_ref, rtol=0, atol=ANSWER)
    nearest, nearest_ref = points - d[:, None] * n, points - d_ref[:, None] * n_ref
    np.testing.assert_allclose(nearest, nearest_ref, rtol=0, atol=ANSWER)
    off = np.abs(d_ref) > 1e-9
    tolerance = np.maximum(ANSWER, 100 * EPS / np.abs(d_ref[off]))
    assert np.all(np.abs(n[off] - n_ref[off]).max(axis=1) <= tolerance)
    assert np.count_nonzero(off) > 0.6 * len(points)  # most off the surface: normals compared


@pytest.mark.parametrize("name", list(MESHES))
def test_the_query_is_coals_answer_everywhere(name):
    mesh = MESHES[name]()
    rng = np.random.default_rng(sorted(MESHES).index(name))
    reference, along = CoalPointQuery(mesh), PointQuery(mesh)
    scattered = points_around(mesh, rng)
    points = np.concatenate([scattered, path_through(mesh, rng)])
    references = [reference.signed_distance(x) for x in points]
    check_same([along.signed_distance(tuple(x)) for x in points], references, points)
    cold = [PointQuery(mesh).signed_distance(tuple(x)) for x in points[::5]]  # nothing cached
    check_same(cold, references[::5], points[::5])


@pytest.mark.parametrize("name", ["box", "sphere80", "random"])
def test_the_exhaustive_search_is_coals_answer_outside(name):
    """The last resort (every triangle and edge) on its own."""
    mesh = MESHES[name]()
    reference, query = CoalPointQuery(mesh), PointQuery(mesh)
    points = points_around(mesh, np.random.default_rng(11))
    references = [reference.signed_distance(x) for x in points]
    outside = np.array([r[0] > 1e-9 for r in references])
    assert np.count_nonzero(outside) > 100
    answers = [query._nearest_on_all(*x) for x in points[outside]]
    check_same(answers, [r for r, o in zip(references, outside, strict=True) if o], points[outside])


def test_consecutive_queries_reuse_the_feature():
    """Along a path of 0.1 mm steps 1 mm outside and inside a sphere of 320
    triangles, a query rarely searches (the cached feature's certificate, or
    a walk to its neighbour, answers the others)."""
    mesh = sphere_mesh(162)
    query = PointQuery(mesh)
    searches = []
    start = query._start
    query._start = lambda *x: searches.append(x) or start(*x)  # type: ignore[method-assign]
    s = np.arange(1000) * 1e-4 / 0.15  # [rad] along a great circle
    circle = np.c_[np.cos(s), np.sin(s), 0.1 * np.sin(3 * s)]
    circle /= np.linalg.norm(circle, axis=1, keepdims=True)
    for radius in (0.151, 0.147):
        searches.clear()
        for x in radius * circle:
            query.signed_distance(tuple(x))
        assert len(searches) < 100, radius  # 1000 without the cache


def test_open_or_misordered_triangles_are_refused():
    mesh = box_mesh(0.1, 0.1, 0.1)
    with pytest.raises(InvalidInputError, match=r"environment\.shape\.mesh.*hole"):
        ConvexMesh(mesh.vertices, mesh.triangles[1:])
    flipped = mesh.triangles.copy()
    flipped[0] = flipped[0, ::-1]
    with pytest.raises(InvalidInputError, match=r"environment\.shape\.mesh.*ordered alike"):
        ConvexMesh(mesh.vertices, flipped)
