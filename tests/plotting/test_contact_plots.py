"""Contact phases in the figures (impedance.plotting.contact): the shaded
contact intervals of the position and force figures, and the figure of the
normal force against the penetration."""

from __future__ import annotations

import dataclasses

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.patches import Polygon, Rectangle

from impedance import plotting
from impedance.errors import InvalidInputError
from impedance.plotting.contact import (
    NO_CONTACT,
    contact_figure,
    has_contact,
    never_touched,
    shade_contacts,
)
from tests.support.result_factory import make_result

SPANS = np.array([[1.0, 1.5], [2.0, 6.0]])


@pytest.fixture
def contact_run():
    """A synthetic run on a floor y = 0.3 (normal +y): pushed 1 N per mm."""
    base = make_result(n_samples=200)
    t = base.t
    inside = np.zeros(len(t), dtype=bool)
    for start, end in SPANS:
        inside |= (t >= start) & (t <= end)
    r = base.r.copy()
    r[:, 1] = np.where(inside, 0.3 - 1e-3 * (1 + np.sin(t)), 0.35)
    r_e = np.tile([0.0, 0.3], (len(t), 1))
    f = np.column_stack([np.zeros_like(t), 1e3 * np.maximum(0.3 - r[:, 1], 0.0)])
    return dataclasses.replace(
        base,
        r=r,
        r_e=r_e,
        f=f,
        environment={
            "kind": "plane",
            "normal": [0.0, 1.0],
            "law": {"kind": "kelvin_voigt", "stiffness": 1000.0, "damping": 0.0},
        },
        contact_state=inside,
        contact_intervals=SPANS,
    )


def _spans(ax):
    """The (start, end) of every shaded interval of ``ax``."""
    out = []
    for patch in ax.patches:
        if isinstance(patch, Polygon | Rectangle):
            xs = patch.get_xy()[:, 0] if isinstance(patch, Polygon) else None
            if xs is None:
                x0 = patch.get_x()
                xs = np.array([x0, x0 + patch.get_width()])
            out.append((float(xs.min()), float(xs.max())))
    return sorted(out)


@pytest.mark.parametrize("kind", ["position", "force"])
def test_position_and_force_figures_shade_the_contact_intervals(contact_run, kind):
    fig = plotting.FIGURE_KINDS[kind](contact_run)
    for ax in fig.axes:
        assert _spans(ax) == [tuple(span) for span in SPANS.tolist()]
        labels = ax.get_legend_handles_labels()[1]
        assert labels.count("in contact") == 1


@pytest.mark.parametrize("kind", ["position", "force"])
def test_no_shading_without_contact(kind):
    fig = plotting.FIGURE_KINDS[kind](make_result(n_samples=50))
    for ax in fig.axes:
        assert _spans(ax) == []


def test_shade_contacts_ignores_runs_without_intervals():
    fig, ax = plt.subplots()
    shade_contacts(object(), [ax])  # any run-like object without the attribute
    assert len(ax.patches) == 0
    plt.close(fig)


def test_normal_force_against_penetration(contact_run):
    fig = contact_figure(contact_run)
    (ax,) = fig.axes
    run_line, law_line = ax.get_lines()
    depth = np.maximum(0.3 - contact_run.r[:, 1], 0.0)
    np.testing.assert_allclose(run_line.get_xdata(), 1e3 * depth)
    np.testing.assert_allclose(run_line.get_ydata(), contact_run.f[:, 1])
    # the law's elastic part K_e δ (1000 N/m, δ in mm on the axis) over the same range, dashed
    np.testing.assert_allclose(law_line.get_ydata(), 1000.0 * law_line.get_xdata() / 1e3)
    assert law_line.get_xdata().max() == pytest.approx(1e3 * depth.max())
    assert law_line.get_linestyle() == "--"
    assert "penetration" in ax.get_xlabel()
    assert "[mm]" in ax.get_xlabel()
    assert "[N]" in ax.get_ylabel()


def test_the_contact_figure_applies_to_contact_runs_only(contact_run):
    assert has_contact(contact_run)
    assert "contact" in plotting.applicable_kinds(contact_run)
    assert "contact" in contact_run.plot("all")
    plain = make_result(n_samples=50)
    assert not has_contact(plain)
    assert "contact" not in plotting.applicable_kinds(plain)
    with pytest.raises(InvalidInputError, match="no unilateral contact"):
        contact_figure(plain)


@pytest.fixture
def untouched_run(contact_run):
    """The plane run held 5 cm off the floor: intervals recorded, none of them."""
    t = contact_run.t
    r = contact_run.r.copy()
    r[:, 1] = 0.35
    return dataclasses.replace(
        contact_run,
        r=r,
        f=np.zeros_like(contact_run.f),
        contact_state=np.zeros(len(t), dtype=bool),
        contact_intervals=np.zeros((0, 2)),
    )


def _notes(fig):
    return [text.get_text() for ax in fig.axes for text in ax.texts]


def test_a_run_that_never_touched_says_so(untouched_run, contact_run):
    """Its force (zero) and force-penetration figures would be empty or flat
    for no visible reason: each axes carries the note, within the axes; a run
    that touched carries none, nor does a run without a surface."""
    assert never_touched(untouched_run)
    assert not never_touched(contact_run)
    assert not never_touched(make_result(n_samples=20))
    for kind in ("force", "contact"):
        fig = plotting.FIGURE_KINDS[kind](untouched_run)
        assert _notes(fig) == [NO_CONTACT] * len(fig.axes)
        for ax in fig.axes:
            (note,) = ax.texts
            x, y = note.get_position()
            assert 0.0 < x < 1.0
            assert 0.5 < y < 1.0  # above the zero force, inside
        assert NO_CONTACT not in _notes(plotting.FIGURE_KINDS[kind](contact_run))


def test_overlays_of_runs_that_never_touched_keep_no_room_for_strips(untouched_run):
    """No contact strip to draw: the y range is the data's, as for runs
    without a surface (no empty band along the top of every axes)."""
    from impedance.plotting.overlay import overlay_figures

    free = dataclasses.replace(untouched_run, contact_state=None, contact_intervals=None)
    never = overlay_figures({"a": untouched_run, "b": untouched_run})["position"]
    plain = overlay_figures({"a": free, "b": free})["position"]
    for ax, other in zip(never.axes, plain.axes, strict=True):
        assert not ax.patches
        assert ax.get_ylim() == other.get_ylim()
    force = overlay_figures({"a": untouched_run, "b": untouched_run})["force"]
    assert _notes(force) == [NO_CONTACT] * len(force.axes)
    assert NO_CONTACT not in _notes(overlay_figures({"a": free, "b": free})["force"])
