"""A point against a convex polytope, exactly, in a few microseconds.

:class:`Polytope` is a closed convex triangle mesh's structure, computed once:
its faces (adjacent coplanar triangles merged into one convex polygon), its
edges (between two faces) and its vertices (where three faces or more meet),
each with the constants of its Voronoi region. :class:`PointQuery` answers
``(d, n)`` for a point ``x`` of the mesh's frame [m]:

* inside (every face plane's height ``h_i = n_i·x - o_i <= 0``): the deepest
  face plane, ``d = max_i h_i`` and its normal (exact for a convex solid);
* outside: the nearest point ``y`` of the surface, ``d = |x - y|``, and
  ``n = (x - y)/d``: the face's normal when ``y`` is inside a face.

The nearest feature outside is certified by its Voronoi region (exact
conditions, a few dot products): a face ``f`` when ``h_f > 0`` and ``x``'s
projection is within every edge of the polygon (``m_e·x <= c_e``, ``m_e`` the
edge's outward normal in the face's plane); an edge ``ab`` when the projection
``t = (x - a)·u/|u|²`` onto it is in ``[0, 1]`` and ``x`` lies beyond it for
both its faces (``m_1·x >= c_1``, ``m_2·x >= c_2``: ``x - y`` in the cone of
their normals); a vertex ``v`` when ``(x - v)·u_k <= 0`` along each of its
edges ``u_k``. A failed certificate names the neighbour to try (the edge
crossed, the face or corner beyond it). Inside, near a point ``c`` where the
deepest plane was found, the deepest plane at ``x`` is that face's or one of
its neighbours' while the highest of these is above ``H + |x - c|``, ``H``
the highest of all the other planes at ``c`` (each height is 1-Lipschitz).

A query first checks the feature the previous one found, and walks at most
:data:`WALK` steps from it (consecutive queries along a trajectory are close:
Python floats, about a microsecond); only then does it search: one
matrix-vector product over the triangles' planes gives the deepest (inside:
the answer) and, outside, the face to walk from. After :data:`SEARCH_WALK`
steps more (never reached on the tests' meshes; tested on its own) the
nearest of every triangle and edge is taken, in NumPy. The answers are
coal's GJK distance outside and the deepest face plane inside, to round-off
(``tests/environment/test_convex_mesh_query.py``; :class:`CoalPointQuery`
asks coal; ``make bench`` times both).
"""

from __future__ import annotations

import math
from typing import Any, Protocol

import coal
import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from ...errors import InvalidInputError

__all__ = [
    "COPLANAR",
    "GJK_TOLERANCE",
    "SEARCH_WALK",
    "WALK",
    "CoalPointQuery",
    "Hull",
    "PointQuery",
    "Polytope",
    "Vec3",
]

Vec3 = tuple[float, float, float]
"""A point or a direction as three Python floats (NumPy's per-call overhead
on 3-vectors would be most of a query's cost)."""

COPLANAR = 1e-14
"""Largest difference of two adjacent triangles' unit normals (each component)
for which they are one face: exactly coplanar triangles differ by round-off
(~1e-16); a face answers with its first triangle's plane, so this bounds the
difference from the triangle's own answer to 1e-14 per metre from the face."""

_INSIDE, _FACE, _EDGE, _VERTEX = 1, 2, 3, 4
"""The kinds of a query's cached feature (0: none)."""
WALK, SEARCH_WALK = 2, 24
"""Most steps from feature to neighbour before a search (from the cached
feature), and before the exhaustive search (from the deepest plane's face)."""


class Polytope:
    """The faces, edges and corners of the closed convex mesh ``vertices``
    (k, 3) [m], ``triangles`` (t, 3) (counter-clockwise from outside), with
    its triangles' unit ``normals`` (t, 3) and ``offsets`` (t,) [m], as the
    tuples of Python floats :class:`PointQuery` reads. Raises
    :class:`InvalidInputError` (naming ``where``) for triangles that do not
    close a surface (each edge in two triangles, in opposite orders)."""

    def __init__(
        self,
        vertices: np.ndarray,
        triangles: np.ndarray,
        normals: np.ndarray,
        offsets: np.ndarray,
        where: str,
    ) -> None:
        count = len(triangles)
        # Directed edges a -> b (three a triangle) and each one's twin b -> a.
        a, b = triangles.ravel(), np.roll(triangles, -1, axis=1).ravel()
        owner = np.repeat(np.arange(count), 3)
        key, twin_key = a * len(vertices) + b, b * len(vertices) + a
        order = np.argsort(key)
        if np.any(np.diff(key[order]) == 0):
            raise InvalidInputError(
                f"{where}: an edge is in two triangles ordered alike; the triangles must "
                "close a convex surface (make them with convex_hull)"
            )
        at = np.minimum(np.searchsorted(key[order], twin_key), len(key) - 1)
        if np.any(key[order][at] != twin_key):
            raise InvalidInputError(
                f"{where}: the triangles leave a hole (an edge in one triangle only); they "
                "must close a convex surface (make them with convex_hull)"
            )
        other = owner[order[at]]  # the triangle across each directed edge
        # Faces: adjacent coplanar triangles merged, each named by its first
        # triangle, whose plane it answers with.
        flat = np.max(np.abs(normals[owner] - normals[other]), axis=1) <= COPLANAR
        graph = coo_matrix((np.ones(int(flat.sum())), (owner[flat], other[flat])), (count, count))
        _, label = connected_components(graph, directed=False)
        first = np.full(label.max() + 1, count)
        np.minimum.at(first, label, np.arange(count))
        firsts = np.sort(first)
        number = np.empty(len(first), dtype=int)
        number[np.argsort(first)] = np.arange(len(first))
        face = number[label]
        self.face: list[int] = face.tolist()
        """Each triangle's face."""
        self.planes = [
            (*n, o) for n, o in zip(normals[firsts].tolist(), offsets[firsts].tolist(), strict=True)
        ]
        """Each face's plane ``(nx, ny, nz, o)``: ``h = n·x - o`` [m]."""
        # Edges between two faces (a face's diagonals are none), with the
        # outward normal m of each face's rim there (in its plane) and m·a.
        f1, f2 = face[owner], face[other]
        keep = (f1 != f2) & (a < b)
        ia, ib, f1, f2 = a[keep], b[keep], f1[keep], f2[keep]
        pa, u = vertices[ia], vertices[ib] - vertices[ia]
        m1 = _units(np.cross(u, normals[firsts[f1]]))
        m2 = _units(np.cross(-u, normals[firsts[f2]]))
        c1, c2 = np.einsum("ij,ij->i", m1, pa), np.einsum("ij,ij->i", m2, pa)
        table = np.c_[pa, u, 1.0 / np.einsum("ij,ij->i", u, u), m1, c1, m2, c2]
        ids = np.c_[ia, ib, f1, f2].tolist()
        self.edges = [(*row, *i) for row, i in zip(table.tolist(), ids, strict=True)]
        """Each edge's ``(a, u, 1/|u|², m1, m1·a, m2, m2·a, i_a, i_b, f1, f2)``."""
        rims: list[list[tuple[float, ...]]] = [[] for _ in firsts]
        near: list[set[int]] = [{f} for f in range(len(firsts))]
        star: dict[int, list[tuple[float, ...]]] = {}
        faces_at: dict[int, set[int]] = {}
        along = _units(u).tolist()
        for e, (row, (i, j, g1, g2), k) in enumerate(zip(table.tolist(), ids, along, strict=True)):
            rims[g1].append((*row[7:11], e))
            rims[g2].append((*row[11:15], e))
            near[g1].add(g2)
            near[g2].add(g1)
            star.setdefault(i, []).append((*k, e))
            star.setdefault(j, []).append((-k[0], -k[1], -k[2], e))
            faces_at.setdefault(i, set()).update((g1, g2))
            faces_at.setdefault(j, set()).update((g1, g2))
        self.rims = [tuple(r) for r in rims]
        """Each face's polygon: ``(mx, my, mz, c, edge)`` a side, inside where ``m·x <= c``."""
        self.faces = [(*plane, rim) for plane, rim in zip(self.planes, self.rims, strict=True)]
        """Each face as a query walks to it: its plane and its polygon."""
        self.corners: dict[int, tuple[tuple[float, ...], tuple[tuple[float, ...], ...]]] = {
            v: (tuple(vertices[v].tolist()), tuple(us))
            for v, us in star.items()
            if len(faces_at[v]) >= 3  # where fewer meet, a point of an edge or a face
        }
        """Each corner's position and its edges' unit directions ``(ux, uy, uz, edge)``."""
        # Inside: a face, its neighbours' planes, and the triangles of either.
        self.neighbours = [
            tuple((*self.planes[g], g) for g in [f, *sorted(n - {f})]) for f, n in enumerate(near)
        ]
        """Each face's plane and number ``(nx, ny, nz, o, f)``, then its neighbours'."""
        members: list[list[int]] = [[] for _ in firsts]
        for i, f in enumerate(self.face):
            members[f].append(i)
        self.near = [np.array(sorted(i for g in n for i in members[g])) for n in near]
        """Each face's and its neighbours' triangles."""
        # The search: the triangles' planes as columns (n, -o) against (x, 1);
        # each triangle's three rims alike; every mesh edge as a segment.
        self.columns = np.ascontiguousarray(np.c_[normals, -offsets].T)
        self.normals = [(x, y, z) for x, y, z in normals.tolist()]
        p = vertices[triangles]  # (t, 3 corners, 3)
        rim = np.cross(np.roll(p, -1, axis=1) - p, normals[:, None, :])
        rim /= np.linalg.norm(rim, axis=2, keepdims=True)
        offset = -np.einsum("tkj,tkj->tk", rim, p)[..., None]
        self.rim_rows = np.ascontiguousarray(np.concatenate([rim, offset], axis=2).reshape(-1, 4))
        self.segment = np.c_[a, b][a < b]
        """Every mesh edge ``(i_a, i_b)``, diagonals included."""
        self.start = vertices[self.segment[:, 0]]
        self.along = vertices[self.segment[:, 1]] - self.start
        self.inverse_square = 1.0 / np.einsum("ij,ij->i", self.along, self.along)


def _units(v: np.ndarray) -> np.ndarray:
    """Each row of ``v`` over its length."""
    return v / np.linalg.norm(v, axis=1, keepdims=True)


class Hull(Protocol):
    """What the queries read of a :class:`~impedance.environment.geometry.shapes.ConvexMesh`."""

    @property
    def polytope(self) -> Polytope: ...

    def coal(self) -> coal.CollisionGeometry: ...

    def face_distance(self, x: Vec3) -> tuple[float, np.ndarray]: ...


class PointQuery:
    """A point against a :class:`~impedance.environment.geometry.shapes.ConvexMesh`
    in the mesh's frame: :meth:`signed_distance`. It remembers the last
    query's nearest feature (scratch: one per thread, as a Pinocchio ``Data``)."""

    def __init__(self, mesh: Hull) -> None:
        self._poly: Polytope = mesh.polytope
        self._kind = 0
        self._data: tuple[Any, ...] = ()
        self._point = np.ones(4)  # (x, 1), for the search's products

    def signed_distance(self, x: Vec3) -> tuple[float, Vec3]:
        """``(d, n)``: the signed distance of ``x`` [m] to the surface (< 0 inside)
        and the outward unit normal at the nearest surface point ``x - d n``."""
        x0, y0, z0 = x
        kind, data = self._kind, self._data
        poly = self._poly
        searched = False
        steps, limit = 0, WALK
        while True:
            steps += 1
            if steps > limit:
                pass  # walked too far: search
            elif kind == _INSIDE:  # the deepest plane is one of these while x is near
                cx, cy, cz, far, planes = data
                dx, dy, dz = x0 - cx, y0 - cy, z0 - cz
                r2 = dx * dx + dy * dy + dz * dz
                if r2 < far * far:  # else the lead below can be no more than -far <= |x - c|
                    best = -math.inf
                    for plane in planes:
                        h = plane[0] * x0 + plane[1] * y0 + plane[2] * z0 - plane[3]
                        if h > best:
                            best, nearest = h, plane
                    lead = best - far  # the others are no higher than far + |x - c|
                    if lead > 0.0 and r2 < lead * lead:
                        if best <= 0.0:
                            return best, (nearest[0], nearest[1], nearest[2])
                        f = nearest[4]  # outside now, over the deepest plane: walk from its face
                        kind, data = _FACE, poly.faces[f]
                        continue
            elif kind == _FACE:
                nx, ny, nz, o, rims = data
                h = nx * x0 + ny * y0 + nz * z0 - o
                if h > 0.0:
                    worst, side = 0.0, -1
                    for mx, my, mz, c, e in rims:
                        s = mx * x0 + my * y0 + mz * z0 - c
                        if s > worst:
                            worst, side = s, e
                    if side < 0:
                        self._kind, self._data = kind, data
                        return h, (nx, ny, nz)
                    kind, data = _EDGE, poly.edges[side]
                    continue
            elif kind == _EDGE:
                ax, ay, az, ux, uy, uz, w, m1x, m1y, m1z, c1, m2x, m2y, m2z, c2, a, b, f1, f2 = data
                dx, dy, dz = x0 - ax, y0 - ay, z0 - az
                t = (dx * ux + dy * uy + dz * uz) * w
                s1 = c1 - (m1x * x0 + m1y * y0 + m1z * z0)  # > 0: over face 1
                s2 = c2 - (m2x * x0 + m2y * y0 + m2z * z0)
                if 0.0 <= t <= 1.0 and s1 <= 0.0 and s2 <= 0.0:
                    rx, ry, rz = dx - t * ux, dy - t * uy, dz - t * uz
                    d = math.sqrt(rx * rx + ry * ry + rz * rz)
                    if d > 0.0:
                        self._kind, self._data = kind, data
                        return d, (rx / d, ry / d, rz / d)
                elif s1 > 0.0 or s2 > 0.0:
                    f = f1 if s1 >= s2 else f2
                    kind, data = _FACE, poly.faces[f]
                    continue
                elif (a if t < 0.0 else b) in poly.corners:
                    kind, data = _VERTEX, poly.corners[a if t < 0.0 else b]
                    continue
            elif kind == _VERTEX:
                (vx, vy, vz), directions = data
                rx, ry, rz = x0 - vx, y0 - vy, z0 - vz
                worst, side = 0.0, -1
                for ux, uy, uz, e in directions:
                    s = rx * ux + ry * uy + rz * uz
                    if s > worst:
                        worst, side = s, e
                d = math.sqrt(rx * rx + ry * ry + rz * rz)
                if side < 0 and d > 0.0:
                    self._kind, self._data = kind, data
                    return d, (rx / d, ry / d, rz / d)
                if side >= 0:
                    kind, data = _EDGE, poly.edges[side]
                    continue
            # The feature's certificate failed, and the walk from it: search.
            if searched:
                return self._nearest_on_all(x0, y0, z0)
            searched, steps, limit = True, 0, SEARCH_WALK
            answer = self._start(x0, y0, z0)
            if answer is not None:  # inside
                return answer
            kind, data = self._kind, self._data

    def _start(self, x0: float, y0: float, z0: float) -> tuple[float, Vec3] | None:
        """Inside, the answer (and the cache of the deepest plane's neighbours);
        outside, None, with the deepest plane's face cached to walk from."""
        poly, point = self._poly, self._point
        point[0], point[1], point[2] = x0, y0, z0
        heights = point.dot(poly.columns)
        i = int(heights.argmax())
        height = heights.item(i)
        face = poly.face[i]
        if height > 0.0:
            self._kind, self._data = _FACE, poly.faces[face]
            return None
        # Inside: near x, the deepest plane is among its face's and their
        # neighbours' while higher than the others' highest here (1-Lipschitz).
        heights[poly.near[face]] = -math.inf
        far = heights.item(heights.argmax()) + 1e-15 * (1.0 + abs(x0) + abs(y0) + abs(z0))
        self._kind, self._data = _INSIDE, (x0, y0, z0, far, poly.neighbours[face])
        return height, poly.normals[i]

    def _nearest_on_all(self, x0: float, y0: float, z0: float) -> tuple[float, Vec3]:
        """Outside, the nearest of every triangle holding x's projection and of
        every edge (each is a point of the surface: no walk, no certificate)."""
        poly, point = self._poly, self._point
        point[0], point[1], point[2] = x0, y0, z0
        heights = point.dot(poly.columns)
        rims = (poly.rim_rows @ point).reshape(-1, 3).max(axis=1)
        over = np.where((rims <= 0.0) & (heights > 0.0), heights, np.inf)
        i = int(over.argmin())
        best_face = float(over[i])
        offset = point[:3] - poly.start
        t = np.einsum("ij,ij->i", offset, poly.along) * poly.inverse_square
        np.clip(t, 0.0, 1.0, out=t)
        offset -= t[:, None] * poly.along
        squares = np.einsum("ij,ij->i", offset, offset)
        k = int(squares.argmin())
        d = math.sqrt(float(squares[k]))
        self._kind = 0
        if best_face <= d:  # in a triangle: its face
            return best_face, poly.normals[i]
        if d == 0.0:  # on the surface: the deepest plane, as inside
            j = int(heights.argmax())
            return float(heights[j]), poly.normals[j]
        rx, ry, rz = offset[k].tolist()
        return d, (rx / d, ry / d, rz / d)


GJK_TOLERANCE = 1e-12
"""coal's GJK tolerance [m] for a point outside a convex mesh (:class:`CoalPointQuery`)."""


class CoalPointQuery:
    """The query as coal answers it, the second opinion :class:`PointQuery` is
    tested and timed against (``make bench``): outside, coal's GJK distance to
    the hull (to :data:`GJK_TOLERANCE`; measured: to round-off); inside (GJK
    finds no separation), the deepest face plane
    (:meth:`~impedance.environment.geometry.shapes.ConvexMesh.face_distance`).
    It owns coal objects (scratch: one per thread)."""

    def __init__(self, mesh: Hull) -> None:
        self._mesh = mesh
        self._geometry = mesh.coal()
        self._identity = coal.Transform3s()
        self._point = coal.Sphere(0.0)
        self._at = coal.Transform3s()
        self._request = coal.DistanceRequest()
        self._request.gjk_tolerance = GJK_TOLERANCE
        self._result = coal.DistanceResult()

    def signed_distance(self, x: Vec3) -> tuple[float, Vec3]:
        """:meth:`PointQuery.signed_distance`, by coal."""
        result = self._result
        result.clear()
        self._at.setTranslation(np.array(x, dtype=float))
        d = coal.distance(
            self._geometry, self._identity, self._point, self._at, self._request, result
        )
        if d > 0.0:  # outside: GJK's distance
            return d, tuple(result.normal.tolist())
        height, normal = self._mesh.face_distance(x)  # inside: the deepest face plane
        return height, tuple(normal.tolist())
