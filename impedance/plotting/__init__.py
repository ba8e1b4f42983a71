"""Figures of runs: the paper's figures, the adaptation and error figures,
overlays of several runs, and writing them to files.

The plotting layer draws anything shaped like a run
(:class:`~impedance.plotting.protocol.RunLike`); it imports nothing above the
model layer, so that :meth:`SimulationResult.plot
<impedance.results.result.SimulationResult.plot>` calls down into it.
"""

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
from .save import save_figure
from .style import (
    column_axes,
    figure_title,
    finish,
    floor_log_axis,
    new_figure,
    series_style,
    task_symbol,
)

__all__ = [
    "BAND",
    "FIGURE_KINDS",
    "OVERLAY_KINDS",
    "RunLike",
    "applicable_kinds",
    "column_axes",
    "error_figure",
    "figure_title",
    "finish",
    "floor_log_axis",
    "force_figure",
    "gains_figure",
    "lyapunov_figure",
    "new_figure",
    "overlay",
    "overlay_figures",
    "paper_figures",
    "path_figure",
    "plot",
    "position_figure",
    "save_figure",
    "series_style",
    "task_symbol",
    "torque_figure",
]
