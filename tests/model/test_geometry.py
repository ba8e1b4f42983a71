"""A robot's visual geometry (impedance.model.geometry.visual_geometry), read
from the description its spec names, with the same joints locked.

The check that matters for drawing: every visual object is placed in the world
where it is on the full (unlocked) robot with the locked joints at their
reference position.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from impedance.errors import ModelLoadError
from impedance.model.geometry import visual_geometry
from impedance.model.paper import PAPER_GRAVITY
from impedance.model.robot import RobotModel
from impedance.resources import PAPER_URDF, urdf_dir


def _world_placements(robot: RobotModel, geometry: pin.GeometryModel, q) -> dict[str, np.ndarray]:
    """Each visual object's world pose (4 x 4) at ``q``."""
    model = robot.pin_model
    data, geometry_data = model.createData(), geometry.createData()
    pin.forwardKinematics(model, data, np.asarray(q, dtype=float))
    pin.updateGeometryPlacements(model, data, geometry, geometry_data)
    return {
        obj.name: geometry_data.oMg[i].homogeneous for i, obj in enumerate(geometry.geometryObjects)
    }


def test_paper_arm_geometry(paper_arm):
    geometry = visual_geometry(paper_arm.spec, paper_arm.pin_model)
    names = {obj.name.rsplit("_", 1)[0] for obj in geometry.geometryObjects}
    assert names == {"base", "link1", "link2", "tip"}
    # The tip marker sits at the tip frame's origin at any q.
    q = np.array([0.4, -1.1])
    placements = _world_placements(paper_arm, geometry, q)
    tip = [pose for name, pose in placements.items() if name.startswith("tip")]
    assert tip
    np.testing.assert_allclose(tip[0][:2, 3], paper_arm.forward_kinematics(q), atol=1e-15)


def test_locked_urdf_joint_geometry_stays_in_place(paper_arm, rng):
    locked = RobotModel.from_urdf(
        urdf_dir() / PAPER_URDF, "tip", ("y",), PAPER_GRAVITY, locked_joints=["joint2"]
    )
    mine = visual_geometry(locked.spec, locked.pin_model)
    full = visual_geometry(paper_arm.spec, paper_arm.pin_model)
    assert len(mine.geometryObjects) == len(full.geometryObjects)
    for q1 in rng.uniform(-np.pi, np.pi, 3):
        got = _world_placements(locked, mine, [q1])
        want = _world_placements(paper_arm, full, [q1, 0.0])  # joint2 at its neutral 0
        assert got.keys() == want.keys()
        for name in want:
            np.testing.assert_allclose(got[name], want[name], rtol=0, atol=1e-14, err_msg=name)


@pytest.mark.slow  # loads example-robot-data's meshes
def test_locked_example_robot_geometry_stays_in_place(rng):
    import example_robot_data

    full = RobotModel.from_example_robot_data("panda", "panda_hand_tcp", ("x", "y", "z"))
    locked = RobotModel.from_example_robot_data(
        "panda", "panda_hand_tcp", ("x", "y", "z"), locked_joints=["panda_joint4"]
    )
    mine = visual_geometry(locked.spec, locked.pin_model)
    theirs = visual_geometry(full.spec, full.pin_model)
    q0 = np.asarray(example_robot_data.load("panda").q0)
    index = full.joint_names.index("panda_joint4")
    q = rng.uniform(-1.0, 1.0, 8)
    got = _world_placements(locked, mine, q)
    want = _world_placements(full, theirs, np.insert(q, index, q0[index]))
    assert got.keys() == want.keys()
    assert len(got) > 5
    for name in want:
        np.testing.assert_allclose(got[name], want[name], rtol=0, atol=1e-12, err_msg=name)


def test_a_model_built_in_python_has_no_geometry(paper_arm):
    built = RobotModel(paper_arm.pin_model, "tip", name="in memory")
    with pytest.raises(ModelLoadError, match="'in memory' was built from a Pinocchio model"):
        visual_geometry(built.spec, built.pin_model)
