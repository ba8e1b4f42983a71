"""The ``impedance`` command line.

::

    impedance list
    impedance show SCENARIO [--set key=value ...]
    impedance run SCENARIO [--out DIR] [--set key=value ...] [--force] [--html]
                  [--figures png|svg|png,svg|none] [--csv]
    impedance paper [--out DIR] [--force] [--figures ...]
    impedance view RESULT_DIR (--html FILE | --live [--port N])
    impedance export RESULT_DIR [--csv FILE]
    impedance compare SCENARIO [--controllers adaptive,classical,force-tracking] [--out DIR]
                      [--set key=value ...] [--force] [--figures ...]
    impedance sweep SCENARIO [--grid key=v1,v2,... ...] [--seeds N] [--set key=value ...]
                    [--workers K] [--executor process|dask] [--scheduler ADDRESS] [--out DIR]
                    [--force]
    impedance --version

Exit status: 0 on success, 2 on bad input or a failed run (the message says
what and where; a failed run's partial result is still written, marked
incomplete). A command that fails after its run was saved (writing a figure,
the CSV or the player) marks the saved result incomplete, with the reason, so
that a folder never reads as a complete result of a command that failed.

Figures are PNG unless ``--figures`` says otherwise (``svg``, ``png,svg``, or
``none`` for no figure at all); the time series as CSV only with ``--csv``
(or later, ``impedance export``).

Each command imports what it needs when it runs: ``impedance list``, ``show``'s
parsing and ``--help`` do not load NumPy, Pinocchio or matplotlib (``make
bench`` times them).
"""

from __future__ import annotations

from .. import _exports
from .options import EXECUTOR_CHOICES as EXECUTOR_CHOICES
from .options import FIGURE_NAMES as FIGURE_NAMES
from .options import PAPER_RUNS as PAPER_RUNS
from .parser import build_parser as build_parser
from .parser import main as main

_exports.define_all(globals())
