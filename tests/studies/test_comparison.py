"""Several controllers on one scenario: impedance.studies.comparison (compare,
check_controllers, Comparison) and the metrics it tabulates. The command line
(`impedance compare`): tests/test_cli.py."""

from __future__ import annotations

import math
import sys

import numpy as np
import pytest

import impedance
from impedance import OutputError, ScenarioError, SimulationError, plotting
from impedance.resources import scenario_dir
from impedance.results.metrics import Metrics
from impedance.results.result import SimulationResult
from impedance.results.tables import COLUMNS, COMPARE_COLUMNS, metrics_table
from impedance.scenario import CONTROLLERS, controller_kinds, load_scenario
from impedance.studies.comparison import Comparison, check_controllers, compare
from tests.support.metrics_csv import read_metrics_csv
from tests.support.result_factory import E0, K_E, make_result

HORIZON = 6.0  # [s]: the "last 5 s" window is then (1, 6) s
N = np.array([1.0, -1.0]) / np.sqrt(2.0)
MAIN = controller_kinds(ablations=False)
"""The registered kinds but the ablations: compare's default, and the README's comparison."""


@pytest.fixture(scope="module")
def compared(tmp_path_factory) -> tuple:
    """The README's comparison, on a 6 s horizon, written to a folder."""
    out = tmp_path_factory.mktemp("compare")
    scenario = load_scenario(scenario_dir() / "paper.toml").with_overrides(
        {"simulation.horizon": HORIZON}
    )
    return out, compare(scenario, ["adaptive", "classical", "force-tracking"], out)


def _independent_summary(result: SimulationResult) -> dict[str, object]:
    """The table's numbers recomputed from the arrays, not through Metrics."""
    t = result.t
    late = t >= t[-1] - 5.0
    e = np.linalg.norm(result.e, axis=1)
    tw, ew = t[late], e[late]
    rms = math.sqrt(np.trapezoid(ew**2, tw) / (tw[-1] - tw[0]))
    return {
        "position_error_rms_window": rms,
        "position_error_max_window": float(ew.max()),
        "force_error_norm_max_run": float(np.linalg.norm(result.f_d - result.f, axis=1).max()),
        "normal_force_error_max_window": float(np.abs((result.f_d - result.f)[late] @ N).max()),
        "torque_max_run": np.abs(result.tau).max(axis=0).tolist(),  # per joint
    }


@pytest.mark.slow  # three 6 s runs and their figures
def test_compare_writes_every_run_the_tables_and_the_overlays(compared):
    out, comparison = compared
    assert isinstance(comparison, Comparison)
    assert comparison.failed == {}
    rows = read_metrics_csv(out / "metrics.csv")  # in SI units again
    assert [row["controller"] for row in rows] == list(MAIN)
    for row in rows:
        result = SimulationResult.load(out / row["controller"])
        assert result.scenario["controller"]["kind"] == row["controller"]
        assert result.controller == row["controller"]
        assert result.t[-1] == pytest.approx(HORIZON)
        for key, value in _independent_summary(result).items():
            stored = row[key]  # a number, or a list per joint
            assert stored == pytest.approx(value, rel=1e-9, abs=1e-12), key
        assert (float(row["window_start"]), float(row["window_end"])) == (HORIZON - 5.0, HORIZON)
        assert row["settling_time"] == ""  # none enters the 1 mm band here
        assert row["complete"] == "True"
    table = (out / "metrics.md").read_text()
    assert table == comparison.table + "\n"
    # turned on its side to fit 100 columns: a row per metric, a column per controller
    assert table.splitlines()[0] == "| metric | " + " | ".join(MAIN) + " |"
    assert max(len(line) for line in table.splitlines()) <= 100
    for key in COMPARE_COLUMNS:
        assert COLUMNS[key].header in table
    assert table.splitlines()[2].startswith("| window [s] |")
    for kind in ("position", "error", "force", "torque"):
        assert (out / f"overlay_{kind}.png").stat().st_size > 1000
        assert not (out / f"overlay_{kind}.svg").exists()  # SVG only when asked
    assert set(comparison.figures) == {"position", "error", "force", "torque"}
    assert comparison.figures.drawn == plotting.OVERLAY_KINDS  # written, so all drawn
    written = {p.relative_to(out).as_posix() for p in comparison.paths}
    assert {"metrics.md", "metrics.csv", "adaptive/result.npz", "overlay_force.png"} <= written
    assert all(p.exists() for p in comparison.paths)


@pytest.mark.slow  # three 6 s runs and their figures
def test_the_metrics_are_each_runs_with_the_constraint_normal(compared):
    """Comparison.metrics (which replaced the old summaries) are each result's
    Metrics with the normal-force error along the scenario's constraint normal."""
    _, comparison = compared
    assert list(comparison.metrics) == list(comparison.results) == list(MAIN)
    normal = load_scenario("paper").constraint_normal()
    for name, metrics in comparison.metrics.items():
        assert isinstance(metrics, Metrics)
        expected = comparison.results[name].metrics(normal=normal)
        assert metrics.row() == expected.row(), name
        assert math.isfinite(metrics.normal_force_error_max_window)
    table = metrics_table(comparison.metrics, COMPARE_COLUMNS, label="controller")
    assert comparison.table == table


@pytest.mark.slow  # three 6 s runs and their figures
def test_compare_refuses_to_overwrite_without_force(compared):
    out, _ = compared
    before = (out / "classical" / "result.npz").stat().st_mtime_ns
    with pytest.raises(OutputError, match="already holds a result") as info:
        compare("paper", ["classical"], out)
    assert "overwrite=True" in str(info.value)
    assert (out / "classical" / "result.npz").stat().st_mtime_ns == before


def test_compare_checks_every_output_folder_before_the_first_run(tmp_path):
    """A result in the last controller's folder stops the comparison before the
    first controller runs (and writes)."""
    target = tmp_path / "again"
    (target / "force-tracking").mkdir(parents=True)
    (target / "force-tracking" / "meta.json").write_text("{}")
    with pytest.raises(OutputError, match=r"force-tracking.*already holds a result"):
        compare("paper", CONTROLLERS, target)
    assert not (target / "adaptive" / "result.npz").exists()


def _partial_classical() -> dict:
    """A classical-only scenario: no [gains], no constraint normal; 0.2 s."""
    data = load_scenario("paper").data
    data = {**data, "controller": {**data["controller"], "kind": "classical"}}
    data["controller"] = {k: v for k, v in data["controller"].items() if k != "force_tracking"}
    data = {k: v for k, v in data.items() if k != "gains"}
    return {**data, "simulation": {**data["simulation"], "horizon": 0.2}}


def test_a_scenario_without_a_normal_has_no_normal_force_error():
    comparison = compare(_partial_classical(), ["classical"])
    assert comparison.figures.drawn == ()  # in memory: drawn when read
    assert comparison.figures["force"].get_suptitle().endswith("contact force")
    assert math.isnan(comparison.metrics["classical"].normal_force_error_max_window)
    assert comparison.table.splitlines()[0] == "| metric | classical |"
    assert "| normal-force error max, window [N] | n/a |" in comparison.table


def test_every_controllers_scenario_is_checked_before_the_first_run(tmp_path):
    with pytest.raises(ScenarioError, match=r"missing key 'gains\.Q_a'"):
        compare(_partial_classical(), ["classical", "adaptive"], tmp_path)
    assert not (tmp_path / "classical" / "result.npz").exists()


@pytest.mark.slow  # runs and writes
def test_overwrite_replaces_earlier_results(tmp_path):
    short = load_scenario("paper").with_overrides({"simulation.horizon": 0.1})
    compare(short, ["classical"], tmp_path, formats=())
    longer = short.with_overrides({"simulation.horizon": 0.2})
    with pytest.raises(OutputError):
        compare(longer, ["classical"], tmp_path, formats=())
    compare(longer, ["classical"], tmp_path, overwrite=True, formats=())
    assert SimulationResult.load(tmp_path / "classical").t[-1] == pytest.approx(0.2)


@pytest.mark.slow  # two 10 s runs
def test_the_force_tracking_row_reaches_the_normal_force_target():
    """On compare_normal_force.toml only the force-tracking law settles on 10 n N."""
    comparison = compare("compare_normal_force", ["classical", "force-tracking"], formats=())
    assert comparison.metrics["force-tracking"].normal_force_error_max_window < 0.1
    assert comparison.metrics["classical"].normal_force_error_max_window > 0.1
    assert comparison.paths == ()
    direct = impedance.simulate(
        load_scenario("compare_normal_force").with_overrides({"controller.kind": "classical"})
    )
    np.testing.assert_array_equal(comparison.results["classical"].tau, direct.tau)


def test_the_default_is_every_registered_controller_but_the_ablations(monkeypatch):
    seen = []

    def fake(scenario, **kwargs):
        seen.append(scenario["controller.kind"])
        return make_result(controller=scenario["controller.kind"])

    monkeypatch.setattr(sys.modules["impedance.studies.comparison"], "simulate", fake)
    comparison = compare("paper")
    assert seen == list(MAIN) == ["adaptive", "classical", "force-tracking"]
    assert list(comparison.results) == list(MAIN)
    assert set(CONTROLLERS) - set(MAIN) == {"adaptive-frozen", "adaptive-c-only"}


# ------------------------------------------------- the metrics and the table


def test_comparison_metrics_have_their_closed_forms():
    """result_factory: ``||e|| = sqrt(2) E0 exp(-t)`` and ``f_d - f = -K_E e``. With
    ``n = (1, 0)`` (given unnormalised as (2, 0)) the normal-force error is
    ``K_E E0 exp(-t)``, largest at the window's start t = 5 s; ``||e||`` leaves the
    1 mm band for good at ``t = ln(sqrt(2) E0 / 1 mm)``."""
    result = make_result(n_samples=20001)
    metrics = result.metrics(normal=np.array([2.0, 0.0]))
    assert metrics.window == (5.0, 10.0)
    assert metrics.normal_force_error_max_window == pytest.approx(
        K_E * E0 * math.exp(-5.0), rel=1e-12
    )
    assert metrics.position_error_max_window == pytest.approx(math.sqrt(2) * E0 * math.exp(-5.0))
    assert metrics.settling_time == pytest.approx(math.log(math.sqrt(2) * E0 / 1e-3), abs=1e-6)
    np.testing.assert_allclose(metrics.torque_max_run, [1.0, 2.0])  # tau_j = (j + 1) cos t
    rms = math.sqrt(2) * E0 * math.sqrt((math.exp(-10) - math.exp(-20)) / (2 * 5.0))
    assert metrics.position_error_rms_window == pytest.approx(rms, rel=1e-6)
    row = metrics.row()
    assert set(COMPARE_COLUMNS) <= set(row)
    assert list(row) == [
        "position_error_max_window",
        "position_error_rms_window",
        "force_error_max_window",
        "force_error_norm_max_window",
        "normal_force_error_max_window",
        "torque_max_window",
        "position_error_max_run",
        "force_error_norm_max_run",
        "torque_max_run",
        "position_error_final",
        "settling_time",
        "settling_tolerance",
        "complete",
        "message",
        "saturated_run",
        "window_start",
        "window_end",
    ]
    assert (row["window_start"], row["window_end"]) == (5.0, 10.0)
    # without a normal the normal-force error is not defined: nan, None in the row
    plain = result.metrics()
    assert math.isnan(plain.normal_force_error_max_window)
    assert plain.row()["normal_force_error_max_window"] is None


def test_compare_table_scales_to_millimetres_and_marks_incomplete_runs():
    done = make_result().metrics(normal=[1.0, 0.0])
    partial = make_result(complete=False, message="stopped").metrics(normal=[1.0, 0.0])
    table = metrics_table(
        {"a": done, "b": partial}, COMPARE_COLUMNS, label="controller", width=None
    )
    lines = table.splitlines()
    assert len(lines) == 4
    assert lines[0].startswith("| controller | window [s] | ‖e‖ rms, window [mm] |")
    assert lines[2].startswith(f"| a | 5–10 | {1e3 * done.position_error_rms_window:.4g} |")
    assert lines[3].startswith("| b (incomplete) |")


# ------------------------------------------------- runs that stop early


@pytest.mark.slow  # runs and writes figures
def test_a_run_that_stops_early_is_kept_and_reported(tmp_path, monkeypatch):
    module = sys.modules["impedance.studies.comparison"]
    real = module.simulate
    partial = make_result(controller="classical", complete=False, message="the solver failed")

    def failing(scenario, **kwargs):
        if scenario["controller.kind"] == "classical":
            raise SimulationError("stopped", t_fail=1.0, result=partial)
        return real(scenario, **kwargs)

    monkeypatch.setattr(module, "simulate", failing)
    short = load_scenario("paper").with_overrides({"simulation.horizon": 0.5})
    comparison = compare(short, ["classical", "force-tracking"], tmp_path, formats=())
    assert comparison.failed == {"classical": "the solver failed"}
    assert comparison.results["classical"] is partial
    assert "| classical (incomplete) |" in comparison.table
    assert not SimulationResult.load(tmp_path / "classical").complete
    assert SimulationResult.load(tmp_path / "force-tracking").complete


def test_a_run_that_cannot_start_stops_the_comparison(monkeypatch):
    """A SimulationError without a partial result has nothing to keep: it propagates."""

    def broken(scenario, **kwargs):
        raise SimulationError("no result", t_fail=0.0, result=None)

    monkeypatch.setattr(sys.modules["impedance.studies.comparison"], "simulate", broken)
    with pytest.raises(SimulationError, match="no result"):
        compare("paper", ["classical"])


@pytest.mark.parametrize(
    ("names", "match"),
    [
        ("adaptive,clasical", r"unknown controller 'clasical'; did you mean 'classical'\?"),
        ("pid", "known controllers: adaptive, classical, force-tracking"),
        ("adaptive,adaptive", "more than once"),
        ("", "expected a list"),
    ],
)
def test_bad_controller_names(names, match):
    with pytest.raises(ScenarioError, match=match):
        check_controllers(names.split(","))
    with pytest.raises(ScenarioError, match=match):
        compare("paper", names.split(","))


def test_check_controllers_strips_and_keeps_the_order():
    assert check_controllers([" classical", "adaptive "]) == ("classical", "adaptive")
    with pytest.raises(ScenarioError, match="expected a list"):
        check_controllers([])
