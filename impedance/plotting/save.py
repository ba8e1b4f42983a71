"""Writing figures to files, atomically and reproducibly."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import IO, Any

import matplotlib as mpl
from matplotlib.figure import Figure

from ..errors import InvalidInputError
from ..io import atomic_write

__all__ = ["DEFAULT_FORMATS", "FIGURE_FORMATS", "check_formats", "save_figure"]

FIGURE_FORMATS = ("png", "svg", "pdf")
"""The formats :func:`save_figure` writes."""
DEFAULT_FORMATS = ("png",)
"""What is written when no format is asked for: PNG (an SVG of a long run
takes several times as long to write, and is asked for explicitly)."""

_REPRODUCIBLE = {"svg": {"Date": None}, "pdf": {"CreationDate": None}}
_PIL = {"png": {"compress_level": 3}}
"""zlib level 3 instead of 6: encodes a figure in 60 % of the time, files ~10 % larger."""


def check_formats(formats: str | Sequence[str], where: str = "save_figure") -> tuple[str, ...]:
    """``formats`` (one format name or a sequence of them) as a tuple of
    distinct names of :data:`FIGURE_FORMATS`; else
    :class:`~impedance.errors.InvalidInputError` naming the allowed ones."""
    names = (formats,) if isinstance(formats, str) else formats
    try:
        names = tuple(names)
    except TypeError:
        names = (formats,)  # type: ignore[assignment]
    allowed = ", ".join(repr(f) for f in FIGURE_FORMATS)
    if not names:
        raise InvalidInputError(
            f"{where}: formats is empty; give one or more of {allowed} (e.g. formats=('png',))"
        )
    bad = [f for f in names if not isinstance(f, str) or f.lower() not in FIGURE_FORMATS]
    if bad:
        raise InvalidInputError(
            f"{where}: unsupported format(s) {', '.join(repr(f) for f in bad)}; "
            f"formats must be among {allowed}"
        )
    names = tuple(f.lower() for f in names)
    repeated = sorted({f for f in names if names.count(f) > 1})
    if repeated:
        raise InvalidInputError(f"{where}: format(s) {', '.join(repeated)} given more than once")
    return names


def save_figure(
    fig: Figure,
    path_without_suffix: str | os.PathLike[str],
    formats: str | Sequence[str] = DEFAULT_FORMATS,
    *,
    dpi: float = 150,
) -> list[Path]:
    """Write ``fig`` as ``path_without_suffix.<format>`` for every one of
    ``formats`` (:data:`FIGURE_FORMATS`; default PNG only, :data:`DEFAULT_FORMATS`).

    Each file is written atomically (temporary file in the same folder, then
    ``os.replace``); missing folders are created and existing files replaced.
    SVG and PDF are written without a creation date (and SVG with fixed ids),
    so the same figure gives the same bytes. Returns the paths in ``formats``
    order. Raises :class:`~impedance.errors.InvalidInputError` for another
    format (naming the allowed ones), an empty or repeated one, or a ``fig``
    that is not a figure, and :class:`~impedance.errors.OutputError` when a
    file cannot be written.
    """
    formats = check_formats(formats)
    if not isinstance(fig, Figure):
        raise InvalidInputError(
            f"save_figure: fig must be a matplotlib Figure, got {type(fig).__name__}"
        )
    base = Path(path_without_suffix)
    paths = []
    for fmt in formats:
        path = base.with_name(f"{base.name}.{fmt}")

        def write(fh: IO[bytes], fmt: str = fmt) -> None:
            with mpl.rc_context({"svg.hashsalt": "impedance"}):
                options: dict[str, Any] = {"pil_kwargs": _PIL[fmt]} if fmt in _PIL else {}
                fig.savefig(fh, format=fmt, dpi=dpi, metadata=_REPRODUCIBLE.get(fmt), **options)

        paths.append(atomic_write(path, write))
    return paths
