"""The HTML player's meshes (impedance.viewer._meshes and friends): small, each
embedded once, cached, and a missing mesh file a clear error.

The Panda's and the UR5's players were 15.8 MB and 10.4 MB (COLLADA text,
base64) before the meshes were simplified and made binary; the bound here is
3 MB. The paper's arm has no mesh files (URDF primitives): it is drawn as
before, with no mesh buffer. A robot whose mesh *file* is missing is an error
that names the file, and nothing is written.
"""

from __future__ import annotations

import dataclasses
import shutil
import struct
from pathlib import Path

import numpy as np
import pytest

import impedance.viewer as viewer
from impedance import RobotModel
from impedance.errors import ImpedanceError, ModelLoadError
from impedance.resources import urdf_dir
from impedance.viewer import _mesh_cache, _meshes
from impedance.viewer import _scene as scene_module
from impedance.viewer._mesh_simplify import CELL, quantise, simplify
from impedance.viewer._primitives import hex_color

MAX_PLAYER_BYTES = 3_000_000
"""The largest player of a real arm's short run [bytes]."""
PAPER_PLAYER_BYTES = 942_663
"""The paper's 1 s player before this change [bytes]: it must not grow."""
BASE_GREY = (0.35, 0.35, 0.38)
"""planar_2link.urdf's base material."""


def _mesh_files(run) -> dict[str, str]:
    """Each visual geometry's mesh file (an empty name for a primitive)."""
    robot = RobotModel.from_spec(run.robot)
    geometry = scene_module.visual_geometry(run.robot, robot.pin_model)
    return {g.name: g.meshPath for g in geometry.geometryObjects}


def _node(path: str) -> str:
    return path.rsplit("/", 1)[-1]


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
@pytest.mark.parametrize("arm", ["panda_run", "ur5_run"])
def test_the_player_is_small_and_embeds_each_mesh_once(arm, request):
    run = request.getfixturevalue(arm)
    if arm == "ur5_run":  # the UR5's player as made_cache built it (meshes made afresh)
        stats = request.getfixturevalue("made_cache")[2]
    else:
        stats = viewer.player_stats(viewer.build_scene(run).html())
    assert stats.n_bytes <= MAX_PLAYER_BYTES, f"{run.name}: {stats.n_bytes} bytes"
    files = _mesh_files(run)
    # one buffer per distinct mesh file, and every geometry drawn by a buffer or a share
    assert len(stats.meshes) == len(set(files.values()))
    assert len(stats.meshes) + len(stats.shared) == len(files)
    drawn = {_node(m.path) for m in stats.meshes}
    assert len(drawn) == len(stats.meshes)
    for node, source in stats.shared:
        assert _node(source) in drawn
        assert files[_node(node)] == files[_node(source)]
    if arm == "panda_run":  # its two fingers are one file, finger.dae
        assert [(_node(a), _node(b)) for a, b in stats.shared] == [
            ("panda_rightfinger_0", "panda_leftfinger_0")
        ]
    assert stats.mesh_bytes < 0.6 * stats.n_bytes


def test_the_paper_player_draws_primitives_and_is_not_larger(run):
    stats = viewer.player_size(run)
    assert stats.meshes == []
    assert stats.shared == []
    assert stats.n_bytes <= PAPER_PLAYER_BYTES


# ------------------------------------------------------------------- cache
def _counting(monkeypatch) -> list[Path]:
    """Count the meshes made (read, simplified, quantised) rather than loaded."""
    made: list[Path] = []
    make = _meshes.make_compact

    def counting(geometry, path, cell):
        made.append(path)
        return make(geometry, path, cell)

    monkeypatch.setattr(_meshes, "make_compact", counting)
    return made


def _signature(run) -> list[tuple]:
    return _signature_of(viewer.player_stats(viewer.build_scene(run).html()))


def _signature_of(stats) -> list[tuple]:
    return [
        (m.path, m.n_vertices, m.n_triangles, m.vertices.tobytes(), tuple(m.colours))
        for m in stats.meshes
    ] + stats.shared


@pytest.fixture(scope="module")
def made_cache(ur5_run, tmp_path_factory) -> tuple[Path, list[tuple], viewer.PlayerStats]:
    """The UR5 player's meshes made once into an empty cache folder, the
    player's signature (each test starts from a copy of that folder) and its
    stats (the player the size test checks)."""
    folder = tmp_path_factory.mktemp("made") / "cache"
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("IMPEDANCE_CACHE_DIR", str(folder))
        made = _counting(patch)
        stats = viewer.player_stats(viewer.build_scene(ur5_run).html())
        assert len(made) == 7  # the UR5's seven mesh files
        assert len(list(_mesh_cache.cache_dir().glob("*.npz"))) == 7
    return folder, _signature_of(stats), stats


@pytest.fixture
def fresh(made_cache, tmp_path, monkeypatch):
    """A copy of ``made_cache``'s folder as this test's cache, the signature,
    and the list of meshes made (rather than loaded) from now on."""
    folder, reference, _ = made_cache
    shutil.copytree(folder, tmp_path / "cache")
    monkeypatch.setenv("IMPEDANCE_CACHE_DIR", str(tmp_path / "cache"))
    return reference, _counting(monkeypatch)


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_a_second_build_reuses_the_cache(ur5_run, fresh):
    reference, made = fresh
    assert _signature(ur5_run) == reference
    assert made == []  # nothing simplified again


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_a_corrupted_cache_is_made_again(ur5_run, fresh):
    reference, made = fresh
    entries = sorted(_mesh_cache.cache_dir().glob("*.npz"))
    entries[0].write_bytes(b"not a zip file")
    entries[1].write_bytes(entries[1].read_bytes()[:100])  # truncated
    with np.load(entries[2]) as data:  # a valid file whose indices run past its vertices
        arrays = dict(data)
    arrays["triangles"] = arrays["triangles"] + len(arrays["positions"])
    np.savez(entries[2], **arrays)
    assert _signature(ur5_run) == reference
    assert len(made) == 3
    assert all(_mesh_cache.load(e.stem) is not None for e in entries)  # written anew


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_an_unwritable_cache_still_draws(ur5_run, fresh, tmp_path, monkeypatch):
    reference, made = fresh
    blocker = tmp_path / "a_file"
    blocker.write_text("the cache folder cannot be made under a file")
    monkeypatch.setenv("IMPEDANCE_CACHE_DIR", str(blocker))
    assert _signature(ur5_run) == reference
    robot = RobotModel.from_spec(ur5_run.robot)
    first = scene_module.visual_geometry(ur5_run.robot, robot.pin_model).geometryObjects[0]
    assert len(_meshes.compact_mesh(first).positions) > 0
    assert len(made) == 7 + 1  # asked again, made again: made every time, written never
    assert not (blocker.parent / "a_file" / "meshes").exists()


def test_the_cache_folder_follows_the_environment(monkeypatch, tmp_path):
    monkeypatch.delenv("IMPEDANCE_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert _mesh_cache.cache_dir() == tmp_path / "impedance" / "meshes"
    monkeypatch.delenv("XDG_CACHE_HOME")
    assert _mesh_cache.cache_dir() == Path.home() / ".cache" / "impedance" / "meshes"
    key = _mesh_cache.cache_key(b"mesh", "cell=0.0015")
    assert key != _mesh_cache.cache_key(b"mesh", "cell=0.002")
    assert key != _mesh_cache.cache_key(b"mesh!", "cell=0.0015")


# -------------------------------------------------------------- simplify
def test_clustering_merges_within_a_cell_and_keeps_the_shape():
    """A finely split square: clustering on a coarse grid keeps its outline and
    its two materials, and drops the triangles that collapse."""
    n = 41
    x, y = np.meshgrid(np.linspace(0.0, 0.1, n), np.linspace(0.0, 0.1, n))
    vertices = np.column_stack([x.ravel(), y.ravel(), np.zeros(n * n)])
    corner = np.arange(n * n).reshape(n, n)[:-1, :-1].ravel()  # each small square's corner
    quads = np.column_stack([corner, corner + 1, corner + n + 1, corner + n])
    triangles = np.vstack([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
    material = (triangles.mean(axis=1) % n < n / 2).astype(int)
    v, t, m = simplify(vertices, triangles, material, cell=0.01)
    assert len(v) <= 11 * 11 + 11
    assert len(t) < len(triangles) / 4
    np.testing.assert_allclose(v.min(axis=0), [0, 0, 0], atol=0.01)
    np.testing.assert_allclose(v.max(axis=0), [0.1, 0.1, 0], atol=0.01)
    assert np.all(t < len(v))
    assert set(m) == {0, 1}
    area = 0.5 * np.linalg.norm(np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]]), axis=1)
    assert np.all(area > 0)  # no degenerate triangle left
    assert area.sum() == pytest.approx(0.01, rel=0.25)  # the square's area, about
    same, _, _ = simplify(vertices, triangles, material, cell=0.0)
    np.testing.assert_array_equal(same, vertices)  # no grid: nothing merged
    mesh = quantise(v, t, m, np.array([[1, 0, 0, 1], [0, 0, 1, 1.0]]))
    np.testing.assert_allclose(mesh.vertices, v, atol=mesh.step)
    assert mesh.step < 2e-6  # 0.05 m / 32767
    np.testing.assert_array_equal(np.sort(mesh.material), np.sort(m))


# ------------------------------------------------------------ bad input
def _stl_box(path: Path, half: tuple[float, float, float]) -> None:
    """A binary STL of a box of half-sides ``half`` [m] (12 triangles)."""
    v = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * half
    faces = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1),
             (2, 3, 7), (2, 7, 6), (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3)]  # fmt: skip
    with path.open("wb") as fh:
        fh.write(b"\0" * 80 + struct.pack("<I", len(faces)))
        for face in faces:
            fh.write(struct.pack("<3f", 0, 0, 0))
            for i in face:
                fh.write(struct.pack("<3f", *v[i]))
            fh.write(b"\0\0")


@pytest.fixture
def stl_run(run, tmp_path):
    """The paper run on a copy of its URDF whose base box is the mesh file base.stl."""
    folder = tmp_path / "robot"
    folder.mkdir()
    text = (urdf_dir() / "planar_2link.urdf").read_text()
    box = '<geometry><box size="0.06 0.06 0.02"/></geometry>'
    assert box in text
    (folder / "arm.urdf").write_text(
        text.replace(box, '<geometry><mesh filename="base.stl"/></geometry>', 1)
    )
    _stl_box(folder / "base.stl", (0.03, 0.03, 0.01))
    spec = dataclasses.replace(run.robot, name=str(folder / "arm.urdf"))
    return dataclasses.replace(run, robot=spec)


def test_an_stl_mesh_is_drawn_binary_in_its_urdf_colour(stl_run):
    stats = viewer.player_size(stl_run)
    (mesh,) = stats.meshes
    assert _node(mesh.path) == "base_0"
    assert (mesh.n_vertices, mesh.n_triangles) == (8, 12)
    np.testing.assert_allclose(mesh.vertices.min(axis=0), [-0.03, -0.03, -0.01], atol=1e-6)
    np.testing.assert_allclose(mesh.vertices.max(axis=0), [0.03, 0.03, 0.01], atol=1e-6)
    assert mesh.colours == [hex_color(BASE_GREY)]


def _nothing_written(folder: Path) -> bool:
    return not folder.exists() or list(folder.iterdir()) == []


def test_a_missing_mesh_file_is_an_error_naming_it(stl_run, tmp_path):
    (Path(stl_run.robot.name).parent / "base.stl").unlink()
    out = tmp_path / "out"
    with pytest.raises(ModelLoadError, match=r"base\.stl") as error:
        viewer.write_html(stl_run, out / "playback.html")
    assert "cannot draw 'paper'" in str(error.value)
    assert _nothing_written(out)


def test_a_mesh_file_gone_after_loading_is_an_error_naming_it(stl_run, tmp_path, monkeypatch):
    """The file disappears between Pinocchio's load and the drawing (the cache is
    empty, so the viewer reads it): an error naming the geometry and the file."""
    monkeypatch.setenv("IMPEDANCE_CACHE_DIR", str(tmp_path / "empty_cache"))
    mesh = Path(stl_run.robot.name).parent / "base.stl"
    load = scene_module.visual_geometry

    def load_then_delete(spec, model):
        geometry = load(spec, model)
        mesh.unlink()
        return geometry

    monkeypatch.setattr(scene_module, "visual_geometry", load_then_delete)
    out = tmp_path / "out"
    with pytest.raises(ImpedanceError, match=r"'base_0'.*base\.stl"):
        viewer.write_html(stl_run, out / "playback.html")
    assert _nothing_written(out)


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_an_unreadable_collada_file_falls_back_to_pinocchios_triangles(ur5_run, tmp_path):
    """A .dae the reader cannot parse but Pinocchio loaded: drawn from Pinocchio's
    triangles in the geometry's own colour, at the same place."""
    robot = RobotModel.from_spec(ur5_run.robot)
    geometry = scene_module.visual_geometry(ur5_run.robot, robot.pin_model)
    base = geometry.geometryObjects[geometry.getGeometryId("base_link_0")]
    broken = tmp_path / "base.dae"
    shutil.copy(base.meshPath, broken)
    broken.write_text(broken.read_text().replace("<library_visual_scenes>", "<broken>", 1))
    good = _meshes.make_compact(base, Path(base.meshPath), CELL)
    fallback = _meshes.make_compact(base, broken, CELL)
    assert np.isnan(fallback.colours).all()  # no colour of its own: the geometry's
    assert not np.isnan(good.colours).any()
    vertices, triangles = _meshes._pinocchio_triangles(base)
    used = vertices[np.unique(triangles)]  # (Pinocchio's triangles leave some vertices out)
    np.testing.assert_allclose(fallback.vertices.min(axis=0), used.min(axis=0), atol=CELL)
    np.testing.assert_allclose(fallback.vertices.max(axis=0), used.max(axis=0), atol=CELL)
    assert len(fallback.triangles) <= base.geometry.num_tris
