"""The span floor of one axis (impedance.plotting.span): units from labels,
the floor, flat signals centred, plain ticks."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
from matplotlib.figure import Figure

from impedance.plotting import span


def axes_with(y, ylabel="", t=None):
    ax = Figure().subplots()
    t = np.linspace(0.0, 1.0, len(y)) if t is None else t
    ax.plot(t, y)
    ax.set_ylabel(ylabel)
    return ax


@pytest.mark.parametrize(
    ("label", "unit"),
    [("$x$ [m]", "m"), ("τ₁ [N m]", "N m"), ("[1/s$^2$]", "1/s^2"), ("‖e‖", ""), ("a [b] c", "")],
)
def test_unit_of(label, unit):
    assert span.unit_of(label) == unit


def test_span_floor_is_the_larger_of_the_unit_and_the_relative_floor():
    assert span.span_floor("m", 0.45) == 1e-6
    assert span.span_floor("N", 2.0) == 1e-3
    assert span.span_floor("1/s", 45.0) == pytest.approx(45e-6)
    assert span.span_floor("unknown", 0.0) == span.DEFAULT_SPAN_FLOOR


def test_a_signal_constant_to_round_off_is_drawn_flat_and_centred():
    y = 0.45 + 1e-13 * np.sin(np.linspace(0.0, 30.0, 200))
    ax = axes_with(y, "$x$ [m]")
    fit = span.fit_axis(ax, "y")
    assert fit.flat
    assert fit.floor == 1e-6
    low, high = ax.get_ylim()
    assert 0.5 * (low + high) == pytest.approx(0.45, abs=1e-12)
    assert high - low == pytest.approx(2 * 0.45e-3)  # ± 1e-3 of the value
    assert ax.texts[0].get_text() == "flat: varies by less than 1e-06 m"
    assert not ax.yaxis.get_major_formatter().get_useOffset()


def test_a_signal_above_the_floor_keeps_its_span():
    y = 0.45 + 1e-5 * np.sin(np.linspace(0.0, 30.0, 200))
    ax = axes_with(y, "$x$ [m]")
    before = ax.get_ylim()
    assert not span.fit_axis(ax, "y").flat
    assert ax.get_ylim() == before
    assert len(ax.texts) == 0


def test_scale_sets_the_relative_floor():
    """A gain's change of 1e-9 beside a gain of 45: round-off of the gain."""
    y = 1e-9 * np.sin(np.linspace(0.0, 30.0, 200))
    ax = axes_with(y, "[1/s]")
    fit = span.fit_axis(ax, "y", scale=45.0)
    assert fit.flat
    low, high = ax.get_ylim()
    assert (low, high) == pytest.approx((-45e-6, 45e-6))
    # without the scale, the floor is the unit's 1e-6
    ax = axes_with(y, "[1/s]")
    span.fit_axis(ax, "y")
    assert ax.get_ylim() == pytest.approx((-1e-6, 1e-6))


def test_log_axes_get_plain_labels_and_at_least_a_decade():
    ax = axes_with(np.full(50, 2e-3))
    span.floor_log_axis(ax, [np.full(50, 2e-3)], "m")
    low, high = ax.get_ylim()
    assert high / low >= 10.0
    span.fit_axis(ax, "y")
    labels = ax.yaxis.get_major_formatter().format_ticks([1e-3, 1e-2])
    assert labels == ["1e\u221203", "1e\u221202"]  # plain text (a Unicode minus), no mathtext
