"""`impedance compare` and the run summaries it tabulates (impedance.compare)."""

from __future__ import annotations

import csv
import math
import sys

import numpy as np
import pytest
from result_factory import E0, K_E, make_result

from impedance import OutputError, ScenarioError, SimulationError
from impedance.cli import main
from impedance.compare import (
    SUMMARY_COLUMNS,
    check_controllers,
    compare,
    markdown_table,
    summarise,
)
from impedance.resources import scenario_dir
from impedance.result import SimulationResult
from impedance.scenario import CONTROLLERS, load_scenario
from impedance.simulate import simulate

HORIZON = 6.0  # [s]: the "last 5 s" window is then (1, 6) s
N = np.array([1.0, -1.0]) / np.sqrt(2.0)


@pytest.fixture(scope="module")
def compared(tmp_path_factory):
    """The README's command, on a 6 s horizon."""
    out = tmp_path_factory.mktemp("compare")
    argv = [
        "compare",
        str(scenario_dir() / "paper.toml"),
        "--controllers",
        "adaptive,classical,force-tracking",
        "--set",
        f"simulation.horizon={HORIZON}",
        "--out",
        str(out),
    ]
    return out, main(argv)


def _independent_summary(result: SimulationResult) -> dict[str, float]:
    """The table's numbers recomputed from the arrays, not through Metrics."""
    t = result.t
    late = t >= t[-1] - 5.0
    e = np.linalg.norm(result.e, axis=1)
    tw, ew = t[late], e[late]
    rms = math.sqrt(np.trapezoid(ew**2, tw) / (tw[-1] - tw[0]))
    return {
        "position_error_rms": rms,
        "position_error_max": float(ew.max()),
        "force_error_bound": float(np.linalg.norm(result.f_d - result.f, axis=1).max()),
        "normal_force_error": float(np.abs((result.f_d - result.f)[late] @ N).max()),
        "torque_peak": float(np.abs(result.tau).max()),
    }


def test_compare_writes_every_run_the_tables_and_the_overlays(compared, capsys):
    out, status = compared
    assert status == 0
    with (out / "metrics.csv").open(newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [row["controller"] for row in rows] == list(CONTROLLERS)
    for row in rows:
        result = SimulationResult.load(out / row["controller"])
        assert result.scenario["controller"]["kind"] == row["controller"]
        assert result.t[-1] == pytest.approx(HORIZON)
        for key, value in _independent_summary(result).items():
            assert float(row[key]) == pytest.approx(value, rel=1e-9, abs=1e-12), key
        assert (float(row["window_start"]), float(row["window_end"])) == (HORIZON - 5.0, HORIZON)
        assert row["settling_time"] == ""  # none enters the 1 mm band here
        assert row["complete"] == "True"
    table = (out / "metrics.md").read_text()
    assert table.count("\n") == 2 + len(CONTROLLERS)
    for column in SUMMARY_COLUMNS:
        assert column.header in table
    for kind in ("position", "error", "force", "torque"):
        for suffix in ("png", "svg"):
            assert (out / f"overlay_{kind}.{suffix}").stat().st_size > 1000


def test_compare_refuses_to_overwrite_without_force(compared, capsys):
    out, _ = compared
    before = (out / "classical" / "result.npz").stat().st_mtime_ns
    status = main(["compare", "paper", "--controllers", "classical", "--out", str(out)])
    err = capsys.readouterr().err
    assert status == 2
    assert "--force" in err
    assert err.count("\n") == 1
    assert (out / "classical" / "result.npz").stat().st_mtime_ns == before


def test_compare_checks_every_output_folder_before_the_first_run(tmp_path):
    """From Python too: a result in the last controller's folder stops the
    comparison before the first controller runs (and writes)."""
    target = tmp_path / "again"
    (target / "force-tracking").mkdir(parents=True)
    (target / "force-tracking" / "meta.json").write_text("{}")
    with pytest.raises(OutputError, match=r"force-tracking.*already holds a result"):
        compare("paper", CONTROLLERS, target)
    assert not (target / "adaptive" / "result.npz").exists()


def test_the_force_tracking_row_reaches_the_normal_force_target(tmp_path):
    """On compare_normal_force.toml only the force-tracking law settles on 10 n N."""
    comparison = compare("compare_normal_force", ["classical", "force-tracking"])
    assert comparison.summaries["force-tracking"].normal_force_error < 0.1
    assert comparison.summaries["classical"].normal_force_error > 0.1
    assert comparison.paths == ()
    direct = simulate(
        load_scenario("compare_normal_force").with_overrides({"controller.kind": "classical"})
    )
    np.testing.assert_array_equal(comparison.results["classical"].tau, direct.tau)


def test_summary_numbers_have_their_closed_forms():
    """result_factory: ``||e|| = sqrt(2) E0 exp(-t)`` and ``f_d - f = -K_E e``. With
    ``n = (1, 0)`` the normal-force error is ``K_E E0 exp(-t)``, largest at the
    window's start t = 5 s; ``||e||`` leaves the 1 mm band for good at
    ``t = ln(sqrt(2) E0 / 1 mm)``."""
    result = make_result(n_samples=20001)
    summary = summarise(result, normal=np.array([2.0, 0.0]))
    assert summary.window == (5.0, 10.0)
    assert summary.normal_force_error == pytest.approx(K_E * E0 * math.exp(-5.0), rel=1e-12)
    assert summary.position_error_max == pytest.approx(math.sqrt(2) * E0 * math.exp(-5.0))
    assert summary.settling_time == pytest.approx(math.log(math.sqrt(2) * E0 / 1e-3), abs=1e-6)
    assert summary.torque_peak == pytest.approx(2.0)  # tau_j = (j + 1) cos t
    rms = math.sqrt(2) * E0 * math.sqrt((math.exp(-10) - math.exp(-20)) / (2 * 5.0))
    assert summary.position_error_rms == pytest.approx(rms, rel=1e-6)
    row = summary.row()
    assert list(row) == [
        *(c.key for c in SUMMARY_COLUMNS),
        *("window_start", "window_end", "complete", "message"),
    ]
    assert (row["window_start"], row["window_end"]) == (5.0, 10.0)


def test_markdown_table_scales_to_millimetres_and_marks_incomplete_runs():
    done = summarise(make_result(), normal=[1.0, 0.0])
    partial = summarise(make_result(complete=False, message="stopped"), normal=[1.0, 0.0])
    table = markdown_table({"a": done, "b": partial})
    lines = table.splitlines()
    assert len(lines) == 4
    assert lines[0].startswith("| controller | window [s] | ‖e‖ rms [mm] |")
    assert lines[2].startswith(f"| a | 5–10 | {1e3 * done.position_error_rms:.4g} |")
    assert lines[3].startswith("| b (incomplete) |")


def test_a_run_that_stops_early_is_kept_and_reported(tmp_path, monkeypatch, capsys):
    module = sys.modules["impedance.simulate"]  # the package may export the function as well
    real = module.simulate
    partial = make_result(complete=False, message="the solver failed")

    def failing(scenario, **kwargs):
        if scenario["controller.kind"] == "classical":
            raise SimulationError("stopped", t_fail=1.0, result=partial)
        return real(scenario, **kwargs)

    monkeypatch.setattr(module, "simulate", failing)
    status = main(
        [
            "compare",
            "paper",
            "--controllers",
            "classical,force-tracking",
            "--set",
            "simulation.horizon=0.5",
            "--out",
            str(tmp_path),
        ]
    )
    captured = capsys.readouterr()
    assert status == 2
    assert "classical: the solver failed" in captured.err
    assert "| classical (incomplete) |" in captured.out
    assert not SimulationResult.load(tmp_path / "classical").complete
    assert SimulationResult.load(tmp_path / "force-tracking").complete


@pytest.mark.parametrize(
    ("names", "match"),
    [
        ("adaptive,clasical", r"unknown controller 'clasical'; did you mean 'classical'\?"),
        ("pid", "known controllers: adaptive, classical, force-tracking"),
        ("adaptive,adaptive", "more than once"),
        ("", "expected a list"),
    ],
)
def test_bad_controller_names(names, match, capsys):
    with pytest.raises(ScenarioError, match=match):
        check_controllers(names.split(","))
    status = main(["compare", "paper", "--controllers", names])
    err = capsys.readouterr().err
    assert status == 2
    assert err.count("\n") == 1
    assert err.startswith("impedance compare: error: ")
