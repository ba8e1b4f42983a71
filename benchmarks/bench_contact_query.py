"""Benchmark of one contact query (issue #23: "a contact query costs <= 5 us").

Times ``SurfaceGeometry._gap_normal`` (the unchecked call the simulator's
contact force and event function make: the tool's centre in the world, the
placed shape, the gap and the normal) and ``SurfaceGeometry._query`` (the
contact record's: the contact point too, as arrays) for each shape kind, as
the median time per call over interleaved repeats, at four sets of points in
the shape's frame (placed by a pose that is neither the identity nor
axis-aligned):

* ``slide in`` / ``slide out``: a path 1 mm inside / outside the surface,
  0.1 mm between consecutive queries (a tool sliding at 0.1 m/s at 1 kHz),
  along directions from the shape's centre turning over its faces, edges and
  corners;
* ``scattered in`` / ``scattered out``: on random rays from the shape's
  centre, between the centre and the surface / up to 0.1 m beyond it (each
  query far from the last one: nothing to reuse).

The convex meshes are the hulls of points on a sphere of 0.15 m (80, 320 and
1280 triangles: icosphere-like) and of a box's 8 corners (12 triangles); each
is also timed through coal's GJK outside and the deepest face plane inside
(``CoalPointQuery``: the query before, and the tests' second opinion).

The table goes into ``docs/benchmark.md`` (section ``contact-query``,
:mod:`page`) unless ``--no-page``.

Usage: ``make bench`` or ``.venv/bin/python benchmarks/bench_contact_query.py
[--repeats N] [--no-page]``. Timings on a shared machine are noisy: compare
medians and ratios of one run.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from page import publish, table

from impedance.environment.geometry import (
    Box,
    Capsule,
    Cylinder,
    HalfSpace,
    Placement,
    Shape,
    Sphere,
    SurfaceGeometry,
    convex_hull,
)
from impedance.environment.geometry.convex_mesh import CoalPointQuery

PLACEMENT = Placement.from_axis([0.4, -0.2, 0.3], [1.0, 2.0, 2.0])
STEP = 1e-4  # [m] between consecutive queries on a path
DEPTH = 1e-3  # [m] of a path inside or outside the surface
POINTS = 1000  # per set
CHUNKS = 5  # timed apart, interleaved with the other cases


def sphere_points(count: int) -> np.ndarray:
    """``count`` points spread over the unit sphere (a golden spiral)."""
    k = np.arange(count) + 0.5
    z = 1.0 - 2.0 * k / count
    phi = np.pi * (1.0 + 5**0.5) * k
    rho = np.sqrt(1.0 - z * z)
    return np.c_[rho * np.cos(phi), rho * np.sin(phi), z]


def shapes() -> dict[str, Shape]:
    corners = np.array([[x, y, z] for x in (-0.1, 0.1) for y in (-0.2, 0.2) for z in (-0.3, 0.3)])
    return {
        "halfspace": HalfSpace(),
        "sphere": Sphere(0.15),
        "cylinder": Cylinder(0.1, 0.4),
        "box": Box((0.2, 0.4, 0.6)),
        "capsule": Capsule(0.05, 0.3),
        "mesh, box (12 triangles)": convex_hull(corners),
        "mesh, sphere (80 triangles)": convex_hull(0.15 * sphere_points(42)),
        "mesh, sphere (320 triangles)": convex_hull(0.15 * sphere_points(162)),
        "mesh, sphere (1280 triangles)": convex_hull(0.15 * sphere_points(642)),
    }


def surface_along(shape: Shape, directions: np.ndarray) -> np.ndarray:
    """The surface point on each ray from the centre (bisection on the signed
    distance), for a half-space the point under each direction's (x, y)."""
    if isinstance(shape, HalfSpace):
        return np.c_[0.3 * directions[:, :2], np.zeros(len(directions))]
    low, high = np.zeros(len(directions)), np.ones(len(directions))
    for _ in range(60):
        mid = (low + high) / 2
        inside = np.array(
            [
                shape.signed_distance(tuple(m * d))[0] < 0
                for m, d in zip(mid, directions, strict=True)
            ]
        )
        low, high = np.where(inside, mid, low), np.where(inside, high, mid)
    return low[:, None] * directions


def point_sets(shape: Shape, rng: np.random.Generator) -> dict[str, np.ndarray]:
    """The four sets of points (world frame) of the module's docstring."""
    # A direction turning over the shape: two incommensurate rotations.
    s = np.linspace(0.0, 1.0, 200)
    turn = np.c_[np.cos(7 * s) * np.cos(3 * s), np.sin(7 * s) * np.cos(3 * s), np.sin(3 * s)]
    on = surface_along(shape, turn / np.linalg.norm(turn, axis=1, keepdims=True))
    # Resample the surface path at STEP along its length.
    length = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(on, axis=0), axis=1))]
    at = np.arange(POINTS) * STEP % length[-1]
    path = np.stack([np.interp(at, length, on[:, k]) for k in range(3)], axis=1)
    normals = np.array([shape.signed_distance(tuple(p))[1] for p in path])
    # Scattered: on random rays from the centre, inside (between the centre and
    # the surface) and outside (up to 0.1 m beyond the surface, along its normal).
    rays = rng.normal(size=(POINTS, 3))
    hits = surface_along(shape, rays / np.linalg.norm(rays, axis=1, keepdims=True))
    outward = np.array([shape.signed_distance(tuple(p))[1] for p in hits])
    depth = rng.uniform(0.0, 0.1, size=(POINTS, 1))
    inside = hits - depth * outward if isinstance(shape, HalfSpace) else hits * depth / 0.1
    sets = {
        "slide in": path - DEPTH * normals,
        "slide out": path + DEPTH * normals,
        "scattered in": inside,
        "scattered out": hits + rng.uniform(0.0, 0.1, size=(POINTS, 1)) * outward,
    }
    return {name: np.array([PLACEMENT.to_world(p) for p in x]) for name, x in sets.items()}


def per_call(query: Callable[[np.ndarray], object], points: np.ndarray) -> float:
    """Seconds per call of ``query`` over ``points``, in order."""
    start = time.perf_counter()
    for p in points:
        query(p)
    return (time.perf_counter() - start) / len(points)


def coal_geometry(shape: Shape) -> SurfaceGeometry:
    """A surface whose mesh queries go through :class:`CoalPointQuery`."""
    geometry = SurfaceGeometry(shape, PLACEMENT)
    geometry._distance = CoalPointQuery(shape).signed_distance  # type: ignore[arg-type]
    return geometry


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=11)
    parser.add_argument("--no-page", action="store_true", help="print only")
    args = parser.parse_args(argv)
    rng = np.random.default_rng(23)
    cases: list[tuple[str, str, Callable[[np.ndarray], object]]] = []
    sets: dict[str, dict[str, np.ndarray]] = {}
    for name, shape in shapes().items():
        sets[name] = point_sets(shape, rng)
        geometry = SurfaceGeometry(shape, PLACEMENT)
        cases.append((name, "now", lambda p, g=geometry: g._gap_normal(*p.tolist())))
        cases.append((name, "record", geometry._query))
        if name.startswith("mesh"):
            coal_based = coal_geometry(shape)
            cases.append((name, "coal", lambda p, g=coal_based: g._gap_normal(*p.tolist())))
    kinds = list(next(iter(sets.values())))
    times: dict[tuple[str, str, str], list[float]] = {}
    ratios: dict[tuple[str, str, str], list[float]] = {}
    for _ in range(args.repeats):  # interleaved: every case, a chunk of each set at a time
        for chunk in np.array_split(np.arange(POINTS), CHUNKS):
            for kind in kinds:
                for name, how, query in cases:
                    t = per_call(query, sets[name][kind][chunk])
                    times.setdefault((name, how, kind), []).append(t)
                    base = times["halfspace", "now", kind][-1]
                    ratios.setdefault((name, how, kind), []).append(t / base)
    rows = []
    labels = {"now": "{}", "record": "{}, with the contact point", "coal": "{}, before: coal's GJK"}
    for name, how, _ in cases:
        label = labels[how].format(name)
        cells = [
            f"{1e6 * statistics.median(times[name, how, kind]):.1f} "
            f"({statistics.median(ratios[name, how, kind]):.1f})"
            for kind in kinds
        ]
        rows.append([label, *cells])
    lines = table(["shape", *(f"{kind} [us] (/ half-space)" for kind in kinds)], rows)
    lines += [
        "",
        f"*Median time per `SurfaceGeometry._gap_normal` (the force's and the events' "
        "query; with the contact point: `_query`, the contact record's) over "
        f"{args.repeats} interleaved "
        f"repeats of {POINTS} points a set (in {CHUNKS} chunks), and in brackets the "
        "median ratio to the half-space's time on the same chunk's kind of points in "
        f"the same round (the stable figure on a loaded machine); a slide moves "
        f"{STEP * 1e3:g} mm a query, {DEPTH * 1e3:g} mm from the surface.*",
    ]
    publish("contact-query", lines, write=not args.no_page)


if __name__ == "__main__":
    main()
