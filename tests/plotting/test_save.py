"""Writing figures (impedance.plotting.save.save_figure): formats, atomic and
reproducible files, errors."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")

import pytest

from impedance import plotting
from impedance.errors import InvalidInputError, OutputError
from tests.support.result_factory import make_result

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
PDF_SIGNATURE = b"%PDF-"


@pytest.fixture
def fig():
    return plotting.torque_figure(make_result(n_samples=60))


def test_save_figure_writes_png_by_default(fig, tmp_path):
    assert plotting.save.DEFAULT_FORMATS == ("png",)
    paths = plotting.save_figure(fig, tmp_path / "torque")
    assert paths == [tmp_path / "torque.png"]
    assert paths[0].read_bytes().startswith(PNG_SIGNATURE)
    assert [p.name for p in tmp_path.iterdir()] == ["torque.png"]


def test_save_figure_writes_each_format_atomically(fig, tmp_path):
    paths = plotting.save_figure(fig, tmp_path / "sub" / "torque", formats=("png", "svg"))
    assert paths == [tmp_path / "sub" / "torque.png", tmp_path / "sub" / "torque.svg"]
    assert paths[0].read_bytes().startswith(PNG_SIGNATURE)
    assert ET.parse(paths[1]).getroot().tag.endswith("svg")
    assert sorted(p.name for p in (tmp_path / "sub").iterdir()) == ["torque.png", "torque.svg"]


def test_save_figure_keeps_dots_in_the_name_and_replaces(fig, tmp_path):
    (tmp_path / "fig.v2.png").write_bytes(b"old")
    (path,) = plotting.save_figure(fig, tmp_path / "fig.v2", ("png",), dpi=30)
    assert path == tmp_path / "fig.v2.png"
    assert path.read_bytes().startswith(PNG_SIGNATURE)


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
@pytest.mark.parametrize("fmt", ["svg", "pdf"])
def test_save_figure_is_reproducible(fig, tmp_path, fmt):
    (a,) = plotting.save_figure(fig, tmp_path / "a", (fmt,))
    (b,) = plotting.save_figure(fig, tmp_path / "b", fmt)
    assert a.read_bytes() == b.read_bytes()
    if fmt == "pdf":
        assert a.read_bytes().startswith(PDF_SIGNATURE)


def test_save_figure_dpi_sets_the_raster_size(fig, tmp_path):
    from PIL import Image

    (low,) = plotting.save_figure(fig, tmp_path / "low", ("png",), dpi=20)
    (high,) = plotting.save_figure(fig, tmp_path / "high", ("png",), dpi=40)
    w_low, h_low = Image.open(low).size
    w_high, h_high = Image.open(high).size
    assert (w_high, h_high) == pytest.approx((2 * w_low, 2 * h_low), abs=2)


@pytest.mark.parametrize(
    ("formats", "message"),
    [
        (
            ("png", "docx"),
            r"unsupported format\(s\) 'docx'; formats must be among 'png', 'svg', 'pdf'",
        ),
        ("jpeg", r"unsupported format\(s\) 'jpeg'"),
        ((), "formats is empty; give one or more of 'png', 'svg', 'pdf'"),
        (("png", 3), r"unsupported format\(s\) 3"),
        (("svg", "SVG"), r"format\(s\) svg given more than once"),
        (None, r"unsupported format\(s\) None"),
    ],
)
def test_save_figure_refuses_other_formats(fig, tmp_path, formats, message):
    with pytest.raises(InvalidInputError, match=f"save_figure: {message}"):
        plotting.save_figure(fig, tmp_path / "x", formats)
    assert list(tmp_path.iterdir()) == []  # nothing written, not even the first format


def test_save_figure_formats_are_case_blind_and_keyword(fig, tmp_path):
    paths = plotting.save_figure(fig, tmp_path / "f", formats=["SVG"], dpi=20)
    assert paths == [tmp_path / "f.svg"]


def test_save_figure_errors(fig, tmp_path):
    with pytest.raises(InvalidInputError, match="fig must be a matplotlib Figure"):
        plotting.save_figure("not a figure", tmp_path / "x")
    assert list(tmp_path.iterdir()) == []
    afile = tmp_path / "afile"
    afile.write_text("x")
    with pytest.raises(OutputError, match="afile"):
        plotting.save_figure(fig, afile / "sub" / "fig")


def test_save_figure_failure_leaves_no_temporary_file(fig, tmp_path, monkeypatch):
    def fail(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(fig, "savefig", fail)
    with pytest.raises(OutputError, match="No space left"):
        plotting.save_figure(fig, tmp_path / "fig")
    assert list(tmp_path.iterdir()) == []
