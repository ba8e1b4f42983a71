"""Several runs overlaid (impedance.plotting.overlay): what each panel draws."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest

from impedance import plotting
from impedance.errors import InvalidInputError
from tests.support.result_factory import make_result


@pytest.fixture(scope="module")
def runs():
    return {
        "adaptive": make_result(n_samples=40, seed=1),
        "classical": make_result(n_samples=50, seed=2, controller="classical"),
    }


def run_lines(ax, runs):
    """The lines of the runs (labelled by name), in order."""
    return [line for line in ax.get_lines() if line.get_label() in runs]


def test_kinds_and_titles(runs):
    figs = plotting.overlay_figures(runs)
    assert tuple(figs) == plotting.OVERLAY_KINDS == ("position", "error", "force", "torque")
    assert figs["position"].get_suptitle() == "synthetic: position"
    assert figs["torque"].get_suptitle() == "synthetic: joint torques"
    for fig in figs.values():
        assert fig.axes[-1].get_xlabel() == "t [s]"


def test_position_panels(runs):
    fig = plotting.overlay_figures(runs)["position"]
    assert [ax.get_ylabel() for ax in fig.axes] == ["x [m]", "y [m]"]
    first = runs["adaptive"]
    for i, ax in enumerate(fig.axes):
        lines = run_lines(ax, runs)
        assert [line.get_label() for line in lines] == ["adaptive", "classical"]
        for line, run in zip(lines, runs.values(), strict=True):
            np.testing.assert_array_equal(line.get_xdata(), run.t)
            np.testing.assert_array_equal(line.get_ydata(), run.r[:, i])
        (desired,) = [line for line in ax.get_lines() if line.get_label() == "desired"]
        np.testing.assert_array_equal(desired.get_ydata(), first.r_d[:, i])
        # the desired signal is a wide light band beneath the runs
        assert desired.get_linewidth() > max(line.get_linewidth() for line in lines)
        assert desired.get_zorder() < min(line.get_zorder() for line in lines)


def test_error_panel_is_log_with_the_band(runs):
    (ax,) = plotting.overlay_figures(runs)["error"].axes
    assert ax.get_yscale() == "log"
    for line, run in zip(run_lines(ax, runs), runs.values(), strict=True):
        np.testing.assert_array_equal(line.get_ydata(), np.linalg.norm(run.e, axis=1))
    (band,) = [line for line in ax.get_lines() if "band" in line.get_label()]
    assert band.get_ydata()[0] == plotting.BAND
    assert band.get_label() == "1 mm band"


def test_force_along_the_normal_and_the_tangent(runs):
    normal = np.array([3.0, -4.0])  # normalised by the figure
    n = normal / 5.0
    tangent = np.array([-n[1], n[0]])
    fig = plotting.overlay_figures(runs, normal)["force"]
    assert [ax.get_ylabel() for ax in fig.axes] == [r"$n^T f$ [N]", r"$t^T f$ [N]"]
    first = runs["adaptive"]
    for ax, direction in zip(fig.axes, (n, tangent), strict=True):
        for line, run in zip(run_lines(ax, runs), runs.values(), strict=True):
            np.testing.assert_allclose(line.get_ydata(), run.f @ direction, rtol=1e-15)
        (desired,) = [line for line in ax.get_lines() if line.get_label() == "desired"]
        np.testing.assert_allclose(desired.get_ydata(), first.f_d @ direction, rtol=1e-15)


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_force_per_axis_without_a_normal(runs):
    fig = plotting.overlay_figures(runs)["force"]
    assert [ax.get_ylabel() for ax in fig.axes] == ["$f_{x}$ [N]", "$f_{y}$ [N]"]
    for i, ax in enumerate(fig.axes):
        for line, run in zip(run_lines(ax, runs), runs.values(), strict=True):
            np.testing.assert_array_equal(line.get_ydata(), run.f[:, i])
    three = {"a": make_result(n_samples=20, n=3, m=3)}
    # a normal of a 3-D task is not split into normal and tangent
    fig = plotting.overlay_figures(three, np.array([1.0, 0.0, 0.0]))["force"]
    assert len(fig.axes) == 3


def test_torque_panels(runs):
    fig = plotting.overlay_figures(runs)["torque"]
    assert len(fig.axes) == 2
    for j, ax in enumerate(fig.axes):
        assert ax.get_ylabel() == f"τ{'₀₁₂₃₄₅₆₇₈₉'[j + 1]} [N m]"
        assert [line.get_label() for line in ax.get_lines()] == ["adaptive", "classical"]
        for line, run in zip(ax.get_lines(), runs.values(), strict=True):
            np.testing.assert_array_equal(line.get_ydata(), run.tau[:, j])


def test_incomplete_runs_are_labelled():
    runs = {"done": make_result(n_samples=20), "cut": make_result(n_samples=20, complete=False)}
    ax = plotting.overlay_figures(runs)["torque"].axes[0]
    assert [line.get_label() for line in ax.get_lines()] == ["done", "cut (incomplete)"]


def test_overlay_of_nothing_or_not_runs():
    with pytest.raises(InvalidInputError, match="overlay_figures: no runs"):
        plotting.overlay_figures({})
    with pytest.raises(InvalidInputError, match="overlay: no runs"):
        plotting.overlay({}, "t", [])
    with pytest.raises(InvalidInputError, match="overlay: run 'x'"):
        plotting.overlay({"x": 42}, "t", [("y", lambda run: run.t, None)])
    with pytest.raises(InvalidInputError, match="overlay_figures: expected a SimulationResult"):
        plotting.overlay_figures({"x": "not a run"})


def test_runs_that_lie_on_each_other_stay_visible():
    """Three identical runs: each its own dash pattern and width, each later one
    narrower and above, so the first shows around the second and the second
    between the dashes of the third."""
    same = make_result(n_samples=30)
    runs = {"a": same, "b": same, "c": same}
    for fig in plotting.overlay_figures(runs).values():
        for ax in fig.axes:
            lines = run_lines(ax, runs)
            assert len({line.get_linestyle() for line in lines}) == 3
            widths = [line.get_linewidth() for line in lines]
            assert widths == sorted(widths, reverse=True)
            assert len(set(widths)) == 3
            zorders = [line.get_zorder() for line in lines]
            assert zorders == sorted(zorders)
            assert len(set(zorders)) == 3


def test_the_error_overlay_is_floored_at_six_decades():
    """‖e‖ falling to 1e-40 m (round-off of a run that converged) would squash
    the axis: it stops LOG_DECADES below the largest value and says so."""
    e = np.array(make_result(n_samples=50).e)
    e[25:] = 1e-40
    runs = {"a": make_result(n_samples=50, e=e)}
    (ax,) = plotting.overlay_figures(runs)["error"].axes
    top = max(np.max(np.linalg.norm(e, axis=1)), plotting.BAND)
    bottom, upper = ax.get_ylim()
    assert bottom == pytest.approx(top * 10.0**-plotting.style.LOG_DECADES / 1.5, rel=1e-12)
    assert upper == pytest.approx(top * 1.5, rel=1e-12)
    assert any("floored at" in text.get_text() for text in ax.texts)


def test_overlay_panels_and_log():
    runs = {"a": make_result(n_samples=20)}
    fig = plotting.overlay(runs, "T", [("one", lambda r: r.t + 1.0, None)], log=True)
    (ax,) = fig.axes
    assert fig.get_suptitle() == "T"
    assert ax.get_yscale() == "log"
    assert ax.get_ylabel() == "one"
    np.testing.assert_array_equal(ax.get_lines()[0].get_ydata(), runs["a"].t + 1.0)


def legend_texts(fig):
    return [t.get_text() for ax in fig.axes if ax.get_legend() for t in ax.get_legend().get_texts()]


def test_a_run_on_an_earlier_one_says_so_in_the_legend():
    """Two baselines in free space run the same law (the UR5's singular
    passage): one line is seen where the legend names two, so the second's
    entry says which it lies on, in every figure where it does throughout
    (the error's zero at t = 0, a gap on the log axis, included); the lines
    keep the runs' names, and a run that differs somewhere is not marked."""
    same = make_result(n_samples=40, seed=2)
    other = make_result(n_samples=40, r=same.r + 0.01, e=2 * same.e, f=2 * same.f, tau=2 * same.tau)
    runs = {"adaptive": other, "classical": same, "force-tracking": same}
    e = np.array(same.e)
    e[0] = 0.0  # ‖e‖ = 0: nan on the log axis, in both
    gap = dict(runs, classical=make_result(n_samples=40, seed=2, e=e))
    gap["force-tracking"] = gap["classical"]
    for overlaid in (runs, gap):
        for kind, fig in plotting.overlay_figures(overlaid).items():
            texts = legend_texts(fig)
            assert "force-tracking\n(on classical)" in texts, kind
            assert "classical" in texts, kind
            assert not any(text.startswith("classical\n") for text in texts), kind
            labels = {line.get_label() for ax in fig.axes for line in ax.get_lines()}
            assert {"adaptive", "classical", "force-tracking"} <= labels
    r = np.array(same.r)
    r[-1, 0] += 1e-3  # one sample apart by a millimetre: not on each other
    apart = dict(runs, **{"force-tracking": make_result(n_samples=40, seed=2, r=r)})
    texts = legend_texts(plotting.overlay_figures(apart)["position"])
    assert "force-tracking" in texts


def _drawn_lines(fig):
    return [
        [(ln.get_label(), np.asarray(ln.get_ydata()).tolist()) for ln in ax.get_lines()]
        for ax in fig.axes
    ]


def test_one_overlay_alone_is_the_one_of_the_set(runs):
    every = plotting.overlay_figures(runs, np.array([0.0, 1.0]))
    for kind in plotting.OVERLAY_KINDS:
        alone = plotting.overlay_figure(runs, kind, np.array([0.0, 1.0]))
        assert alone.get_suptitle() == every[kind].get_suptitle()
        assert _drawn_lines(alone) == _drawn_lines(every[kind])
    with pytest.raises(InvalidInputError, match=r"unknown kind\(s\) \['forces'\].*position, error"):
        plotting.overlay_figure(runs, "forces")
    with pytest.raises(InvalidInputError, match="a mapping of names to runs, got list"):
        plotting.overlay_figures(list(runs.values()))  # type: ignore[arg-type]


def test_lazy_overlays_draw_each_figure_when_first_read(runs):
    """The mapping's keys are overlay_figures' in its order; nothing is drawn
    until a figure is read, then that one alone, kept for the next read."""
    lazy = plotting.LazyOverlays(runs)
    assert tuple(lazy) == plotting.OVERLAY_KINDS
    assert len(lazy) == 4
    assert lazy.drawn == ()
    force = lazy["force"]
    assert lazy.drawn == ("force",)
    assert lazy["force"] is force
    assert _drawn_lines(force) == _drawn_lines(plotting.overlay_figures(runs)["force"])
    assert "force" in lazy
    assert "nope" not in lazy
    with pytest.raises(KeyError):
        lazy["nope"]
    assert [kind for kind, _ in lazy.items()] == list(plotting.OVERLAY_KINDS)
    assert lazy.drawn == ("force", "position", "error", "torque")
    assert dict(plotting.LazyOverlays(runs, kinds=())) == {}
    with pytest.raises(InvalidInputError, match=r"unknown kind\(s\) \['forces'\]"):
        plotting.LazyOverlays(runs, kinds=("forces",))
    with pytest.raises(InvalidInputError, match="no runs"):
        plotting.LazyOverlays({})
