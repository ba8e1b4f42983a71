"""Writing figures to files, atomically and reproducibly."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import IO

import matplotlib as mpl
from matplotlib.figure import Figure

from ..errors import InvalidInputError
from ..io import atomic_write

__all__ = ["save_figure"]

_REPRODUCIBLE = {"svg": {"Date": None}, "pdf": {"CreationDate": None}}


def save_figure(
    fig: Figure,
    path_without_suffix: str | os.PathLike[str],
    formats: Sequence[str] = ("png", "svg"),
    *,
    dpi: float = 150,
) -> list[Path]:
    """Write ``fig`` as ``path_without_suffix.<format>`` for every format.

    Each file is written atomically (temporary file in the same folder, then
    ``os.replace``); missing folders are created and existing files replaced.
    SVG and PDF are written without a creation date (and SVG with fixed ids),
    so the same figure gives the same bytes. Returns the paths in ``formats``
    order. Raises :class:`~impedance.errors.InvalidInputError` for a format
    matplotlib cannot write and :class:`~impedance.errors.OutputError` when a
    file cannot be written.
    """
    if isinstance(formats, str):
        formats = (formats,)
    supported = fig.canvas.get_supported_filetypes()
    bad = [f for f in formats if f not in supported]
    if bad or not formats:
        raise InvalidInputError(
            f"save_figure: unsupported format(s) {bad or '(none given)'}; "
            f"matplotlib writes {', '.join(sorted(supported))}"
        )
    base = Path(path_without_suffix)
    paths = []
    for fmt in formats:
        path = base.with_name(f"{base.name}.{fmt}")

        def write(fh: IO[bytes], fmt: str = fmt) -> None:
            with mpl.rc_context({"svg.hashsalt": "impedance"}):
                fig.savefig(fh, format=fmt, dpi=dpi, metadata=_REPRODUCIBLE.get(fmt))

        paths.append(atomic_write(path, write))
    return paths
