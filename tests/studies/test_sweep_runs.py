"""One run of a sweep: impedance.studies.sweeps.runs (RunTask, execute, RunRecord,
the record files)."""

from __future__ import annotations

import json
import math
import pickle

import pytest

import impedance
from impedance import OutputError
from impedance.errors import SimulationError
from impedance.studies.sweeps import RunRecord, execute, plan_sweep
from impedance.studies.sweeps import runs as runs_module
from impedance.studies.sweeps.runs import finished_ids, read_record, record_path


def test_rows_are_the_metrics_of_independent_runs(serial, base):
    """A sweep row is the run's labels (run_id, grid values, seed) then
    Metrics.row() of the same run simulated directly, with the normal-force
    error along the scenario's constraint normal."""
    _, result = serial
    assert (result.ran, result.skipped, result.failed) == (4, 0, 0)
    row = result.rows[0]  # plan order: (band_limited, 0), (band_limited, 1), (rotating, 0), ...
    assert (row["disturbance.kind"], row["seed"]) == ("band_limited", 0)
    direct = impedance.simulate(base.with_overrides({"disturbance.kind": "band_limited"}))
    expected = direct.metrics(normal=base.constraint_normal()).row()
    assert {k: row[k] for k in expected} == expected
    assert list(row) == ["run_id", "disturbance.kind", "seed", *expected]
    assert row["normal_force_error_max_window"] is not None
    # the other seed is another run: the band-limited disturbance and sensor seeds changed
    assert result.rows[1]["seed"] == 1
    assert result.rows[1]["position_error_max_window"] != row["position_error_max_window"]


def test_execute_returns_the_record_of_one_task(base):
    (task,) = plan_sweep(base, {"gains.Q_a": [2.0]}).tasks
    pickle.dumps(task)  # a task crosses to the workers
    record = execute(task)
    assert isinstance(record, RunRecord)
    assert record.run_id == task.run_id
    assert record.row["run_id"] == task.run_id
    assert record.row["gains.Q_a"] == 2.0
    assert "seed" not in record.row  # no seeds: no seed column
    assert record.row["complete"] is True
    assert 0.0 < record.wall_time_s < 60.0
    json.dumps(record.row, allow_nan=False)  # the record is plain JSON


def test_a_run_that_stops_early_is_summarised_up_to_where_it_stopped(base):
    """A_hat(0) = -50 I drives the arm into a singularity at about 1.06 s."""
    (task,) = plan_sweep(base, {"gains.A_hat0": [-50.0], "simulation.horizon": [3.0]}).tasks
    record = execute(task)
    assert record.row["complete"] is False
    assert "singularity" in record.row["message"]
    assert 0.5 < record.row["window_end"] < 3.0
    assert record.row["position_error_max_run"] > 0.0


def test_a_run_that_cannot_start_gets_an_empty_row(base, monkeypatch):
    """A package error before any sample (here a SimulationError without a
    result): the row has every number empty and the message."""

    def broken(scenario, **kwargs):
        raise SimulationError("could not start", t_fail=0.0, result=None)

    monkeypatch.setattr(runs_module, "simulate", broken)
    (task,) = plan_sweep(base, {"gains.Q_a": [2.0]}).tasks
    record = execute(task)
    assert record.row["complete"] is False
    assert record.row["message"] == "could not start"
    assert record.row["position_error_rms_window"] is None
    assert record.row["window_start"] is None
    assert record.row["torque_max_run"] == []


def test_other_exceptions_propagate(base, monkeypatch):
    """A non-package exception in a run is a bug: not summarised, raised."""

    def bug(scenario, **kwargs):
        raise ZeroDivisionError("bug")

    monkeypatch.setattr(runs_module, "simulate", bug)
    (task,) = plan_sweep(base, {"gains.Q_a": [2.0]}).tasks
    with pytest.raises(ZeroDivisionError):
        execute(task)


def test_records_round_trip_and_a_bad_one_says_to_delete_it(serial, tmp_path):
    out, result = serial
    ids = finished_ids(out)
    assert ids == {row["run_id"] for row in result.rows}
    for row in result.rows:
        record = read_record(record_path(out, row["run_id"]))
        assert record.row == row
        assert math.isfinite(record.wall_time_s)
    assert finished_ids(tmp_path) == set()
    bad = record_path(tmp_path, "0123456789ab")
    bad.parent.mkdir(parents=True)
    bad.write_text("{not json")
    with pytest.raises(OutputError, match="delete it to run that run again") as info:
        read_record(bad)
    assert str(bad) in str(info.value)
    bad.write_text('{"run_id": "x"}')  # valid JSON, not a record
    with pytest.raises(OutputError, match="cannot read the run record"):
        read_record(bad)
