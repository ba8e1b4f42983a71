"""Where the package's data files live: the arm's URDF and the scenario files.

In a source checkout (or an editable install) they are the top-level folders
``urdf/`` and ``sims/``; in an installed wheel they are package data under
``impedance/_data/``. Both layouts are searched, wheel first.
"""

from __future__ import annotations

from pathlib import Path

from .errors import ImpedanceError, InvalidInputError

__all__ = ["PAPER_URDF", "bundled_scenarios", "data_dir", "scenario_dir", "urdf_dir"]

_PACKAGE_DIR = Path(__file__).resolve().parent
_SEARCH_ROOTS = (_PACKAGE_DIR / "_data", _PACKAGE_DIR.parent)


def data_dir(kind: str) -> Path:
    """The folder holding the package's ``kind`` files (``"urdf"`` or ``"sims"``)."""
    if kind not in ("urdf", "sims"):
        raise InvalidInputError(f"data_dir: unknown kind {kind!r}; expected 'urdf' or 'sims'")
    for root in _SEARCH_ROOTS:
        candidate = root / kind
        if candidate.is_dir():
            return candidate
    searched = ", ".join(str(r / kind) for r in _SEARCH_ROOTS)
    raise ImpedanceError(
        f"impedance data folder {kind!r} not found (searched {searched}); "
        "reinstall the package or run from a source checkout"
    )


def urdf_dir() -> Path:
    """Folder of the bundled URDF files."""
    return data_dir("urdf")


def scenario_dir() -> Path:
    """Folder of the bundled scenario TOML files."""
    return data_dir("sims")


def bundled_scenarios() -> dict[str, Path]:
    """The bundled scenario files by name (the file's stem), sorted by name."""
    return {p.stem: p for p in sorted(scenario_dir().glob("*.toml"))}


PAPER_URDF = "planar_2link.urdf"
"""File name of the paper's two-link arm in :func:`urdf_dir`."""
