"""Sphinx configuration of the documentation site (``make docs``).

The source folder is the repository root, read through ``include_patterns``:
the pages in ``docs/``, the changelog and the notebooks in ``notebooks/``
(executed by myst-nb at build time, so the site shows their figures while the
repository keeps them stripped of outputs). Nothing is copied or linked, so a
fresh clone builds as it is, and a page's relative link (``../notebooks/...``,
``figures/...``) means the same on GitHub and on the site.

Build: ``sphinx-build -W --keep-going -b html -c docs . out/docs`` (warnings
are errors). The build needs no network: furo bundles its assets and
intersphinx is not used.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
# The package of this checkout, installed or not, for autodoc and for the
# kernels that execute the notebooks (they inherit the environment).
sys.path.insert(0, str(ROOT))
os.environ["PYTHONPATH"] = os.pathsep.join(
    [str(ROOT), *filter(None, [os.environ.get("PYTHONPATH")])]
)

from impedance import __version__  # noqa: E402  (after the path is set)

project = "impedance"
author = "impedance developers"
copyright = "impedance developers, BSD 3-Clause"
version = release = __version__

extensions = [
    "myst_nb",  # MyST Markdown pages and executed notebooks
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.napoleon",
    "sphinx.ext.viewcode",
]

root_doc = "docs/index"
include_patterns = ["docs/**", "notebooks/*.ipynb", "CHANGELOG.md"]
exclude_patterns = ["docs/_root/**", "**/.ipynb_checkpoints"]

# -- MyST ---------------------------------------------------------------------
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
# `[text](#a-heading)` links, as GitHub makes them, for headings down to ####.
myst_heading_anchors = 4

# -- Notebooks ----------------------------------------------------------------
# Committed without outputs: executed at every build, in their own folder (the
# working directory `make lab` gives them), any error failing the build.
nb_execution_mode = "force"
nb_execution_timeout = 600  # seconds per cell; the five together take about a minute
nb_execution_raise_on_error = True
nb_execution_show_tb = True
nb_merge_streams = True

# -- API reference --------------------------------------------------------------
autosummary_generate = True
autosummary_imported_members = False
autodoc_default_options = {
    "members": True,
    "show-inheritance": True,
    # What a module defines, not what it re-exports (`impedance.RobotModel` is
    # documented once, as `impedance.model.robot.RobotModel`).
    "ignore-module-all": True,
    # `tau = loop(t, q, dq, f)` is ControlLoop.__call__.
    "special-members": "__call__",
}
autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_preserve_defaults = True

# -- HTML -----------------------------------------------------------------------
html_theme = "furo"
html_title = f"impedance {release}"
html_static_path: list[str] = []
html_show_sourcelink = False
# The site's front page is docs/index.html; the root's index.html sends a
# browser there.
html_extra_path = ["_root"]


def setup(app):
    """``mermaid`` fences (GitHub draws them) shown as text: Pygments has no lexer."""
    from pygments.lexers.special import TextLexer

    app.add_lexer("mermaid", TextLexer)
