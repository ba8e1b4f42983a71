"""Where a sweep's runs are done: impedance.studies.sweeps.executors (this
process, worker processes, Dask), with the same rows everywhere."""

from __future__ import annotations

import pytest

from impedance import InvalidInputError, SimulationError
from impedance.studies.sweeps import (
    EXECUTORS,
    check_executor,
    describe_executor,
    plan_sweep,
    run_sweep,
    sweep,
)
from impedance.studies.sweeps import executors as executors_module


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
    if executor == "process":
        assert executors_module.runs_here(pending, workers) == (where == "this process")


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"workers": 0}, "workers: expected an integer >= 1, got 0"),
        ({"workers": 1.5}, "workers: expected an integer"),
        ({"executor": "threads"}, r"executor: must be one of \['process', 'dask'\]"),
        ({"scheduler": "tcp://127.0.0.1:8786"}, "needs the dask executor"),
    ],
)
def test_bad_executor_settings(base, tmp_path, kwargs, match):
    plan = plan_sweep(base, {"gains.Q_a": [1.5]})
    with pytest.raises(InvalidInputError, match=match):
        run_sweep(plan, tmp_path, **kwargs)
    assert list(tmp_path.iterdir()) == []  # refused before writing anything
    settings = {"workers": 1, "executor": "process", "scheduler": None, **kwargs}
    with pytest.raises(InvalidInputError, match=match):
        check_executor(settings["workers"], settings["executor"], settings["scheduler"])


def test_the_executors():
    assert EXECUTORS == ("process", "dask")


@pytest.mark.slow  # over 0.4 s: left out of make test-fast
def test_one_worker_runs_in_this_process(base, tmp_path, monkeypatch):
    """workers=1 never starts a pool (the runs' pids are this process's)."""

    def no_pool(*args, **kwargs):
        raise AssertionError("a process pool was started")

    monkeypatch.setattr(executors_module, "ProcessPoolExecutor", no_pool)
    result = sweep(base, {"gains.Q_a": [1.5, 2.0]}, tmp_path, workers=1, formats=())
    assert result.ran == 2


@pytest.mark.slow  # a pool of two processes starts
def test_rows_identical_with_two_worker_processes(serial, base, grid, tmp_path, monkeypatch):
    _, one = serial
    pools = []
    real = executors_module._processes
    monkeypatch.setattr(
        executors_module,
        "_processes",
        lambda tasks, workers: pools.append(workers) or real(tasks, workers),
    )
    two = sweep(base, grid, tmp_path, seeds=2, workers=2, formats=())
    assert pools == [2]  # the runs went to a pool of two worker processes
    assert two.ran == 4
    assert two.rows == one.rows


@pytest.mark.slow  # a local cluster's scheduler and worker process start in ~3 s
def test_rows_identical_on_a_dask_cluster(serial, base, grid, tmp_path):
    """A scheduler and one worker process (a second adds only its start)."""
    distributed = pytest.importorskip("dask.distributed")
    _, one = serial
    with distributed.LocalCluster(
        n_workers=1,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
    ) as cluster:
        on_dask = sweep(
            base,
            grid,
            tmp_path,
            seeds=2,
            executor="dask",
            scheduler=cluster.scheduler_address,
            formats=(),
        )
    assert on_dask.ran == 4
    assert on_dask.rows == one.rows


def test_a_dead_worker_is_a_simulation_error_saying_to_resume(base, tmp_path, monkeypatch):
    from concurrent.futures.process import BrokenProcessPool

    class Broken:
        def __init__(self, *args, **kwargs):
            pass

        def submit(self, *args, **kwargs):
            raise BrokenProcessPool("a worker died")

        def shutdown(self, *args, **kwargs):
            pass

    monkeypatch.setattr(executors_module, "ProcessPoolExecutor", Broken)
    with pytest.raises(SimulationError, match="a sweep worker process died") as info:
        sweep(base, {"gains.Q_a": [1.5, 2.0]}, tmp_path, workers=2)
    assert "rerun to resume" in str(info.value)
