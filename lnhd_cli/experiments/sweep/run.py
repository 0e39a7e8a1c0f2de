"""A sweep's run: the points not finished yet on a backend, ``points.json`` after each one,
then the results and the summary (:mod:`lnhd_cli.experiments.sweep.report`)."""

from __future__ import annotations

import importlib.util
import json
import os
from dataclasses import dataclass
from pathlib import Path

from pydantic import ValidationError

from lnhd_cli.artifacts import atomic_write, write_json
from lnhd_cli.errors import InputError, mention
from lnhd_cli.experiments.sweep import grid, report
from lnhd_cli.experiments.sweep.backends import BACKENDS, run_local, run_ray
from lnhd_cli.experiments.sweep.point import PointResult
from lnhd_cli.experiments.sweep.spec import Sweep

STATE = "points.json"
FIGURE = "fusion.png"
OUTPUTS = ("results.csv", "summary.md", "results.md", FIGURE, STATE)


@dataclass(frozen=True)
class Counts:
    """What a run did: points in the grid, run now, kept from before, failed."""

    points: int
    run: int
    skipped: int
    failed: int


def check_run(backend: str, workers: int | None) -> None:
    """The run's own parameters, checked before the sweep file is read."""
    if backend not in BACKENDS:
        raise InputError(f"{mention('backend')}: unknown value '{backend}': use "
                         f"{' or '.join(BACKENDS)}")
    if backend == "ray" and importlib.util.find_spec("ray") is None:
        raise InputError(f"{mention('backend')} ray needs Ray: pip install 'lnhd[ray]'")
    if workers is not None and workers < 1:
        raise InputError("must be at least 1", field="workers")


def run_sweep(sweep: Sweep, out: Path, *, backend: str = "local", workers: int | None = None,
              resume: bool = False, advance=None, message=None, command: str = "lnhd sweep",
              options: dict | None = None) -> Counts:
    """Every point not already finished; writes points.json after each, then results.csv,
    summary.md, results.md (the figures docs/sweeps.md quotes, made by ``command`` with the
    ``options`` that chose them: see :mod:`lnhd_cli.experiments.results`) and the figure."""
    check_run(backend, workers)
    jobs = list(grid.jobs(sweep))
    finished = _finished(out / STATE, jobs) if resume else {}
    todo = [job for job in jobs if job.id not in finished]
    if advance and finished:
        advance(len(finished))
    if todo:
        if backend == "ray":  # no more in flight than points (None: Ray's free CPUs)
            results = run_ray(todo, min(workers, len(todo)) if workers else None)
        else:  # no more processes than points
            results = run_local(todo, min(workers or os.cpu_count() or 1, len(todo)))
        for result in results:
            finished[result.id] = result
            _write_state(out / STATE, jobs, finished)
            if result.error and message:
                message(f"point failed: {result.id}: {result.error}")
            if advance:
                advance(1)
    _write_state(out / STATE, jobs, finished)  # in grid order, whatever order points finished
    ordered = [finished[job.id] for job in jobs]
    rows = report.result_rows(ordered, sweep.trials, list(sweep.evaluate))
    atomic_write(out / "results.csv", report.results_csv(rows))
    atomic_write(out / "summary.md", report.summary_markdown(rows, sweep, FIGURE))
    report.write_results_file(out / "results.md", rows, sweep, command, options or {})
    report.figure(out / FIGURE, rows, sweep.trials)
    return Counts(points=len(jobs), run=len(todo), skipped=len(jobs) - len(todo),
                  failed=sum(1 for r in ordered if r.error))


def _finished(state: Path, jobs: list[grid.Job]) -> dict[str, PointResult]:
    """Points of an earlier run that succeeded with the same job (failed ones run again)."""
    if not state.exists():
        raise InputError(f"{mention('resume')}: no {STATE} in {state.parent}", file=str(state))
    foreign = f"{mention('resume')}: not a {STATE} of lnhd sweep (damaged or foreign)"
    try:
        stored = json.loads(state.read_text())["points"]
        if not isinstance(stored, list):
            raise TypeError("points is not a list")
    except (ValueError, KeyError, TypeError, UnicodeDecodeError):
        raise InputError(foreign, file=str(state)) from None
    stored = [_stored_point(point, k, state, foreign) for k, point in enumerate(stored)]
    prints = {job.id: job.fingerprint for job in jobs}
    return {r.id: r for r in stored if not r.error and prints.get(r.id) == r.fingerprint}


def _stored_point(point, index: int, state: Path, foreign: str) -> PointResult:
    """One point of points.json, every field checked (its number and the field at fault)."""
    try:
        return PointResult.model_validate(point, strict=True)
    except ValidationError as exc:
        error = exc.errors()[0]
        where = ".".join(str(part) for part in error["loc"]) or "the point"
        raise InputError(f"{foreign}: point {index + 1}: {where}: {error['msg']}",
                         file=str(state)) from None


def _write_state(state: Path, jobs: list[grid.Job], finished: dict[str, PointResult]) -> None:
    write_json(state, {"points": [finished[j.id].stored() for j in jobs if j.id in finished]})
