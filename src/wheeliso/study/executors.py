"""Where chunks of designs are evaluated: here, one after the other, or on Dask.

An executor takes a picklable function and a list of chunks and yields
``(chunk index, result)`` as chunks finish (in any order; the evaluator puts rows back in
point order). :class:`SerialExecutor` runs them in this process;
:class:`DaskExecutor` submits each chunk as one task to a ``distributed`` client (a
``LocalCluster`` on this machine's cores by default, or an existing scheduler) with
``retries=``, so a chunk whose worker died runs again on another.
"""

from __future__ import annotations

import logging
import os
import warnings
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any, Protocol

__all__ = ["DaskExecutor", "Executor", "SerialExecutor", "dask_executor"]

log = logging.getLogger("wheeliso.study")


class Executor(Protocol):
    """Runs ``fn`` on each chunk; yields ``(index, fn(chunk))`` as chunks finish."""

    def map(self, fn: Callable[[Any], Any], chunks: Sequence[Any]) -> Iterator[tuple[int, Any]]:
        ...


class SerialExecutor:
    """Every chunk in this process, in order (``wheeliso study --serial``)."""

    description = "serial (this process)"

    def map(self, fn: Callable[[Any], Any], chunks: Sequence[Any]) -> Iterator[tuple[int, Any]]:
        for i, chunk in enumerate(chunks):
            yield i, fn(chunk)


class DaskExecutor:
    """Each chunk one task on a ``distributed.Client``, retried ``retries`` times."""

    def __init__(self, client: Any, retries: int, description: str) -> None:
        self.client = client
        self.retries = retries
        self.description = description

    def map(self, fn: Callable[[Any], Any], chunks: Sequence[Any]) -> Iterator[tuple[int, Any]]:
        from distributed import as_completed

        if not chunks:
            return
        futures = self.client.map(fn, list(chunks), retries=self.retries, pure=False)
        index = {f.key: i for i, f in enumerate(futures)}
        try:
            for future in as_completed(futures):
                yield index[future.key], future.result()
        finally:
            self.client.cancel(futures)


@contextmanager
def dask_executor(*, scheduler: str | None, workers: int | None,
                  retries: int) -> Iterator[DaskExecutor]:
    """A Dask executor: the cluster at ``scheduler``, else a ``LocalCluster`` of
    ``workers`` processes (default: this machine's cores), one thread each."""
    from distributed import Client, LocalCluster

    if scheduler is not None:
        with Client(scheduler) as client:
            yield DaskExecutor(client, retries, f"Dask cluster at {scheduler}")
        return
    n = workers or os.cpu_count() or 1
    with warnings.catch_warnings():
        # the scheduler's HTTP server (health, metrics; on 127.0.0.1) takes another port
        # when 8787 is taken by another cluster: nothing for the user to do
        warnings.filterwarnings("ignore", message="Port .* is already in use")
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                               dashboard_address=None)
    try:
        with Client(cluster) as client:
            yield DaskExecutor(client, retries, f"Dask LocalCluster, {n} worker processes")
    finally:
        # the client is closed first; then the cluster, without its shutdown warning
        nanny = logging.getLogger("distributed.nanny")
        quiet = _ShutdownKill()
        nanny.addFilter(quiet)
        try:
            cluster.close()
        finally:
            nanny.removeFilter(quiet)


class _ShutdownKill(logging.Filter):
    """Drops the nanny's "Worker process still alive after 4.0 seconds, killing" while our
    own LocalCluster closes: the study is over (finished, or stopped) and the client is
    closed, so a worker process slow to exit (its interpreter's teardown, on a loaded
    machine) has nothing left to lose, and the warning would only alarm the user at the
    end of every study. Any other record passes."""

    def filter(self, record: logging.LogRecord) -> bool:
        msg = record.getMessage()
        return not (msg.startswith("Worker process still alive after")
                    and msg.endswith("killing"))
