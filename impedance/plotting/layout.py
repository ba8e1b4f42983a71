"""Where the axes, legends and titles of a figure go: a fixed layout in inches.

The figures are laid out once, when built, from fixed margins (no
constrained layout: it draws every figure twice and took half the drawing
time of a run's figures). Stacked axes share the time axis; the y margin is
sized from the tick labels the axes will show; every legend sits in a column
to the right of the axes, outside the data, so no legend hides a line or a
note. A legend repeating the previous axes' entries is drawn once.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.font_manager import FontProperties
from matplotlib.ticker import MaxNLocator

from .span import fit_axes

__all__ = [
    "AXES_WIDTH",
    "LEGEND_COLUMN",
    "ROW_HEIGHT",
    "WIDTH",
    "column_axes",
    "finish",
    "legend_column",
    "new_figure",
    "place_legends",
    "row_height",
    "single_axes",
]

AXES_WIDTH = 5.6
"""Width of a data axes [in]."""
LEGEND_COLUMN = 2.1
"""Width of the legend column right of the axes [in]."""
LEFT = 0.95
"""Left margin [in] before it is sized from the tick labels."""
RIGHT = 0.15
"""Margin right of the axes, or of the legend column [in]."""
TOP = 0.5
"""Space for the title [in]."""
BOTTOM = 0.6
"""Space for the time axis' tick labels and label [in]."""
GAP = 0.25
"""Vertical space between stacked axes [in] (room for a tick multiplier)."""
ROW_HEIGHT = 2.4
"""Height per axes [in], for up to :data:`COMPACT_ROWS` rows."""
COMPACT_ROWS = 4
COMPACT_ROW_HEIGHT = 1.55
"""Height per axes [in] of a figure of more than :data:`COMPACT_ROWS` rows (a
7-joint arm's torques)."""
WIDTH = LEFT + AXES_WIDTH + RIGHT
"""Width of a figure without a legend column [in]."""
X_TICKS = 7
"""At most this many intervals between time ticks (matplotlib's automatic
count, from the font size, makes twice as many ticks: each costs ~1 ms to draw)."""
Y_TICKS = 5
"""At most this many intervals between y ticks of a full-height axes (3 of a compact one)."""
MIN_TICKS = 3
"""At least this many labelled ticks within a linear axis' view (matplotlib's
default, 2, left a compact torque axis over -190 ... 150 N m with ``-200`` and
``0`` only, the top third unlabelled)."""
TICK_FONT = "small"
LEGEND_FONT = "small"
TITLE_SIZE = 12.0
"""Font size of a figure's title [pt] (matplotlib's "large")."""
_EM_PER_TITLE_CHAR = 0.56
"""Mean width of a title character [em] (DejaVu Sans text: ~0.5)."""
_EM_PER_CHAR = 0.64
"""Width of a tick label character [em] (DejaVu Sans digits 0.636, minus 0.838, point 0.318)."""


def row_height(rows: int) -> float:
    """Height of each of ``rows`` stacked axes [in]."""
    return ROW_HEIGHT if rows <= COMPACT_ROWS else COMPACT_ROW_HEIGHT


def new_figure(rows: int, *, legend: bool = True) -> Figure:
    """A figure sized for ``rows`` stacked axes of :data:`AXES_WIDTH`, with the
    legend column when ``legend``."""
    width = WIDTH + (LEGEND_COLUMN if legend else 0.0)
    height = TOP + BOTTOM + rows * row_height(rows) + (rows - 1) * GAP
    return Figure(figsize=(width, height))


def legend_column(fig: Figure) -> bool:
    """True when ``fig`` was made with room for a legend column."""
    return bool(fig.get_figwidth() >= WIDTH + 0.5 * LEGEND_COLUMN)


def _place(fig: Figure, axes: Sequence[Axes], left: float) -> None:
    """Stack ``axes`` top to bottom, ``left`` [in] from the figure's edge."""
    width, height = fig.get_size_inches()
    rows = len(axes)
    h = (height - TOP - BOTTOM - (rows - 1) * GAP) / rows
    right = width - RIGHT - (LEGEND_COLUMN if legend_column(fig) else 0.0)
    for k, ax in enumerate(axes):
        bottom = BOTTOM + (rows - 1 - k) * (h + GAP)
        ax.set_position((left / width, bottom / height, (right - left) / width, h / height))


def column_axes(fig: Figure, rows: int) -> list[Axes]:
    """``rows`` axes stacked in one column, sharing the time axis, placed by
    the fixed layout (the left margin is sized again by :func:`finish`)."""
    axes = list(fig.subplots(rows, 1, sharex=True, squeeze=False)[:, 0])
    _place(fig, axes, LEFT)
    for ax in axes:
        _ticks(ax, rows)
    return axes


def _ticks(ax: Axes, rows: int) -> None:
    """Tick label size and count of a 2-D axes in a column of ``rows``."""
    ax.tick_params(labelsize=TICK_FONT)
    if ax.name != "3d":
        steps = [1, 2, 2.5, 5, 10]
        ax.xaxis.set_major_locator(MaxNLocator(nbins=X_TICKS, steps=steps, min_n_ticks=MIN_TICKS))
        nbins = Y_TICKS if rows <= COMPACT_ROWS else 3
        ax.yaxis.set_major_locator(MaxNLocator(nbins=nbins, steps=steps, min_n_ticks=MIN_TICKS))


def single_axes(fig: Figure, projection: str | None = None) -> Axes:
    """One axes (of ``projection``, e.g. ``"3d"``) filling the figure by the fixed layout."""
    ax = fig.add_subplot(projection=projection)
    _place(fig, [ax], LEFT)
    _ticks(ax, 1)
    return ax


def _tick_chars(ax: Axes) -> int:
    """The length of the longest y tick label ``ax`` will show."""
    low, high = sorted(ax.get_ylim())
    locs = [v for v in ax.yaxis.get_majorticklocs() if low <= v <= high]
    labels = ax.yaxis.get_major_formatter().format_ticks(locs) if locs else []
    return max((len(label) for label in labels), default=1)


def _left_margin(axes: Sequence[Axes]) -> float:
    """The left margin [in] the y labels and tick labels of ``axes`` need."""
    size = FontProperties(size=TICK_FONT).get_size_in_points()
    ticks = max(_tick_chars(ax) for ax in axes) * _EM_PER_CHAR * size / 72.0
    return 0.1 + 0.2 + 0.07 + ticks + 0.1  # edge, label, label pad, ticks, tick pad


def place_legends(
    fig: Figure, axes: Sequence[Axes], relabel: Mapping[str, str] | None = None
) -> None:
    """A legend for each of ``axes`` with labelled artists, in the column right
    of it (upper left corner at the axes' top), unless it repeats the entries
    of the legend above. A figure without a legend column gets legends of at
    most four entries inside the axes. ``relabel`` gives the legend's text of
    an artist's label (the artists keep theirs)."""
    column = legend_column(fig)
    previous: list[str] | None = None
    for ax in axes:
        handles, labels = ax.get_legend_handles_labels()
        labels = [(relabel or {}).get(label, label) for label in labels]
        if not handles or labels == previous:
            continue
        previous = labels
        if column:
            ax.legend(
                handles,
                labels,
                loc="upper left",
                bbox_to_anchor=(1.0 + 0.1 / ax.get_position().width / fig.get_figwidth(), 1.0),
                borderaxespad=0.0,
                fontsize=LEGEND_FONT,
            )
        else:
            ax.legend(handles[:4], labels[:4], loc="best", fontsize=LEGEND_FONT)


def finish(
    fig: Figure,
    axes: Sequence[Axes],
    text: str,
    *,
    scales: Sequence[float | None] | None = None,
    xlabel: str | None = "t [s]",
    relabel: Mapping[str, str] | None = None,
) -> Figure:
    """Grid, span floors and plain ticks (:func:`~impedance.plotting.span.fit_axes`,
    ``scales[i]`` the magnitude of axes ``i``'s quantity when it is not the
    largest drawn), the legends (:func:`place_legends`), the x label of the
    last axes, the title, and the left margin sized to the tick labels;
    ``relabel``: legend texts by label (:func:`place_legends`)."""
    if scales is None:
        scales = [None] * len(axes)
    for ax, scale in zip(axes, scales, strict=True):
        ax.grid(True, alpha=0.35)
        fit_axes(ax, scale=scale)
    if xlabel is not None:
        axes[-1].set_xlabel(xlabel)
    place_legends(fig, axes, relabel)
    fig.suptitle(
        text, y=1.0 - 0.08 / fig.get_figheight(), va="top", fontsize=_title_size(fig, text)
    )
    if all(ax.name != "3d" for ax in axes):
        left = max(LEFT, _left_margin(axes))
        if not math.isclose(left, LEFT):
            _shift_left(fig, axes, left)
    return fig


def _title_size(fig: Figure, text: str) -> float:
    """The title's font size [pt]: 12, smaller for a title too long for the
    figure's width (a long scenario name), at least 7."""
    room = (fig.get_figwidth() - 0.3) * 72.0 / (_EM_PER_TITLE_CHAR * max(len(text), 1))
    return max(7.0, min(TITLE_SIZE, room))


def _shift_left(fig: Figure, axes: Sequence[Axes], left: float) -> None:
    """Move the left edge of every one of ``axes`` to ``left`` [in], right edges kept."""
    width = fig.get_figwidth()
    for ax in axes:
        box = ax.get_position(original=True)
        right = box.x0 + box.width
        ax.set_position((left / width, box.y0, right - left / width, box.height))
