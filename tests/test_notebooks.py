"""The notebooks in ``notebooks/`` run top to bottom, and are committed without outputs.

Every ``*.ipynb`` found there is executed (a notebook added later is covered
without editing this file) by ``nbclient`` in an empty namespace of a
``python3`` kernel the module's notebooks share (:func:`kernel`), with
``notebooks/`` as the working directory; any cell that raises fails the test.
Execution works on an in-memory copy: the files on disk are never written.
Every figure a notebook makes must reach the reader as an image: the package
draws on :class:`matplotlib.figure.Figure` directly (not pyplot), and such a
figure without the inline backend's formatter (``%matplotlib inline``) shows
only its text, ``<Figure size 700x560 with 2 Axes>``.
"""

from __future__ import annotations

import ast
import json
import re
import sys
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import pytest

NOTEBOOKS_DIR = Path(__file__).resolve().parents[1] / "notebooks"
NOTEBOOKS = sorted(NOTEBOOKS_DIR.glob("*.ipynb"))
EXPECTED = (
    "01_dynamics.ipynb",
    "02_paper_reproduction.ipynb",
    "03_gains_and_environment.ipynb",
    "04_robustness.ipynb",
    "05_redundant_arms.ipynb",
)
KERNEL_NAME = "python3"
CELL_TIMEOUT = 120  # [s] per cell

FIGURE_TEXT = re.compile(r"<Figure size \d+(\.\d+)?x\d+(\.\d+)? with \d+ Axes>")
"""The text matplotlib shows for a figure it does not render."""
FIGURE_CALLS = re.compile(r"(.+_figures?|subplots|figure|Image)")
"""Names of the calls that make a figure: the package's ``*_figure``/``*_figures``,
pyplot's ``subplots``/``figure``, and IPython's ``Image`` (of a saved figure)."""


def _nbformat() -> Any:
    """nbformat, imported when a test needs it: through jsonschema's format
    checkers it can cost seconds, and every worker imports this module to
    collect it."""
    import nbformat

    return nbformat


def _client(nb: Any, km: Any = None) -> Any:
    # nbclient (jupyter_client, zmq, tornado) is imported here, not at the top:
    # every test worker imports this module to collect it, and most never run a kernel.
    import nbclient

    return nbclient.NotebookClient(
        nb,
        km=km,
        timeout=CELL_TIMEOUT,
        kernel_name=KERNEL_NAME,
        resources={"metadata": {"path": str(NOTEBOOKS_DIR)}},
    )


RESET = f"%reset -f\n__spec__ = None\nimport os\nos.chdir({str(NOTEBOOKS_DIR)!r})\ndel os"
"""Run in the shared kernel before each notebook: an empty namespace (a name a
notebook forgets to define or import is an error) with a fresh kernel's
``__spec__ = None`` (``%reset`` removes it; multiprocessing reads it),
``notebooks/`` the working directory."""


@pytest.fixture(scope="module")
def kernel() -> Any:
    """One ``python3`` kernel for the module's notebooks: each runs in an empty
    namespace (:data:`RESET`) of the same interpreter, so the imports and the
    kernel's start (about 3 s a notebook) are paid once. The modules a notebook
    imported stay imported for the next: that each notebook runs in a fresh
    kernel of its own is checked by ``make docs``, which executes every
    notebook so (myst-nb), in CI."""
    from jupyter_client.utils import run_sync

    client = _client(_nbformat().v4.new_notebook())
    km = client.create_kernel_manager()
    client.start_new_kernel(cwd=str(NOTEBOOKS_DIR))
    client.start_new_kernel_client()
    try:
        yield km
    finally:
        client.kc.stop_channels()
        run_sync(km.shutdown_kernel)(now=True)


def _execute(nb: Any, km: Any) -> None:
    """Execute ``nb`` in the kernel of ``km`` after :data:`RESET` (a first cell,
    taken out again after the run)."""
    nb.cells.insert(0, _nbformat().v4.new_code_cell(RESET))
    client = _client(nb, km)
    try:
        client.execute()
    finally:
        nb.cells.pop(0)
        if client.kc is not None:
            client.kc.stop_channels()


def _makes_figure(source: str) -> bool:
    """Whether the cell's own statements (not the bodies of functions it only
    defines) call something of :data:`FIGURE_CALLS`, or index a ``figures`` mapping."""
    code = "\n".join(line for line in source.splitlines() if not line.lstrip().startswith("%"))
    pending = list(ast.parse(code).body)
    while pending:
        node = pending.pop()
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef | ast.Lambda):
            continue
        if isinstance(node, ast.Call):
            func = node.func
            name = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", "")
            if FIGURE_CALLS.fullmatch(name):
                return True
        if (
            isinstance(node, ast.Subscript)
            and isinstance(node.value, ast.Attribute)
            and node.value.attr == "figures"
        ):
            return True
        pending.extend(ast.iter_child_nodes(node))
    return False


def _cell_error() -> type[Exception]:
    from nbclient.exceptions import CellExecutionError

    return CellExecutionError


def _unrendered_figures(nb: Any) -> list[str]:
    """Code cells of an executed notebook that show a figure as text only, or
    make a figure (:func:`_makes_figure`) and have no ``image/png`` output."""
    problems = []
    for index, cell in enumerate(nb.cells):
        if cell.cell_type != "code":
            continue
        shown = [
            o.data for o in cell.outputs if o.output_type in ("display_data", "execute_result")
        ]
        as_text = [
            data["text/plain"]
            for data in shown
            if "image/png" not in data and FIGURE_TEXT.fullmatch(data.get("text/plain", "").strip())
        ]
        if as_text:
            problems.append(f"cell {index} shows {as_text[0]} as text, not as an image")
        elif _makes_figure(cell.source) and not any("image/png" in data for data in shown):
            problems.append(f"cell {index} makes a figure but has no image/png output")
    return problems


def _node(**fields: Any) -> Any:
    """A stand-in for nbformat's attribute dictionaries (importing nbformat
    costs 2 s: the checks need only the attributes)."""
    return SimpleNamespace(**fields)


def test_figure_checks_can_fail():
    """The checks of :func:`_unrendered_figures` on hand-made outputs."""
    nb = _node(cells=[])
    text_only = _node(
        output_type="execute_result", data={"text/plain": "<Figure size 700x560 with 2 Axes>"}
    )
    image = _node(
        output_type="display_data",
        data={"text/plain": "<Figure size 700x560 with 2 Axes>", "image/png": "iVBO"},
    )
    cells = [
        ('comparison.figures["force"]', [text_only]),  # the known defect
        ("position_figure(run)", []),  # made, never shown
        ("fig, ax = plt.subplots()\nax.plot([0, 1])", []),
        ('display(comparison.figures["force"])', [image]),  # fine
        ("def compare(runs):\n    fig, ax = plt.subplots()", []),  # only defines
        ("%matplotlib inline\nimport numpy as np", []),
    ]
    for source, outputs in cells:
        nb.cells.append(_node(cell_type="code", source=source, outputs=outputs))
    assert _unrendered_figures(nb) == [
        "cell 0 shows <Figure size 700x560 with 2 Axes> as text, not as an image",
        "cell 1 makes a figure but has no image/png output",
        "cell 2 makes a figure but has no image/png output",
    ]


def test_expected_notebooks_are_present():
    names = {path.name for path in NOTEBOOKS}
    missing = [name for name in EXPECTED if name not in names]
    assert not missing, f"missing notebooks in {NOTEBOOKS_DIR}: {missing}"


@pytest.mark.notebook
def test_kernel_runs_this_interpreter(kernel):
    """The ``python3`` kernel is this environment's Python (so it imports this checkout)."""
    nb = _nbformat().v4.new_notebook()
    nb.cells.append(_nbformat().v4.new_code_cell("import sys\nprint(sys.prefix)"))
    _execute(nb, kernel)
    (output,) = nb.cells[0].outputs
    assert Path(output["text"].strip()).resolve() == Path(sys.prefix).resolve(), (
        f"the {KERNEL_NAME!r} kernel runs in {output['text'].strip()}, the tests in {sys.prefix}; "
        "run pytest from the project's virtualenv (ipykernel installed there)"
    )


@pytest.mark.notebook
@pytest.mark.parametrize("path", NOTEBOOKS, ids=[path.name for path in NOTEBOOKS])
def test_notebook_executes(path: Path, kernel):
    before = path.read_bytes()
    nb = _nbformat().read(path, as_version=4)
    _nbformat().validate(nb)
    try:
        _execute(nb, kernel)
    except _cell_error() as exc:
        pytest.fail(f"{path.name}: a cell raised\n{exc}", pytrace=False)
    assert path.read_bytes() == before, f"executing {path.name} modified the file on disk"
    unrendered = _unrendered_figures(nb)
    assert not unrendered, (
        f"{path.name}: {'; '.join(unrendered)} (show a Figure with IPython.display.display "
        "after `%matplotlib inline`, which registers the image formatter)"
    )


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[path.name for path in NOTEBOOKS])
def test_notebook_is_committed_clean(path: Path):
    """No outputs and no execution counts in the file (strip them before
    committing); read as plain JSON (``test_notebook_executes`` reads it with
    nbformat, whose schema validation costs seconds to import)."""
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    dirty = [
        index
        for index, cell in enumerate(cells)
        if cell["cell_type"] == "code" and (cell["outputs"] or cell["execution_count"] is not None)
    ]
    assert not dirty, (
        f"{path.name}: code cells {dirty} hold outputs or execution counts; clear them "
        "(e.g. `jupyter nbconvert --clear-output --inplace`) before committing"
    )
