"""The meshcat scene of a real arm's run (sims/panda_plane.toml): the robot's
own meshes, the contact surface as a slab, the paths and the tool, read back
from the in-process recorder and compared with the run's forward kinematics."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
import umsgpack

import impedance.viewer as viewer
from impedance import RobotModel
from impedance.viewer._collada import read_collada
from impedance.viewer._compact import TRACK_DTYPE, track_arrays
from impedance.viewer._framing import SPATIAL_ELEVATION_DEG
from impedance.viewer._mesh_simplify import CELL
from impedance.viewer._primitives import hex_color
from impedance.viewer._scene import SLAB_THICKNESS
from impedance.viewer._stats import mesh_buffers

F32 = 4.0 * float(np.finfo(TRACK_DTYPE).eps)
"""The animation's tracks are stored as float32 (what three.js keeps): a value of
size <= 1 read back, or a rotation made from a stored quaternion, is within a
few of its roundings (4 eps32 = 4.8e-7)."""


PANDA_MESHES = (
    "panda_link0_0", "panda_link1_0", "panda_link2_0", "panda_link3_0", "panda_link4_0",
    "panda_link5_0", "panda_link6_0", "panda_link7_0", "panda_hand_0", "panda_leftfinger_0",
    "panda_rightfinger_0",
)  # fmt: skip
NORMAL = np.array([0.0, -np.sin(np.radians(15.0)), np.cos(np.radians(15.0))])


def _tracks(scene, path):
    command = scene.window.decoded("/")["animation"]
    for entry in command["animations"]:
        if entry["path"] == path:
            return {
                track["name"]: track_arrays(track, every_frame=True)[1]
                for track in entry["clip"]["tracks"]
            }
    raise KeyError(path)


def _rotation(xyzw):
    x, y, z, w = xyzw
    return pin.Quaternion(w, x, y, z).toRotationMatrix()


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_every_visual_mesh_is_drawn_from_its_collada_file(panda_run, panda_scene):
    """Each link's mesh is a binary mesh whose vertices span its COLLADA file's
    bounding box (to the clustering grid) in the file's own colours (the Panda's
    links are white with dark grey parts)."""
    assert set(panda_scene.arm_nodes) == set(PANDA_MESHES)
    robot = RobotModel.from_spec(panda_run.robot)
    geometry = viewer._scene.visual_geometry(panda_run.robot, robot.pin_model)
    for name, path in panda_scene.arm_nodes.items():
        command = {"path": path, "object": panda_scene.window.decoded(path)["object"]["object"]}
        (mesh,) = mesh_buffers(command)
        dae = read_collada(geometry.geometryObjects[geometry.getGeometryId(name)].meshPath)
        np.testing.assert_allclose(mesh.vertices.min(axis=0), dae.vertices.min(axis=0), atol=CELL)
        np.testing.assert_allclose(mesh.vertices.max(axis=0), dae.vertices.max(axis=0), atol=CELL)
        assert 0 < mesh.n_vertices <= len(np.unique(dae.vertices, axis=0)), name
        files = {hex_color(tuple(c[:3])) for c in dae.colours}
        assert set(mesh.colours) == files, name
    link0 = panda_scene.window.decoded(panda_scene.arm_nodes["panda_link0_0"])["object"]
    colours = {m["color"] for m in link0["object"]["materials"]}
    assert {0xFFFFFF, 0x404040} <= colours  # white and dark grey (0.25), as in link0.dae


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_the_player_is_self_contained(panda_scene):
    page = panda_scene.html()
    viewer.check_self_contained(page)
    # no COLLADA text (the recorder names its namespace urn:x-collada...): binary meshes
    assert "urn:x-collada" not in page
    assert "dXJuOngtY29sbGFkYT" not in page


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_mesh_placements_follow_forward_kinematics(panda_run, panda_scene):
    robot = RobotModel.from_spec(panda_run.robot)
    geometry = viewer._scene.visual_geometry(panda_run.robot, robot.pin_model)
    model = robot.pin_model
    data, gdata = model.createData(), geometry.createData()
    hand = panda_scene.arm_nodes["panda_hand_0"]
    tracks = _tracks(panda_scene, hand)
    tip = _tracks(panda_scene, panda_scene.nodes["tip"])[".position"]
    for k in (0, 7, panda_scene.n_frames - 1):
        q = panda_scene.q_frames[k]
        pin.forwardKinematics(model, data, q)
        pin.updateGeometryPlacements(model, data, geometry, gdata)
        placement = gdata.oMg[geometry.getGeometryId("panda_hand_0")]
        np.testing.assert_allclose(tracks[".position"][k], placement.translation, atol=F32)
        np.testing.assert_allclose(
            _rotation(tracks[".quaternion"][k]), placement.rotation, atol=F32
        )
        np.testing.assert_allclose(tip[k], robot.forward_kinematics(q), atol=F32)
    assert np.linalg.norm(tip[-1] - tip[0]) > 0.02  # the tool travels along the circle


def test_the_surface_is_a_still_translucent_slab(panda_run, panda_scene):
    wall = panda_scene.window.decoded(panda_scene.nodes["wall"])["object"]["object"]
    geometry, material = wall["geometries"][0], wall["materials"][0]
    assert geometry["type"] == "BoxGeometry"
    assert geometry["depth"] == pytest.approx(SLAB_THICKNESS)
    assert geometry["width"] == geometry["height"] >= 0.15  # about the 0.1 m circle
    assert material["transparent"]
    assert material["opacity"] < 0.5
    tracks = _tracks(panda_scene, panda_scene.nodes["wall"])
    centre = panda_run.r_e.mean(axis=0)
    for k in (0, panda_scene.n_frames - 1):
        R = _rotation(tracks[".quaternion"][k])
        np.testing.assert_allclose(np.abs(R[:, 2] @ NORMAL), 1.0, atol=F32)  # normal to the plane
        top = tracks[".position"][k] + 0.5 * SLAB_THICKNESS * R[:, 2]
        assert abs((top - centre) @ NORMAL) < 1e-3  # its top face is the surface (r_e's plane)
    np.testing.assert_allclose(tracks[".position"][0], tracks[".position"][-1], atol=1e-12)


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_the_view_looks_down_on_the_surface(panda_scene):
    view = panda_scene.view
    elevation = np.degrees(np.arcsin(view.normal @ [0.0, 0.0, 1.0]))
    assert elevation == pytest.approx(SPATIAL_ELEVATION_DEG)
    assert view.normal @ NORMAL > 0.5  # the slab's top face is seen, not its edge


def test_the_force_arrow_ends_at_the_tool(panda_run, panda_scene):
    tracks = _tracks(panda_scene, panda_scene.nodes["force_arrow"])
    shaft = _tracks(panda_scene, panda_scene.nodes["force_arrow"] + "/shaft")[".scale"]
    head = _tracks(panda_scene, panda_scene.nodes["force_arrow"] + "/head")[".scale"]
    tip = _tracks(panda_scene, panda_scene.nodes["tip"])[".position"]
    k = panda_scene.n_frames - 1
    pointing = _rotation(tracks[".quaternion"][k])[:, 1]
    length = shaft[k][1] + head[k][1] * panda_scene.head_length
    np.testing.assert_allclose(tracks[".position"][k] + length * pointing, tip[k], atol=1e-6)
    assert pointing @ NORMAL > 0.99  # the plane pushes the tool out along its normal


def test_the_recorder_names_the_collada_namespace_only_in_meshes():
    window = viewer.RecordingWindow()
    text = '<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1"/>'
    window.record(
        {
            "type": "set_object",
            "path": "/meshcat/a",
            "object": {"object": {"format": "dae", "data": text}},
        }
    )
    window.record(
        {
            "type": "set_object",
            "path": "/meshcat/b",
            "object": {"object": {"format": "obj", "data": text}},
        }
    )
    a = umsgpack.unpackb(window.tree["meshcat"]["a"].object)
    b = umsgpack.unpackb(window.tree["meshcat"]["b"].object)
    assert "urn:x-collada:2005:11:COLLADASchema" in a["object"]["object"]["data"]
    assert b["object"]["object"]["data"] == text  # another format is left as it is
