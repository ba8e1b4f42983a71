"""What a reader sees in every figure: no axis spans round-off, no offset
tick labels, no legend over the data or over a note, and each controller in
its own colour and line style wherever runs are overlaid.

Every Axes of every figure kind (FIGURE_KINDS), of the paper figures and of
the overlays is walked for a few runs: two simulated stiff-wall impacts (the
Panda's pose task on a unilateral table under the classical law, whose joint 2
saturates at the impact: the torque figure's limits and shading; and the
paper's arm), the Panda's press and slide over a sphere (the contact-frame
force and the surface path on a curved surface), a synthetic run whose
signals are constant to round-off, and a smooth synthetic run.
"""

from __future__ import annotations

import dataclasses

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import to_rgba
from matplotlib.ticker import ScalarFormatter

import impedance.plotting.paper as paper
from impedance import plotting, simulate
from impedance.scenario.controllers import controller_kinds
from impedance.scenario.scenario import load_scenario
from tests.support.result_factory import make_arrays, make_result, truncated
from tests.support.shared_runs import shared_run

ABSOLUTE_FLOORS = {"m": 1e-6, "mm": 1e-3, "N": 1e-3, "N m": 1e-3}
"""The smallest span [unit] an axis may show (a micrometre, a millinewton);
1e-6 for any other unit (gains)."""
SATURATING = {"controller.kind": "classical", "simulation.horizon": 0.6}
"""panda_stiff_wall_impact under the classical law: joint 2 saturates at its
87 N m for two samples at the impact (0.44 s)."""
RELATIVE_FLOOR = 1e-6
"""... and at least this fraction of the largest magnitude it shows."""

# Each test walks the figures the module fixture draws for five runs (~11 s):
# left out of make test-fast.
pytestmark = pytest.mark.slow


def constant_run():
    """Every signal constant up to round-off (1e-13 relative wiggles): what a
    run that holds still records."""
    arrays = make_arrays(n_samples=400)
    t = arrays["t"]
    wiggle = 1e-13 * np.sin(50.0 * t)[:, None]
    held = {
        name: arrays[name][:1] * (1.0 + wiggle) if arrays[name].ndim == 2 else arrays[name]
        for name in ("r", "r_d", "r_e", "f", "f_d", "tau", "c_hat")
    }
    held["r"] = np.full_like(arrays["r"], 0.45) + 1e-13 * np.sin(50.0 * t)[:, None]
    held["r_d"] = held["r"] - 2e-13 * np.cos(20.0 * t)[:, None]
    held["f"] = 1e-15 * np.cos(9.0 * t)[:, None] * np.ones(2)  # zero force, round-off
    held["f_d"] = -held["f"]
    gains = {
        name: arrays[name][:1] + 1e-14 * np.sin(30.0 * t)[:, None, None]
        for name in ("A_hat", "B_hat")
    }
    e = np.full_like(arrays["e"], 1e-15)
    return make_result(n_samples=400, **held, **gains, e=e, e_m=e.copy())


@pytest.fixture(scope="module")
def runs(sphere_run):
    panda = shared_run("panda_stiff_wall_impact", SATURATING)  # test_baselines_hold.py's too
    arm = simulate(load_scenario("stiff_wall_impact"))
    return {
        "panda stiff wall": panda,
        "arm stiff wall": arm,
        "panda sphere": sphere_run,
        "constant": constant_run(),
        "smooth": make_result(n_samples=300),
    }


PAPER_WALK = ("arm stiff wall",)
"""The runs whose paper figures are walked too: they are the figure kinds' own
functions with the paper's titles, so one run checks what they add (a third of
the walk's drawing, 30 figures, when every run's were drawn)."""


def all_figures(run, tmp_path, monkeypatch, with_paper=False):
    """Every figure kind that applies and the overlays of ``run``, and its paper
    figures ``with_paper``."""
    figures = {kind: plotting.FIGURE_KINDS[kind](run) for kind in plotting.applicable_kinds(run)}
    if with_paper:
        saved = []
        monkeypatch.setattr(paper, "save_figure", lambda fig, *a, **k: saved.append(fig) or [])
        plotting.paper_figures(run, tmp_path)
        figures.update({f"paper {i}": fig for i, fig in enumerate(saved)})
    normal = run.environment.get("normal") if run.task_dim == 2 else None
    overlays = plotting.overlay_figures({"adaptive": run, "classical": run}, normal)
    figures.update({f"overlay {kind}": fig for kind, fig in overlays.items()})
    for fig in figures.values():
        lay_out(fig)
    return figures


def lay_out(fig):
    """Draw ``fig`` on an Agg canvas without rasterising it: the same draw (the
    ticks, the text extents, the legends' places: every number the checks here
    read, measured equal to a full draw's) with the renderer's pixel operations
    left out, a third of the walk's time. The pixels are written and checked
    where the figures are saved (tests/test_cli.py, test_paper_figures.py)."""
    FigureCanvasAgg(fig)
    fig.draw_without_rendering()


@pytest.fixture(scope="module")
def drawn(runs, tmp_path_factory):
    monkeypatch = pytest.MonkeyPatch()
    try:
        return {
            name: all_figures(
                run, tmp_path_factory.mktemp("paper"), monkeypatch, name in PAPER_WALK
            )
            for name, run in runs.items()
        }
    finally:
        monkeypatch.undo()


def every_axes(drawn):
    for run, figures in drawn.items():
        for kind, fig in figures.items():
            for ax in fig.axes:
                yield f"{run}: {kind}: {ax.get_ylabel() or ax.get_xlabel()}", fig, ax


def axes_of(ax):
    return [ax.xaxis, ax.yaxis] + ([ax.zaxis] if ax.name == "3d" else [])


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_no_axis_spans_less_than_its_floor(drawn):
    """A linear axis over a signal constant to round-off (the constant run;
    the wall's x before the impact) spans at least a micrometre, a millinewton,
    1e-6 of a gain: never 1e-13."""
    checked = 0
    for where, _, ax in every_axes(drawn):
        for axis in axes_of(ax):
            if axis.get_scale() != "linear":
                continue
            low, high = sorted(axis.get_view_interval())
            unit = plotting.span.unit_of(axis.get_label_text())
            floor = max(ABSOLUTE_FLOORS.get(unit, 1e-6), RELATIVE_FLOOR * max(abs(low), abs(high)))
            assert high - low >= floor * (1 - 1e-9), (where, axis.axis_name, low, high, floor)
            checked += 1
    assert checked > 200


def test_flat_signals_are_centred_and_say_so(drawn):
    fig = drawn["constant"]["position"]
    for ax in fig.axes:
        low, high = ax.get_ylim()
        line = ax.get_lines()[0]
        assert np.mean(line.get_ydata()) == pytest.approx(0.5 * (low + high), abs=1e-9)
        assert any(text.get_text().startswith("flat: varies by less than") for text in ax.texts)
    # the zero force: a span of the millinewton floor around zero
    low, high = drawn["constant"]["force"].axes[0].get_ylim()
    assert (low, high) == pytest.approx((-1e-3, 1e-3))


def test_no_offset_notation(drawn):
    """Tick labels are the values themselves: no ``1e-10+4.5e-1`` offset."""
    for where, _, ax in every_axes(drawn):
        for axis in axes_of(ax):
            formatter = axis.get_major_formatter()
            if isinstance(formatter, ScalarFormatter):
                assert not formatter.get_useOffset(), where
                assert "+" not in axis.get_offset_text().get_text(), where
            for label in axis.get_ticklabels():
                assert "$" not in label.get_text() or ax.name == "3d", where  # plain text


def inside_figure(box, fig, slack=1.0):
    """True when display box ``box`` lies in ``fig`` (to ``slack`` pixels)."""
    return bool(
        box.x0 >= -slack
        and box.y0 >= -slack
        and box.x1 <= fig.bbox.x1 + slack
        and box.y1 <= fig.bbox.y1 + slack
    )


def title_of(fig):
    """The figure's title (suptitle) artist."""
    (title,) = [text for text in fig.texts if text.get_text() == fig.get_suptitle()]
    return title


def _extent(artist, fig):
    return artist.get_window_extent(fig.canvas.get_renderer())


def test_legends_sit_outside_the_data_or_are_short(drawn):
    """Every legend lies outside every data axes of its figure (or has at most
    four entries), inside the figure, and no note of an axes lies under one."""
    legends = 0
    for where, fig, ax in every_axes(drawn):
        legend = ax.get_legend()
        if legend is None:
            continue
        legends += 1
        box = _extent(legend, fig)
        if len(legend.get_texts()) > 4:
            for other in fig.axes:
                assert not box.overlaps(_extent(other, fig)), where
        assert inside_figure(box, fig), where
        for other in fig.axes:
            for text in other.texts:
                assert not box.overlaps(_extent(text, fig)), (where, text.get_text())
    assert legends > 30
    # every legend of the package's figures is outside the data, however short
    for where, fig, ax in every_axes(drawn):
        if ax.get_legend() is not None:
            box = _extent(ax.get_legend(), fig)
            assert not any(box.overlaps(_extent(a, fig)) for a in fig.axes), where


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_nothing_is_cut_at_the_figure_edge(drawn):
    """The fixed layout leaves room for the tick labels, axis labels and the
    title (a long one, of a paper figure of an incomplete run, is set smaller)."""
    for where, fig, ax in every_axes(drawn):
        box = ax.get_tightbbox(fig.canvas.get_renderer())
        assert inside_figure(box, fig), where
        assert inside_figure(_extent(title_of(fig), fig), fig), where
    long = truncated(make_result(n_samples=30), 20)
    long = dataclasses.replace(long, scenario={**long.scenario, "name": "a_rather_long_name" * 3})
    fig = plotting.torque_figure(long, title=f"Joint torques (cf. paper Fig. 4): {long.name}")
    FigureCanvasAgg(fig).draw()
    assert inside_figure(_extent(title_of(fig), fig), fig)


def run_line_styles(figures, names):
    """(colour, line style) of each named run's line, per axes of every figure."""
    found = []
    for fig in figures.values():
        for ax in fig.axes:
            lines = {line.get_label(): line for line in ax.get_lines()}
            found.append(
                {n: (to_rgba(lines[n].get_color()), lines[n].get_linestyle()) for n in names}
            )
    return found


def test_overlays_draw_each_controller_in_its_own_colour_and_line_style():
    """The registered controllers and two other runs: every run its own
    (colour, line style) pair, and a controller the same pair in every figure,
    whichever others are overlaid with it and in whatever order."""
    names = [*controller_kinds(), "tuned", "other"]
    res = make_result(n_samples=30)
    everything = plotting.overlay_figures(dict.fromkeys(names, res), np.array([0.0, 1.0]))
    styles = run_line_styles(everything, names)
    for per_axes in styles:
        assert len(set(per_axes.values())) == len(names), per_axes
        assert per_axes == styles[0]
    assert {style for _, style in styles[0].items()} >= {
        (to_rgba("C0"), "-"),
        (to_rgba("C1"), "--"),
        (to_rgba("C2"), "-."),
    }
    reordered = list(reversed(controller_kinds()))
    some = plotting.overlay_figures(dict.fromkeys(reordered, res))
    for per_axes in run_line_styles(some, reordered):
        assert per_axes == {n: styles[0][n] for n in reordered}
    # runs named otherwise take the styles no controller of the overlay uses
    plain = run_line_styles(plotting.overlay_figures({"a": res, "b": res}), ["a", "b"])[0]
    assert plain["a"] == styles[0]["adaptive"]
    assert len(set(plain.values())) == 2


def test_the_contact_figures_are_among_those_walked(drawn):
    """The surface path and the force in the contact frame (on the plane and on
    the sphere) are in the figures the checks above walk."""
    for run in ("panda stiff wall", "panda sphere"):
        assert "surface_path" in drawn[run]
        force = drawn[run]["force"]
        assert [ax.get_ylabel() for ax in force.axes] == [
            "normal $f_n$ [N]",
            "tangential $|f_t|$ [N]",
        ]
        overlay = drawn[run]["overlay force"]
        assert "surface's frame" in overlay.get_suptitle()


def test_every_linear_axis_labels_at_least_three_ticks(drawn):
    """A compact torque axis over -190 ... 150 N m labels -100, 0 and 100, not
    only -200 and 0 (plotting.layout.MIN_TICKS): a reader can read a value
    off every axis."""
    for where, _, ax in every_axes(drawn):
        if ax.name == "3d":
            continue
        for axis in (ax.xaxis, ax.yaxis):
            if axis.get_scale() != "linear" or not axis.get_visible():
                continue
            low, high = sorted(axis.get_view_interval())
            shown = [v for v in axis.get_majorticklocs() if low - 1e-12 <= v <= high + 1e-12]
            assert len(shown) >= 3, (where, axis.axis_name, shown)


def levels(ax):
    """The values of the dashed horizontal lines across ``ax`` (axhline)."""
    return sorted(
        float(line.get_ydata()[0])
        for line in ax.lines
        if line.get_linestyle() == "--" and list(line.get_xdata()) == [0, 1]
    )


def test_the_saturated_torque_figure_shows_limits_shading_and_says_so(drawn, runs):
    """Joint 2 of the classical impact saturates for two samples (0.3 % of a
    0.6 s run): its axes draws ±87 N m dashed, shades the saturation at least
    1 % of the run wide (a visible band, not a 1-pixel sliver) and notes both
    above the axes; a joint that reaches no half of its limit draws neither."""
    run = runs["panda stiff wall"]
    assert run.stats["saturation"]["fraction"][1] > 0.0
    for fig in (drawn["panda stiff wall"]["torque"], drawn["panda stiff wall"]["overlay torque"]):
        second = fig.axes[1]
        assert levels(second) == [-87.0, 87.0]
        assert "±87 N m effort limit" in second.get_title(loc="right")
        first = fig.axes[0]
        assert first.get_title(loc="right") == ""
        assert levels(first) == []
    torque = drawn["panda stiff wall"]["torque"]
    second = torque.axes[1]
    (shade,) = second.patches  # one stretch of two samples
    assert shade.get_x() == run.t[np.argmax(run.diagnostics["saturated"][:, 1] > 0)]
    assert shade.get_width() >= 0.01 * (run.t[-1] - run.t[0]) * (1 - 1e-9)
    note = second.get_title(loc="right")
    assert "shaded: saturated" in note
    assert "from t = 0.44 s" in note
    assert "x the limit" in note
    assert not torque.axes[0].patches
