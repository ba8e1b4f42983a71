"""A sweep's summary figures: impedance.studies.sweeps.summary.summary_figures."""

from __future__ import annotations

import pytest

from impedance.errors import InvalidInputError
from impedance.results.tables import COLUMNS, COMPARE_COLUMNS
from impedance.studies.sweeps import summary_figures


def test_summary_figures_only_for_keys_that_vary(serial):
    """A key with one value would give a figure with one abscissa: it is left out,
    and with no varying key the numbers are drawn against the seed."""
    _, result = serial
    rows = [{**row, "constant.key": 1.0} for row in result.rows]
    figures = summary_figures(rows, ["disturbance.kind", "constant.key"])
    assert list(figures) == ["disturbance_kind"]
    one_kind = [row for row in rows if row["disturbance.kind"] == "band_limited"]
    assert list(summary_figures(one_kind, ["disturbance.kind", "constant.key"])) == ["seed"]
    unseeded = [{k: v for k, v in row.items() if k != "seed"} for row in one_kind[:1]]
    assert list(summary_figures(unseeded, ["disturbance.kind"])) == ["disturbance_kind"]


def test_one_panel_per_compared_number(serial):
    """Six panels, one per COMPARE_COLUMNS number, labelled with its header; a
    non-numeric key's values become tick labels; the seeds give one line with
    a band."""
    _, result = serial
    figure = summary_figures(result.rows, ["disturbance.kind"])["disturbance_kind"]
    axes = figure.axes
    assert [ax.get_ylabel() for ax in axes] == [COLUMNS[k].header for k in COMPARE_COLUMNS]
    for ax in axes:
        assert [t.get_text() for t in ax.get_xticklabels()] == ["band_limited", "rotating"]
        assert ax.get_xlabel() == "disturbance.kind"
    assert figure.get_suptitle() == "sweep over disturbance.kind: 4 runs"
    rms = axes[0]
    (line,) = rms.get_lines()
    scale = COLUMNS["position_error_rms_window"].scale
    by_kind = {
        kind: [
            scale * r["position_error_rms_window"]
            for r in result.rows
            if r["disturbance.kind"] == kind
        ]
        for kind in ("band_limited", "rotating")
    }
    expected = [sum(v) / len(v) for v in by_kind.values()]
    assert list(line.get_ydata()) == expected  # the mean over the seeds
    assert rms.collections  # the min-max band over the seeds


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_a_number_with_no_value_says_so(serial):
    """The normal-force error is empty without a constraint normal: its panel
    says there is nothing to draw."""
    _, result = serial
    rows = [{**row, "normal_force_error_max_window": None} for row in result.rows]
    figure = summary_figures(rows, ["disturbance.kind"])["disturbance_kind"]
    panel = figure.axes[list(COMPARE_COLUMNS).index("normal_force_error_max_window")]
    assert not panel.get_lines()
    assert [t.get_text() for t in panel.texts] == ["no values (never)"]


def _rows(values, column="force_error_norm_max_window"):
    """Rows of a one-key sweep with ``column`` taking ``values`` (others 1.0)."""
    base = {key: 1.0 for key in COMPARE_COLUMNS}
    return [{**base, "k": float(i), column: v, "complete": True} for i, v in enumerate(values)]


def test_a_number_flat_to_round_off_is_drawn_flat_and_said_so():
    """10.6066031 N with a 1e-7 N spread (integration round-off) is not drawn as
    a trend under an offset label: the panel spans +-5 % around it and says it
    does not vary; a number that does vary keeps its autoscaled axis."""
    values = [10.60660312, 10.60660318, 10.60660315]
    rows = _rows(values)
    rows = [{**row, "position_error_rms_window": 0.01 * (1 + i)} for i, row in enumerate(rows)]
    figure = summary_figures(rows, ["k"])["k"]
    panels = dict(zip(COMPARE_COLUMNS, figure.axes, strict=False))
    flat = panels["force_error_norm_max_window"]
    low, high = flat.get_ylim()
    middle = (max(values) + min(values)) / 2
    assert (low, high) == pytest.approx((0.95 * middle, 1.05 * middle), rel=1e-9)
    (note,) = [t.get_text() for t in flat.texts]
    assert note == f"does not vary: {middle:.6g} N (spread {max(values) - min(values):.1g})"
    figure.canvas.draw()
    assert flat.yaxis.get_offset_text().get_text() == ""  # no "1e-7 + 1.06e1"
    varying = panels["position_error_rms_window"]
    assert not varying.texts
    low, high = varying.get_ylim()  # autoscaled around 10-30 mm, not centred at +-5 %
    assert low <= 10.0
    assert high >= 30.0
    assert high - low < 2 * 20.0


def test_a_flat_zero_and_a_real_change():
    zero = summary_figures(_rows([0.0, 0.0], "normal_force_error_max_window"), ["k"])["k"]
    panel = zero.axes[list(COMPARE_COLUMNS).index("normal_force_error_max_window")]
    assert panel.get_ylim() == (-1.0, 1.0)
    assert panel.texts[0].get_text().startswith("does not vary: 0 N")
    changing = summary_figures(_rows([10.0, 10.1]), ["k"])["k"]
    panel = changing.axes[list(COMPARE_COLUMNS).index("force_error_norm_max_window")]
    assert not panel.texts


def test_one_panel_per_column_and_no_empty_ones():
    figure = summary_figures(_rows([1.0, 2.0]), ["k"])["k"]
    visible = [ax for ax in figure.axes if ax.get_visible()]
    assert len(visible) == len(COMPARE_COLUMNS)
    assert all(not ax.get_visible() for ax in figure.axes[len(COMPARE_COLUMNS) :])


def _lines(figure):
    return [
        [(line.get_xdata().tolist(), line.get_ydata().tolist()) for line in ax.get_lines()]
        for ax in figure.axes
    ]


def test_against_draws_only_the_figures_asked_for(serial):
    """``against`` draws the named figures alone, the same as the full call's;
    the sweep's result draws one by its key whatever its formats wrote."""
    _, result = serial
    rows = [{**row, "gains.Q_a": 1.5 + (row["seed"] == 1)} for row in result.rows]
    keys = ["disturbance.kind", "gains.Q_a"]
    every = summary_figures(rows, keys)
    assert list(every) == ["disturbance_kind", "gains_Q_a"]
    only = summary_figures(rows, keys, against=["gains.Q_a"])
    assert list(only) == ["gains_Q_a"]
    assert _lines(only["gains_Q_a"]) == _lines(every["gains_Q_a"])
    assert result.keys == ("disturbance.kind",)
    figure = result.summary_figure("disturbance.kind")
    full = summary_figures(result.rows, ["disturbance.kind"])["disturbance_kind"]
    assert _lines(figure) == _lines(full)
    assert figure.get_suptitle() == full.get_suptitle()


@pytest.mark.parametrize(
    ("against", "match"),
    [
        (["constant.key"], r"no summary figure against \['constant.key'\].*'disturbance.kind'"),
        (["nope"], r"no summary figure against \['nope'\]"),
        ("disturbance.kind", r"a list of keys, got the string 'disturbance.kind'"),
    ],
)
def test_against_a_key_without_a_figure_is_refused_naming_those_with_one(serial, against, match):
    _, result = serial
    rows = [{**row, "constant.key": 1.0} for row in result.rows]
    with pytest.raises(InvalidInputError, match=match):
        summary_figures(rows, ["disturbance.kind", "constant.key"], against=against)


def test_the_sweep_result_refuses_a_key_without_a_figure(serial):
    _, result = serial
    with pytest.raises(InvalidInputError, match=r"no summary figure against \['gains.Q_a'\]"):
        result.summary_figure("gains.Q_a")
    with pytest.raises(InvalidInputError, match="a grid key name, got 3"):
        result.summary_figure(3)  # type: ignore[arg-type]
