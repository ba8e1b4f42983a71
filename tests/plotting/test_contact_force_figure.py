"""The contact force in the surface's frame (impedance.plotting.contact,
contact_force_figure), its target per controller, the compare overlays'
contact strips and force panels, and the contact metrics' f_n errors."""

from __future__ import annotations

import dataclasses

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
from matplotlib.colors import to_rgba

from impedance import plotting
from impedance.errors import InvalidInputError
from impedance.plotting.contact import contact_force_figure, regulates_force
from impedance.plotting.overlay import CONTACT_STRIP
from impedance.plotting.style import run_styles
from impedance.results import contact_metrics
from impedance.results.tables import metrics_table
from tests.support.result_factory import make_result
from tests.support.shared_runs import shared_run

CONTROLLERS = ("adaptive", "classical", "force-tracking")

# three 4 s Panda runs on the table (touch at ~1.4 s, press, the first second of the slide)
pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def runs():
    return {  # the adaptive run is test_surface_path.py's too
        kind: shared_run(
            "panda_approach_press_slide", {"simulation.horizon": 4.0, "controller.kind": kind}
        )
        for kind in CONTROLLERS
    }


def lines_by_label(ax):
    return {line.get_label(): line for line in ax.get_lines()}


def check_line(line, t, values):
    """The drawn (decimated) points are samples of ``values(t)``: the same numbers."""
    x, y = line.get_xdata(), line.get_ydata()
    k = np.searchsorted(t, x)
    np.testing.assert_array_equal(t[k], x)
    np.testing.assert_array_equal(y, values[k])


@pytest.mark.parametrize("kind", CONTROLLERS)
def test_the_force_figure_of_a_unilateral_run_plots_f_n_and_f_t(runs, kind):
    run = runs[kind]
    frame = run.contact_frame()
    fig = plotting.force_figure(run)
    normal, tangential = fig.axes
    assert "f_n" in normal.get_ylabel()
    assert "[N]" in normal.get_ylabel()
    assert "f_t" in tangential.get_ylabel()
    check_line(lines_by_label(normal)["$f_n$ (run)"], run.t, frame.f_n)
    check_line(lines_by_label(tangential)["$|f_t|$ (run)"], run.t, frame.f_t_norm)
    assert frame.f_t_norm.max() > 1.0  # friction on the slide: not a zero line
    assert "surface's frame" in fig.get_suptitle()


def test_the_desired_force_is_drawn_for_the_baselines_only(runs):
    classical, tracking, adaptive = (runs[k] for k in ("classical", "force-tracking", "adaptive"))
    n = np.array([0.0, 0.0, 1.0])
    # classical impedance: f_d = 10 N along n throughout, no tangential part
    normal, tangential = plotting.force_figure(classical).axes
    check_line(lines_by_label(normal)["desired $n^T f_d$"], classical.t, classical.f_d @ n)
    check_line(lines_by_label(tangential)["desired $|f_{d,t}|$"], classical.t, 0.0 * classical.t)
    # force tracking: f_d only where the law applies it, in contact (|f| > 0 N)
    fig = plotting.force_figure(tracking)
    drawn = lines_by_label(fig.axes[0])["desired $n^T f_d$"]
    touching = np.linalg.norm(tracking.f, axis=1) > 0.0
    assert 0 < touching.sum() < len(touching)
    check_line(drawn, tracking.t, np.where(touching, tracking.f_d @ n, np.nan))
    assert "in contact" in fig.get_suptitle()
    # the adaptive law has no f_d input: no desired line, its equilibrium instead
    fig = plotting.force_figure(adaptive)
    for ax in fig.axes:
        assert not any(label.startswith("desired") for label in lines_by_label(ax))
    assert "f_d" not in fig.get_suptitle().split("(no f_d input)")[0]
    assert "equilibrium e = 0" in fig.get_suptitle()
    limit = adaptive.equilibrium_contact_frame()
    check_line(lines_by_label(fig.axes[0])["$f_n$ at e = 0"], adaptive.t, limit.f_n)
    check_line(lines_by_label(fig.axes[1])["$|f_t|$ at e = 0"], adaptive.t, limit.f_t_norm)


def test_a_controller_without_a_target_draws_none_and_says_so(runs):
    frozen = dataclasses.replace(runs["adaptive"], controller_parameters={"adapting": []})
    fig = plotting.force_figure(frozen)
    for ax in fig.axes:
        assert next(line.get_label() for line in ax.get_lines()).endswith("(run)")
        assert len(ax.get_lines()) == 1
    assert "no target" in fig.get_suptitle()


def test_the_papers_bilateral_figure_is_unchanged():
    run = make_result(n_samples=50)
    fig = plotting.force_figure(run)
    assert [ax.get_ylabel() for ax in fig.axes] == ["$f_{x}$ [N]", "$f_{y}$ [N]"]
    with pytest.raises(InvalidInputError, match="no unilateral surface"):
        contact_force_figure(run)


def test_the_rule_for_a_desired_force_is_the_metrics_rule(runs):
    for kind, run in runs.items():
        assert regulates_force(run) == contact_metrics.regulates_force(run.controller_parameters)
        assert regulates_force(run) == (kind != "adaptive")


def test_no_f_n_error_against_f_d_for_the_adaptive_law(runs):
    metrics = {kind: run.metrics() for kind, run in runs.items()}
    assert np.isnan(metrics["adaptive"].contact.normal_force_error_rms)
    for kind in ("classical", "force-tracking"):
        contact = metrics[kind].contact
        n = np.array([0.0, 0.0, 1.0])
        inside = runs[kind].contact_state
        error = (runs[kind].f_d - runs[kind].f)[inside] @ n
        assert contact.normal_force_error_rms == pytest.approx(np.sqrt(np.mean(error**2)))
    # the window's normal-force error too: along the surface's normal, baselines only
    assert np.isnan(metrics["adaptive"].normal_force_error_max_window)
    classical = runs["classical"]
    window = classical.t >= metrics["classical"].window[0]
    frame = classical.contact_frame()
    along = np.einsum("ij,ij->i", (classical.f_d - classical.f)[window], frame.normal[window])
    assert metrics["classical"].normal_force_error_max_window == np.max(np.abs(along))
    row = metrics["adaptive"].row()
    assert row["normal_force_error_max_window"] is None
    assert row["normal_force_error_rms"] is None
    assert row["normal_force_error_contact_max"] is None
    table = metrics_table(metrics, ("normal_force_error_rms",), label="controller")
    (rms,) = [line for line in table.splitlines() if line.startswith("| f_n error rms")]
    assert rms.split("|")[2].strip() == "n/a"  # the adaptive column; the baselines' numbers
    assert all(cell.strip() != "n/a" for cell in rms.split("|")[3:5])


def test_no_f_d_minus_f_for_the_adaptive_law_on_a_surface(runs):
    """Without an ``f_d`` the ‖f_d − f‖ numbers would be ‖f‖ under another
    name: n/a for the adaptive law, the error against ``f_d`` for the baselines."""
    metrics = {kind: run.metrics() for kind, run in runs.items()}
    adaptive = metrics["adaptive"]
    assert np.isnan(adaptive.force_error_norm_max_window)
    assert np.isnan(adaptive.force_error_norm_max_run)
    assert np.isnan(adaptive.force_error_max_window).all()
    assert adaptive.force_error_max_window.shape == (runs["adaptive"].task_dim,)
    for kind in ("classical", "force-tracking"):
        run = runs[kind]
        assert metrics[kind].force_error_norm_max_run == np.max(
            np.linalg.norm(run.f_d - run.f, axis=1)
        )
    table = metrics_table(metrics, ("force_error_norm_max_run",), label="controller")
    (line,) = [row for row in table.splitlines() if row.startswith("| ‖f_d − f‖ max")]
    cells = [cell.strip() for cell in line.split("|")[2:5]]
    assert cells[0] == "n/a"
    assert "n/a" not in cells[1:]


def strips(ax):
    """Each shaded strip of ``ax``: (colour, x0, x1, y0, y1) in axes fractions for y."""
    out = []
    for patch in ax.patches:  # axvspan's Rectangle: x in data, y in axes fractions
        x0, y0 = patch.get_x(), patch.get_y()
        x1, y1 = x0 + patch.get_width(), y0 + patch.get_height()
        out.append((to_rgba(patch.get_facecolor(), 1.0), x0, x1, y0, y1))
    return out


def test_compare_overlays_strip_each_runs_contact_intervals(runs):
    figures = plotting.overlay_figures(runs)
    styles = run_styles(runs)
    for kind, fig in figures.items():
        for ax in fig.axes:
            found = strips(ax)
            for k, (name, run) in enumerate(runs.items()):
                colour = to_rgba(styles[name]["color"], 1.0)
                mine = sorted(s[1:] for s in found if s[0] == colour)
                spans = np.asarray(run.contact_intervals)
                assert len(mine) == len(spans), (kind, name)
                for (x0, x1, y0, y1), (start, end) in zip(mine, spans, strict=True):
                    assert (x0, x1) == (start, end)
                    top = 1.0 - k * CONTACT_STRIP
                    assert (y0, y1) == pytest.approx((top - CONTACT_STRIP, top))
            labels = ax.get_legend_handles_labels()[1]
            assert [f"{name} in contact" in labels for name in runs] == [True] * 3


def test_the_overlays_force_is_in_the_surface_frame(runs):
    fig = plotting.overlay_figures(runs)["force"]
    normal, tangential = fig.axes
    for name, run in runs.items():
        frame = run.contact_frame()
        check_line(lines_by_label(normal)[name], run.t, frame.f_n)
        check_line(lines_by_label(tangential)[name], run.t, frame.f_t_norm)
    # the band: the desired force of the first controller that has one
    band = lines_by_label(normal)["desired f_d (classical)"]
    check_line(band, runs["classical"].t, runs["classical"].f_d @ np.array([0.0, 0.0, 1.0]))
    # without a baseline, no band: the adaptive law has no f_d
    alone = plotting.overlay_figures({"adaptive": runs["adaptive"]})["force"]
    assert not any(label.startswith("desired") for label in lines_by_label(alone.axes[0]))
