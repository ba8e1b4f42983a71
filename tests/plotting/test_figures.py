"""Figures of one run (impedance.plotting.figures): axes, labels with units,
the plotted data, which figures apply to which controller, the dispatcher."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.figure import Figure

from impedance import plotting
from impedance.errors import InvalidInputError
from impedance.results import SimulationResult
from impedance.results.metrics import SETTLING_TOLERANCE
from tests.support.result_factory import make_arrays, make_result, truncated

FORMAT1 = Path(__file__).resolve().parents[1] / "fixtures" / "format1"


@pytest.fixture
def result():
    """A 2-joint, 2-axis synthetic run with a non-symmetric Â (entry order matters)."""
    A = np.array(make_arrays(n_samples=60)["A_hat"])
    A[:, 0, 1] += np.linspace(0.0, 3.0, 60)
    return make_result(n_samples=60, A_hat=A)


def lines_by_label(ax):
    return {line.get_label(): line for line in ax.get_lines()}


def assert_line(line, x, y, linestyle=None):
    np.testing.assert_array_equal(line.get_xdata(), x)
    np.testing.assert_array_equal(line.get_ydata(), y)
    if linestyle is not None:
        assert line.get_linestyle() == linestyle


def legend_texts(ax):
    legend = ax.get_legend()
    assert legend is not None
    return [t.get_text() for t in legend.get_texts()]


# --------------------------------------------------------------------------- figures


def test_position_figure(result):
    fig = plotting.position_figure(result)
    assert isinstance(fig, Figure)
    axes = fig.axes
    assert len(axes) == 2
    for i, (ax, name) in enumerate(zip(axes, ("x", "y"), strict=True)):
        assert ax.get_ylabel() == f"${name}$ [m]"
        lines = lines_by_label(ax)
        assert set(lines) == {"tip $r$", "desired $r_d$"}
        assert_line(lines["tip $r$"], result.t, result.r[:, i], "-")
        assert_line(lines["desired $r_d$"], result.t, result.r_d[:, i], "--")
        assert all(gl.get_visible() for gl in ax.get_xgridlines() + ax.get_ygridlines())
    # one legend, beside the first axes: every axes draws the same two lines
    assert legend_texts(axes[0]) == ["tip $r$", "desired $r_d$"]
    assert axes[1].get_legend() is None
    assert axes[-1].get_xlabel() == "t [s]"
    assert "synthetic" in fig.get_suptitle()
    assert "position" in fig.get_suptitle()


def test_position_figure_with_constraint_and_title(result):
    fig = plotting.position_figure(result, title="My title", constraint=True)
    assert fig.get_suptitle() == "My title"
    for i, ax in enumerate(fig.axes):
        assert len(ax.get_lines()) == 3
        assert_line(ax.get_lines()[2], result.t, result.r_e[:, i], ":")


def test_position_figure_has_one_axes_per_task_axis():
    res = make_result(n_samples=30, n=3, m=3)
    fig = plotting.position_figure(res)
    assert [ax.get_ylabel() for ax in fig.axes] == ["$x$ [m]", "$y$ [m]", "$z$ [m]"]
    assert_line(fig.axes[2].get_lines()[0], res.t, res.r[:, 2])


def test_numbered_axes_without_a_robot():
    res = make_result(n_samples=30, robot=None)
    fig = plotting.position_figure(res)
    assert [ax.get_ylabel() for ax in fig.axes] == ["$r_{1}$ [m]", "$r_{2}$ [m]"]
    fig = plotting.force_figure(res)
    assert [ax.get_ylabel() for ax in fig.axes] == ["$f_{1}$ [N]", "$f_{2}$ [N]"]
    fig.canvas.draw()  # the mathtext must render
    gains = plotting.gains_figure(res)
    assert any(label.startswith("Â[1,2] from") for label in lines_by_label(gains.axes[0]))
    gains.canvas.draw()


def test_force_figure(result):
    fig = plotting.force_figure(result)
    assert len(fig.axes) == 2
    for i, (ax, name) in enumerate(zip(fig.axes, ("x", "y"), strict=True)):
        assert ax.get_ylabel() == f"$f_{{{name}}}$ [N]"
        solid, dashed = ax.get_lines()
        assert_line(solid, result.t, result.f[:, i], "-")
        assert_line(dashed, result.t, result.f_d[:, i], "--")
        assert (solid.get_label(), dashed.get_label()) == ("contact $f$", "desired $f_d$")
    assert fig.axes[-1].get_xlabel() == "t [s]"
    assert "force" in fig.get_suptitle()


@pytest.mark.parametrize("n", [2, 3])
def test_torque_figure(n):
    res = make_result(n_samples=30, n=n)
    fig = plotting.torque_figure(res)
    assert len(fig.axes) == n
    for j, ax in enumerate(fig.axes):
        assert ax.get_ylabel() == f"τ{'₀₁₂₃₄₅₆₇₈₉'[j + 1]} [N m]"
        (line,) = ax.get_lines()
        assert_line(line, res.t, res.tau[:, j], "-")
    assert fig.axes[-1].get_xlabel() == "t [s]"


def test_gains_figure_draws_the_change_from_the_initial_value(result):
    """Each entry minus its first sample (the paper's Â moves by 0.003 from 45:
    drawn as it is, the motion would be a flat line), the start in the legend."""
    fig = plotting.gains_figure(result)
    assert len(fig.axes) == 3
    ax_a, ax_b, ax_c = fig.axes
    assert ax_a.get_ylabel() == "Â − Â(t₀) [1/s]"
    assert ax_b.get_ylabel() == "B\u0302 − B\u0302(t₀) [1/s²]"
    assert ax_c.get_ylabel() == "ĉ − ĉ(t₀) [m/s²]"
    for ax, arr, sym in ((ax_a, result.A_hat, "A"), (ax_b, result.B_hat, "B")):
        lines = ax.get_lines()
        assert len(lines) == 4
        k = 0
        for a, na in enumerate("xy"):
            for b, nb in enumerate("xy"):
                label = lines[k].get_label()
                assert label.startswith(
                    f"{plotting.figures.HATS[sym]}[{na},{nb}] from {arr[0, a, b]:.4g}"
                )
                assert_line(lines[k], result.t, arr[:, a, b] - arr[0, a, b])
                k += 1
    lines = ax_c.get_lines()
    assert len(lines) == 2
    for i, line in enumerate(lines):
        assert_line(line, result.t, result.c_hat[:, i] - result.c_hat[0, i])
    fig.canvas.draw()


def test_gains_figure_keeps_coinciding_entries_visible(result):
    """The fixture's Â: Â_xx, Â_yx, Â_yy move alike, Â_xy does not. Every line
    has its own style (later ones narrower, broken, above), and one that moves
    as an earlier entry says so in the legend."""
    ax_a = plotting.gains_figure(result).axes[0]
    lines = ax_a.get_lines()
    styles = {(line.get_linestyle(), line.get_linewidth()) for line in lines}
    assert len(styles) == len(lines) == 4
    assert [line.get_zorder() for line in lines] == sorted(line.get_zorder() for line in lines)
    labels = [line.get_label() for line in lines]
    assert "(on" not in labels[0]
    assert "(on" not in labels[1]  # Â_xy has the extra ramp
    assert labels[2].endswith("(on Â[x,x])")
    assert labels[3].endswith("(on Â[x,x])")


def test_coincident_finds_the_first_equal_earlier_series():
    a = np.linspace(0.0, 1.0, 5)
    assert plotting.style.coincident([a, a + 1.0, a + 1e-9, a + 1.0]) == [None, None, 0, 1]


@pytest.mark.parametrize("controller", ["classical", "force-tracking"])
def test_gains_figure_refuses_a_run_that_adapts_nothing(controller):
    res = make_result(n_samples=20, controller=controller)
    with pytest.raises(InvalidInputError, match=r"records no adapted parameters") as info:
        plotting.gains_figure(res)
    assert "A_hat, B_hat, c_hat" in str(info.value)
    assert "'synthetic'" in str(info.value)


def test_band_is_the_settling_tolerance():
    assert plotting.BAND == SETTLING_TOLERANCE


def test_error_figure():
    e = np.array(make_arrays(n_samples=40)["e"])
    e[0] = 0.0  # a zero cannot go on a log axis
    res = make_result(n_samples=40, e=e)
    fig = plotting.error_figure(res)
    (ax,) = fig.axes
    assert ax.get_yscale() == "log"
    assert "[m]" in ax.get_ylabel()
    norm, norm_m = ax.get_lines()[:2]
    expected = np.linalg.norm(res.e, axis=1)
    np.testing.assert_array_equal(norm.get_ydata()[1:], expected[1:])
    assert np.isnan(norm.get_ydata()[0])
    np.testing.assert_array_equal(norm_m.get_ydata(), np.linalg.norm(res.e_m, axis=1))
    assert len(ax.get_lines()) == 3  # the 1 mm threshold
    assert ax.get_lines()[2].get_ydata()[0] == plotting.BAND == pytest.approx(1e-3)
    fig.canvas.draw()


def test_error_figure_of_a_run_without_a_reference_model():
    res = make_result(n_samples=40, controller="classical")
    (ax,) = plotting.error_figure(res, tolerance=2e-3).axes
    norm, band = ax.get_lines()
    np.testing.assert_array_equal(norm.get_ydata(), np.linalg.norm(res.e, axis=1))
    assert band.get_ydata()[0] == 2e-3
    assert not any("e_m" in label for label in lines_by_label(ax))


def test_error_figure_all_zero_stays_linear():
    zeros = np.zeros((20, 2))
    res = make_result(n_samples=20, e=zeros, e_m=zeros)
    ax = plotting.error_figure(res, tolerance=None).axes[0]
    assert ax.get_yscale() == "linear"
    assert len(ax.get_lines()) == 2


def test_incomplete_run_is_marked_in_titles(result):
    partial = truncated(result, 10)
    assert "incomplete" in plotting.torque_figure(partial).get_suptitle()
    assert "incomplete" not in plotting.torque_figure(result).get_suptitle()


def test_figures_stay_out_of_pyplot(result):
    plt.close("all")
    plotting.plot(result, "all")
    assert plt.get_fignums() == []


# --------------------------------------------------------------------------- dispatch


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_result_plot_dispatches(result):
    figs = result.plot()
    kinds = ("position", "force", "torque", "gains", "error", "path", "lyapunov")
    assert tuple(figs) == kinds  # all but the contact figures: the synthetic run touches no surface
    assert tuple(plotting.FIGURE_KINDS) == (*kinds, "contact", "surface_path")
    assert all(isinstance(f, Figure) for f in figs.values())
    assert [len(figs[k].axes) for k in kinds] == [2, 2, 2, 3, 1, 1, 1]
    fig = result.plot("force", title="F")
    assert fig.get_suptitle() == "F"
    assert len(fig.axes) == 2


@pytest.mark.parametrize("controller", ["classical", "force-tracking"])
def test_plot_all_of_a_baseline_has_no_gains(controller):
    res = make_result(n_samples=30, controller=controller)
    assert plotting.applicable_kinds(res) == ("position", "force", "torque", "error", "path")
    assert list(res.plot("all")) == ["position", "force", "torque", "error", "path"]
    with pytest.raises(InvalidInputError, match="gains_figure"):
        res.plot("gains")
    with pytest.raises(InvalidInputError, match="lyapunov_figure: 'synthetic' records no"):
        res.plot("lyapunov")


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_plot_all_of_a_classical_run_from_disk():
    """The paper's classical run (written by the old code, format 1)."""
    classical = SimulationResult.load(FORMAT1 / "paper_classical")
    assert "gains" not in classical.plot("all")
    adaptive = SimulationResult.load(FORMAT1 / "paper_adaptive")
    # format 1 recorded no Lyapunov function, and the paper's spring has no contact phases
    assert list(adaptive.plot("all")) == [
        k for k in plotting.FIGURE_KINDS if k not in ("lyapunov", "contact", "surface_path")
    ]


def test_plot_rejects_unknown_kind_and_options_for_all(result):
    with pytest.raises(InvalidInputError, match="unknown kind 'speed'"):
        result.plot("speed")
    with pytest.raises(InvalidInputError, match="takes no options"):
        result.plot("all", title="x")
    with pytest.raises(InvalidInputError, match="unknown kind"):
        result.plot(["force"])


def test_plot_refuses_what_is_not_a_run():
    with pytest.raises(InvalidInputError, match="plot: expected a SimulationResult"):
        plotting.plot(42)
    with pytest.raises(InvalidInputError, match="gains_figure: expected a SimulationResult"):
        plotting.gains_figure({"t": [0.0]})


@dataclasses.dataclass
class PlainRun:
    """Shaped like a run, but no SimulationResult: the figures need only RunLike."""

    t: np.ndarray
    tau: np.ndarray
    r: np.ndarray
    r_d: np.ndarray
    r_e: np.ndarray
    f: np.ndarray
    f_d: np.ndarray
    e: np.ndarray
    diagnostics: dict
    complete: bool = True
    name: str = "plain"
    task_axes: tuple = ("a", "b")
    named_axes: bool = False
    task_dim: int = 2
    n_joints: int = 2


def test_any_run_like_object_is_drawn():
    arrays = make_arrays(n_samples=15)
    run = PlainRun(
        **{k: arrays[k] for k in ("t", "tau", "r", "r_d", "r_e", "f", "f_d", "e")},
        diagnostics={},
    )
    assert isinstance(run, plotting.RunLike)
    figs = plotting.plot(run)
    assert list(figs) == ["position", "force", "torque", "error", "path"]
    assert figs["position"].get_suptitle() == "plain: position tracking"
    assert [ax.get_ylabel() for ax in figs["force"].axes] == ["$f_{a}$ [N]", "$f_{b}$ [N]"]


# --------------------------------------------------------------------------- log floors


def test_error_figure_is_floored_where_round_off_begins():
    """‖e_m‖ decaying to 1e-63 (as a run's reference model does) would stretch
    the axis over 60 decades: it stops LOG_DECADES below its top (the larger of
    the data and the 1 mm band), and says so."""
    arrays = make_arrays(n_samples=60)
    e_m = np.array(arrays["e_m"])
    e_m[30:] = 1e-63
    res = make_result(n_samples=60, e_m=e_m)
    (ax,) = plotting.error_figure(res).axes
    top = max(np.max(np.linalg.norm(res.e, axis=1)), np.max(np.linalg.norm(e_m, axis=1)))
    bottom, upper = ax.get_ylim()
    decades = plotting.style.LOG_DECADES
    assert bottom == pytest.approx(top * 10.0**-decades / 1.5, rel=1e-12)
    assert upper == pytest.approx(top * 1.5, rel=1e-12)
    assert [t.get_text() for t in ax.texts] == [
        f"floored at {top * 10.0**-decades:.0e} m ({decades} decades below the top): "
        "smaller values are round-off"
    ]
    # ‖e‖ of 14 mm to 0.6 µm (no reference model): within six decades, no note
    plain = make_result(n_samples=60, controller="classical")
    (ax,) = plotting.error_figure(plain).axes
    assert not ax.texts
    assert ax.get_ylim()[0] == pytest.approx(np.min(np.linalg.norm(plain.e, axis=1)) / 1.5)


def test_error_figure_says_when_the_reference_model_error_is_zero():
    res = make_result(n_samples=30, e_m=np.zeros((30, 2)))
    (ax,) = plotting.error_figure(res).axes
    assert "‖eₘ‖ (reference model): zero throughout" in legend_texts(ax)


def test_lyapunov_figure():
    """V of result_factory (the paper's P on x = (ξ, ξ̇)) on a log axis, its
    floor twice as deep as the error's: V is quadratic in ξ."""
    res = make_result(n_samples=50)
    fig = plotting.lyapunov_figure(res)
    (ax,) = fig.axes
    assert ax.get_yscale() == "log"
    (line,) = ax.get_lines()
    np.testing.assert_array_equal(line.get_ydata(), res.V)
    assert "(10)-(11)" in fig.get_suptitle()
    tiny = np.array(res.V)
    tiny[20:] = 1e-300
    (ax,) = plotting.lyapunov_figure(make_result(n_samples=50, V=tiny)).axes
    assert ax.get_ylim()[0] == pytest.approx(np.max(tiny) * 1e-12 / 1.5, rel=1e-12)
    fig.canvas.draw()


def test_error_figure_says_when_the_reference_model_error_is_below_its_floor():
    """A reference model error of round-off (1e-15 m beside an ‖e‖ of mm, as
    the Panda's and the UR5's runs record) lies under the log floor: not drawn,
    and the legend says so, rather than naming a line nobody sees."""
    res = make_result(n_samples=30, e_m=np.full((30, 2), 1e-15))
    fig = plotting.error_figure(res)
    (ax,) = fig.axes
    assert np.max(np.linalg.norm(res.e_m, axis=1)) < ax.get_ylim()[0]
    assert "‖eₘ‖ (reference model):\nround-off, below the axis" in legend_texts(ax)
    assert "‖e‖" in legend_texts(ax)  # the error itself is drawn: no such words
    plain = plotting.error_figure(make_result(n_samples=30)).axes[0]
    assert "‖eₘ‖ (reference model)" in legend_texts(plain)


def _saturated(res, joint, samples, limit):
    """``res`` with joint ``joint`` saturated at ``samples`` (its limit ``limit`` [N m])."""
    from impedance.results.saturation import SATURATION_DIAGNOSTICS

    mask = np.zeros_like(res.tau)
    mask[samples, joint] = 1.0
    diagnostics = {n: (a, res.diagnostics.spec(n)) for n, a in res.diagnostics.items()}
    diagnostics["saturated"] = (mask, SATURATION_DIAGNOSTICS["saturated"])
    limits = [None] * res.n_joints
    limits[joint] = limit
    record = {
        "effort_limit": limits,
        "fraction": list(mask.mean(axis=0)),
        "first_time": [
            float(res.t[samples[0]]) if j == joint else None for j in range(res.n_joints)
        ],
        "peak": [1.25 if j == joint else None for j in range(res.n_joints)],
        "counted_over": "samples",
    }
    return dataclasses.replace(
        res, diagnostics=diagnostics, stats={**res.stats, "saturation": record}
    )


def test_a_saturation_of_one_sample_is_shaded_wide_enough_to_see():
    """One saturated sample of 1000 over 10 s is 0.1 % of the run (a pixel):
    shaded from its start SATURATION_MIN_WIDTH of the run wide, and the note
    above the axes gives its share, start and how far beyond the limit."""
    res = make_result(n_samples=1000)
    limit = float(np.max(np.abs(res.tau[:, 1])))
    run = _saturated(res, 1, [500], limit)
    fig = plotting.torque_figure(run)
    first, second = fig.axes
    (shade,) = second.patches
    assert shade.get_x() == run.t[500]
    duration = run.t[-1] - run.t[0]
    assert shade.get_width() == pytest.approx(plotting.limits.SATURATION_MIN_WIDTH * duration)
    assert shade.get_width() > 5 * (run.t[501] - run.t[500])
    assert second.get_title(loc="right") == (
        f"dashed: ±{limit:.4g} N m effort limit; shaded: saturated 0.1 % of the samples "
        f"from t = {run.t[500]:.3g} s, asked 1.25 x the limit"
    )
    assert not first.patches
    assert first.get_title(loc="right") == ""
    # a long saturation keeps its own width
    long = plotting.torque_figure(_saturated(res, 1, list(range(100, 400)), limit))
    (shade,) = long.axes[1].patches
    assert shade.get_width() == pytest.approx(run.t[400] - run.t[100])
