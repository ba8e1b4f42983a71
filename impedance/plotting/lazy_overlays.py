"""The overlay figures of a set of runs, each drawn when first read.

:func:`~impedance.studies.comparison.compare` keeps its overlays so: a
comparison in memory (a notebook) pays for the figures it shows, not for all
four (about 0.2-0.3 s each); writing them (an output folder) reads them all.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping

import numpy as np
from matplotlib.figure import Figure

from .overlay import OVERLAY_KINDS, check_overlay_kinds, check_overlay_runs, overlay_figure
from .protocol import RunLike

__all__ = ["LazyOverlays"]


class LazyOverlays(Mapping[str, Figure]):
    """A read-only mapping of :data:`~.overlay.OVERLAY_KINDS` to the runs'
    :func:`~.overlay.overlay_figure`, drawn on first access and kept (the same
    figure each time). Its keys, order and figures are those of
    :func:`~.overlay.overlay_figures` (``kinds=()``: an empty mapping). The
    runs are checked at construction."""

    def __init__(
        self,
        runs: Mapping[str, RunLike],
        normal: np.ndarray | None = None,
        kinds: tuple[str, ...] = OVERLAY_KINDS,
    ) -> None:
        check_overlay_kinds(kinds, "LazyOverlays")
        if kinds:
            check_overlay_runs(runs)
        self._runs = dict(runs)
        self._normal = normal
        self._kinds = tuple(kinds)
        self._drawn: dict[str, Figure] = {}

    def __getitem__(self, kind: str) -> Figure:
        if kind not in self._kinds:
            raise KeyError(kind)
        figure = self._drawn.get(kind)
        if figure is None:
            figure = self._drawn[kind] = overlay_figure(self._runs, kind, self._normal)
        return figure

    def __iter__(self) -> Iterator[str]:
        return iter(self._kinds)

    def __len__(self) -> int:
        return len(self._kinds)

    @property
    def drawn(self) -> tuple[str, ...]:
        """The kinds drawn so far, in the order drawn."""
        return tuple(self._drawn)

    def __repr__(self) -> str:
        return f"LazyOverlays(kinds={list(self._kinds)}, drawn={list(self._drawn)})"
