"""`impedance sweep` (impedance.sweep): plans, parallel runs, resuming, Dask."""

from __future__ import annotations

import csv
import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from impedance import InvalidInputError, ScenarioError
from impedance.cli import main
from impedance.compare import summarise
from impedance.scenario import load_scenario
from impedance.simulate import simulate
from impedance.sweep import (
    describe_executor,
    parse_grid,
    plan_sweep,
    run_sweep,
    summary_figures,
    sweep,
)

SHORT = {"simulation.horizon": 0.5}
GRID = {"disturbance.kind": ["band_limited", "rotating"]}


@pytest.fixture(scope="module")
def base():
    return load_scenario("paper").with_overrides(SHORT)


@pytest.fixture(scope="module")
def serial(base, tmp_path_factory):
    """2 grid points x 2 seeds in this process."""
    out = tmp_path_factory.mktemp("serial")
    return out, sweep(base, GRID, out, seeds=2)


@pytest.mark.parametrize(
    ("pending", "workers", "executor", "scheduler", "where"),
    [
        (8, 1, "process", None, "this process"),
        (1, 2, "process", None, "this process"),  # one run is not worth a worker
        (8, 2, "process", None, "2 worker processes"),
        (3, 8, "process", None, "3 worker processes"),  # no more workers than runs
        (8, 2, "dask", None, "a local Dask cluster"),
        (8, 2, "dask", "tcp://127.0.0.1:8786", "the Dask scheduler at tcp://127.0.0.1:8786"),
    ],
)
def test_describe_executor_says_where_run_sweep_runs(pending, workers, executor, scheduler, where):
    assert describe_executor(pending, workers, executor, scheduler) == where


# --------------------------------------------------------------------------- grid and plan


def test_parse_grid_splits_at_top_level_commas_and_parses_like_set():
    grid = parse_grid(
        [
            "mismatch.mass_scale=0.5, 1,2",
            "sensor.bias=[0, 0],[1.5, -1]",
            'disturbance.kind=none,"band_limited"',
        ]
    )
    assert grid == {
        "mismatch.mass_scale": [0.5, 1, 2],
        "sensor.bias": [[0, 0], [1.5, -1]],
        "disturbance.kind": ["none", "band_limited"],
    }


@pytest.mark.parametrize(
    ("items", "match"),
    [
        (["gains.Q_a"], "expects key=v1,v2"),
        (["=1,2"], "expects key=v1,v2"),
        (["gains.Q_a="], "has no values"),
        (["gains.Q_a=1,,2"], "empty value"),
        (["gains.Q_a=1", "gains.Q_a=2"], "given twice"),
    ],
)
def test_bad_grid_text(items, match):
    with pytest.raises(ScenarioError, match=match):
        parse_grid(items)


def test_plan_order_ids_and_what_the_seed_controls(base):
    plan = plan_sweep(base, {"disturbance.kind": ["none", "band_limited"]}, seeds=2)
    assert [(t.point["disturbance.kind"], t.seed) for t in plan.tasks] == [
        ("none", 0),
        ("none", 1),
        ("band_limited", 0),
        ("band_limited", 1),
    ]
    for task in plan.tasks:
        assert task.scenario["sensor"]["seed"] == task.seed
        expected = task.seed if task.point["disturbance.kind"] == "band_limited" else 0
        assert task.scenario["disturbance"]["seed"] == expected
    assert len({t.run_id for t in plan.tasks}) == 4
    again = plan_sweep(base, {"disturbance.kind": ["none", "band_limited"]}, seeds=2)
    assert [t.run_id for t in again.tasks] == [t.run_id for t in plan.tasks]
    # values are canonical: 1 and 1.0 are the same run, and the base scenario is in the id
    one = plan_sweep(base, {"mismatch.mass_scale": [1]}).tasks[0]
    assert one.point == {"mismatch.mass_scale": 1.0}
    assert one.run_id == plan_sweep(base, {"mismatch.mass_scale": [1.0]}).tasks[0].run_id
    longer = load_scenario("paper").with_overrides({"simulation.horizon": 0.6})
    assert plan_sweep(longer, {"mismatch.mass_scale": [1]}).tasks[0].run_id != one.run_id


@pytest.mark.parametrize(
    ("grid", "seeds", "match"),
    [
        ({}, None, "nothing to sweep"),
        ({"gains.Q_a": []}, None, "has no values"),
        ({"gains.Qa": [1.0]}, None, r"unknown key 'gains.Qa'; did you mean 'gains.Q_a'\?"),
        ({"nonsense.key": [1.0]}, None, "unknown key 'nonsense.key'"),
        ({"sensor.noise_std": [0.0, -1.0]}, None, r"grid point sensor.noise_std=-1.0: "),
        ({"sensor.seed": [1, 2]}, 2, "do not also put sensor.seed"),
        ({"mismatch.mass_scale": [1, 1.0]}, None, "describe the same run"),
        ({"gains.Q_a": [1.0]}, 0, "seeds must be an integer >= 1"),
    ],
)
def test_bad_plans_fail_before_any_work(base, grid, seeds, match):
    with pytest.raises(ScenarioError, match=match):
        plan_sweep(base, grid, seeds)


# --------------------------------------------------------------------------- running


def test_rows_are_the_summaries_of_independent_runs(serial, base):
    out, result = serial
    assert (result.ran, result.skipped, result.failed) == (4, 0, 0)
    row = result.rows[0]  # plan order: (band_limited, 0), (band_limited, 1), (rotating, 0), ...
    assert (row["disturbance.kind"], row["seed"]) == ("band_limited", 0)
    direct = simulate(base.with_overrides({"disturbance.kind": "band_limited"}))
    assert {k: row[k] for k in summarise(direct).row()} == summarise(direct).row()
    with (out / "table.csv").open(newline="") as fh:
        table = list(csv.DictReader(fh))
    assert [r["run_id"] for r in table] == [r["run_id"] for r in result.rows]
    assert float(table[0]["position_error_rms"]) == row["position_error_rms"]  # exact text
    assert (out / "summary_disturbance_kind.png").stat().st_size > 1000


def test_parquet_table_matches(serial):
    pq = pytest.importorskip("pyarrow.parquet")
    out, result = serial
    assert pq.read_table(out / "table.parquet").to_pylist() == result.rows


def test_rows_identical_with_two_worker_processes(serial, base, tmp_path):
    _, one = serial
    two = sweep(base, GRID, tmp_path, seeds=2, workers=2)
    assert two.ran == 4
    assert two.rows == one.rows


def test_rows_identical_on_a_dask_cluster(serial, base, tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    _, one = serial
    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
    ) as cluster:
        on_dask = sweep(
            base, GRID, tmp_path, seeds=2, executor="dask", scheduler=cluster.scheduler_address
        )
    assert on_dask.ran == 4
    assert on_dask.rows == one.rows


def test_a_finished_sweep_reruns_nothing(serial, base):
    out, first = serial
    files = sorted((out / "runs").glob("*.json"))
    stamps = [(p.stat().st_mtime_ns, p.read_bytes()) for p in files]
    again = sweep(base, GRID, out, seeds=2)
    assert (again.ran, again.skipped) == (0, 4)
    assert again.rows == first.rows
    # the runs' own times, from their records, not this call's
    assert again.run_times_s == first.run_times_s
    assert all(0.0 < s < first.wall_time_s for s in first.run_times_s)
    assert [(p.stat().st_mtime_ns, p.read_bytes()) for p in files] == stamps


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_unreachable_scheduler_fails_fast_with_its_address(tmp_path, capsys):
    pytest.importorskip("dask.distributed")
    address = f"tcp://127.0.0.1:{_free_port()}"
    start = time.monotonic()
    status = main(
        [
            "sweep",
            "paper",
            "--grid",
            "gains.Q_a=1.5",
            "--executor",
            "dask",
            "--scheduler",
            address,
            "--out",
            str(tmp_path),
        ]
    )
    err = capsys.readouterr().err
    assert time.monotonic() - start < 10.0
    assert status == 2
    assert f"cannot reach the Dask scheduler at {address!r}" in err
    assert not (tmp_path / "runs").exists()


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"workers": 0}, "workers must be an integer >= 1"),
        ({"executor": "threads"}, "executor must be one of process, dask"),
        ({"scheduler": "tcp://127.0.0.1:8786"}, "needs the dask executor"),
    ],
)
def test_bad_executor_settings(base, tmp_path, kwargs, match):
    plan = plan_sweep(base, {"gains.Q_a": [1.5]})
    with pytest.raises(InvalidInputError, match=match):
        run_sweep(plan, tmp_path, **kwargs)


def test_cli_bad_grid_key_is_one_line(capsys, tmp_path):
    status = main(["sweep", "paper", "--grid", "gains.Qa=1,2", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert status == 2
    assert err.count("\n") == 1
    assert "did you mean 'gains.Q_a'?" in err


# --------------------------------------------------------------------------- interrupted


RUNS = 10


def _sweep_command(out: Path) -> list[str]:
    values = ",".join(f"{0.6 + 0.05 * k:.2f}" for k in range(RUNS))
    return [
        sys.executable,
        "-m",
        "impedance.cli",
        "sweep",
        "paper",
        "--grid",
        f"mismatch.mass_scale={values}",
        "--set",
        "simulation.horizon=0.5",
        "--workers",
        "2",
        "--out",
        str(out),
    ]


def test_a_killed_sweep_resumes_without_recomputing(tmp_path):
    runs = tmp_path / "runs"
    first = subprocess.Popen(
        _sweep_command(tmp_path),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,  # its own process group: the kill takes its workers too
    )
    deadline = time.monotonic() + 120.0
    try:
        while len(list(runs.glob("*.json"))) < 3:
            assert first.poll() is None, "the sweep ended before it could be killed"
            assert time.monotonic() < deadline, "no run finished in time"
            time.sleep(0.01)
    finally:
        os.killpg(first.pid, signal.SIGKILL)
        first.wait(timeout=30)
    finished = {p.name: (p.stat().st_mtime_ns, p.read_bytes()) for p in runs.glob("*.json")}
    assert 3 <= len(finished) < RUNS

    second = subprocess.run(
        _sweep_command(tmp_path), capture_output=True, text=True, timeout=300, check=False
    )
    assert second.returncode == 0, second.stderr
    assert f"{len(finished)} already done (skipped), {RUNS - len(finished)} to run" in second.stderr
    assert f"sweep: {RUNS - len(finished)} ran, {len(finished)} skipped" in second.stderr
    for name, stamp in finished.items():
        path = runs / name
        assert (path.stat().st_mtime_ns, path.read_bytes()) == stamp
    with (tmp_path / "table.csv").open(newline="") as fh:
        table = list(csv.DictReader(fh))
    assert len(table) == RUNS
    assert {f"{row['run_id']}.json" for row in table} == {p.name for p in runs.glob("*.json")}
    assert [float(row["mismatch.mass_scale"]) for row in table] == [
        round(0.6 + 0.05 * k, 2) for k in range(RUNS)
    ]
    plan = json.loads((tmp_path / "sweep.json").read_text())
    assert plan["runs"] == [row["run_id"] for row in table]


def test_summary_figures_only_for_keys_that_vary(serial):
    """A key with one value would give a figure with one abscissa: it is left out,
    and with no varying key the numbers are drawn against the seed."""
    _, result = serial
    rows = [{**row, "constant.key": 1.0} for row in result.rows]
    figures = summary_figures(rows, ["disturbance.kind", "constant.key"])
    assert list(figures) == ["disturbance_kind"]
    one_kind = [row for row in rows if row["disturbance.kind"] == "band_limited"]
    assert list(summary_figures(one_kind, ["disturbance.kind", "constant.key"])) == ["seed"]
    unseeded = [{k: v for k, v in row.items() if k != "seed"} for row in one_kind[:1]]
    assert list(summary_figures(unseeded, ["disturbance.kind"])) == ["disturbance_kind"]
