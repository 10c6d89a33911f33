"""Where the runs execute: in this process, in worker processes, or on a Dask cluster.

Each executor is a generator of records in the order runs finish; closing it
(or a Ctrl-C while it waits) stops the work that is left: pending runs are
cancelled, worker processes terminated. Every run is ``runs.run_job(spec,
job)``, a pure function of its arguments but for the timings, so where it
ran never changes its record.
"""

from __future__ import annotations

import multiprocessing
import signal
from collections.abc import Iterator, Sequence
from functools import partial

from tamp.bench.model import BenchSpec, Job, RunRecord
from tamp.bench.runs import run_job


def serial(spec: BenchSpec, jobs: Sequence[Job], ompl_seconds: float) -> Iterator[RunRecord]:
    for job in jobs:
        yield run_job(spec, job, ompl_seconds)


def _worker_init() -> None:
    """Workers leave Ctrl-C to the parent, which terminates them (no traceback from each)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _pool(workers: int):
    """The spawned pool, its workers started with Ctrl-C ignored.

    A Ctrl-C reaches the whole process group: one landing while a worker is still starting, before its
    initializer, printed that worker's traceback (multiprocessing's spawn_main). An ignored signal stays
    ignored across exec, so the workers are started with it ignored here; a Ctrl-C in those few
    milliseconds of the parent's is lost (press it again).
    """
    try:
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    except ValueError:  # not the main thread: the signal is not ours to set
        return multiprocessing.get_context("spawn").Pool(workers, initializer=_worker_init)
    try:
        return multiprocessing.get_context("spawn").Pool(workers, initializer=_worker_init)
    finally:
        signal.signal(signal.SIGINT, previous)


def processes(spec: BenchSpec, jobs: Sequence[Job], ompl_seconds: float, workers: int) -> Iterator[RunRecord]:
    """``workers`` fresh processes (spawned: nothing inherited from this one, as on a cluster)."""
    pool = _pool(workers)
    try:
        yield from pool.imap_unordered(partial(run_job, spec, ompl_seconds=ompl_seconds), jobs, chunksize=1)
        pool.close()
    finally:
        pool.terminate()
        pool.join()


def cluster(spec: BenchSpec, jobs: Sequence[Job], ompl_seconds: float, address: str,
            timeout: float = 10.0) -> Iterator[RunRecord]:
    """Each run an independent task on the Dask scheduler at ``address``, results as they come back.

    Connects (and raises ``TampError`` if it cannot) before returning the generator.
    """
    from tamp.errors import TampError

    try:
        from distributed import Client
    except ImportError:
        raise TampError("--cluster needs Dask's 'distributed', which is not installed",
                        "pip install 'tamp[cluster]'") from None
    try:
        client = Client(address, timeout=timeout)
    except (OSError, TimeoutError, ValueError) as e:
        raise TampError(f"cannot reach a Dask scheduler at {address}: {e}",
                        "start one with 'dask scheduler' and give its address, e.g. tcp://host:8786") from None
    return _stream(client, [client.submit(run_job, spec, job, ompl_seconds, pure=False) for job in jobs])


def _stream(client, futures: list) -> Iterator[RunRecord]:
    from distributed import as_completed

    try:
        for fut in as_completed(futures):
            yield fut.result()
    finally:
        client.cancel(futures)
        client.close()


def executor(spec: BenchSpec, jobs: Sequence[Job], ompl_seconds: float, *, workers: int = 1,
             address: str | None = None) -> Iterator[RunRecord]:
    """The right executor for the options: a cluster address wins over worker processes."""
    if address:
        return cluster(spec, jobs, ompl_seconds, address)
    if workers > 1 and len(jobs) > 1:
        return processes(spec, jobs, ompl_seconds, min(workers, len(jobs)))
    return serial(spec, jobs, ompl_seconds)
