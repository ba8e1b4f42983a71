"""The paper's Figures 2-7 of one run, and the figures beside them, written to
files: :func:`paper_figures`."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

from ..errors import InvalidInputError
from .figures import (
    applicable_kinds,
    force_figure,
    gains_figure,
    lyapunov_figure,
    path_figure,
    position_figure,
    torque_figure,
)
from .protocol import RunLike
from .save import DEFAULT_FORMATS, check_formats, save_figure

__all__ = ["paper_figures"]


def paper_figures(
    result: RunLike,
    out_dir: str | os.PathLike[str],
    numbers: Sequence[int] = (2, 3, 4),
    gains_name: str | None = None,
    *,
    name: str | None = None,
    formats: str | Sequence[str] = DEFAULT_FORMATS,
    dpi: float = 150,
) -> list[Path]:
    """Write the paper's three figures of one run, and the figures beside them,
    to ``out_dir``.

    ``numbers = (a, b, c)`` are the paper's figure numbers: ``(2, 3, 4)`` for
    the undisturbed run, ``(5, 6, 7)`` for the disturbed one. Writes
    ``fig{a}_position``, ``fig{b}_force``, ``fig{c}_torque``, the tip's path
    :func:`path_figure` as ``path_<name>`` and, for a run of a controller that
    adapts (it records ``A_hat, B_hat, c_hat`` and ``V``), the
    :func:`gains_figure` as ``gains_<name>`` (or ``gains_name``) and the
    :func:`lyapunov_figure` as ``lyapunov_<name>``; ``name`` defaults to
    ``fig{a}-{c}``. Each in every one of ``formats`` (``"png"``, ``"svg"``,
    ``"pdf"``; default PNG only; ``dpi`` for raster ones), checked before any
    figure is drawn (:class:`InvalidInputError` naming the allowed ones).
    Returns the paths written.
    """
    formats = check_formats(formats, "paper_figures")
    try:
        a, b, c = (int(k) for k in numbers)
    except (TypeError, ValueError):
        raise InvalidInputError(
            f"paper_figures: numbers must be three figure numbers, e.g. (2, 3, 4), got {numbers!r}"
        ) from None
    if name is None:
        name = f"fig{a}-{c}"
    if gains_name is None:
        gains_name = f"gains_{name}"
    for what, stem in (("name", name), ("gains_name", gains_name)):
        if not isinstance(stem, str) or not stem or Path(stem).name != stem:
            raise InvalidInputError(
                f"paper_figures: {what} must be a plain file name without folder, got {stem!r}"
            )
    suffix = "" if result.complete else " (incomplete run)"
    out = Path(out_dir)
    jobs = [
        (f"fig{a}_position", position_figure, f"Position tracking (cf. paper Fig. {a})"),
        (f"fig{b}_force", force_figure, f"Contact force (cf. paper Fig. {b})"),
        (f"fig{c}_torque", torque_figure, f"Joint torques (cf. paper Fig. {c})"),
    ]
    kinds = applicable_kinds(result)
    if "path" in kinds:
        jobs.append((f"path_{name}", path_figure, "Tip path, desired path and constraint"))
    if "gains" in kinds:  # a controller that adapts nothing has none
        jobs.append((gains_name, gains_figure, "Adapted impedance parameters, eqs. (21)-(23)"))
    if "lyapunov" in kinds:
        jobs.append(
            (f"lyapunov_{name}", lyapunov_figure, "Tracking Lyapunov function, eqs. (10)-(11)")
        )
    paths: list[Path] = []
    for stem, make, what in jobs:
        fig = make(result, title=f"{what}: {result.name}{suffix}")
        paths.extend(save_figure(fig, out / stem, formats, dpi=dpi))
    return paths
