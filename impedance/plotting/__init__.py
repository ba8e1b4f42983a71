"""Figures of runs: the paper's figures, the adaptation and error figures,
overlays of several runs, and writing them to files.

Every figure is laid out in fixed inches (:mod:`.layout`: legends beside the
axes), draws long series reduced to its pixel columns (:mod:`.decimate`),
and keeps round-off from being magnified (:mod:`.span`: span floors, plain
tick labels); runs named after a controller kind are drawn in that kind's
colour and line style (:func:`run_styles`).

The plotting layer draws anything shaped like a run
(:class:`~impedance.plotting.protocol.RunLike`); it imports nothing above the
model layer, so that :meth:`SimulationResult.plot
<impedance.results.result.SimulationResult.plot>` calls down into it.
"""

from .decimate import min_max_decimate, plot_series
from .figures import (
    BAND,
    FIGURE_KINDS,
    applicable_kinds,
    error_figure,
    force_figure,
    gains_figure,
    lyapunov_figure,
    path_figure,
    plot,
    position_figure,
    torque_figure,
)
from .overlay import OVERLAY_KINDS, overlay, overlay_figures
from .paper import paper_figures
from .protocol import RunLike
from .save import FIGURE_FORMATS, save_figure
from .span import fit_axes, fit_axis
from .style import (
    CONTROLLER_STYLES,
    column_axes,
    figure_title,
    finish,
    floor_log_axis,
    new_figure,
    run_styles,
    series_style,
    task_symbol,
)

__all__ = [
    "BAND",
    "CONTROLLER_STYLES",
    "FIGURE_FORMATS",
    "FIGURE_KINDS",
    "OVERLAY_KINDS",
    "RunLike",
    "applicable_kinds",
    "column_axes",
    "error_figure",
    "figure_title",
    "finish",
    "fit_axes",
    "fit_axis",
    "floor_log_axis",
    "force_figure",
    "gains_figure",
    "lyapunov_figure",
    "min_max_decimate",
    "new_figure",
    "overlay",
    "overlay_figures",
    "paper_figures",
    "path_figure",
    "plot",
    "plot_series",
    "position_figure",
    "run_styles",
    "save_figure",
    "series_style",
    "task_symbol",
    "torque_figure",
]
