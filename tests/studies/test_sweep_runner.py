"""Running a planned sweep into a folder, resumably: impedance.studies.sweeps.runner
(run_sweep, sweep, SweepResult) and its files."""

from __future__ import annotations

import csv
import itertools
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from impedance.cli import main
from impedance.results.tables import COLUMNS, COMPARE_COLUMNS, rows_table
from impedance.studies.sweeps import SweepProgress, plan_sweep, run_sweep, sweep


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_the_folder_holds_every_table_and_the_plan(serial, base, grid):
    out, result = serial
    assert result.out == out
    with (out / "table.csv").open(newline="") as fh:
        table = list(csv.DictReader(fh))
    assert [r["run_id"] for r in table] == [r["run_id"] for r in result.rows]
    row = result.rows[0]
    rms = "position_error_rms_window"
    assert float(table[0][f"{rms} [mm]"]) == 1e3 * row[rms]  # the Markdown table's unit
    # per joint, as JSON
    assert json.loads(table[0]["torque_max_run [N m]"]) == row["torque_max_run"]
    assert (out / "summary_disturbance_kind.png").stat().st_size > 1000
    # table.md: the rows under the grid keys and the seed, in the comparison's columns
    markdown = (out / "table.md").read_text()
    assert markdown == result.table + "\n"
    assert result.table == rows_table(result.rows, ["disturbance.kind", "seed"], COMPARE_COLUMNS)
    assert markdown.startswith("| disturbance.kind | seed | window [s] |")
    for key in COMPARE_COLUMNS:
        assert COLUMNS[key].header in markdown
    assert markdown.count("\n") == 2 + len(result.rows)
    plan = json.loads((out / "sweep.json").read_text())
    assert plan["runs"] == [r["run_id"] for r in result.rows]
    assert plan["grid"] == grid
    assert plan["seeds"] == 2
    assert plan["scenario"] == base.data
    assert plan["source"] == str(base.source)
    assert {p.name for p in result.paths} >= {
        "table.csv",
        "table.md",
        "table.parquet",
        "summary_disturbance_kind.png",
    }
    assert all(p.exists() for p in result.paths)


def test_parquet_table_matches(serial):
    pq = pytest.importorskip("pyarrow.parquet")
    out, result = serial
    assert pq.read_table(out / "table.parquet").to_pylist() == result.rows


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_a_finished_sweep_reruns_nothing(serial, base, grid, tmp_path):
    src, first = serial
    out = tmp_path / "copy"
    shutil.copytree(src, out)
    files = sorted((out / "runs").glob("*.json"))
    assert len(files) == 4
    stamps = [(p.stat().st_mtime_ns, p.read_bytes()) for p in files]
    again = sweep(base, grid, out, seeds=2, formats=())
    assert (again.ran, again.skipped) == (0, 4)
    assert again.rows == first.rows
    # the runs' own times, from their records, not this call's
    assert again.run_times_s == first.run_times_s
    assert all(0.0 < s < first.wall_time_s for s in first.run_times_s)
    assert [(p.stat().st_mtime_ns, p.read_bytes()) for p in files] == stamps


def test_a_finished_sweep_keeps_its_figures_and_draws_the_missing(serial, base, grid, tmp_path):
    """Nothing ran: the summary figures drawn from the same records are kept
    (not drawn again) and returned; a format not there yet, or a figure
    removed, is drawn."""
    src, first = serial
    out = tmp_path / "copy"
    shutil.copytree(src, out)
    png = out / "summary_disturbance_kind.png"
    stamp = (png.stat().st_mtime_ns, png.read_bytes())
    again = sweep(base, grid, out, seeds=2)
    assert again.ran == 0
    assert png in again.paths
    assert (png.stat().st_mtime_ns, png.read_bytes()) == stamp
    both = sweep(base, grid, out, seeds=2, formats=("png", "svg"))
    svg = out / "summary_disturbance_kind.svg"
    assert svg.stat().st_size > 1000
    assert {png, svg} <= set(both.paths)
    assert png.stat().st_mtime_ns != stamp[0]  # drawn with the svg, from the same rows
    png.unlink()
    sweep(base, grid, out, seeds=2)
    assert png.stat().st_size > 1000
    drawn = png.stat().st_mtime_ns
    (out / "runs" / f"{first.rows[0]['run_id']}.json").unlink()  # a run to do again
    rerun = sweep(base, grid, out, seeds=2)
    assert rerun.ran == 1
    assert png.stat().st_mtime_ns != drawn  # a run ran: drawn anew


@pytest.mark.slow  # sweeps in subprocesses
def test_a_partly_done_sweep_runs_only_the_rest(serial, base, grid, tmp_path):
    src, first = serial
    out = tmp_path / "partial"
    shutil.copytree(src, out)
    dropped = first.rows[2]["run_id"]
    (out / "runs" / f"{dropped}.json").unlink()
    seen: list[SweepProgress] = []
    again = sweep(base, grid, out, seeds=2, progress=seen.append, formats=())
    assert (again.ran, again.skipped, again.failed) == (1, 3, 0)
    assert again.rows == first.rows
    assert seen == [SweepProgress(4, 4, 3, 1, 0, seen[0].elapsed_s)]
    assert again.throughput == pytest.approx(60.0 / again.wall_time_s)


@pytest.mark.slow  # sweeps in subprocesses
def test_progress_is_reported_after_every_run(base, tmp_path):
    seen: list[SweepProgress] = []
    plan = plan_sweep(base, {"gains.Q_a": [1.5, 2.0, 2.5]})
    result = run_sweep(plan, tmp_path, progress=seen.append, formats=())
    assert [(p.done, p.total, p.skipped, p.ran, p.failed) for p in seen] == [
        (1, 3, 0, 1, 0),
        (2, 3, 0, 2, 0),
        (3, 3, 0, 3, 0),
    ]
    assert all(a.elapsed_s <= b.elapsed_s for a, b in itertools.pairwise(seen))
    assert result.ran == 3


@pytest.mark.slow  # sweeps in subprocesses
def test_an_incomplete_run_is_counted_and_marked(base, tmp_path):
    """A_hat(0) = -50 I: the run stops at a singularity (at about 1.06 s); the
    sweep goes on."""
    longer = base.with_overrides({"simulation.horizon": 1.5})
    result = sweep(longer, {"gains.A_hat0": [45.0, -50.0]}, tmp_path, formats=())
    assert (result.ran, result.failed) == (2, 1)
    assert [row["complete"] for row in result.rows] == [True, False]
    assert "| -50.0 (incomplete) |" in result.table


# --------------------------------------------------------------------------- interrupted


RUNS = 10


def _sweep_args(out: Path, workers: int) -> list[str]:
    values = ",".join(f"{0.6 + 0.05 * k:.2f}" for k in range(RUNS))
    return [
        "sweep",
        "paper",
        "--grid",
        f"mismatch.mass_scale={values}",
        "--set",
        "simulation.horizon=0.5",
        "--workers",
        str(workers),
        "--figures",
        "none",
        "--out",
        str(out),
    ]


@pytest.mark.slow  # sweeps in subprocesses
def test_a_killed_sweep_resumes_without_recomputing(tmp_path, capsys):
    """A sweep of two worker processes killed (SIGKILL, workers too) after three
    runs; the same sweep again, here in this process, runs only the rest."""
    runs = tmp_path / "runs"
    first = subprocess.Popen(
        [sys.executable, "-m", "impedance.cli", *_sweep_args(tmp_path, workers=2)],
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

    capsys.readouterr()
    assert main(_sweep_args(tmp_path, workers=1)) == 0
    err = capsys.readouterr().err
    assert f"{len(finished)} already done (skipped), {RUNS - len(finished)} to run" in err
    assert f"sweep: {RUNS - len(finished)} ran, {len(finished)} skipped" in err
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
