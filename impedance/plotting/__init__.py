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

from .. import _exports
from .decimate import min_max_decimate as min_max_decimate
from .decimate import plot_series as plot_series
from .figures import BAND as BAND
from .figures import FIGURE_KINDS as FIGURE_KINDS
from .figures import applicable_kinds as applicable_kinds
from .figures import error_figure as error_figure
from .figures import force_figure as force_figure
from .figures import gains_figure as gains_figure
from .figures import lyapunov_figure as lyapunov_figure
from .figures import path_figure as path_figure
from .figures import plot as plot
from .figures import position_figure as position_figure
from .figures import torque_figure as torque_figure
from .lazy_overlays import LazyOverlays as LazyOverlays
from .overlay import OVERLAY_KINDS as OVERLAY_KINDS
from .overlay import overlay as overlay
from .overlay import overlay_figure as overlay_figure
from .overlay import overlay_figures as overlay_figures
from .paper import paper_figures as paper_figures
from .protocol import RunLike as RunLike
from .save import FIGURE_FORMATS as FIGURE_FORMATS
from .save import save_figure as save_figure
from .span import fit_axes as fit_axes
from .span import fit_axis as fit_axis
from .style import CONTROLLER_STYLES as CONTROLLER_STYLES
from .style import column_axes as column_axes
from .style import figure_title as figure_title
from .style import finish as finish
from .style import floor_log_axis as floor_log_axis
from .style import new_figure as new_figure
from .style import run_styles as run_styles
from .style import series_style as series_style
from .style import task_symbol as task_symbol

_exports.define_all(globals())
