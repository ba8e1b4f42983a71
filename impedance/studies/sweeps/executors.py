"""Where a sweep's runs are done: in this process, in worker processes, or on
a Dask cluster. Every executor yields :class:`~impedance.studies.sweeps.runs.RunRecord`
objects as the runs finish; only the caller writes files.

Workers are forked from this process when it runs a single thread (they start
at once, with the package and its compiled kernels already loaded), and
otherwise from a fork server that imported the package once (forking a
multi-threaded process, e.g. a Jupyter kernel, is unsafe); where neither
exists, spawned. ``"dask"`` submits to a ``dask.distributed`` scheduler
(``pip install 'impedance[dask]'``), or to a local cluster on 127.0.0.1.
"""

from __future__ import annotations

import multiprocessing
import threading
from collections.abc import Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from contextlib import ExitStack

from ..._validate import as_choice, as_integer
from ...errors import InvalidInputError, SimulationError
from .runs import RunRecord, RunTask, execute

__all__ = [
    "CONNECT_TIMEOUT",
    "EXECUTORS",
    "check_executor",
    "describe_executor",
    "records",
    "runs_here",
]

EXECUTORS = ("process", "dask")
"""The ways to run a sweep's runs."""

CONNECT_TIMEOUT = "3s"
"""How long to try to reach a Dask scheduler."""


def _in_process(tasks: Sequence[RunTask]) -> Iterator[RunRecord]:
    for task in tasks:
        yield execute(task)


def _worker_context() -> multiprocessing.context.BaseContext:
    """How worker processes start (see the module docstring): a spawned worker
    spends about a second importing NumPy, SciPy, Pinocchio and numba, which
    would be a tenth of a 64-run sweep."""
    methods = multiprocessing.get_all_start_methods()
    if "fork" in methods and threading.active_count() == 1:
        return multiprocessing.get_context("fork")
    if "forkserver" in methods:
        context = multiprocessing.get_context("forkserver")
        context.set_forkserver_preload(["impedance"])
        return context
    return multiprocessing.get_context("spawn")


def _processes(tasks: Sequence[RunTask], workers: int) -> Iterator[RunRecord]:
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=_worker_context())
    finished = False
    try:
        futures = [pool.submit(execute, task) for task in tasks]
        for future in as_completed(futures):
            yield future.result()
        finished = True
    except BrokenProcessPool as exc:
        raise SimulationError(
            f"a sweep worker process died ({exc}); the runs finished so far are kept, rerun "
            'to resume. In a script, call the sweep under `if __name__ == "__main__":` '
            "(spawned workers import the main module)"
        ) from None
    finally:
        # Every result is in when finished: the workers exit while the caller
        # writes the tables. On an error or interrupt, drop the queued runs and
        # do not wait for the others.
        pool.shutdown(wait=False, cancel_futures=not finished)


def _dask(tasks: Sequence[RunTask], workers: int, scheduler: str | None) -> Iterator[RunRecord]:
    try:
        from dask.distributed import Client, LocalCluster
        from dask.distributed import as_completed as dask_completed
    except ImportError:
        raise InvalidInputError(
            "the dask executor needs dask.distributed: pip install 'impedance[dask]'"
        ) from None
    with ExitStack() as stack:
        if scheduler is None:
            cluster = LocalCluster(
                n_workers=workers,
                threads_per_worker=1,
                processes=True,
                host="127.0.0.1",
                dashboard_address=None,
            )
            stack.enter_context(cluster)
            client = stack.enter_context(Client(cluster))
        else:
            try:
                client = stack.enter_context(Client(scheduler, timeout=CONNECT_TIMEOUT))
            except (OSError, ValueError, TimeoutError) as exc:
                raise InvalidInputError(
                    f"cannot reach the Dask scheduler at {scheduler!r} within {CONNECT_TIMEOUT}: "
                    f"{exc}. Check the address, or start one with `dask scheduler`"
                ) from None
        futures = [client.submit(execute, task, pure=False) for task in tasks]
        try:
            for future in dask_completed(futures):
                yield future.result()
        finally:
            client.cancel(futures)


def check_executor(workers: int, executor: str, scheduler: str | None) -> None:
    """Raise :class:`InvalidInputError` for a worker count below 1, an unknown
    executor, or a scheduler address without the dask executor."""
    as_integer(workers, "workers", low=1)
    as_choice(executor, "executor", EXECUTORS)
    if scheduler is not None and executor != "dask":
        raise InvalidInputError("a scheduler address needs the dask executor (--executor dask)")


def runs_here(pending: int, workers: int) -> bool:
    """Whether the process executor runs ``pending`` runs in this process."""
    return workers == 1 or pending <= 1


def describe_executor(pending: int, workers: int, executor: str, scheduler: str | None) -> str:
    """Where :func:`run_sweep` runs ``pending`` runs, in words (for messages)."""
    if executor == "dask":
        return f"the Dask scheduler at {scheduler}" if scheduler else "a local Dask cluster"
    if runs_here(pending, workers):
        return "this process"
    return f"{min(workers, pending)} worker processes"


def records(
    tasks: Sequence[RunTask], workers: int, executor: str, scheduler: str | None
) -> Iterator[RunRecord]:
    """The records of ``tasks`` as they finish, from the executor chosen."""
    if not tasks:
        return iter(())
    if executor == "dask":
        return _dask(tasks, workers, scheduler)
    if runs_here(len(tasks), workers):
        return _in_process(tasks)
    return _processes(tasks, min(workers, len(tasks)))
