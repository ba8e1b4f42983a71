"""The player on a unilateral surface (impedance.viewer): the wall turns
CONTACT_COLOR in every frame that overlaps a contact interval, and keeps its
grey otherwise; runs without contact phases animate no colour."""

from __future__ import annotations

import numpy as np
import pytest

import impedance.viewer as viewer
from impedance import load_scenario, simulate
from impedance.viewer._animation import CONTACT_COLOR, frames_in_contact
from impedance.viewer._compact import TRACK_DTYPE, track_arrays
from impedance.viewer._nodes import WALL_GREY

F32 = 4.0 * float(np.finfo(TRACK_DTYPE).eps)
"""The animation's tracks are stored as float32 (what three.js keeps): a value of
size <= 1 read back, or a rotation made from a stored quaternion, is within a
few of its roundings (4 eps32 = 4.8e-7)."""


WALL = "/meshcat/wall/<object>"


@pytest.fixture(scope="module")
def press():
    """The approach-press-slide scenario over 2 s (touch at 1.25 s)."""
    return simulate(
        load_scenario("approach_press_slide").with_overrides({"simulation.horizon": 2.0})
    )


def _colour_track(scene):
    command = scene.window.decoded("/")["animation"]
    for entry in command["animations"]:
        if entry["path"] == WALL:
            (track,) = entry["clip"]["tracks"]
            assert track["name"] == ".material.color"
            assert track["type"] == "color"
            return track_arrays(track, every_frame=True)
    return None


def test_frames_in_contact_overlap_their_slot():
    times = np.arange(0.0, 1.0, 0.1)
    spans = np.array([[0.32, 0.33], [0.6, 0.8]])  # a 10 ms bounce and a longer contact
    inside = frames_in_contact(times, spans, fps=10.0)  # slots of +-50 ms
    np.testing.assert_array_equal(np.flatnonzero(inside), [3, 6, 7, 8])
    assert not frames_in_contact(times, np.zeros((0, 2)), 10.0).any()


def test_the_wall_is_coloured_while_in_contact(press):
    scene = viewer.build_scene(press, fps=20.0)
    frames, colours = _colour_track(scene)
    np.testing.assert_array_equal(frames, np.arange(scene.n_frames))
    start, end = press.contact_intervals[0]
    expected = frames_in_contact(scene.frame_times, press.contact_intervals, 20.0)
    assert expected.any()
    assert not expected.all()
    np.testing.assert_allclose(colours[expected], np.tile(CONTACT_COLOR, (expected.sum(), 1)))
    np.testing.assert_allclose(colours[~expected], np.tile(WALL_GREY, ((~expected).sum(), 1)))
    # the frames before the touch are grey, the last ones (pressing) coloured
    assert scene.frame_times[~expected].max() < start + 0.5 / 20.0
    assert end == pytest.approx(press.t[-1])


def test_the_wall_lies_along_the_plane(press):
    """The table's normal is +y: the wall is drawn along x (screen right)."""
    scene = viewer.build_scene(press, fps=5.0)
    command = scene.window.decoded("/")["animation"]
    (wall,) = [e for e in command["animations"] if e["path"] == "/meshcat/wall"]
    _, values = track_arrays({t["name"]: t for t in wall["clip"]["tracks"]}[".quaternion"])
    x, y, z, w = values[0]
    along = np.array([1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w)])
    np.testing.assert_allclose(np.abs(along), [1.0, 0.0, 0.0], atol=F32)  # the box's long side


def test_no_colour_track_without_contact_phases(scene):
    """The paper run (the bilateral spring): the wall keeps its colour."""
    assert _colour_track(scene) is None
