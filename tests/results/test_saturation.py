"""The saturation record (impedance.results.saturation), its warning line on the
command line, its table column and the torque figure's limits and shading."""

from __future__ import annotations

import math

import numpy as np
import pytest

import impedance
from impedance.cli.parser import main
from impedance.plotting.figures import torque_figure
from impedance.results.saturation import SaturationRecord, saturation_record
from impedance.scenario import load_scenario

JOINTS = ("a", "b", "c")


def _record(**kwargs) -> SaturationRecord:
    t = np.arange(5) * 0.1
    tau = np.array([[1.0, 0.0, 9.0]] * 5)
    tau[2:4, 0] = 3.0  # joint 1 beyond its 2 N m at t = 0.2, 0.3
    dq = np.zeros((5, 3))
    dq[4, 1] = -2.5  # joint 2 beyond its 2 rad/s at t = 0.4
    return saturation_record(
        t,
        tau,
        kwargs.get("effort", np.array([2.0, 5.0, np.inf])),
        dq,
        kwargs.get("velocity", np.array([2.0, 2.0, 2.0])),
        JOINTS,
        counts=kwargs.get("counts"),
    )


def test_the_record_counts_the_samples_beyond_each_limit():
    record = _record()
    assert record.fraction == [0.4, 0.0, 0.0]
    assert record.first_time == [pytest.approx(0.2, abs=0.0), None, None]
    assert record.peak == [1.5, 0.0, None]  # joint 3 has no limit: no ratio
    assert record.effort_limit == [2.0, 5.0, None]
    assert record.velocity_peak == [0.0, 1.25, 0.0]
    assert record.velocity_first_time == [None, 0.4, None]
    assert record.saturated
    assert record.velocity_exceeded
    assert record.cell() == "j1 40 %, j2 v"
    line = record.warning("run")
    assert line is not None
    assert line.count("\n") == 0
    assert "joint 1 (a) saturated at 2 N m for 40 % of the samples from t = 0.2 s" in line
    assert "joint 2 (b) exceeded its velocity limit from t = 0.4 s (peak 1.25" in line
    assert SaturationRecord.from_dict(record.as_dict()) == record


def test_the_sampled_modes_counts_are_of_its_control_instants():
    counts = (100, np.array([3, 0, 0]), np.array([0.05, math.nan, math.nan]))
    record = _record(counts=counts)
    assert record.fraction == [0.03, 0.0, 0.0]
    assert record.first_time == [0.05, None, None]
    assert record.counted_over == "control instants"
    assert record.peak[0] == 1.5  # the peak is of the samples


def test_a_record_without_limits_says_nothing():
    record = _record(effort=None, velocity=None)
    assert not record.saturated
    assert not record.velocity_exceeded
    assert record.warning("run") is None
    assert record.cell() == "no"
    assert record.effort_limit is None
    assert record.peak == [None] * 3


SATURATING = {"limits.torque": [30.0, 2.0], "simulation.horizon": 1.0}


@pytest.fixture(scope="module")
def runs():
    scenario = load_scenario("paper").with_overrides({"simulation.horizon": 1.0})
    return impedance.simulate(scenario), impedance.simulate(scenario.with_overrides(SATURATING))


def test_the_torque_figure_draws_the_limits_and_shades_the_saturated_intervals(runs):
    within, saturated = runs
    fig = torque_figure(saturated)
    first, second = fig.axes[:2]
    levels = sorted(float(line.get_ydata()[0]) for line in second.lines[1:])
    assert levels == [-2.0, 2.0]  # joint 2 reaches its 2 N m
    assert len(first.lines) == 1  # joint 1's 3 N m are 10 % of its 30 N m: not drawn
    mask = saturated.diagnostics["saturated"][:, 1] > 0
    stretches = int(np.sum(np.diff(np.concatenate(([0], mask.astype(int), [0]))) == 1))
    assert len(second.patches) == stretches > 0
    assert not first.patches
    x0 = min(p.get_x() for p in second.patches)
    assert x0 == saturated.t[np.argmax(mask)]
    plain = torque_figure(within)  # the paper arm's 1000 N m: nothing drawn
    assert all(len(ax.lines) == 1 and not ax.patches for ax in plain.axes[:2])


def test_the_run_table_has_a_saturated_column(runs):
    from impedance.results.tables import metrics_table

    within, saturated = runs
    table = metrics_table({"within": within.metrics(), "beyond": saturated.metrics()})
    row = next(line for line in table.splitlines() if line.startswith("| saturated"))
    assert row.split("|")[2].strip() == "no"
    assert row.split("|")[3].strip().startswith("j2 ")


def test_impedance_run_prints_one_warning_line_for_a_saturated_run(tmp_path, capsys):
    args = ["run", "paper", "--out", str(tmp_path / "run"), "--figures", "none"]
    sets = ["--set", "limits.torque=[30.0, 2.0]", "--set", "simulation.horizon=0.5"]
    assert main([*args, *sets]) == 0
    lines = [line for line in capsys.readouterr().err.splitlines() if "warning" in line]
    assert len(lines) == 1
    assert lines[0].startswith("warning: run 'paper' asked for more")
    assert main(["run", "paper", "--out", str(tmp_path / "free"), "--figures", "none",
                 "--set", "simulation.horizon=0.5"]) == 0  # fmt: skip
    assert "warning" not in capsys.readouterr().err


def test_impedance_compare_prints_one_warning_line_per_saturated_run(tmp_path, capsys):
    args = ["compare", "paper", "--out", str(tmp_path / "cmp"), "--figures", "none"]
    sets = ["--set", "limits.torque=[30.0, 2.0]", "--set", "simulation.horizon=0.5"]
    assert main([*args, "--controllers", "adaptive,classical", *sets]) == 0
    out = capsys.readouterr()
    lines = [line for line in out.err.splitlines() if line.startswith("warning: run")]
    assert [line.split("'")[1] for line in lines] == ["adaptive", "classical"]
    assert "saturated" in out.out  # the table's column
