"""A sweep's summary figures: impedance.studies.sweeps.summary.summary_figures."""

from __future__ import annotations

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


def test_a_number_with_no_value_says_so(serial):
    """The normal-force error is empty without a constraint normal: its panel
    says there is nothing to draw."""
    _, result = serial
    rows = [{**row, "normal_force_error_max_window": None} for row in result.rows]
    figure = summary_figures(rows, ["disturbance.kind"])["disturbance_kind"]
    panel = figure.axes[list(COMPARE_COLUMNS).index("normal_force_error_max_window")]
    assert not panel.get_lines()
    assert [t.get_text() for t in panel.texts] == ["no values (never)"]
