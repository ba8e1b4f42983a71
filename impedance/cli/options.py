"""The command line's fixed choices, written out so that parsing imports
nothing heavy (tests check each against the layer it names)."""

from __future__ import annotations

__all__ = ["EXECUTOR_CHOICES", "FIGURE_FORMATS", "FIGURE_NAMES", "PAPER_RUNS"]

PAPER_RUNS = (("paper", (2, 3, 4)), ("paper_disturbed", (5, 6, 7)))
"""The paper's two simulations and the figure numbers they reproduce."""

FIGURE_FORMATS = ("png", "svg")
"""What ``--figures`` may name (comma-separated), besides ``none``."""

FIGURE_NAMES = (
    "position",
    "force",
    "torque",
    "gains",
    "error",
    "path",
    "lyapunov",
    "contact",
    "surface_path",
)
"""The figures ``impedance run`` may write (:data:`impedance.plotting.figures.FIGURE_KINDS`,
written out so that a run without figures does not import matplotlib; a test
checks they agree)."""

EXECUTOR_CHOICES = ("process", "dask")
"""``--executor``'s choices: :data:`impedance.studies.sweeps.EXECUTORS`, written
out so that parsing does not import the sweeps (a test checks they agree)."""
