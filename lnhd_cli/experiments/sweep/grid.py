"""The grid of a sweep as points, planned lazily: its size at once, its jobs one by one.

A point's grid values are None where the point does not use them, so that it runs
once: without learning (``trials: 0``) no training scenario, feedback or seed; a
start from one source alone no operator; an operator only the parameters it
declares. Points come in a fixed order (training scenario, sources, operator, its
parameters, feedback, seed).
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
from dataclasses import dataclass, fields
from functools import cached_property
from typing import TYPE_CHECKING, Iterator

from lnhd_cli.knowledge.fusion_operators import declared_parameters, get_operator

if TYPE_CHECKING:
    from lnhd_cli.experiments.sweep.spec import Sweep, SweepFile


def swept_parameters() -> list[str]:
    """The operators' parameters that are grid dimensions: the numbers (per-source weights
    would need one list per point and are not swept)."""
    return [name for name, users in declared_parameters().items() if not users[0][1].per_source]


def dimensions() -> tuple[str, ...]:
    """The grid's columns, in the order points vary (the last fastest)."""
    return ("train", "sources", "op", *swept_parameters(), "feedback", "seed")


def point_id(grid: dict) -> str:
    return " ".join(f"{k}={grid[k]}" for k in dimensions() if grid[k] is not None)


@dataclass(frozen=True)
class Job:
    """One point as plain data (rule bases as YAML text, scenarios as dicts, URDF text), so
    it runs in any process on any machine; ``fingerprint`` tells whether a stored result
    is of the same job."""

    id: str
    grid: dict
    trials: int
    learn: str
    rules: list[str]
    evaluation: str | None  # fuzzy feedback's rule base, YAML
    train_scenario: dict | None
    evaluate: dict[str, dict]
    robots: dict[str, str]  # robot path -> URDF text
    learner: dict | None = None  # the learner's settings that differ from its defaults
    learner_name: str = "garic"  # the registered learner (lnhd train --learner)

    @cached_property
    def fingerprint(self) -> str:
        data = {f.name: getattr(self, f.name) for f in fields(self)}
        if data["learner"] is None:  # points without settings keep their fingerprints
            del data["learner"]
        if data["learner_name"] == "garic":  # ... and so do points of the first learner
            del data["learner_name"]
        return hashlib.sha256(json.dumps(data, sort_keys=True).encode()).hexdigest()


def _starts(spec: SweepFile) -> Iterator[tuple[str, str | None, dict]]:
    """(sources, operator, its parameters) of every start, in grid order."""
    g = spec.sweep
    for sources in g.sources:
        if sources != "both":
            yield sources, None, {}
            continue
        for op in g.op:
            used = [p.name for p in get_operator(op).parameters if p.name in swept_parameters()]
            for values in itertools.product(*(getattr(g, name) for name in used)):
                yield sources, op, dict(zip(used, values))


def _trains(spec: SweepFile) -> list[str | None]:
    if not spec.trials:
        return [None]  # no learning: no training scenario
    return [spec.train] if isinstance(spec.train, str) else list(spec.train)


def size(spec: SweepFile) -> int:
    """How many points the grid has, without making them."""
    g = spec.sweep
    starts = sum(1 if sources != "both" else sum(
        math.prod(len(getattr(g, p.name)) for p in get_operator(op).parameters
                  if p.name in swept_parameters()) for op in g.op) for sources in g.sources)
    learning = len(g.feedback) * len(g.seed) if spec.trials else 1
    return len(_trains(spec)) * starts * learning


def jobs(sweep: Sweep) -> Iterator[Job]:
    """Every point of the grid as a :class:`Job`, in grid order, made as they are asked for."""
    g, trials = sweep.spec.sweep, sweep.trials
    evaluate = {name: s.model_dump() for name, s in sweep.evaluate.items()}
    trains = list(sweep.train) if trials else [None]
    learning = itertools.product(g.feedback, g.seed) if trials else [(None, None)]
    for train, (sources, op, params), (feedback, seed) in itertools.product(
            trains, list(_starts(sweep.spec)), list(learning)):
        grid = {"train": train, "sources": sources, "op": op,
                **{name: params.get(name) for name in swept_parameters()},
                "feedback": feedback, "seed": seed}
        yield Job(id=point_id(grid), grid=grid, trials=trials, learn=sweep.spec.learn,
                  rules=sweep.start(sources, op, params),
                  evaluation=sweep.evaluation_text if feedback == "fuzzy" else None,
                  train_scenario=sweep.train[train].model_dump() if trials else None,
                  evaluate=evaluate, robots=sweep.robots, learner=sweep.learner_changes,
                  learner_name=sweep.learner)
