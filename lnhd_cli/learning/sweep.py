"""``lnhd sweep``: a grid of fusions, sources, seeds and feedback, each point walked and trained.

A sweep file (YAML) names the grid and the scenarios::

    lnhd: 1
    sweep:                       # every combination is one point
      op: [mean, wavg, max]      # fusion operators (lnhd_cli.knowledge.fusion)
      alpha: [0.25, 0.75]        # only for operators that take it (wavg); others run once
      sources: [expert, data, both]   # expert rules alone, the NFRB alone, or both fused
      seed: [0, 1, 2]
      feedback: [fuzzy, numeric]
    trials: 25                   # walks of learning per point; 0: walk the start only
    train: robots/scenarios/payload.yaml      # one file or a list (a dimension of the grid)
    evaluate: [robots/scenarios/heldout_shove.yaml]
    learn: phase                 # optional: phase | all
    learner: {sigma0: 0.003}     # optional: the learner's settings (docs/learning.md)
    experts: {sagittal: rules/sagittal_expert.yaml, ...}   # optional: the shipped ones
    demonstration: data/biped_demo_dd.csv     # optional: the shipped DD log
    evaluation: rules/evaluation.yaml         # optional: fuzzy feedback's rules
    quick: {sweep: {seed: [0]}, trials: 2}    # optional: what --quick changes

Relative paths are relative to the sweep file. One point builds its start (the
expert's rules and the NFRB extracted from the demonstration, per part, fused
with the point's operator), walks every evaluation scenario, trains on the
training scenario and walks them again, all without exploration outside
training. With ``trials: 0`` neither seed nor feedback is used, and each
remaining combination runs once.

A point is plain data in and plain data out (rule bases as YAML text, scenarios
as dicts, the robot's URDF as text), so it runs in any process on any machine:
a local process pool or a Ray cluster, with the same results. A point that
raises is recorded with its error; the others go on. Finished points are kept
in ``points.json`` (written after each point), which ``resume`` reads back.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import math
import os
import tempfile
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Iterator, Literal

import numpy as np
from pydantic import AfterValidator, BaseModel, ConfigDict, Field, model_validator

from lnhd_cli import yamlio
from lnhd_cli.artifacts import atomic_write, write_json
from lnhd_cli.errors import InputError, LnhdError, SweepError
from lnhd_cli.knowledge.fusion import get_operator
from lnhd_cli.knowledge.start import DEMONSTRATION, EXPERT_SOURCES, SOURCES
from lnhd_cli.learning.agent import LearnerSettings
from lnhd_cli.robot.scenario import Scenario
from lnhd_cli.shipped import shipped_path

BACKENDS = ("local", "ray")
ALPHA_OPERATORS = ("wavg",)  # the operators fuse() hands alpha to
GRID = ("train", "sources", "op", "alpha", "feedback", "seed")
METRICS = ("zmp_rms_x_m", "zmp_rms_y_m", "fell")
RESULT_COLUMNS = list(GRID) + [
    "scenario", "trials", "zmp_rms_x_before_mm", "zmp_rms_y_before_mm", "fell_before",
    "zmp_rms_x_after_mm", "zmp_rms_y_after_mm", "fell_after", "walks", "error"]
STATE = "points.json"
FIGURE = "fusion.png"


# ----------------------------------------------------------------------------- the file
def _checked_operator(name: str) -> str:
    """The operator's own name (aliases resolved); a ValueError is what pydantic locates."""
    try:
        operator = get_operator(name)
    except InputError as exc:
        raise ValueError(exc.message) from None
    if operator.name == "owa":
        raise ValueError("owa needs weights, which a sweep does not give: use wavg or a mean")
    return operator.name


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


Probability = Annotated[float, Field(ge=0.0, le=1.0)]


class Grid(_Strict):
    op: list[Annotated[str, AfterValidator(_checked_operator)]] = Field(["wavg"], min_length=1)
    alpha: list[Probability] = Field([0.5], min_length=1)
    sources: list[Literal[SOURCES]] = Field(["both"], min_length=1)
    seed: list[Annotated[int, Field(ge=0)]] = Field([0], min_length=1)
    feedback: list[Literal["fuzzy", "numeric"]] = Field(["fuzzy"], min_length=1)

    def duplicate(self) -> tuple[str, int] | None:
        """(dimension, index) of the first value given twice in one dimension, if any."""
        for name in type(self).model_fields:
            values = getattr(self, name)
            for index, value in enumerate(values):
                if value in values[:index]:
                    return name, index
        return None


class Quick(_Strict):
    """What ``--quick`` changes besides shortening every scenario."""

    sweep: Grid | None = None
    trials: int | None = Field(None, ge=0, le=10000)


class SweepFile(_Strict):
    lnhd: int = 1
    sweep: Grid = Grid()
    trials: int = Field(25, ge=0, le=10000)
    train: str | Annotated[list[str], Field(min_length=1)] | None = None
    evaluate: list[str] = Field(min_length=1)
    learn: Literal["phase", "all"] = "phase"
    learner: LearnerSettings | None = None  # the learner's settings that differ from its defaults
    experts: dict[str, str] | None = Field(None, min_length=1)
    demonstration: str | None = None
    evaluation: str | None = None
    quick: Quick | None = None

    @model_validator(mode="after")
    def _version(self):
        if self.lnhd != 1:
            raise ValueError("only format version 1 is known")
        return self



@dataclass
class Sweep:
    """A loaded sweep file: the grid, its scenarios and knowledge, ready to make points."""

    file: str
    spec: SweepFile
    train: dict[str, Scenario]
    evaluate: dict[str, Scenario]
    starts: dict[tuple, list[str]]  # (sources, op, alpha) -> rule bases as YAML text
    evaluation_text: str
    inputs: dict[str, str] = field(default_factory=dict)  # role -> path, for the manifest

    @property
    def trials(self) -> int:
        return self.spec.trials

    def points(self) -> list[dict]:
        """Every point of the grid as a plain-data job, in a fixed order."""
        g, jobs, seen = self.spec.sweep, [], set()
        robots = {s.robot: Path(s.robot).read_text() for s in
                  [*self.train.values(), *self.evaluate.values()]}
        evaluate = {name: s.model_dump() for name, s in self.evaluate.items()}
        for train in (self.train if self.trials else [None]):  # unused without learning
            for sources in g.sources:
                for op in g.op:
                    for alpha in g.alpha:
                        for feedback in g.feedback:
                            for seed in g.seed:
                                grid = _grid_values(train, sources, op, alpha, feedback, seed,
                                                    self.trials)
                                key = tuple(grid[k] for k in GRID)
                                if key in seen:
                                    continue
                                seen.add(key)
                                job = {"grid": grid, "trials": self.trials,
                                       "learn": self.spec.learn,
                                       "rules": self.starts[(grid["sources"], grid["op"],
                                                             grid["alpha"])],
                                       "evaluation": self.evaluation_text
                                       if grid["feedback"] == "fuzzy" else None,
                                       "train_scenario": self.train[train].model_dump()
                                       if self.trials else None,
                                       "evaluate": evaluate, "robots": robots}
                                if self.spec.learner is not None:
                                    job["learner"] = self.spec.learner.model_dump(
                                        exclude_unset=True)
                                job["id"] = point_id(grid)
                                job["fingerprint"] = hashlib.sha256(
                                    json.dumps(job, sort_keys=True).encode()).hexdigest()
                                jobs.append(job)
        return jobs


def _grid_values(train, sources, op, alpha, feedback, seed, trials) -> dict:
    """The point's grid values; those the point does not use are None (it runs once)."""
    fused = sources == "both"
    return {"train": train if trials else None, "sources": sources, "op": op if fused else None,
            "alpha": alpha if fused and op in ALPHA_OPERATORS else None,
            "feedback": feedback if trials else None, "seed": seed if trials else None}


def point_id(grid: dict) -> str:
    return " ".join(f"{k}={grid[k]}" for k in GRID if grid[k] is not None)


def load_sweep(text: str, file: str, base_dir: Path, *, quick: bool = False) -> Sweep:
    """A sweep file -> :class:`Sweep`: every file it names loaded and checked, errors located."""
    from lnhd_cli.fuzzy.rulebase import load_rule_base
    from lnhd_cli.knowledge.start import build_start, start_rule_bases
    from lnhd_cli.learning.pipeline import shortened
    from lnhd_cli.robot.scenario import load_scenario

    data, marks = yamlio.load_with_marks(text, file=file, error=SweepError)
    if not isinstance(data, dict):
        raise SweepError("a sweep file is a mapping (lnhd: 1, sweep: ...)", file=file, line=1,
                         column=1)
    spec = yamlio.validate(SweepFile, data, marks, file=file, error=SweepError)
    for where, grid in ((("sweep",), spec.sweep),
                        (("quick", "sweep"), spec.quick and spec.quick.sweep)):
        twice = grid.duplicate() if grid is not None else None
        if twice:
            line, column = yamlio.locate(marks, where + twice)
            raise SweepError(f"{'.'.join(map(str, where + twice))}: "
                             f"{getattr(grid, twice[0])[twice[1]]} is given twice",
                             file=file, line=line, column=column)

    def path(value: str, where: tuple) -> Path:
        found = Path(value) if Path(value).is_absolute() else base_dir / value
        if not found.is_file():
            line, column = yamlio.locate(marks, where)
            raise SweepError(f"{'.'.join(str(p) for p in where)}: no such file: {value}",
                             file=file, line=line, column=column)
        return found

    def scenarios(values: list[str], key: str) -> dict[str, Scenario]:
        out = {}
        for index, value in enumerate(values):
            where = (key, index) if isinstance(data[key], list) else (key,)
            found = path(value, where)
            if found.stem in out:
                line, column = yamlio.locate(marks, where)
                raise SweepError(f"{key}: two scenarios named '{found.stem}'", file=file,
                                 line=line, column=column)
            scene = load_scenario(found.read_text(), str(found), found.parent)
            out[found.stem] = shortened(scene) if quick else scene
            inputs[f"{key}_{found.stem}"] = str(found)
            robots.setdefault(scene.robot, f"robot_{len(robots) + 1}")
        return out

    inputs, robots = {"sweep": file}, {}
    if quick and spec.quick is not None:
        if spec.quick.sweep is not None:
            given = {k: getattr(spec.quick.sweep, k) for k in spec.quick.sweep.model_fields_set}
            spec = spec.model_copy(update={"sweep": spec.sweep.model_copy(update=given)})
        if spec.quick.trials is not None:
            spec = spec.model_copy(update={"trials": spec.quick.trials})
    if spec.train is None and spec.trials:
        raise SweepError(f"train: required when trials is {spec.trials} (learning needs a "
                         "training scenario)", file=file, line=1, column=1)
    train = scenarios([] if spec.train is None else [spec.train] if isinstance(spec.train, str)
                      else spec.train, "train")
    evaluate = scenarios(spec.evaluate, "evaluate")
    if spec.experts is None:
        experts = {k: str(shipped_path(v)) for k, v in EXPERT_SOURCES.items()}
    else:
        experts = {k: str(path(v, ("experts", k))) for k, v in spec.experts.items()}
    demonstration = (str(shipped_path(DEMONSTRATION)) if spec.demonstration is None
                     else str(path(spec.demonstration, ("demonstration",))))
    evaluation = (shipped_path("rules/evaluation.yaml") if spec.evaluation is None
                  else path(spec.evaluation, ("evaluation",)))
    evaluation_text = evaluation.read_text()
    load_rule_base(evaluation_text, str(evaluation))  # a bad file fails here, not in every point
    inputs.update({f"expert_{k}": v for k, v in experts.items()})
    inputs["demonstration"] = demonstration
    inputs["evaluation"] = str(evaluation)
    inputs.update({role: path for path, role in robots.items()})
    parts = build_start(experts, demonstration)
    starts = {}
    g = spec.sweep
    for sources in g.sources:
        for op in g.op:
            for alpha in g.alpha:
                grid = _grid_values(None, sources, op, alpha, None, None, 0)
                key = (grid["sources"], grid["op"], grid["alpha"])
                if key not in starts:
                    bases = start_rule_bases(parts, sources, op=op, alpha=grid["alpha"])
                    starts[key] = [b.to_yaml() for b in bases]
    return Sweep(file, spec, train, evaluate, starts, evaluation_text, inputs)


# ----------------------------------------------------------------------------- one point
def run_point(job: dict) -> dict:
    """One point, anywhere: plain data in, plain data out; a failure is returned, not raised."""
    result = {"id": job["id"], "fingerprint": job["fingerprint"], "grid": job["grid"],
              "before": None, "after": None, "walks": 0, "error": None}
    try:
        with tempfile.TemporaryDirectory(prefix="lnhd-point-") as scratch:
            _walk_point(job, result, Path(scratch))
    except Exception as exc:  # recorded with the point; the sweep goes on
        text = exc.located() if isinstance(exc, LnhdError) else str(exc)
        result["error"] = f"{type(exc).__name__}: {text}".replace("\n", " ")
    return result


def _walk_point(job: dict, result: dict, scratch: Path) -> None:
    from lnhd_cli.fuzzy.rulebase import load_rule_base
    from lnhd_cli.learning.train import TrainingOptions, build_trainer, evaluate

    robots = _robots_here(job["robots"], scratch)

    def scene(dump: dict) -> Scenario:
        return Scenario.model_validate({**dump, "robot": robots[dump["robot"]]})

    scenes = {name: scene(dump) for name, dump in job["evaluate"].items()}
    rules = [load_rule_base(text) for text in job["rules"]]
    result["before"] = _kept(evaluate(rules, scenes))
    result["walks"] = len(scenes)
    if not job["trials"]:
        return
    grid = job["grid"]
    evaluation = load_rule_base(job["evaluation"]) if job["evaluation"] else None
    options = TrainingOptions(feedback=grid["feedback"], learn=job["learn"], seed=grid["seed"],
                              trials=job["trials"], settings=job.get("learner"))
    trainer = build_trainer(rules, scene(job["train_scenario"]), options, evaluation=evaluation)
    trainer.fit()
    result["walks"] += len(trainer.curve_)
    result["after"] = _kept(evaluate(trainer.learned_rule_bases_, scenes))
    result["walks"] += len(scenes)
    result["kept_trial"] = trainer.kept_trial_


def _robots_here(robots: dict[str, str], scratch: Path) -> dict[str, str]:
    """Each robot path of the job -> a path on this machine with that URDF text (the same
    path where the file is there and unchanged; otherwise a copy in ``scratch``)."""
    here = {}
    for index, (path, text) in enumerate(sorted(robots.items())):
        try:
            same = Path(path).read_text() == text
        except OSError:
            same = False
        if not same:
            copy = scratch / f"{index}_{Path(path).name}"
            copy.write_text(text)
            path_here = str(copy)
        else:
            path_here = path
        here[path] = path_here
    return here


def _kept(metrics: dict[str, dict]) -> dict[str, dict]:
    return {name: {k: m[k] for k in METRICS} for name, m in metrics.items()}


# ----------------------------------------------------------------------------- backends
def run_local(jobs: list[dict], workers: int) -> Iterator[dict]:
    """Points on a local process pool, yielded as they finish."""
    pool = ProcessPoolExecutor(max_workers=max(1, workers))
    try:
        futures = {pool.submit(run_point, job): job for job in jobs}
        for future in as_completed(futures):
            try:
                yield future.result()
            except Exception as exc:  # the worker process died (run_point itself never raises)
                yield _lost(futures[future], exc)
    finally:  # interrupted: the points not started yet are dropped, not run
        pool.shutdown(wait=True, cancel_futures=True)


def run_ray(jobs: list[dict], workers: int | None) -> Iterator[dict]:
    """Points as Ray tasks: on the cluster at RAY_ADDRESS if set, else on a local Ray."""
    try:
        import ray
    except ImportError:
        raise InputError("--backend ray needs Ray: pip install 'lnhd[ray]'") from None
    address = os.environ.get("RAY_ADDRESS") or None
    ray.init(address=address, num_cpus=None if address else workers, include_dashboard=False,
             log_to_driver=False, logging_level="ERROR", ignore_reinit_error=True)
    try:
        task = ray.remote(num_cpus=1)(run_point)
        waiting, running = list(jobs), {}
        limit = workers or len(jobs)
        while waiting or running:
            while waiting and len(running) < limit:
                job = waiting.pop(0)
                running[task.remote(job)] = job
            done, _ = ray.wait(list(running), num_returns=1)
            for ref in done:
                job = running.pop(ref)
                try:
                    yield ray.get(ref)
                except Exception as exc:  # the task or its node died
                    yield _lost(job, exc)
    finally:
        ray.shutdown()


def _lost(job: dict, exc: Exception) -> dict:
    return {"id": job["id"], "fingerprint": job["fingerprint"], "grid": job["grid"],
            "before": None, "after": None, "walks": 0,
            "error": f"{type(exc).__name__}: {exc}".replace("\n", " ")}


# ----------------------------------------------------------------------------- the run
def run_sweep(sweep: Sweep, out: Path, *, backend: str = "local", workers: int | None = None,
              resume: bool = False, advance=None, message=None) -> dict:
    """Every point not already finished; writes points.json after each, then results.csv,
    summary.md and the figure. Returns counts: points, run, skipped, failed."""
    if backend not in BACKENDS:
        raise InputError(f"--backend: unknown value '{backend}': use {' or '.join(BACKENDS)}")
    if workers is not None and workers < 1:
        raise InputError("--workers must be at least 1")
    jobs = sweep.points()
    finished = _finished(out / STATE, jobs) if resume else {}
    todo = [job for job in jobs if job["id"] not in finished]
    if advance and finished:
        advance(len(finished))
    if todo:
        if backend == "ray":
            results = run_ray(todo, workers)
        else:
            results = run_local(todo, workers or min(len(todo), os.cpu_count() or 1))
        for result in results:
            finished[result["id"]] = result
            _write_state(out / STATE, jobs, finished)
            if result["error"] and message:
                message(f"point failed: {result['id']}: {result['error']}")
            if advance:
                advance(1)
    _write_state(out / STATE, jobs, finished)  # in grid order, whatever order points finished
    ordered = [finished[job["id"]] for job in jobs]
    rows = result_rows(ordered, sweep.trials, list(sweep.evaluate))
    atomic_write(out / "results.csv", results_csv(rows))
    atomic_write(out / "summary.md", summary_markdown(rows, sweep, FIGURE))
    figure(out / FIGURE, rows, sweep.trials)
    return {"points": len(jobs), "run": len(todo), "skipped": len(jobs) - len(todo),
            "failed": sum(1 for r in ordered if r["error"])}


def _finished(state: Path, jobs: list[dict]) -> dict[str, dict]:
    """Points of an earlier run that succeeded with the same job (failed ones run again)."""
    if not state.exists():
        raise InputError(f"--resume: no {STATE} in {state.parent}", file=str(state))
    try:
        stored = json.loads(state.read_text())["points"]
        ok = isinstance(stored, list) and all(isinstance(r, dict) and "id" in r for r in stored)
    except (ValueError, KeyError, TypeError, UnicodeDecodeError):
        ok = False
    if not ok:
        raise InputError(f"--resume: not a {STATE} of lnhd sweep (damaged or foreign)",
                         file=str(state))
    prints = {job["id"]: job["fingerprint"] for job in jobs}
    return {r["id"]: r for r in stored
            if not r.get("error") and prints.get(r["id"]) == r.get("fingerprint")}


def _write_state(state: Path, jobs: list[dict], finished: dict[str, dict]) -> None:
    write_json(state, {"points": [finished[j["id"]] for j in jobs if j["id"] in finished]})


# ----------------------------------------------------------------------------- results.csv
def result_rows(results: list[dict], trials: int, scenarios: list[str]) -> list[dict]:
    """One row per point and evaluation scenario, in ``scenarios``' order (a point that failed
    before any walk: one row)."""
    rows = []
    for r in results:
        names = [s for s in scenarios if s in (r["before"] or {})] or [None]
        for name in names:
            row = dict(r["grid"], scenario=name, trials=trials, walks=r["walks"],
                       error=r["error"])
            for stage in ("before", "after"):
                m = (r[stage] or {}).get(name)
                row[f"zmp_rms_x_{stage}_mm"] = _mm(m and m["zmp_rms_x_m"])
                row[f"zmp_rms_y_{stage}_mm"] = _mm(m and m["zmp_rms_y_m"])
                row[f"fell_{stage}"] = None if m is None else int(m["fell"])
            rows.append(row)
    return rows


def _mm(metres) -> float | None:
    return None if metres is None else 1000.0 * metres


def results_csv(rows: list[dict]) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(RESULT_COLUMNS)
    for row in rows:
        writer.writerow(["" if row[c] is None else f"{row[c]:.4f}" if isinstance(row[c], float)
                         else row[c] for c in RESULT_COLUMNS])
    return buffer.getvalue()


# ----------------------------------------------------------------------------- summary
def label(config: tuple) -> str:
    """(sources, op, alpha) as a reader says it."""
    sources, op, alpha = config
    if sources != "both":
        return f"{sources} only"
    return op if alpha is None else f"{op} alpha {alpha:g}"


def _score(row: dict, stage: str) -> float:
    """Mean of the two planes' ZMP RMS error (mm); NaN where not measured."""
    x, y = row[f"zmp_rms_x_{stage}_mm"], row[f"zmp_rms_y_{stage}_mm"]
    return math.nan if x is None or y is None else 0.5 * (x + y)


@dataclass
class Cell:
    """One configuration at one stage, over seeds and evaluation scenarios."""

    mean: float  # mean score over seeds and scenarios (mm)
    spread: float  # standard deviation over seeds of the per-seed mean over scenarios
    x: float
    y: float
    falls: int
    walked: int  # walks behind the figures
    failed: int  # points that failed
    per_scenario: dict[str, float]


def aggregate(rows: list[dict]) -> dict[tuple, dict[tuple, dict[str, Cell]]]:
    """(train, feedback) -> (sources, op, alpha) -> stage -> :class:`Cell`."""
    groups: dict[tuple, dict[tuple, list[dict]]] = {}
    for row in rows:
        g = groups.setdefault((row["train"], row["feedback"]), {})
        g.setdefault((row["sources"], row["op"], row["alpha"]), []).append(row)
    out = {}
    for group, configs in groups.items():
        out[group] = {}
        for config, members in configs.items():
            out[group][config] = {stage: _cell(members, stage) for stage in ("before", "after")}
    return out


def _cell(rows: list[dict], stage: str) -> Cell:
    measured = [r for r in rows if r[f"zmp_rms_x_{stage}_mm"] is not None]
    failed = len({r["seed"] for r in rows if r["error"]})
    if not measured:
        return Cell(math.nan, math.nan, math.nan, math.nan, 0, 0, failed, {})
    seeds = sorted({r["seed"] for r in measured}, key=str)
    per_seed = [np.mean([_score(r, stage) for r in measured if r["seed"] == s]) for s in seeds]
    scenarios = list(dict.fromkeys(r["scenario"] for r in measured))
    return Cell(float(np.mean(per_seed)), float(np.std(per_seed)),
                float(np.mean([r[f"zmp_rms_x_{stage}_mm"] for r in measured])),
                float(np.mean([r[f"zmp_rms_y_{stage}_mm"] for r in measured])),
                sum(r[f"fell_{stage}"] for r in measured), len(measured), failed,
                {s: float(np.mean([_score(r, stage) for r in measured if r["scenario"] == s]))
                 for s in scenarios})


def plain_mean(configs) -> tuple | None:
    """The plain average of expert and data DOBs: op mean, else wavg with alpha 0.5."""
    for config in (("both", "mean", None), ("both", "wavg", 0.5)):
        if config in configs:
            return config
    return None


def answer(configs: dict[tuple, dict[str, Cell]], stage: str) -> str:
    """Which fusion beat the plain mean at ``stage``, by how much, where (one sentence group)."""
    when = "before learning" if stage == "before" else "after learning"
    base_key = plain_mean(configs)
    if base_key is None:
        return (f"{when.capitalize()}: the grid has no plain mean (op mean, or wavg with alpha "
                "0.5) to compare with.")
    base = configs[base_key][stage]
    if math.isnan(base.mean):
        return f"{when.capitalize()}: the plain mean has no measured walk."
    n = len(base.per_scenario)
    rivals = {k: c[stage] for k, c in configs.items()
              if k != base_key and k[0] == "both" and not math.isnan(c[stage].mean)}
    winners = {k: c for k, c in rivals.items()
               if c.mean < base.mean and c.falls <= base.falls and not c.failed}
    head = (f"{when.capitalize()}, the plain mean scored {base.mean:.2f} mm (mean ZMP RMS error "
            f"of both planes over {n} evaluation scenario{'s' * (n != 1)}"
            f"{'' if stage == 'before' else ' and the seeds'}, {base.falls} falls)")
    if not rivals:
        text = head + "; the grid has no other fusion to compare with it."
    elif not winners:
        closest = min(rivals, key=lambda k: rivals[k].mean)
        c = rivals[closest]
        others = "the other fusion did not" if len(rivals) == 1 else \
            f"none of the {len(rivals)} other fusions"
        text = (head + f"; {others} beat it: the closest, "
                f"{label(closest)}, scored {c.mean:.2f} mm ({c.mean - base.mean:+.2f} mm, "
                f"{100 * (c.mean / base.mean - 1):+.1f} %, {c.falls} falls).")
    else:
        best = min(winners, key=lambda k: winners[k].mean)
        c = winners[best]
        better = [s for s, v in c.per_scenario.items() if v < base.per_scenario.get(s, math.inf)]
        text = (head + f"; {len(winners)} of {len(rivals)} other fusions beat it "
                f"({', '.join(label(k) for k in sorted(winners, key=lambda k: winners[k].mean))}). "
                f"The best, {label(best)}, scored {c.mean:.2f} mm, {base.mean - c.mean:.2f} mm "
                f"({100 * (1 - c.mean / base.mean):.1f} %) lower, and was lower on "
                f"{len(better)} of {n} scenarios ({', '.join(better) or 'none'})")
        if stage == "after":
            text += (f"; the spread over seeds was {c.spread:.2f} mm for it and "
                     f"{base.spread:.2f} mm for the plain mean")
        text += "."
    alone = [f"{label(k)} {configs[k][stage].mean:.2f} mm" for k in configs
             if k[0] != "both" and not math.isnan(configs[k][stage].mean)]
    if alone:
        text += f" Without fusion: {', '.join(alone)}."
    return text


def _fmt(value: float, spread: float | None = None) -> str:
    if math.isnan(value):
        return "-"
    return f"{value:.2f}" if spread is None else f"{value:.2f} ± {spread:.2f}"


def summary_markdown(rows: list[dict], sweep: Sweep, figure_name: str) -> str:
    table = aggregate(rows)
    stages = ("before", "after") if sweep.trials else ("before",)
    n_points = len({tuple(r[k] for k in GRID) for r in rows})
    learning = (f"{sweep.trials} walks of learning each on {', '.join(sweep.train)}"
                if sweep.trials else "no learning (trials 0)")
    lines = ["# Sweep: when does fusion beat the plain mean?", "",
             f"Sweep file `{Path(sweep.file).name}`: {n_points} point{'s' * (n_points != 1)}, "
             f"{learning}, evaluated on {', '.join(sweep.evaluate)} (walks without exploration). "
             "Score: the mean of the sagittal and frontal ZMP RMS error (mm), lower is better; "
             "mean over the evaluation scenarios and the seeds, ± its standard deviation over "
             "seeds." + (" Before learning every seed walks the same rules." if sweep.trials
                         else ""), ""]
    for (train, feedback), configs in table.items():
        heading = f"trained on {train}" + (f", {feedback} feedback" if feedback else "")
        lines += [f"## {heading.capitalize() if sweep.trials else 'The starts, no learning'}", ""]
        lines += ["**Answer.** " + " ".join(answer(configs, stage) for stage in stages), ""]
        head = "| start |" + "".join(
            f" {s}: score (mm) | {s}: sagittal / frontal (mm) | {s}: falls |" for s in stages)
        lines += [head + " failed points |",
                  "|" + " --- |" * (1 + 3 * len(stages) + 1)]
        for config, cells in configs.items():
            cols = "".join(f" {_fmt(cells[s].mean, cells[s].spread)} | {_fmt(cells[s].x)} / "
                           f"{_fmt(cells[s].y)} | {cells[s].falls} |" for s in stages)
            lines.append(f"| {label(config)} |{cols} {cells['before'].failed} |")
        lines.append("")
        scenarios = list(dict.fromkeys(r["scenario"] for r in rows if r["scenario"]))
        for stage in stages:
            lines += [f"Per scenario, {stage} learning (score, mm, mean over seeds):", "",
                      "| start | " + " | ".join(scenarios) + " |",
                      "|" + " --- |" * (1 + len(scenarios))]
            for config, cells in configs.items():
                cells_here = cells[stage].per_scenario
                lines.append(f"| {label(config)} | " + " | ".join(
                    _fmt(cells_here.get(s, math.nan)) for s in scenarios) + " |")
            lines.append("")
    errors = [r for r in rows if r["error"]]
    if errors:
        lines += ["## Failed points", ""]
        for r in {point_id(r): r for r in errors}.values():
            lines.append(f"- {point_id(r)}: {r['error']}")
        lines.append("")
    lines += [f"![score per start]({figure_name})", ""]
    return "\n".join(lines)


def figure(path: Path, rows: list[dict], trials: int) -> None:
    """Score per start (operator x alpha, no-fusion starts), before and after, with spread."""
    from lnhd_cli.robot.plots import pyplot, save_figure

    plt = pyplot()
    table = aggregate(rows)
    stages = ("before", "after") if trials else ("before",)
    fig, axes = plt.subplots(len(table), 1, figsize=(max(6.0, 0.7 * max(
        len(c) for c in table.values()) + 2), 3.6 * len(table)), squeeze=False)
    colours = {"before": "#7f8c8d", "after": "#c0392b"}
    for ax, ((train, feedback), configs) in zip(axes[:, 0], table.items()):
        keys = list(configs)
        xs = np.arange(len(keys))
        for offset, stage in zip((-0.12, 0.12) if trials else (0.0,), stages):
            means = [configs[k][stage].mean for k in keys]
            spreads = [configs[k][stage].spread for k in keys]
            ax.errorbar(xs + offset, means, yerr=spreads, fmt="o", capsize=3,
                        color=colours[stage], label=f"{stage} learning")
            base = plain_mean(configs)
            if base is not None:
                ax.axhline(configs[base][stage].mean, color=colours[stage], lw=0.8, ls=":")
        ax.set_xticks(xs, [label(k) for k in keys], rotation=30, ha="right", fontsize=8)
        ax.set_ylabel("ZMP RMS, mean of planes (mm)")
        title = f"trained on {train}, {feedback} feedback" if trials else "starts, no learning"
        ax.set_title(f"{title}\ndotted: the plain mean; bars: standard deviation over seeds",
                     fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)
