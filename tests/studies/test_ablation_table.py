"""benchmarks/ablation.py, the generator of docs/baselines.md's ablation tables:
one row per controller kind, the estimates' movement, and the verdict line."""

from __future__ import annotations

import pytest

from benchmarks.ablation import KINDS, designed, table


@pytest.mark.slow  # five 0.3 s runs
def test_the_table_has_a_row_per_kind_and_a_verdict():
    text = table("paper", {"simulation.horizon": 0.3})
    lines = text.splitlines()
    assert lines[0].startswith("#### `paper`, `simulation.horizon = 0.3`")
    rows = [line for line in lines if line.startswith("| ") and not line.startswith("| contr")]
    assert [row.split(" | ")[0][2:] for row in rows] == list(KINDS)
    cells = {row.split(" | ")[0][2:]: row.split(" | ") for row in rows}
    assert cells["adaptive-frozen"][5:8] == ["0", "0", "0"]  # ΔÂ, ΔB̂, Δĉ
    assert cells["adaptive-c-only"][5:7] == ["0", "0"]
    assert cells["adaptive-c-only"][7] != "0"
    assert cells["classical"][5] == "n/a"
    assert lines[-1].startswith("Ablation: frozen - adaptive = ")
    assert "ĉ alone gives" in lines[-1]


def test_the_design_option_gives_the_papers_P_from_the_papers_Q():
    """design_from_Q with the paper's Q = diag(1000, 259.9) returns its P_1, P_2."""
    values = designed("1000,259.9", ["paper"], {})
    assert values["gains.P_1"] == pytest.approx(1.25, rel=1e-3)
    assert values["gains.P_2"] == pytest.approx(6.56, rel=1e-3)
