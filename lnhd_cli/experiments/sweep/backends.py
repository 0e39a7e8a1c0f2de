"""Where points run: a local process pool, or Ray (a cluster, or Ray on this machine).

Both take jobs lazily and yield results as points finish, in any order; a worker or
node that dies gives a failed result for its point, never an exception.
"""

from __future__ import annotations

import os
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from typing import Iterable, Iterator

from lnhd_cli.errors import InputError, mention
from lnhd_cli.experiments.sweep.grid import Job
from lnhd_cli.experiments.sweep.point import PointResult, failed, run_point

BACKENDS = ("local", "ray")


def run_local(jobs: Iterable[Job], workers: int) -> Iterator[PointResult]:
    """Points on a local process pool of ``workers``, a few in flight per worker."""
    pool = ProcessPoolExecutor(max_workers=max(1, workers))
    pending = iter(jobs)
    running: dict = {}
    try:
        while True:
            for job in pending:
                running[pool.submit(run_point, job)] = job
                if len(running) >= 2 * max(1, workers):
                    break
            if not running:
                return
            done, _ = wait(running, return_when=FIRST_COMPLETED)
            for future in done:
                job = running.pop(future)
                try:
                    yield future.result()
                except Exception as exc:  # the worker process died (run_point itself never raises)
                    yield failed(job, exc)
    finally:  # interrupted: the points not started yet are dropped, not run
        pool.shutdown(wait=True, cancel_futures=True)


def run_ray(jobs: Iterable[Job], workers: int | None) -> Iterator[PointResult]:
    """Points as Ray tasks: on the cluster at RAY_ADDRESS if set, else on a local Ray; at
    most ``workers`` in flight (None: all, Ray schedules them on the free CPUs)."""
    try:
        import ray
    except ImportError:
        raise InputError(f"{mention('backend')} ray needs Ray: pip install 'lnhd[ray]'") from None
    address = os.environ.get("RAY_ADDRESS") or None
    ray.init(address=address, num_cpus=None if address else workers, include_dashboard=False,
             log_to_driver=False, logging_level="ERROR", ignore_reinit_error=True)
    try:
        task = ray.remote(num_cpus=1)(run_point)
        waiting, running = iter(jobs), {}
        while True:
            for job in waiting:
                running[task.remote(job)] = job
                if workers is not None and len(running) >= workers:
                    break
            if not running:
                return
            done, _ = ray.wait(list(running), num_returns=1)
            for ref in done:
                job = running.pop(ref)
                try:
                    yield ray.get(ref)
                except Exception as exc:  # the task or its node died
                    yield failed(job, exc)
    finally:
        ray.shutdown()
