"""The notebooks in ``notebooks/`` run top to bottom, and are committed without outputs.

Every ``*.ipynb`` found there is executed (a notebook added later is covered
without editing this file) by ``nbclient`` in a fresh ``python3`` kernel, with
``notebooks/`` as the working directory; any cell that raises fails the test.
Execution works on an in-memory copy: the files on disk are never written.
"""

from __future__ import annotations

import sys
from pathlib import Path

import nbclient
import nbformat
import pytest
from nbclient.exceptions import CellExecutionError

NOTEBOOKS_DIR = Path(__file__).resolve().parents[1] / "notebooks"
NOTEBOOKS = sorted(NOTEBOOKS_DIR.glob("*.ipynb"))
EXPECTED = (
    "01_dynamics.ipynb",
    "02_paper_reproduction.ipynb",
    "03_gains_and_environment.ipynb",
    "04_robustness.ipynb",
)
KERNEL_NAME = "python3"
CELL_TIMEOUT = 120  # [s] per cell


def _client(nb: nbformat.NotebookNode) -> nbclient.NotebookClient:
    return nbclient.NotebookClient(
        nb,
        timeout=CELL_TIMEOUT,
        kernel_name=KERNEL_NAME,
        resources={"metadata": {"path": str(NOTEBOOKS_DIR)}},
    )


def test_expected_notebooks_are_present():
    names = {path.name for path in NOTEBOOKS}
    missing = [name for name in EXPECTED if name not in names]
    assert not missing, f"missing notebooks in {NOTEBOOKS_DIR}: {missing}"


@pytest.mark.notebook
def test_kernel_runs_this_interpreter():
    """The ``python3`` kernel is this environment's Python (so it imports this checkout)."""
    nb = nbformat.v4.new_notebook()
    nb.cells.append(nbformat.v4.new_code_cell("import sys\nprint(sys.prefix)"))
    _client(nb).execute()
    (output,) = nb.cells[0].outputs
    assert Path(output["text"].strip()).resolve() == Path(sys.prefix).resolve(), (
        f"the {KERNEL_NAME!r} kernel runs in {output['text'].strip()}, the tests in {sys.prefix}; "
        "run pytest from the project's virtualenv (ipykernel installed there)"
    )


@pytest.mark.notebook
@pytest.mark.parametrize("path", NOTEBOOKS, ids=[path.name for path in NOTEBOOKS])
def test_notebook_executes(path: Path):
    before = path.read_bytes()
    nb = nbformat.read(path, as_version=4)
    try:
        _client(nb).execute()
    except CellExecutionError as exc:
        pytest.fail(f"{path.name}: a cell raised\n{exc}", pytrace=False)
    assert path.read_bytes() == before, f"executing {path.name} modified the file on disk"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[path.name for path in NOTEBOOKS])
def test_notebook_is_committed_clean(path: Path):
    """No outputs and no execution counts in the file (strip them before committing)."""
    nb = nbformat.read(path, as_version=4)
    nbformat.validate(nb)
    dirty = [
        index
        for index, cell in enumerate(nb.cells)
        if cell.cell_type == "code" and (cell.outputs or cell.execution_count is not None)
    ]
    assert not dirty, (
        f"{path.name}: code cells {dirty} hold outputs or execution counts; clear them "
        "(e.g. `jupyter nbconvert --clear-output --inplace`) before committing"
    )
