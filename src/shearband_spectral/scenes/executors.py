"""Where tasks run: this process, local worker processes, or dask.distributed.

All three call the same ``tasks.run_task`` on the same arguments, so they
give the same numbers; results are handed back as they complete so that each
can be stored at once (resume)."""
from __future__ import annotations

import os
from concurrent.futures import ProcessPoolExecutor, as_completed

from .tasks import run_task


def _init_worker():
    os.environ.setdefault("OMP_NUM_THREADS", "1")


def run_serial(jobs):
    for key, (name, kwargs) in jobs:
        yield key, run_task(name, kwargs)


def run_processes(jobs, workers: int):
    jobs = list(jobs)
    with ProcessPoolExecutor(max_workers=workers, initializer=_init_worker) as pool:
        futures = {pool.submit(run_task, name, kwargs): key for key, (name, kwargs) in jobs}
        try:
            for fut in as_completed(futures):
                yield futures[fut], fut.result()
        except BaseException:
            for f in futures:
                f.cancel()
            pool.shutdown(wait=False, cancel_futures=True)
            raise


def run_dask(jobs, address: str | None, workers: int):
    try:
        from dask.distributed import Client, LocalCluster, as_completed as dask_completed
    except ImportError as exc:
        raise RuntimeError("executor 'dask' needs dask.distributed: pip install 'dask[distributed]'") from exc
    jobs = list(jobs)
    cluster = None
    if address is None:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               host="127.0.0.1", dashboard_address=None)
        client = Client(cluster)
    else:
        client = Client(address)
    try:
        futures = {client.submit(run_task, name, kwargs, pure=False, key=f"shearband-{key}"): key
                   for key, (name, kwargs) in jobs}
        for fut in dask_completed(list(futures)):
            yield futures[fut], fut.result()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def execute(jobs, kind: str = "serial", workers: int = 1, address: str | None = None):
    if kind == "serial" or (kind == "processes" and workers <= 1):
        return run_serial(jobs)
    if kind == "processes":
        return run_processes(jobs, workers)
    if kind == "dask":
        return run_dask(jobs, address, workers)
    raise ValueError(f"executor must be serial, processes or dask, got {kind!r}")
