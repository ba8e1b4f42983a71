"""A sweep folder holds one sweep (impedance.studies.sweeps.runner:
check_sweep_folder, clear_sweep_folder, run_sweep's ``overwrite``): the same
sweep resumes, a different one is refused naming the way to replace it, and
replacing starts the folder clean; stale temporary files of a killed save go."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from impedance.cli import main
from impedance.errors import InvalidInputError, OutputError, OutputExistsError
from impedance.io import TEMP_SUFFIX
from impedance.scenario import load_scenario
from impedance.studies.sweeps import (
    SWEEP_FORMAT,
    check_sweep_folder,
    clear_sweep_folder,
    plan_sweep,
    run_sweep,
)

TINY = {"simulation.horizon": 0.05}

NO_FIGURES = ()
"""What the sweeps of the folder tests draw: nothing (their summary figures cost
0.3 s each; tests/studies/test_sweep_runner.py checks them)."""


@pytest.fixture(scope="module")
def tiny():
    return load_scenario("paper").with_overrides(TINY)


def _listing(folder):
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))


def _dead_pid() -> int:
    """The pid of a process that has exited (and been reaped)."""
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


@pytest.mark.slow  # sweeps that run and write
def test_the_same_sweep_resumes(tiny, tmp_path):
    plan = plan_sweep(tiny, {"gains.Q_a": [1.5, 2.0]})
    first = run_sweep(plan, tmp_path, formats=NO_FIGURES)
    assert (first.ran, first.skipped) == (2, 0)
    before = {p: (tmp_path / p).read_bytes() for p in _listing(tmp_path) if "runs/" in p}
    assert check_sweep_folder(plan, tmp_path) == tmp_path
    again = run_sweep(plan_sweep(tiny, {"gains.Q_a": [1.5, 2.0]}), tmp_path, formats=NO_FIGURES)
    assert (again.ran, again.skipped) == (0, 2)
    assert {p: (tmp_path / p).read_bytes() for p in before} == before
    assert json.loads((tmp_path / "sweep.json").read_text())["format"] == SWEEP_FORMAT


@pytest.mark.slow  # sweeps that run and write
@pytest.mark.parametrize(
    ("grid", "seeds", "what"),
    [
        ({"gains.Q_a": [1.5, 3.0]}, None, "(its grid and runs differ)"),
        ({"gains.Q_b": [1.5, 2.0]}, None, "(its grid and runs differ)"),
        ({"gains.Q_a": [1.5, 2.0]}, 2, "(its seeds and runs differ)"),
    ],
)
def test_a_different_sweep_is_refused_before_any_run(tiny, tmp_path, grid, seeds, what):
    run_sweep(plan_sweep(tiny, {"gains.Q_a": [1.5, 2.0]}), tmp_path, formats=NO_FIGURES)
    before = {p: (tmp_path / p).read_bytes() for p in _listing(tmp_path) if "." in p}
    other = plan_sweep(tiny, grid, seeds)
    with pytest.raises(OutputExistsError, match="holds a different sweep") as info:
        run_sweep(other, tmp_path)
    assert what in str(info.value)
    assert str(info.value).endswith("pass overwrite=True to replace it")
    assert {p: (tmp_path / p).read_bytes() for p in _listing(tmp_path) if "." in p} == before


@pytest.mark.slow  # sweeps that run and write
def test_another_base_scenario_is_a_different_sweep(tiny, tmp_path):
    run_sweep(plan_sweep(tiny, {"gains.Q_a": [1.5]}), tmp_path, formats=NO_FIGURES)
    other = tiny.with_overrides({"force.desired": [4.0, 4.0]})
    with pytest.raises(OutputExistsError, match="its runs differ: another base scenario"):
        run_sweep(plan_sweep(other, {"gains.Q_a": [1.5]}), tmp_path)


@pytest.mark.slow  # sweeps that run and write
def test_overwrite_starts_the_folder_clean(tiny, tmp_path):
    """The old records, tables and summary figures go; a file of the user's stays."""
    run_sweep(plan_sweep(tiny, {"gains.Q_a": [1.5, 2.0]}), tmp_path)
    (tmp_path / "notes.txt").write_text("mine")
    old_records = set((tmp_path / "runs").iterdir())
    result = run_sweep(
        plan_sweep(tiny, {"mismatch.mass_scale": [0.8, 1.2]}), tmp_path, overwrite=True
    )
    assert (result.ran, result.skipped) == (2, 0)
    records = set((tmp_path / "runs").iterdir())
    assert len(records) == 2
    assert not records & old_records
    assert sorted(p.name for p in tmp_path.glob("summary_*.png")) == [
        "summary_mismatch_mass_scale.png"
    ]
    assert (tmp_path / "notes.txt").read_text() == "mine"
    header = (tmp_path / "table.csv").read_text().splitlines()[0]
    assert "mismatch.mass_scale" in header
    assert "gains.Q_a" not in header


def test_clear_removes_only_what_a_sweep_writes(tmp_path):
    (tmp_path / "runs").mkdir()
    for name in ("sweep.json", "table.csv", "table.md", "table.parquet", "summary_k.png"):
        (tmp_path / name).write_text("x")
    (tmp_path / "runs" / "abc.json").write_text("{}")
    (tmp_path / "runs" / "keep.txt").write_text("x")
    (tmp_path / "result.npz").write_text("x")
    removed = clear_sweep_folder(tmp_path)
    assert len(removed) == 6
    assert _listing(tmp_path) == ["result.npz", "runs", "runs/keep.txt"]
    assert clear_sweep_folder(tmp_path / "missing") == []


def test_a_folder_of_other_files_is_refused(tiny, tmp_path):
    (tmp_path / "result.npz").write_text("not a sweep")
    plan = plan_sweep(tiny, {"gains.Q_a": [1.5]})
    with pytest.raises(
        OutputExistsError, match=r"holds files of no sweep \(result\.npz; no sweep\.json\)"
    ):
        check_sweep_folder(plan, tmp_path)
    (tmp_path / "result.npz").unlink()
    assert check_sweep_folder(plan, tmp_path) == tmp_path  # empty: fine
    afile = tmp_path / "afile"
    afile.write_text("x")
    with pytest.raises(OutputError, match="it is a file, not a folder"):
        check_sweep_folder(plan, afile)


def test_a_sweep_of_another_version_or_unreadable_is_refused(tiny, tmp_path):
    plan = plan_sweep(tiny, {"gains.Q_a": [1.5]})
    old = {"scenario": tiny.data, "grid": {"gains.Q_a": [1.5]}, "seeds": None, "runs": []}
    (tmp_path / "sweep.json").write_text(json.dumps(old))
    with pytest.raises(OutputExistsError, match=r"another version of impedance \(format '1'"):
        check_sweep_folder(plan, tmp_path)
    (tmp_path / "sweep.json").write_bytes(b"\xff\xfe not json")
    with pytest.raises(OutputExistsError, match=r"sweep\.json cannot be read"):
        check_sweep_folder(plan, tmp_path)
    assert check_sweep_folder(plan, tmp_path, overwrite=True) == tmp_path


@pytest.mark.slow  # sweeps that run and write
def test_stale_temporary_files_are_removed_by_the_next_sweep(tiny, tmp_path):
    """A save killed in a process that no longer runs leaves a hidden temp file;
    the next sweep into the folder removes it (and keeps one of a live process)."""
    plan = plan_sweep(tiny, {"gains.Q_a": [1.5]})
    run_sweep(plan, tmp_path, formats=NO_FIGURES)
    dead, alive = _dead_pid(), os.getppid()
    stale = tmp_path / f".table.csv.{dead}.0123abcd{TEMP_SUFFIX}"
    stale_record = tmp_path / "runs" / f".x.json.{dead}.deadbeef{TEMP_SUFFIX}"
    live = tmp_path / f".table.md.{alive}.0123abcd{TEMP_SUFFIX}"
    lookalike = tmp_path / f".notes.{dead}.xyz{TEMP_SUFFIX}"  # not the package's pattern
    for path in (stale, stale_record, live, lookalike):
        path.write_text("partial")
    run_sweep(plan, tmp_path, formats=NO_FIGURES)
    assert not stale.exists()
    assert not stale_record.exists()
    assert live.exists()
    assert lookalike.exists()


@pytest.mark.slow  # sweeps that run and write
def test_cli_sweep_into_a_different_sweep_names_force(tmp_path, capsys):
    out = tmp_path / "sweep"
    argv = ["sweep", "paper", "--set", "simulation.horizon=0.05", "--out", str(out)]
    assert main([*argv, "--grid", "gains.Q_a=1.5,2", "--figures", "none"]) == 0
    assert (out / "table.md").exists()
    assert not list(out.glob("summary_*"))  # --figures none
    (out / "runs" / f".r.json.{_dead_pid()}.00000000{TEMP_SUFFIX}").write_text("partial")
    capsys.readouterr()
    assert main([*argv, "--grid", "gains.Q_b=1.5,2"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("impedance sweep: error: ")
    assert "holds a different sweep (its grid and runs differ); pass --force to replace it" in err
    assert "overwrite=True" not in err
    assert err.count("\n") == 1
    assert main([*argv, "--grid", "gains.Q_b=1.5,2", "--force"]) == 0
    err = capsys.readouterr().err
    assert "0 already done (skipped), 2 to run" in err
    assert len(list((out / "runs").iterdir())) == 2  # the stale temp file went too
    assert [p.name for p in out.glob("summary_*.png")] == ["summary_gains_Q_b.png"]
    # the same sweep again resumes without --force
    assert main([*argv, "--grid", "gains.Q_b=1.5,2", "--figures", "none"]) == 0
    assert "2 already done (skipped), 0 to run" in capsys.readouterr().err


def test_a_bad_figure_format_is_refused_before_any_run(tiny, tmp_path):
    with pytest.raises(InvalidInputError, match=r"sweep: unsupported format\(s\) 'jpg'"):
        run_sweep(plan_sweep(tiny, {"gains.Q_a": [1.5]}), tmp_path, formats=("jpg",))
    assert not any(tmp_path.iterdir())
