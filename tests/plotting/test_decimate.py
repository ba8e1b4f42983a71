"""Long series reduced to the pixel columns of a figure
(impedance.plotting.decimate): every extreme kept, short series untouched."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest

from impedance import plotting
from impedance.errors import InvalidInputError
from impedance.plotting.decimate import axes_pixels, min_max_decimate, plot_series
from tests.support.result_factory import make_result


def columns(t, pixels):
    """The pixel column of each sample, as min_max_decimate cuts them."""
    return np.minimum(((t - t[0]) * (pixels / (t[-1] - t[0]))).astype(int), pixels - 1)


@pytest.mark.parametrize("pixels", [1, 7, 500])
def test_every_column_keeps_its_extremes_exactly(pixels):
    rng = np.random.default_rng(3)
    t = np.sort(rng.uniform(0.0, 10.0, 50_000))  # uneven sampling
    y = np.cumsum(rng.normal(size=t.size)) + 40.0 * (np.abs(t - 6.0) < 1e-3)  # a spike
    line = min_max_decimate(t, y, pixels)
    assert line.t.size <= 2 * pixels + 2
    # the kept samples are samples of the series, in time order
    index = np.searchsorted(t, line.t)
    np.testing.assert_array_equal(t[index], line.t)
    np.testing.assert_array_equal(y[index], line.y)
    assert np.all(np.diff(index) > 0)
    assert (index[0], index[-1]) == (0, t.size - 1)
    # per column, the same smallest and largest value
    whole, kept = columns(t, pixels), columns(line.t, pixels)
    for c in np.unique(whole):
        assert line.y[kept == c].max() == y[whole == c].max()
        assert line.y[kept == c].min() == y[whole == c].min()
    assert line.y.max() == y.max()


def test_a_series_shorter_than_the_pixels_is_unchanged():
    t = np.linspace(0.0, 1.0, 300)
    y = np.sin(40 * t)
    line = min_max_decimate(t, y, 400)
    assert line.t is t
    assert line.y is y
    # up to twice the pixels (no fewer points would be kept) also unchanged
    assert min_max_decimate(t, y, 150).t is t
    assert min_max_decimate(t, y, 149).t.size < t.size


def test_gaps_and_unordered_time_stay():
    t = np.linspace(0.0, 1.0, 10_000)
    y = np.cos(7 * t)
    y[4000:4100] = np.nan  # a gap (zeros left out of a log axis)
    line = min_max_decimate(t, y, 100)
    assert np.isnan(line.y).sum() == 100
    # the samples around the gap are kept, so the gap is drawn where it is
    assert line.t[np.flatnonzero(np.isnan(line.y))[0] - 1] == t[3999]
    backwards = t[::-1].copy()
    assert min_max_decimate(backwards, y, 100).t is backwards


@pytest.mark.parametrize(
    ("t", "y", "pixels", "message"),
    [
        (np.zeros(3), np.zeros(4), 10, "one length"),
        (np.zeros((3, 2)), np.zeros((3, 2)), 10, "1-D"),
        (np.zeros(3), np.zeros(3), 0, "pixels must be an int >= 1"),
        (np.zeros(3), np.zeros(3), 2.5, "pixels must be an int >= 1"),
    ],
)
def test_bad_input(t, y, pixels, message):
    with pytest.raises(InvalidInputError, match=message):
        min_max_decimate(t, y, pixels)


def test_plot_series_reduces_to_the_axes_width():
    fig = plotting.new_figure(1)
    (ax,) = plotting.column_axes(fig, 1)
    pixels = axes_pixels(ax)
    assert pixels == pytest.approx(plotting.layout.AXES_WIDTH * 150, abs=2)
    t = np.linspace(0.0, 5.0, 40_000)
    y = np.sin(3 * t) + (t > 2.5) * 1e-3
    line = plot_series(ax, t, y, color="C3")
    assert len(line.get_xdata()) <= 2 * pixels + 2
    assert line.get_color() == "C3"
    assert np.max(line.get_ydata()) == y.max()
    assert np.min(line.get_ydata()) == y.min()


def test_every_time_series_figure_draws_decimated_lines():
    """A run of 30 000 samples: no line of a time-series figure or overlay
    holds more points than twice its axes' pixel columns (and the first axes'
    tip line keeps the run's extremes)."""
    res = make_result(n_samples=30_000)
    figures = [plotting.plot(res, kind) for kind in ("position", "force", "torque", "gains")]
    figures += [plotting.error_figure(res), plotting.lyapunov_figure(res)]
    figures += list(plotting.overlay_figures({"adaptive": res}).values())
    for fig in figures:
        for ax in fig.axes:
            limit = 2 * axes_pixels(ax) + 2
            for line in ax.get_lines():
                assert len(line.get_xdata()) <= limit, (fig.get_suptitle(), line.get_label())
    tip = figures[0].axes[0].get_lines()[0]
    assert np.max(tip.get_ydata()) == res.r[:, 0].max()
    assert np.min(tip.get_ydata()) == res.r[:, 0].min()
