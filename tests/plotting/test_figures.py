"""Figures of a SimulationResult: axes, labels with units, plotted data, files."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.figure import Figure
from result_factory import make_arrays, make_result

from impedance import plotting
from impedance.errors import InvalidInputError, OutputError

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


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
        assert set(lines) == {f"${name}$", f"${name}_{{d}}$"}
        assert_line(lines[f"${name}$"], result.t, result.r[:, i], "-")
        assert_line(lines[f"${name}_{{d}}$"], result.t, result.r_d[:, i], "--")
        assert legend_texts(ax) == [f"${name}$", f"${name}_{{d}}$"]
        assert all(gl.get_visible() for gl in ax.get_xgridlines() + ax.get_ygridlines())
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


def test_numbered_axes_without_scenario_names():
    res = make_result(n_samples=30, scenario={"name": "plain"})
    fig = plotting.position_figure(res)
    assert [ax.get_ylabel() for ax in fig.axes] == ["$r_{1}$ [m]", "$r_{2}$ [m]"]
    fig = plotting.force_figure(res)
    assert [ax.get_ylabel() for ax in fig.axes] == ["$f_{1}$ [N]", "$f_{2}$ [N]"]
    fig.canvas.draw()  # the mathtext must render


def test_force_figure(result):
    fig = plotting.force_figure(result)
    assert len(fig.axes) == 2
    for i, (ax, name) in enumerate(zip(fig.axes, ("x", "y"), strict=True)):
        assert ax.get_ylabel() == f"$f_{{{name}}}$ [N]"
        solid, dashed = ax.get_lines()
        assert_line(solid, result.t, result.f[:, i], "-")
        assert_line(dashed, result.t, result.f_d[:, i], "--")
        assert dashed.get_label() == f"$f_{{{name}d}}$"
    assert fig.axes[-1].get_xlabel() == "t [s]"
    assert "force" in fig.get_suptitle()


@pytest.mark.parametrize("n", [2, 3])
def test_torque_figure(n):
    res = make_result(n_samples=30, n=n)
    fig = plotting.torque_figure(res)
    assert len(fig.axes) == n
    for j, ax in enumerate(fig.axes):
        assert ax.get_ylabel() == rf"$\tau_{{{j + 1}}}$ [N m]"
        (line,) = ax.get_lines()
        assert_line(line, res.t, res.tau[:, j], "-")
    assert fig.axes[-1].get_xlabel() == "t [s]"


def test_gains_figure(result):
    fig = plotting.gains_figure(result)
    assert len(fig.axes) == 3
    ax_a, ax_b, ax_c = fig.axes
    assert ax_a.get_ylabel() == r"$\hat{A}$ [1/s]"
    assert ax_b.get_ylabel() == r"$\hat{B}$ [1/s$^2$]"
    assert ax_c.get_ylabel() == r"$\hat{c}$ [m/s$^2$]"
    for ax, arr, sym in ((ax_a, result.A_hat, "A"), (ax_b, result.B_hat, "B")):
        lines = lines_by_label(ax)
        assert len(lines) == 4
        for a, na in enumerate("xy"):
            for b, nb in enumerate("xy"):
                assert_line(lines[rf"$\hat{{{sym}}}_{{{na}{nb}}}$"], result.t, arr[:, a, b])
    lines = ax_c.get_lines()
    assert len(lines) == 2
    for i, line in enumerate(lines):
        assert_line(line, result.t, result.c_hat[:, i])
    fig.canvas.draw()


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
    assert ax.get_lines()[2].get_ydata()[0] == pytest.approx(1e-3)
    fig.canvas.draw()


def test_error_figure_all_zero_stays_linear():
    zeros = np.zeros((20, 2))
    res = make_result(n_samples=20, e=zeros, e_m=zeros)
    ax = plotting.error_figure(res, tolerance=None).axes[0]
    assert ax.get_yscale() == "linear"
    assert len(ax.get_lines()) == 2


def test_incomplete_run_is_marked_in_titles(result):
    import dataclasses

    partial = dataclasses.replace(
        result, **{k: v[:10] for k, v in result.arrays().items()}, complete=False
    )
    assert "incomplete" in plotting.torque_figure(partial).get_suptitle()
    assert "incomplete" not in plotting.torque_figure(result).get_suptitle()


def test_figures_stay_out_of_pyplot(result):
    plt.close("all")
    plotting.plot(result, "all")
    assert plt.get_fignums() == []


# --------------------------------------------------------------------------- dispatch


def test_result_plot_dispatches(result):
    figs = result.plot()
    assert set(figs) == {"position", "force", "torque", "gains", "error"}
    assert all(isinstance(f, Figure) for f in figs.values())
    assert [len(figs[k].axes) for k in ("position", "force", "torque", "gains", "error")] == [
        2,
        2,
        2,
        3,
        1,
    ]
    fig = result.plot("force", title="F")
    assert fig.get_suptitle() == "F"
    assert len(fig.axes) == 2


def test_plot_rejects_unknown_kind_and_options_for_all(result):
    with pytest.raises(InvalidInputError, match="unknown kind 'speed'"):
        result.plot("speed")
    with pytest.raises(InvalidInputError, match="takes no options"):
        result.plot("all", title="x")


# --------------------------------------------------------------------------- files


def test_save_figure_writes_each_format_atomically(result, tmp_path):
    fig = plotting.torque_figure(result)
    paths = plotting.save_figure(fig, tmp_path / "sub" / "torque")
    assert paths == [tmp_path / "sub" / "torque.png", tmp_path / "sub" / "torque.svg"]
    assert paths[0].read_bytes().startswith(PNG_SIGNATURE)
    assert ET.parse(paths[1]).getroot().tag.endswith("svg")
    assert sorted(p.name for p in (tmp_path / "sub").iterdir()) == ["torque.png", "torque.svg"]


def test_save_figure_svg_is_reproducible(result, tmp_path):
    fig = plotting.torque_figure(result)
    (a,) = plotting.save_figure(fig, tmp_path / "a", ("svg",))
    (b,) = plotting.save_figure(fig, tmp_path / "b", "svg")
    assert a.read_bytes() == b.read_bytes()


def test_save_figure_errors(result, tmp_path):
    fig = plotting.torque_figure(result)
    with pytest.raises(InvalidInputError, match="unsupported format"):
        plotting.save_figure(fig, tmp_path / "x", ("png", "docx"))
    with pytest.raises(InvalidInputError, match="unsupported format"):
        plotting.save_figure(fig, tmp_path / "x", ())
    assert list(tmp_path.iterdir()) == []
    afile = tmp_path / "afile"
    afile.write_text("x")
    with pytest.raises(OutputError, match="afile"):
        plotting.save_figure(fig, afile / "sub" / "fig")


def test_save_figure_failure_leaves_no_temporary_file(result, tmp_path, monkeypatch):
    fig = plotting.torque_figure(result)

    def fail(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(fig, "savefig", fail)
    with pytest.raises(OutputError, match="No space left"):
        plotting.save_figure(fig, tmp_path / "fig")
    assert list(tmp_path.iterdir()) == []


@pytest.fixture(scope="module")
def paper_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper")
    paths = plotting.paper_figures(make_result(n_samples=60), out, numbers=(5, 6, 7), dpi=60)
    return out, paths


def test_paper_figures_writes_png_and_svg(paper_dir):
    out, paths = paper_dir
    stems = ["fig5_position", "fig6_force", "fig7_torque", "fig5-7_gains"]
    assert paths == [out / f"{s}.{ext}" for s in stems for ext in ("png", "svg")]
    assert sorted(p.name for p in out.iterdir()) == sorted(p.name for p in paths)
    for path in paths:
        data = path.read_bytes()
        assert len(data) > 1000, path
        if path.suffix == ".png":
            assert data.startswith(PNG_SIGNATURE), path
        else:
            root = ET.fromstring(data)
            assert root.tag.endswith("svg"), path


def test_paper_figures_titles_name_the_paper_figure(tmp_path, monkeypatch):
    saved = []
    monkeypatch.setattr(
        plotting, "save_figure", lambda fig, path, formats, dpi: saved.append(fig) or []
    )
    plotting.paper_figures(make_result(n_samples=20), tmp_path, numbers=(5, 6, 7))
    titles = [fig.get_suptitle() for fig in saved]
    assert len(titles) == 4
    for title, number in zip(titles, (5, 6, 7), strict=False):
        assert f"Fig. {number})" in title
        assert title.endswith(": synthetic")
    assert "(21)-(23)" in titles[3]


def test_paper_figures_default_numbers_and_gains_name(tmp_path):
    res = make_result(n_samples=20)
    paths = plotting.paper_figures(res, tmp_path, gains_name="gains", formats=("png",), dpi=40)
    assert [p.name for p in paths] == [
        "fig2_position.png",
        "fig3_force.png",
        "fig4_torque.png",
        "gains.png",
    ]


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"numbers": (2, 3)}, "three figure numbers"),
        ({"numbers": "abc"}, "three figure numbers"),
        ({"gains_name": "sub/gains"}, "gains_name"),
        ({"gains_name": ""}, "gains_name"),
    ],
)
def test_paper_figures_rejects_bad_arguments(tmp_path, kwargs, match):
    with pytest.raises(InvalidInputError, match=match):
        plotting.paper_figures(make_result(n_samples=20), tmp_path, **kwargs)
    assert list(tmp_path.iterdir()) == []
