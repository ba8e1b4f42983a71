"""What a run writes and draws: ``simulate`` draws nothing, ``--figures none``
imports no plotting, and the CLI's figure names agree with the plotting layer."""

from __future__ import annotations

import subprocess
import sys

import pytest

from impedance import cli
from impedance.plotting.figures import FIGURE_KINDS


@pytest.fixture(scope="module")
def loaded(tmp_path_factory) -> dict[str, object]:
    """The modules one fresh interpreter has loaded after ``simulate`` from
    Python, then after an ``impedance run --figures none`` (one interpreter
    for both: neither imports what the other would hide), and that run's folder."""
    out = tmp_path_factory.mktemp("bare") / "bare"
    snapshot = "print('\\n'.join(sorted(sys.modules)) + '\\n--')"
    probe = (
        "import sys\n"
        "import impedance\n"
        "impedance.simulate(impedance.load_scenario('paper').with_overrides("
        "{'simulation.horizon': 0.05}))\n"
        f"{snapshot}\n"
        "import contextlib, io\n"
        "from impedance.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        f"    assert main(['run', 'paper', '--out', {str(out)!r}, '--figures', 'none',"
        " '--set', 'simulation.horizon=0.05']) == 0\n"
        f"{snapshot}\n"
    )
    proc = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, timeout=300, check=False
    )
    assert proc.returncode == 0, proc.stderr
    lists = [part.split() for part in proc.stdout.split("\n--\n")]
    return {"simulate": set(lists[0]), "run": set(lists[1]), "out": out}


def _plotting(modules: set[str]) -> set[str]:
    return {m for m in modules if m.startswith(("matplotlib", "impedance.plotting"))}


@pytest.mark.slow  # a fresh interpreter: left out of make test-fast
def test_simulate_draws_nothing(loaded):
    """A run from Python computes; drawing is the caller's choice: neither
    matplotlib nor the plotting layer is imported by simulate."""
    assert "impedance.sim.driver" in loaded["simulate"]  # it ran
    assert not _plotting(loaded["simulate"])


@pytest.mark.slow  # a fresh interpreter: left out of make test-fast
def test_a_run_without_figures_imports_no_plotting(loaded):
    assert "impedance.results.tables" in loaded["run"]
    assert not _plotting(loaded["run"])
    assert not [p for p in loaded["out"].iterdir() if p.suffix in (".png", ".svg")]


def test_the_cli_knows_every_figure_kind():
    assert tuple(FIGURE_KINDS) == cli.FIGURE_NAMES
