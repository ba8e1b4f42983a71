"""A run on a curved surface in the player: the shape drawn translucent where
the scenario places it (a sphere, a cylinder along its axis, a capsule as
triangles), and the contact mark at the surface point nearest the tool, along
the outward normal, shown only in the frames in contact."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import impedance.viewer as viewer
from impedance import load_scenario, simulate
from impedance.viewer._compact import TRACK_DTYPE, track_arrays
from tests.support.shared_runs import panda_over_a_sphere
from tests.viewer.test_scene_arms import F32

SPHERE = {
    "environment.kind": "surface",
    "environment.rest.offset": [0.5, 0.0, 0.1],
    "environment.shape.kind": "sphere",
    "environment.shape.radius": 0.15,
}
FPS = 10.0


@pytest.fixture(scope="module")
def sphere_run():
    """The Panda's press and slide over SPHERE (6 s, in contact from 4.45 to 5.55 s),
    shared with the plotting and scenario tests (tests/support/shared_runs.py)."""
    return panda_over_a_sphere()


def _tracks(scene, name):
    command = scene.window.decoded("/")["animation"]
    for entry in command["animations"]:
        if entry["path"] == scene.nodes[name]:
            return {
                track["name"]: track_arrays(track, every_frame=True)[1]
                for track in entry["clip"]["tracks"]
            }
    raise KeyError(name)


def _object(scene, path):
    return scene.window.decoded(path)["object"]["object"]


@pytest.mark.slow  # a 6 s Panda contact run and its scene
def test_the_sphere_and_the_contact_mark(sphere_run):
    scene = viewer.build_scene(sphere_run, fps=FPS)
    wall = _object(scene, scene.nodes["wall"])
    geometry, material = wall["geometries"][0], wall["materials"][0]
    assert geometry["type"] == "SphereGeometry"
    assert geometry["radius"] == pytest.approx(0.15)
    assert material["transparent"]
    wall_tracks = _tracks(scene, "wall")
    centre = np.array([0.5, 0.0, 0.1])  # the nodes' tracks are in the world frame
    np.testing.assert_allclose(wall_tracks[".position"][0], centre, atol=4 * F32)
    mark = _tracks(scene, "contact_mark")
    times = np.minimum(sphere_run.t[0] + np.arange(scene.n_frames) / FPS, sphere_run.t[-1])
    contact = sphere_run.contact_intervals[0]
    inside = (times > contact[0] + 0.1) & (times < contact[1] - 0.1)
    apart = times < contact[0] - 0.1
    assert inside.sum() > 3
    assert apart.sum() > 3
    scale = mark[".scale"][:, 0]
    assert np.all(scale[inside] == 1.0)
    assert np.all(scale[apart] < 1e-5)
    eps32 = float(np.finfo(TRACK_DTYPE).eps)
    for k in np.flatnonzero(inside)[::3]:
        tip = np.array([np.interp(times[k], sphere_run.t, sphere_run.r[:, i]) for i in range(3)])
        outward = (tip - np.array([0.5, 0.0, 0.1])) / np.linalg.norm(tip - [0.5, 0.0, 0.1])
        point = np.array([0.5, 0.0, 0.1]) + 0.15 * outward
        drawn = mark[".position"][k]
        np.testing.assert_allclose(drawn, point, atol=4 * eps32)
        x, y, z, w = mark[".quaternion"][k]
        R = pin.Quaternion(w, x, y, z).toRotationMatrix()
        np.testing.assert_allclose(R[:, 1], outward, atol=F32)  # the stick along n


@pytest.mark.slow  # two short Panda runs and their scenes
@pytest.mark.parametrize(
    ("shape", "extra", "kind"),
    [
        (
            "cylinder",
            {"environment.shape.length": 0.5, "environment.shape.axis": [0, 1, 0]},
            "CylinderGeometry",
        ),
        (
            "capsule",
            {"environment.shape.length": 0.2, "environment.shape.radius": 0.05},
            "BufferGeometry",
        ),
    ],
)
def test_cylinders_and_capsules_are_drawn(shape, extra, kind):
    scenario = load_scenario("panda_approach_press_slide").with_overrides(
        {**SPHERE, "environment.shape.kind": shape, **extra, "simulation.horizon": 0.5}
    )
    scene = viewer.build_scene(simulate(scenario), fps=FPS)
    geometry = _object(scene, scene.nodes["wall"])["geometries"][0]
    assert geometry["type"] == kind
    if shape == "cylinder":  # meshcat's cylinder lies along its y: turned onto the world's y
        x, y, z, w = _tracks(scene, "wall")[".quaternion"][0]
        R = pin.Quaternion(w, x, y, z).toRotationMatrix()
        np.testing.assert_allclose(abs(R[1, 1]), 1.0, atol=F32)  # its y along the world's y
