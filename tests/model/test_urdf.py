"""urdf/planar_2link.urdf carries exactly the paper's arm, and the package ships it.

The file is read twice, independently: by ``xml.etree`` here (what the file
says) and by Pinocchio through ``RobotModel.paper_arm()`` (what the package
loads). Both must give the paper's Section 5 numbers.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap
import xml.etree.ElementTree as ET
import zipfile
from importlib.util import find_spec
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from impedance.resources import PAPER_URDF, urdf_dir

REPO = Path(__file__).resolve().parents[2]
URDF = REPO / "urdf" / "planar_2link.urdf"

# The paper's Section 5 (docs/paper-reading.md), per link.
LENGTH = 0.3  # [m]
MASS = 0.1  # [kg]
IZZ = 0.3  # [kg m^2], about the centre of mass, axis normal to the plane
COM = 0.15  # [m] from the proximal joint, along the link
GRAVITY = (0.0, -9.81, 0.0)  # [m/s^2]
PRIMITIVES = {"box", "cylinder", "sphere"}


def _floats(text: str) -> np.ndarray:
    return np.array([float(v) for v in text.split()])


@pytest.fixture(scope="module")
def robot_xml() -> ET.Element:
    return ET.parse(URDF).getroot()


def _by_name(root: ET.Element, tag: str) -> dict[str, ET.Element]:
    return {e.get("name"): e for e in root.findall(tag)}


def _origin(element: ET.Element) -> tuple[np.ndarray, np.ndarray]:
    origin = element.find("origin")
    if origin is None:  # URDF default: identity
        return np.zeros(3), np.zeros(3)
    return _floats(origin.get("xyz", "0 0 0")), _floats(origin.get("rpy", "0 0 0"))


def _inertia(link: ET.Element) -> tuple[float, np.ndarray, np.ndarray]:
    """(mass, centre of mass, inertia tensor about it) of a link's <inertial>."""
    inertial = link.find("inertial")
    xyz, rpy = _origin(inertial)
    assert np.array_equal(rpy, np.zeros(3)), "inertia axes must be the link's"
    i = {k: float(v) for k, v in inertial.find("inertia").attrib.items()}
    tensor = np.array(
        [
            [i["ixx"], i["ixy"], i["ixz"]],
            [i["ixy"], i["iyy"], i["iyz"]],
            [i["ixz"], i["iyz"], i["izz"]],
        ]
    )
    return float(inertial.find("mass").get("value")), xyz, tensor


# ------------------------------------------------------------------ the file
def test_file_is_the_one_the_package_loads(paper_arm):
    # In a source checkout urdf_dir() is urdf/ itself (the byte comparison is then
    # trivially true); from an installed wheel it is the package-data copy.
    assert URDF.is_file()
    assert (urdf_dir() / PAPER_URDF).read_bytes() == URDF.read_bytes()
    # What the package loads is this file's content: the same Pinocchio model, once
    # the loader's gravity is set on the model built from the file here.
    assert paper_arm.spec.name == URDF.name
    raw = pin.buildModelFromUrdf(str(URDF))
    raw.gravity = pin.Motion(np.array(GRAVITY), np.zeros(3))
    assert paper_arm.pin_model == raw
    changed = pin.buildModelFromUrdf(str(URDF))  # and the comparison can fail:
    assert paper_arm.pin_model != changed  # the raw model's gravity is Pinocchio's -z


def test_kinematic_chain(robot_xml):
    joints = _by_name(robot_xml, "joint")
    links = _by_name(robot_xml, "link")
    assert robot_xml.get("name") == "planar_2link"
    assert set(links) == {"base", "link1", "link2", "tip"}
    chain = [
        (j.find("parent").get("link"), name, j.find("child").get("link"))
        for name, j in joints.items()
    ]
    assert sorted(chain) == sorted(
        [
            ("base", "joint1", "link1"),
            ("link1", "joint2", "link2"),
            ("link2", "tip_joint", "tip"),
        ]
    )


def test_joints_revolute_about_z_with_limits(robot_xml):
    joints = _by_name(robot_xml, "joint")
    for name in ("joint1", "joint2"):
        joint = joints[name]
        assert joint.get("type") == "revolute"  # not 'continuous': Pinocchio's nq = nv
        np.testing.assert_array_equal(_floats(joint.find("axis").get("xyz")), [0.0, 0.0, 1.0])
        limit = joint.find("limit")
        assert limit is not None
        lower, upper = float(limit.get("lower")), float(limit.get("upper"))
        # Wide enough never to bind in the paper's motion (several turns either way).
        assert lower <= -4 * np.pi
        assert upper >= 4 * np.pi
        assert float(limit.get("effort")) > 0
        assert float(limit.get("velocity")) > 0
    assert joints["tip_joint"].get("type") == "fixed"


def test_link_lengths_are_the_papers(robot_xml):
    joints = _by_name(robot_xml, "joint")
    # Base at the world origin; joint 1 -> joint 2 and joint 2 -> tip are 0.3 m along x.
    for name, expected in (("joint1", 0.0), ("joint2", LENGTH), ("tip_joint", LENGTH)):
        xyz, rpy = _origin(joints[name])
        np.testing.assert_array_equal(xyz, [expected, 0.0, 0.0])
        np.testing.assert_array_equal(rpy, [0.0, 0.0, 0.0])


def test_masses_and_inertias_are_the_papers(robot_xml):
    links = _by_name(robot_xml, "link")
    for name in ("link1", "link2"):
        mass, com, tensor = _inertia(links[name])
        assert mass == MASS
        # Mid-link: half-way to the next joint (joint2 for link1, the tip for link2).
        np.testing.assert_array_equal(com, [COM, 0.0, 0.0])
        assert tensor[2, 2] == IZZ
        np.testing.assert_array_equal(tensor[[0, 0, 1], [1, 2, 2]], 0.0)
    # Base and tip carry no mass (the base is fixed, the tip is a point).
    for name in ("base", "tip"):
        inertial = links[name].find("inertial")
        assert inertial is None or float(inertial.find("mass").get("value")) == 0.0


def test_inertia_tensors_are_physical(robot_xml):
    for link in robot_xml.findall("link"):
        if link.find("inertial") is None:
            continue
        mass, _, tensor = _inertia(link)
        assert mass > 0.0
        np.testing.assert_array_equal(tensor, tensor.T)
        principal = np.linalg.eigvalsh(tensor)
        assert principal[0] > 0.0, f"{link.get('name')}: inertia not positive definite"
        a, b, c = principal
        # Triangle inequalities on the principal moments (any real mass distribution).
        assert a + b >= c
        assert a + c >= b
        assert b + c >= a
        ixx, iyy, izz = np.diag(tensor)
        assert ixx + iyy >= izz
        assert ixx + izz >= iyy
        assert iyy + izz >= ixx


def test_geometry_is_primitive(robot_xml):
    geometries = robot_xml.findall(".//geometry")
    assert geometries, "the arm has visual geometry"
    assert not robot_xml.findall(".//mesh")
    for geometry in geometries:
        shapes = list(geometry)
        assert len(shapes) == 1, ET.tostring(geometry)
        assert shapes[0].tag in PRIMITIVES, ET.tostring(geometry)
        shape = shapes[0]
        sizes = (
            _floats(shape.get("size"))
            if shape.tag == "box"
            else np.array([float(v) for k, v in shape.attrib.items() if k in ("radius", "length")])
        )
        assert sizes.size > 0
        assert np.all(sizes > 0.0)
    for link in ("link1", "link2", "tip"):
        assert _by_name(robot_xml, "link")[link].find("visual") is not None


# ----------------------------------------------------------- Pinocchio's view
def test_pinocchio_model_matches_file(robot_xml, paper_arm):
    model = paper_arm.pin_model
    assert model.nq == model.nv == 2
    assert paper_arm.joint_names == ("joint1", "joint2")
    links = _by_name(robot_xml, "link")
    for joint_id, link in ((1, "link1"), (2, "link2")):
        mass, com, tensor = _inertia(links[link])
        inertia = model.inertias[joint_id]
        # Parsed from the same decimal strings: equal to rounding.
        assert inertia.mass == pytest.approx(mass, abs=1e-15)
        np.testing.assert_allclose(inertia.lever, com, rtol=0, atol=1e-15)
        np.testing.assert_allclose(inertia.inertia, tensor, rtol=0, atol=1e-15)
        assert model.joints[joint_id].shortname() == "JointModelRZ"
    np.testing.assert_allclose(model.jointPlacements[2].translation, [LENGTH, 0, 0], atol=1e-15)
    assert model.existFrame("tip")
    tip = model.frames[model.getFrameId("tip")]
    assert tip.parentJoint == 2
    np.testing.assert_allclose(tip.placement.translation, [LENGTH, 0, 0], atol=1e-15)
    np.testing.assert_allclose(model.lowerPositionLimit, [-100.0, -100.0])
    np.testing.assert_allclose(model.upperPositionLimit, [100.0, 100.0])


def test_gravity_is_the_papers(paper_arm):
    # The URDF has no gravity; the loader sets it. Pinocchio's own default is -z.
    np.testing.assert_array_equal(paper_arm.pin_model.gravity.linear, GRAVITY)
    np.testing.assert_array_equal(paper_arm.pin_model.gravity.angular, [0.0, 0.0, 0.0])
    np.testing.assert_array_equal(paper_arm.gravity, GRAVITY)
    raw = pin.buildModelFromUrdf(str(URDF))
    np.testing.assert_array_equal(raw.gravity.linear, [0.0, 0.0, -9.81])


# -------------------------------------------------------------- the wheel
_CHECK_INSTALLED = textwrap.dedent(
    """
    import sys
    from pathlib import Path

    site = Path(sys.argv[1]).resolve()
    import impedance
    from impedance import RobotModel, resources

    package = Path(impedance.__file__).resolve()
    assert package.is_relative_to(site), f"impedance imported from {package}, not {site}"
    urdf = resources.urdf_dir().resolve()
    assert urdf.is_relative_to(site / "impedance" / "_data"), urdf
    sims = resources.scenario_dir().resolve()
    assert sims.is_dir() and sims.is_relative_to(site / "impedance" / "_data"), sims
    arm = RobotModel.paper_arm()
    terms = arm.terms([0.3, 1.2], [0.0, 0.0])
    assert terms.M.shape == (2, 2), terms
    print("ok", package)
    """
)


@pytest.mark.slow
def test_package_data(tmp_path):
    """A wheel built from the tree carries the URDF and the scenarios, and the
    installed package finds them (not the source checkout)."""
    python = sys.executable
    outdir = tmp_path / "dist"
    # No build isolation when hatchling is importable (offline); otherwise `build`
    # fetches hatchling into an isolated environment (needs network).
    isolation = ["--no-isolation"] if find_spec("hatchling") else []
    build = subprocess.run(
        [python, "-m", "build", "--wheel", *isolation, "--outdir", str(outdir), str(REPO)],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=300,
    )
    assert build.returncode == 0, build.stdout + build.stderr
    (wheel,) = outdir.glob("impedance-*.whl")
    with zipfile.ZipFile(wheel) as archive:
        names = set(archive.namelist())
    assert "impedance/_data/urdf/planar_2link.urdf" in names
    assert any(n.startswith("impedance/_data/sims/") for n in names), sorted(names)

    site = tmp_path / "site"
    install = subprocess.run(
        [
            python,
            "-m",
            "pip",
            "install",
            "--no-deps",
            "--no-index",
            "--target",
            str(site),
            str(wheel),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert install.returncode == 0, install.stdout + install.stderr
    # The .venv has an editable install of the checkout (a .pth file, after
    # site-packages); PYTHONPATH comes first, so the wheel's copy wins. -P: no script
    # directory on sys.path, -s: no user site; cwd away from the checkout.
    check = subprocess.run(
        [python, "-P", "-s", "-c", _CHECK_INSTALLED, str(site)],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env={"PYTHONPATH": str(site), "PATH": "/usr/bin:/bin", "HOME": str(tmp_path)},
        timeout=120,
    )
    assert check.returncode == 0, check.stdout + check.stderr
    assert check.stdout.startswith("ok")
