"""What a run writes and draws: ``simulate`` draws nothing, ``--figures none``
imports no plotting, and the CLI's figure names agree with the plotting layer."""

from __future__ import annotations

import subprocess
import sys

import pytest

from impedance import cli
from impedance.plotting.figures import FIGURE_KINDS


def _modules_after(code: str) -> set[str]:
    """The modules a fresh interpreter has loaded after running ``code``."""
    probe = f"{code}\nimport sys\nprint('\\n'.join(sorted(sys.modules)))"
    proc = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, timeout=300, check=False
    )
    assert proc.returncode == 0, proc.stderr
    return set(proc.stdout.split())


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_simulate_draws_nothing():
    """A run from Python computes; drawing is the caller's choice: neither
    matplotlib nor the plotting layer is imported by simulate."""
    loaded = _modules_after(
        "import impedance\n"
        "impedance.simulate(impedance.load_scenario('paper').with_overrides("
        "{'simulation.horizon': 0.05}))"
    )
    assert "impedance.sim.driver" in loaded  # it ran
    assert not {m for m in loaded if m.startswith(("matplotlib", "impedance.plotting"))}


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_a_run_without_figures_imports_no_plotting(tmp_path):
    out = tmp_path / "bare"
    loaded = _modules_after(
        "from impedance.cli import main\n"
        f"assert main(['run', 'paper', '--out', {str(out)!r}, '--figures', 'none',"
        " '--set', 'simulation.horizon=0.05']) == 0"
    )
    assert "impedance.results.tables" in loaded
    assert not {m for m in loaded if m.startswith(("matplotlib", "impedance.plotting"))}
    assert not [p for p in out.iterdir() if p.suffix in (".png", ".svg")]


def test_the_cli_knows_every_figure_kind():
    assert tuple(FIGURE_KINDS) == cli.FIGURE_NAMES
