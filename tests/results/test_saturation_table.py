"""docs/real-arms.md's table of peak |τ|/limit per joint per controller is the one
benchmarks/saturation_table.py renders from its record (benchmarks/saturation_peaks.json),
the record covers every bundled Panda and UR5 scenario under the three controllers, and
a run of it reproduces its row."""

from __future__ import annotations

import importlib.util
import json

import pytest

from impedance.resources import bundled_scenarios
from impedance.results.saturation import saturation_of
from tests.support.shared_runs import shared_run
from tests.support.tolerance import integrated

ROOT = __import__("pathlib").Path(__file__).resolve().parents[2]


def _script():
    spec = importlib.util.spec_from_file_location(
        "saturation_table", ROOT / "benchmarks" / "saturation_table.py"
    )
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def rows():
    return json.loads((ROOT / "benchmarks" / "saturation_peaks.json").read_text())


def test_the_page_shows_the_record(rows):
    script = _script()
    text = (ROOT / "docs" / "real-arms.md").read_text()
    start, end = script.MARKERS
    shown = text[text.index(start) + len(start) : text.index(end)].strip()
    assert shown == script.render(rows)


def test_the_record_covers_every_real_arm_scenario_and_controller(rows):
    arms = {name for name in bundled_scenarios() if name.startswith(("panda_", "ur5_"))}
    assert set(_script().scenarios()) == arms
    assert {(r["scenario"], r["controller"]) for r in rows} == {
        (s, c) for s in arms for c in ("adaptive", "classical", "force-tracking")
    }
    for row in rows:  # a peak above its limit is a saturation, and only then
        for peak, share in zip(row["peak"], row["fraction"], strict=True):
            assert (peak is not None and peak > 1.0) == (share > 0.0), row


@pytest.mark.slow  # a 12 s Panda run
@pytest.mark.numerics
def test_a_run_reproduces_its_row(rows):
    row = next(r for r in rows if (r["scenario"], r["controller"]) == ("panda_plane", "adaptive"))
    record = saturation_of(shared_run("panda_plane"))  # test_arms.py's run
    assert record is not None
    assert record.effort_limit == row["effort_limit"]
    for now, then, limit in zip(record.peak, row["peak"], row["effort_limit"], strict=True):
        # a peak torque of an integrated run: the integrator's tolerance, in N m
        assert now * limit == pytest.approx(then * limit, abs=integrated(then * limit, 1e-6, 1e-6))
