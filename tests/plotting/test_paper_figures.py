"""The paper's figures of one run written to files (impedance.plotting.paper)."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")

import pytest

import impedance.plotting.paper as paper
from impedance import plotting
from impedance.errors import InvalidInputError
from tests.support.result_factory import make_result

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def paper_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper")
    paths = plotting.paper_figures(
        make_result(n_samples=60), out, numbers=(5, 6, 7), dpi=60, formats=("png", "svg")
    )
    return out, paths


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_paper_figures_writes_png_by_default_and_svg_when_asked(paper_dir, tmp_path):
    stems = ["fig2_position", "fig3_force", "fig4_torque", "path_fig2-4"]
    paths = plotting.paper_figures(make_result(n_samples=30, controller="classical"), tmp_path)
    assert paths == [tmp_path / f"{s}.png" for s in stems]
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(p.name for p in paths)
    with pytest.raises(InvalidInputError, match=r"paper_figures: unsupported format\(s\) 'jpg'"):
        plotting.paper_figures(make_result(n_samples=30), tmp_path / "bad", formats=("jpg",))
    assert not (tmp_path / "bad").exists()  # refused before any figure is drawn


def test_paper_figures_writes_png_and_svg(paper_dir):
    out, paths = paper_dir
    stems = [
        "fig5_position",
        "fig6_force",
        "fig7_torque",
        "path_fig5-7",
        "gains_fig5-7",
        "lyapunov_fig5-7",
    ]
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


def _saved_figures(monkeypatch):
    saved = []
    monkeypatch.setattr(
        paper, "save_figure", lambda fig, path, formats, dpi: saved.append(fig) or []
    )
    return saved


def test_paper_figures_titles_name_the_paper_figure(tmp_path, monkeypatch):
    saved = _saved_figures(monkeypatch)
    plotting.paper_figures(make_result(n_samples=20), tmp_path, numbers=(5, 6, 7))
    titles = [fig.get_suptitle() for fig in saved]
    assert len(titles) == 6
    for title, number in zip(titles, (5, 6, 7), strict=False):
        assert f"Fig. {number})" in title
    assert all(title.endswith(": synthetic") for title in titles)
    assert titles[3].startswith("Tip path")
    assert "(21)-(23)" in titles[4]
    assert "(10)-(11)" in titles[5]
    assert len(saved[0].axes) == 2  # position: one axes per task axis
    assert len(saved[4].axes) == 3  # gains: A, B, c


def test_paper_figures_of_an_incomplete_run_say_so(tmp_path, monkeypatch):
    saved = _saved_figures(monkeypatch)
    plotting.paper_figures(make_result(n_samples=20, complete=False), tmp_path)
    assert all(fig.get_suptitle().endswith("synthetic (incomplete run)") for fig in saved)


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_paper_figures_default_numbers_and_gains_name(tmp_path):
    res = make_result(n_samples=20)
    paths = plotting.paper_figures(res, tmp_path, gains_name="gains", formats=("png",), dpi=40)
    assert [p.name for p in paths] == [
        "fig2_position.png",
        "fig3_force.png",
        "fig4_torque.png",
        "path_fig2-4.png",
        "gains.png",
        "lyapunov_fig2-4.png",
    ]
    named = plotting.paper_figures(res, tmp_path / "n", name="paper", formats=("png",), dpi=40)
    assert [p.name for p in named][3:] == [
        "path_paper.png",
        "gains_paper.png",
        "lyapunov_paper.png",
    ]


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"numbers": (2, 3)}, "three figure numbers"),
        ({"numbers": "abc"}, "three figure numbers"),
        ({"gains_name": "sub/gains"}, "gains_name"),
        ({"gains_name": ""}, "gains_name"),
        ({"name": "a/b"}, "name must be a plain file name"),
        ({"name": 3}, "name must be a plain file name"),
    ],
)
def test_paper_figures_rejects_bad_arguments(tmp_path, kwargs, match):
    with pytest.raises(InvalidInputError, match=match):
        plotting.paper_figures(make_result(n_samples=20), tmp_path, **kwargs)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_paper_figures_of_a_baseline_has_no_gains_figure(tmp_path):
    """A controller that adapts nothing gets the three paper figures and the
    path, and no gains or Lyapunov figure (which would refuse it), not a
    half-written folder."""
    paths = plotting.paper_figures(
        make_result(n_samples=20, controller="classical"), tmp_path, formats=("png",), dpi=20
    )
    assert sorted(p.name for p in paths) == [
        "fig2_position.png",
        "fig3_force.png",
        "fig4_torque.png",
        "path_fig2-4.png",
    ]
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(p.name for p in paths)
