"""``lnhd pipeline``: the whole method on the shipped files, ending in report.md.

1. integrate: per part of the controller (error map, gait-phase and integral rules,
   per plane) the NFRBs of the demonstrator's log and of lnhd's experience logs,
   and the default start fused from them and the expert's rules
   (:mod:`lnhd_cli.knowledge.start`);
2. baselines: the error-map UFRB (the comparison row, and the base of every target)
   walks every scenario once per seed (walk seed k: the scenario's noise seed plus k, and
   the perturbed start k; a row one walk decides would rest on the last bits of its start);
3. learning as a robot pays for it: every start of :func:`plan_starts` (the default
   start, each source alone, the expert with one source, random rules) trained with
   fuzzy feedback on each held-out task itself, several seeds, ``task_walks`` walks
   each: walks to a fixed target, the cost of the first walks, falls;
4. transfer: the default start trained on the training scenario with fuzzy and with
   numeric feedback, its rules then walked on scenarios never used in training or
   tuning (``robots/scenarios/heldout_*.yaml``), without exploration;
5. report: every comparison with the difference of the means and its 95 % bootstrap
   interval over seeds (a finding only where the interval excludes 0), the goals,
   ZMP plots, the learned phase rules, the learning curves.

Each step is a function of its own, called in turn by :func:`run_pipeline`. What
varies is data: the starts (:func:`plan_starts`, a :class:`KnowledgeStart` each),
the goals (:data:`GOALS`, functions giving :class:`Goal` values with ids) and the
report's sections (:data:`SECTIONS`); a new start, goal or section is one entry there.
"""

from __future__ import annotations

import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from lnhd_cli.artifacts import atomic_write, write_json
from lnhd_cli.fuzzy.rulebase import RuleBase, load_rule_base
from lnhd_cli.experiments.pipeline_results import plane_differences, write_pipeline_results
from lnhd_cli.learning.measures import (FALL_COST, bootstrap_difference, learning_cost,
                                        millimetres, verdict, walks_to_target, zmp_score)
from lnhd_cli.robot.scenario import Scenario, load_scenario
from lnhd_cli.shipped import shipped_path

TRAINING = "payload"
UNSEEN = ("heldout_stride", "heldout_load", "heldout_shove", "heldout_downhill")
# walked while the learner and the knowledge were designed (and in the experience logs): no
# evidence of transfer, so the pipeline no longer walks them (its ten minutes go to UNSEEN)
SEEN: tuple[str, ...] = ()
TARGET_FACTOR = 0.8  # the target on a task: this times the error-map UFRB's error there
TASK_WALKS = 10  # walks of learning per run on each held-out task: the cost's window
GOAL_WALKS = 1 / 3  # the LNHD start reaches the target in at most this share of random's walks
GOAL_COST = 0.30  # ... at a cost at least this much lower over the first TASK_WALKS walks
GOAL_TASKS = 3  # ... on at least this many held-out tasks
GOAL_FUSION_TASKS = 2  # the fused start beats each single source on at least this many
GOAL_TRANSFER = 0.30  # transfer: at least this far below the error-map UFRB, per plane
GOAL_STANDING = 0.005  # m: standing-phase error after transfer, payload-type scenarios
GOAL_MINUTES, GOAL_QUICK_SECONDS = 10, 30
QUICK = {"duration": 2.0, "gait": {"steps": 2}}
LNHD = "lnhd"  # the default start's id; RANDOM the random start's
RANDOM = "random"
SINGLE_SOURCES = ("expert", "demonstrator", "experience")
START_IDS = (LNHD, *SINGLE_SOURCES, "expert+demonstrator", "expert+experience", RANDOM)


def scenario_path(name: str) -> Path:
    return shipped_path(f"robots/scenarios/{name}.yaml")


def load_scenarios(names, quick: bool) -> dict[str, Scenario]:
    scenarios = {}
    for name in names:
        path = scenario_path(name)
        scene = load_scenario(path.read_text(), str(path), path.parent)
        scenarios[name] = shortened(scene) if quick else scene
    return scenarios


def shortened(scene: Scenario) -> Scenario:
    """The quick form of a scenario: a short walk, its pushes early enough to happen."""
    return scene.with_changes(duration=min(scene.duration, QUICK["duration"]), gait=QUICK["gait"],
                              pushes=[p.model_copy(update={"at": min(p.at, 1.2)})
                                      for p in scene.pushes])


def push_type(scene: Scenario) -> bool:
    return bool(scene.pushes)


def payload_type(scene: Scenario) -> bool:
    """A payload the gait planner does not know of, and no push."""
    return scene.payload.mass > 0 and not scene.pushes


@dataclass
class Scenarios:
    """The walks of a pipeline: training, never used in training or tuning, seen in tuning."""

    training: Scenario
    unseen: dict[str, Scenario]
    seen: dict[str, Scenario]

    @classmethod
    def shipped(cls, quick: bool) -> "Scenarios":
        return cls(load_scenarios([TRAINING], quick)[TRAINING],
                   load_scenarios(UNSEEN[:1] if quick else UNSEEN, quick),
                   load_scenarios(() if quick else SEEN, quick))

    @property
    def evaluated(self) -> dict[str, Scenario]:
        """Where trained rules are walked."""
        return {**self.unseen, **self.seen}

    @property
    def everywhere(self) -> dict[str, Scenario]:
        return {TRAINING: self.training, **self.evaluated}


# ----------------------------------------------------------------------------- 1. integrate
def integrate(out: Path) -> tuple[list, list, dict]:
    """The parts of the start; writes their NFRBs, UFRBs and fusion reports; returns (parts,
    the default start's UFRBs, the table)."""
    from lnhd_cli.knowledge.start import DEFAULT_DATA, build_start, start_paths

    parts = build_start()
    table = {}
    for part, shipped in zip(parts, start_paths()):
        atomic_write(out / f"nfrb_demonstration_{part.name}.yaml", part.nfrb.to_yaml())
        atomic_write(out / f"nfrb_experience_{part.name}.yaml", part.experience.to_yaml())
        atomic_write(out / f"ufrb_{part.name}.yaml", part.ufrb.to_yaml())
        write_json(out / f"fuse_{part.name}.json", part.fusion)
        table[part.name] = {"data": DEFAULT_DATA[part.name],
                            "demonstration_rules": len(part.nfrb.rules),
                            "experience_rules": len(part.experience.rules),
                            "ufrb_rules": len(part.ufrb.rules),
                            "conflicts": len(part.fusion["conflicts"]),
                            "gaps": len(part.fusion["gaps"]),
                            "same_as_shipped": Path(shipped).read_text() == part.ufrb.to_yaml()}
    return parts, [p.ufrb for p in parts], table


def error_map(start: list[RuleBase]) -> list[RuleBase]:
    """The start without its gait-phase and integral rules: the comparison row."""
    return [b for b in start if "phase" not in b.inputs]


# ----------------------------------------------------------------------------- 2. baselines
def walk_baselines(start: list[RuleBase], scenarios: Scenarios, seeds: int,
                   workers: int = 1) -> dict[str, list[dict]]:
    """Scenario -> the error-map UFRB's walks there, one per walk seed (metrics and the
    standing split)."""
    return walk_seeds(error_map(start), scenarios.everywhere, seeds, workers)


def evaluate_split(rule_bases: list[RuleBase], scenarios: dict[str, Scenario],
                   walk_seed: int = 0) -> dict[str, dict]:
    """Walk each scenario without exploration: its metrics with the standing split. Walk
    seed k: the scenario's noise seed plus k, and the perturbed start k."""
    from lnhd_cli.learning.measures import phase_split
    from lnhd_cli.robot.controllers import FuzzyController
    from lnhd_cli.robot.gait import SETTLE
    from lnhd_cli.robot.simulate import walk

    walked = {}
    for name, scenario in scenarios.items():
        walker, ticks = walk(scenario, FuzzyController(rule_bases), seed=scenario.seed + walk_seed,
                             perturbation=walk_seed)
        walked[name] = {**walker.metrics(), **phase_split(ticks, SETTLE)}
    return walked


def _evaluate_seed(job: tuple[list[str], dict[str, dict], int]) -> dict[str, dict]:
    texts, scenes, walk_seed = job
    return evaluate_split([load_rule_base(t) for t in texts],
                          {n: Scenario.model_validate(s) for n, s in scenes.items()}, walk_seed)


def walk_seeds(rule_bases: list[RuleBase], scenarios: dict[str, Scenario], seeds: int,
               workers: int = 1) -> dict[str, list[dict]]:
    """Scenario -> :func:`evaluate_split`'s walks for walk seeds 0 .. seeds - 1, in seed
    order, ``workers`` processes at a time."""
    texts = [b.to_yaml() for b in rule_bases]
    scenes = {n: s.model_dump() for n, s in scenarios.items()}
    jobs = [(texts, scenes, k) for k in range(seeds)]
    if workers > 1:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            walked = list(pool.map(_evaluate_seed, jobs))
    else:
        walked = [_evaluate_seed(job) for job in jobs]
    return {name: [w[name] for w in walked] for name in scenarios}


def task_target(baseline: list[dict]) -> tuple[float, float]:
    """The target on a task: TARGET_FACTOR times the error-map UFRB's mean error there over
    its walk seeds."""
    return tuple(TARGET_FACTOR * float(np.mean([m[key] for m in baseline]))
                 for key in ("zmp_rms_x_m", "zmp_rms_y_m"))


# ----------------------------------------------------------------------------- 3-4. training
@dataclass(frozen=True)
class KnowledgeStart:
    """A start of the learning comparison: its rule bases, how they start, which sources."""

    id: str
    label: str
    sources: str  # what it is built from, as the report says it
    rules: list[RuleBase]
    init: str = "rules"


def plan_starts(parts: list) -> list[KnowledgeStart]:
    """The default start, each source alone, the expert with one source, and random rules
    of the same structure (every consequent drawn uniformly on its output's range). All of
    them learn every rule base. Their order is that of every table."""
    from lnhd_cli.knowledge.start import start_rule_bases

    rules = {s: start_rule_bases(parts, s) for s in ("lnhd", "expert", "data", "experience",
                                                     "both", "expert+experience")}
    return [
        KnowledgeStart(LNHD, "LNHD start (expert + demonstrator + experience)",
                       "error maps: expert + demonstrator; phase and integral rules: expert + "
                       "experience", rules["lnhd"]),
        KnowledgeStart("expert", "expert only", "the expert's rules", rules["expert"]),
        KnowledgeStart("demonstrator", "demonstrator data only", "NFRBs of the demonstrator's "
                       "log", rules["data"]),
        KnowledgeStart("experience", "experience only", "NFRBs of the experience logs",
                       rules["experience"]),
        KnowledgeStart("expert+demonstrator", "expert + demonstrator", "every part: expert + "
                       "demonstrator (normalized wavg, alpha 0.5)", rules["both"]),
        KnowledgeStart("expert+experience", "expert + experience", "every part: expert + "
                       "experience (normalized wavg, alpha 0.25)", rules["expert+experience"]),
        KnowledgeStart(RANDOM, "random", "the expert's rule bases, every consequent random",
                       rules["expert"], init="random"),
    ]


@dataclass(frozen=True)
class TrainingJob:
    """One training run as plain data, for a process of its own."""

    start: str
    task: str  # the scenario it trains on
    rules: list[str]  # YAML
    evaluation: str  # fuzzy feedback's rule base, YAML
    scenario: dict
    feedback: str
    init: str
    learn: str
    seed: int  # the learner's, and every walk's perturbed start (its walk seed)
    trials: int
    evaluate: dict[str, dict] | None  # scenarios its trained rules walk (walk seed: ``seed``)


@dataclass
class TrainingRun:
    """What a training run gives back: its curve, the rules kept and their walks."""

    start: str
    task: str
    feedback: str
    seed: int
    curve: list[dict]
    kept_trial: int
    learned: list[str]  # YAML
    evaluation: dict[str, dict] | None = None  # scenario -> metrics of the trained rules
    learned_bases: list[RuleBase] = field(default_factory=list)  # loaded where it is read


def train_run(job: TrainingJob) -> TrainingRun:
    """One training run in a process of its own, then its evaluation walks; plain data."""
    from lnhd_cli.learning.train import TrainingOptions, build_trainer

    rules = [load_rule_base(text) for text in job.rules]
    scenario = Scenario.model_validate(job.scenario)
    options = TrainingOptions(feedback=job.feedback, init=job.init, learn=job.learn,
                              seed=job.seed, trials=job.trials, perturbation=job.seed)
    trainer = build_trainer(rules, scenario, options,
                            evaluation=load_rule_base(job.evaluation)).fit()
    run = TrainingRun(job.start, job.task, job.feedback, job.seed, trainer.curve_,
                      trainer.kept_trial_, [rb.to_yaml() for rb in trainer.learned_rule_bases_])
    if job.evaluate:
        scenes = {name: Scenario.model_validate(s) for name, s in job.evaluate.items()}
        run.evaluation = evaluate_split(trainer.learned_rule_bases_, scenes, job.seed)
    return run


def task_jobs(starts: list[KnowledgeStart], scenarios: Scenarios, evaluation: str, seeds: int,
              walks: int) -> list[TrainingJob]:
    """Every start trained on each held-out task itself, every seed, fuzzy feedback."""
    return [TrainingJob(start.id, task, [rb.to_yaml() for rb in start.rules], evaluation,
                        scene.model_dump(), "fuzzy", start.init, "all", seed, walks, None)
            for task, scene in scenarios.unseen.items() for start in starts
            for seed in range(seeds)]


def transfer_jobs(start: list[RuleBase], scenarios: Scenarios, evaluation: str, seeds: int,
                  trials: int) -> list[TrainingJob]:
    """The default start trained on the training scenario with each feedback (its learned
    rule bases those that read the phase), walked on the evaluation scenarios (numeric
    feedback: the unseen ones only)."""
    texts = [rb.to_yaml() for rb in start]
    jobs = []
    for feedback, walked in (("fuzzy", scenarios.evaluated), ("numeric", scenarios.unseen)):
        evaluate = {n: s.model_dump() for n, s in walked.items()}
        jobs += [TrainingJob(LNHD, TRAINING, texts, evaluation, scenarios.training.model_dump(),
                             feedback, "rules", "phase", seed, trials, evaluate)
                 for seed in range(seeds)]
    return jobs


def run_jobs(jobs: list[TrainingJob], workers: int, advance=None) -> list[TrainingRun]:
    """The runs, ``workers`` processes at a time, their rules loaded back."""
    runs = []
    with ProcessPoolExecutor(max_workers=max(1, workers)) as pool:
        for run in pool.map(train_run, jobs):
            run.learned_bases = [load_rule_base(text) for text in run.learned]
            runs.append(run)
            if advance:
                advance(1)
    return runs


# ----------------------------------------------------------------------------- 5. measures
def _mm_array(metrics: list[dict], key: str) -> np.ndarray:
    return np.array([np.nan if m[key] is None else millimetres(m[key]) for m in metrics])


def row(name: str, runs: list[dict], reference: list[dict], rng=None) -> dict:
    """Mean, spread, per-seed figures and change against the ``reference`` walks of some walks
    (both in walk-seed order), their standing-phase error, and with ``rng`` the paired
    difference from the reference per plane with its 95 % bootstrap interval (mm)."""
    xs, ys = _mm_array(runs, "zmp_rms_x_m"), _mm_array(runs, "zmp_rms_y_m")
    rxs, rys = _mm_array(reference, "zmp_rms_x_m"), _mm_array(reference, "zmp_rms_y_m")
    standing = np.array([[np.nan if v is None else millimetres(v) for v in m["standing_m"]]
                         for m in runs])
    out = {"controller": name, "x_mm": xs.round(2).tolist(), "y_mm": ys.round(2).tolist(),
           "fell": [bool(m["fell"]) for m in runs], "x_mean": float(np.mean(xs)),
           "x_std": float(np.std(xs)), "y_mean": float(np.mean(ys)), "y_std": float(np.std(ys)),
           "x_change": float(np.mean(xs) / np.mean(rxs) - 1),
           "y_change": float(np.mean(ys) / np.mean(rys) - 1),
           "standing_mm": np.nanmean(standing, axis=0).round(2).tolist(),
           "standing_share": float(np.mean([m["standing_share"] for m in runs]))}
    if rng is not None and len(runs) == len(reference) > 1:
        for plane, a, b in (("x", xs, rxs), ("y", ys, rys)):
            difference, low, high = bootstrap_difference(a, b, rng)
            out[f"{plane}_difference"] = {"difference": difference, "low": low, "high": high,
                                          "verdict": verdict(low, high)}
    return out


TRANSFER_ROWS = {"fuzzy": "after fuzzy RL on payload", "numeric": "after numeric RL on payload"}


def transfer_tables(names, baselines: dict, start_walks: dict, runs: list[TrainingRun]) -> dict:
    """Scenario -> row id -> :func:`row`: the error map, the default start before learning,
    and after learning on the training scenario, against the error map (every row over the
    walk seeds, paired with the error map's walks of the same seed)."""
    rng = np.random.default_rng(0)  # the bootstrap's resamples: the same tables every run
    tables = {}
    for name in names:
        reference = baselines[name]
        rows = {"error-map": row("error-map UFRB", reference, reference),
                "before": row("LNHD start, before learning", start_walks[name], reference, rng)}
        for feedback, label in TRANSFER_ROWS.items():
            walks = [r.evaluation[name] for r in sorted(runs, key=lambda r: r.seed)
                     if r.task == TRAINING and r.feedback == feedback and r.evaluation
                     and name in r.evaluation]
            if walks:
                rows[feedback] = row(label, walks, reference[:len(walks)], rng)
        tables[name] = rows
    return tables


def start_measures(runs: list[TrainingRun], target, walks: int) -> dict:
    """Per seed (in seed order): walks to the target (None: not within ``walks``), the cost
    of the first ``walks`` walks (m), falls, the first walk's error (m)."""
    runs = sorted(runs, key=lambda r: r.seed)
    return {"walks": [walks_to_target(r.curve, target) for r in runs],
            "cost": [learning_cost(r.curve, walks) for r in runs],
            "falls": [sum(row["fell"] for row in r.curve) for r in runs],
            "first": [[r.curve[0]["zmp_rms_x_m"], r.curve[0]["zmp_rms_y_m"]] for r in runs]}


def censored(walks: list[int | None], budget: int) -> np.ndarray:
    """Walks to the target with a run that never got there counted as ``budget + 1``."""
    return np.array([budget + 1 if w is None else w for w in walks], dtype=float)


def compare(mine: dict, theirs: dict, budget: int, rng) -> dict:
    """Walks to the target and cost of two starts on one task: differences of the means with
    their 95 % bootstrap intervals (seeds paired), the ratio of the means, the verdicts."""
    out = {}
    for key, a, b in (("walks", censored(mine["walks"], budget), censored(theirs["walks"], budget)),
                      ("cost", np.array(mine["cost"]), np.array(theirs["cost"]))):
        difference, low, high = bootstrap_difference(a, b, rng)
        out[key] = {"difference": difference, "low": low, "high": high,
                    "ratio": float(a.mean() / b.mean()), "verdict": verdict(low, high)}
    return out


def task_tables(starts: list[KnowledgeStart], scenarios: Scenarios, baselines: dict,
                runs: list[TrainingRun], walks: int) -> dict:
    """Held-out task -> its target, per start the measures, and the comparisons: every start
    against random, and the default start against each single source."""
    rng = np.random.default_rng(0)  # the bootstrap's resamples: the same tables every run
    tables = {}
    for task in scenarios.unseen:
        target = task_target(baselines[task])
        measures = {s.id: start_measures([r for r in runs if r.task == task and r.start == s.id],
                                         target, walks) for s in starts}
        tables[task] = {
            "target_m": list(target), "push_type": push_type(scenarios.unseen[task]),
            "measures": measures,
            "against_random": {s.id: compare(measures[s.id], measures[RANDOM], walks, rng)
                               for s in starts if s.id != RANDOM},
            "against_sources": {s: compare(measures[LNHD], measures[s], walks, rng)
                                for s in SINGLE_SOURCES}}
    return tables


def phase_rule_table(start: list, learned: list[list]) -> list[dict]:
    """Per phase rule: the start's consequent centre and the learned ones (mm), per seed."""
    from lnhd_cli.fuzzy.engine import Engine

    rows = []
    for index, base in enumerate(start):
        if "phase" not in base.inputs:
            continue
        start_centres = Engine(base).rule_centre
        seeds = [Engine(run[index]).rule_centre for run in learned]
        for r, rule in enumerate(base.rules):
            rows.append({"rule_base": base.name.split("+")[0],
                         "when": " AND ".join(f"{k} is {v}" for k, v in rule.antecedent.items()),
                         "start_mm": round(1000 * float(start_centres[r]), 1),
                         "learned_mm": [round(1000 * float(s[r]), 1) for s in seeds]})
    return rows


def phase_rule_diffs(start: list, learned: list) -> dict[str, dict]:
    """Per phase rule base: ``lnhd diff`` of the start against one run's learned rules."""
    from lnhd_cli.knowledge.diff import diff_rule_bases

    return {base.name.split("+")[0]: diff_rule_bases(base, after, ("LNHD start", "after fuzzy RL"))
            for base, after in zip(start, learned) if "phase" in base.inputs}


@dataclass
class Measured:
    """Everything the goals and the report read."""

    tasks: dict  # held-out task -> task_tables' entry
    unseen: dict[str, dict[str, dict]]  # scenario -> row id -> row (transfer)
    seen: dict[str, dict[str, dict]]
    payload_type: list[str]  # the unseen scenarios with a payload and no push
    phase_rules: list[dict]
    phase_rule_diffs: dict[str, dict]  # seed 0's learned phase rules against the start


def measure(start: list[RuleBase], starts: list[KnowledgeStart], scenarios: Scenarios,
            baselines: dict, start_walks: dict, runs: list[TrainingRun], walks: int) -> Measured:
    fuzzy = [r.learned_bases for r in runs if r.task == TRAINING and r.feedback == "fuzzy"]
    return Measured(task_tables(starts, scenarios, baselines, runs, walks),
                    transfer_tables(scenarios.unseen, baselines, start_walks, runs),
                    transfer_tables(scenarios.seen, baselines, start_walks, runs),
                    [n for n, s in scenarios.unseen.items() if payload_type(s)],
                    phase_rule_table(start, fuzzy), phase_rule_diffs(start, fuzzy[0]))


# ----------------------------------------------------------------------------- 5. goals
@dataclass(frozen=True)
class Goal:
    """A goal of the learning issue and the figure that decides it."""

    id: str
    goal: str
    figure: str
    met: bool

    def as_json(self) -> dict:
        return {"id": self.id, "goal": self.goal, "figure": self.figure, "met": self.met}


def _pays(c: dict) -> bool:
    """A comparison with random meets the learning goal: a third of the walks, 30 % lower cost,
    both intervals excluding 0."""
    return (c["walks"]["ratio"] <= GOAL_WALKS and c["walks"]["high"] < 0
            and c["cost"]["ratio"] <= 1 - GOAL_COST and c["cost"]["high"] < 0)


def learning_goals(m: Measured, walks: int) -> list[Goal]:
    """The LNHD start against random on each held-out task, trained on that task."""
    paying = [t for t, table in m.tasks.items() if _pays(table["against_random"][LNHD])]
    falls = sum(sum(table["measures"][LNHD]["falls"]) for table in m.tasks.values())
    random_falls = sum(sum(table["measures"][RANDOM]["falls"]) for table in m.tasks.values())
    figures = "; ".join(f"{t}: walks x{c['walks']['ratio']:.2f}, cost {100 * (c['cost']['ratio'] - 1):+.0f} %"
                        for t, table in m.tasks.items() for c in [table["against_random"][LNHD]])
    need = min(GOAL_TASKS, len(m.tasks))
    return [Goal("learning-pays", f"new task, trained on it, LNHD start against random: at most "
                 f"1/3 of the walks to the target and at least {100 * GOAL_COST:.0f} % lower "
                 f"cost over the first {walks} walks, intervals excluding 0, on at least {need} "
                 f"of {len(m.tasks)} held-out tasks", f"{len(paying)} of {len(m.tasks)} ({figures})",
                 len(paying) >= need),
            Goal("learning-safe", "0 falls during learning from the LNHD start (the random "
                 "start's counted)", f"LNHD start {falls} falls, random start {random_falls}",
                 falls == 0)]


def fusion_goals(m: Measured) -> list[Goal]:
    """The fused start against each single source: lower cost, interval excluding 0."""
    better = [t for t, table in m.tasks.items()
              if all(c["cost"]["high"] < 0 for c in table["against_sources"].values())]
    need = min(GOAL_FUSION_TASKS, len(m.tasks))
    return [Goal("fusion-pays", f"the fused LNHD start costs less than each single source "
                 f"({', '.join(SINGLE_SOURCES)}) by more than the interval on at least {need} "
                 f"of {len(m.tasks)} held-out tasks", f"on {len(better)}: "
                 f"{', '.join(better) or 'none'}", len(better) >= need)]


def transfer_goals(m: Measured) -> list[Goal]:
    """After fuzzy RL on the training scenario: far below the error map, standing offsets
    removed on the payload-type scenarios."""
    goals = []
    for name, rows in m.unseen.items():
        r = rows["fuzzy"]
        goals.append(Goal(f"transfer-{name}", f"{name}: fuzzy RL on {TRAINING} at least "
                          f"{100 * GOAL_TRANSFER:.0f} % below the error-map UFRB in each plane, "
                          "no falls", f"{100 * r['x_change']:+.0f} % / {100 * r['y_change']:+.0f} %, "
                          f"{sum(r['fell'])} falls", r["x_change"] <= -GOAL_TRANSFER
                          and r["y_change"] <= -GOAL_TRANSFER and not any(r["fell"])))
    for name in m.payload_type:
        s = m.unseen[name]["fuzzy"]["standing_mm"]
        goals.append(Goal(f"standing-{name}", f"{name} (payload-type): standing-phase error "
                          f"after transfer at most {millimetres(GOAL_STANDING):.0f} mm per plane",
                          f"{s[0]:.1f} / {s[1]:.1f} mm", max(s) <= millimetres(GOAL_STANDING)))
    return goals


def feedback_goals(m: Measured) -> list[Goal]:
    """Fuzzy feedback at least as good as numeric, per plane, over seeds and unseen scenarios."""
    goals = []
    for plane, key in (("sagittal", "x_mean"), ("frontal", "y_mean")):
        f = np.mean([rows["fuzzy"][key] for rows in m.unseen.values()])
        n = np.mean([rows["numeric"][key] for rows in m.unseen.values()])
        goals.append(Goal(f"fuzzy-feedback-{plane}", f"fuzzy feedback at least as good as "
                          f"numeric, {plane}, mean over seeds and unseen scenarios",
                          f"fuzzy {f:.1f} mm, numeric {n:.1f} mm", bool(f <= n)))
    return goals


GOALS = (learning_goals, fusion_goals, transfer_goals, feedback_goals)


def goals(m: Measured, walks: int) -> list[Goal]:
    """Each goal of the learning issue (:data:`GOALS`), with the figure that decides it."""
    return [goal for check in GOALS
            for goal in (check(m, walks) if check is learning_goals else check(m))]


def time_goal(seconds: float, quick: bool) -> Goal:
    """The pipeline's own wall time against its budget."""
    budget = GOAL_QUICK_SECONDS if quick else 60 * GOAL_MINUTES
    goal = (f"the quick pipeline within {GOAL_QUICK_SECONDS} s" if quick else
            f"the pipeline within {GOAL_MINUTES} minutes")
    return Goal("time", goal + " (this run's wall time, on this machine as loaded)",
                f"{seconds:.0f} s", seconds <= budget)


# ----------------------------------------------------------------------------- 5. figures
def phase_rule_figure(path: Path, start: list, learned: dict[str, list[list]], title: str) -> None:
    """The phase rule bases' hip shift over the step (left-foot frame), start and learned."""
    from lnhd_cli.fuzzy.engine import Engine
    from lnhd_cli.robot.plots import pyplot, save_figure

    plt = pyplot()
    phase = np.linspace(0.0, 0.999, 200)
    planes = [(i, b) for i, b in enumerate(start) if b.input_names == ["phase"]]
    fig, axes = plt.subplots(1, len(planes), figsize=(10, 3.8), squeeze=False)
    colours = {"numeric": "#2471a3", "fuzzy": "#c0392b"}
    for ax, (index, base) in zip(axes[0], planes):
        for feedback, runs in learned.items():
            curves = np.array([1000 * Engine(r[index])(phase[:, None]) for r in runs])
            for c in curves:
                ax.plot(phase, c, color=colours[feedback], lw=0.5, alpha=0.4)
            ax.plot(phase, curves.mean(axis=0), color=colours[feedback], lw=2.4,
                    label=f"after RL, {feedback} (mean; thin: seeds)")
        ax.plot(phase, 1000 * Engine(base)(phase[:, None]), color="black", lw=1.2, ls="--",
                label="start", zorder=5)  # on top: an unchanged curve hides under it
        ax.axhline(0, color="grey", lw=0.6)
        ax.set_xlabel("phase (fraction of the step; 0 = double support begins)")
        ax.set_ylabel(f"{base.output.name} offset (mm)" + (", left-foot frame" if base.output.mirror else ""))
        ax.set_title(base.name.split("+")[0])
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    save_figure(fig, path)


def task_curve_figure(path: Path, starts: list[KnowledgeStart], runs: list[TrainingRun],
                      tasks: dict) -> None:
    """Per held-out task, each start's mean walk score over the seeds, walk by walk (a fall
    drawn at its cost), and the task's target."""
    from lnhd_cli.robot.plots import pyplot, save_figure

    plt = pyplot()
    fig, axes = plt.subplots(1, len(tasks), figsize=(4 * len(tasks), 3.6), squeeze=False)
    for ax, (task, table) in zip(axes[0], tasks.items()):
        for start in starts:
            mine = [r.curve for r in runs if r.task == task and r.start == start.id]
            cost = [[FALL_COST if row["fell"] or row["zmp_rms_x_m"] is None else
                     zmp_score(row["zmp_rms_x_m"], row["zmp_rms_y_m"]) for row in c] for c in mine]
            ax.plot(range(1, len(cost[0]) + 1), 1000 * np.mean(cost, axis=0), marker=".",
                    label=start.label, lw=2.2 if start.id in (LNHD, RANDOM) else 1.0)
        ax.axhline(1000 * zmp_score(*table["target_m"]), color="grey", ls=":", lw=1)
        ax.set_title(task)
        ax.set_xlabel("walk")
        ax.set_ylabel("mean ZMP RMS error of the walk (mm)")
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=6)
    fig.suptitle("Learning on each held-out task itself: the walk's error, mean over seeds "
                 f"(a fall counts {millimetres(FALL_COST):.0f} mm; dotted: the target)")
    fig.tight_layout()
    save_figure(fig, path)


def shown_scenario(unseen: dict[str, Scenario]) -> str:
    """The unseen scenario the ZMP figures walk: a push-type one where there is one."""
    return next((n for n, s in unseen.items() if push_type(s)), next(iter(unseen)))


def _transfer_runs(runs: list[TrainingRun]) -> dict[str, list[TrainingRun]]:
    """The default start's runs on the training scenario per feedback, numeric first."""
    return {fb: sorted((r for r in runs if r.task == TRAINING and r.feedback == fb),
                       key=lambda r: r.seed) for fb in ("numeric", "fuzzy")}


def draw_figures(out: Path, start: list[RuleBase], starts: list[KnowledgeStart],
                 scenarios: Scenarios, runs: list[TrainingRun], tasks: dict, trials: int) -> None:
    """One unseen push-type scenario walked before and after, the phase rules, the curves."""
    from lnhd_cli.robot.controllers import FuzzyController
    from lnhd_cli.robot.plots import zmp_figure
    from lnhd_cli.robot.walker import TRAJECTORY_COLUMNS
    from lnhd_cli.robot.simulate import walk

    shown = shown_scenario(scenarios.unseen)
    scene = scenarios.unseen[shown]
    zmp_figure(out / "zmp_before.png",
               [("error-map UFRB", walk(scene, FuzzyController(error_map(start)))[0].trajectory()),
                ("LNHD start", walk(scene, FuzzyController(start))[0].trajectory())],
               TRAJECTORY_COLUMNS, f"Before learning ({shown}, never trained on)")
    transfer = _transfer_runs(runs)
    for feedback, mine in transfer.items():
        zmp_figure(out / f"zmp_{feedback}_rl.png",
                   [(f"after RL on {TRAINING}, {feedback} feedback",
                     walk(scene, FuzzyController(mine[0].learned_bases))[0].trajectory())],
                   TRAJECTORY_COLUMNS, f"After RL with {feedback} feedback (seed 0, {shown})")
    phase_rule_figure(out / "phase_rules.png", start,
                      {fb: [r.learned_bases for r in mine] for fb, mine in transfer.items()},
                      f"Gait-phase rules before and after {trials} training walks on {TRAINING}")
    task_curve_figure(out / "learning_curves.png", starts, runs, tasks)


def write_learned(out: Path, start: list[RuleBase], runs: list[TrainingRun]) -> None:
    """The rules the default start learned on the training scenario with each feedback (seed 0)."""
    for feedback, mine in _transfer_runs(runs).items():
        for base, text in zip(start, mine[0].learned):
            atomic_write(out / f"learned_{feedback}" / f"{_file_name(base.name)}.yaml", text)


# ----------------------------------------------------------------------------- the run
def run_pipeline(out: Path, *, seeds: int = 10, trials: int = 25, task_walks: int = TASK_WALKS,
                 quick: bool = False, workers: int = 2, advance=None, message=print,
                 command: str = "lnhd pipeline") -> dict:
    """Every step above; writes report.md, metrics.json and results.md (the figures docs/
    quotes, made by ``command``) into ``out``; returns the metrics."""
    started = time.monotonic()
    scenarios = Scenarios.shipped(quick)
    parts, start, integration = integrate(out)
    parts_text = ", ".join(f"{n} {t['ufrb_rules']} rules" for n, t in integration.items())
    message(f"LNHD start: {parts_text}")
    baselines = walk_baselines(start, scenarios, seeds, workers)
    start_walks = walk_seeds(start, scenarios.evaluated, seeds, workers)
    starts = plan_starts(parts)
    evaluation = shipped_path("rules/evaluation.yaml").read_text()
    jobs = (task_jobs(starts, scenarios, evaluation, seeds, task_walks)
            + transfer_jobs(start, scenarios, evaluation, seeds, trials))
    runs = run_jobs(jobs, workers, advance)
    measured = measure(start, starts, scenarios, baselines, start_walks, runs, task_walks)
    draw_figures(out, start, starts, scenarios, runs, measured.tasks, trials)
    write_learned(out, start, runs)
    achieved = [g.as_json() for g in goals(measured, task_walks)]
    seconds = time.monotonic() - started
    metrics = {"integration": integration, "starts": [{"id": s.id, "label": s.label,
                                                       "sources": s.sources, "init": s.init}
                                                      for s in starts],
               "training_scenario": TRAINING, "quick": quick, "seeds": seeds, "trials": trials,
               "task_walks": task_walks, "target_factor": TARGET_FACTOR,
               "fall_cost_m": FALL_COST, "tasks": measured.tasks,
               "unseen": _listed(measured.unseen), "seen_in_tuning": _listed(measured.seen),
               "payload_type": measured.payload_type, "phase_rules": measured.phase_rules,
               "shown_scenario": shown_scenario(scenarios.unseen),
               "phase_rule_diffs": measured.phase_rule_diffs, "wall_time_s": seconds,
               "goals": achieved + [time_goal(seconds, quick).as_json()]}
    write_json(out / "metrics.json", metrics)
    atomic_write(out / "report.md", report(metrics))
    write_pipeline_results(out / "results.md", metrics, command)
    return metrics


def count_runs(seeds: int, quick: bool) -> int:
    """Training runs of a pipeline: every start on every unseen task, and the transfer runs
    (each feedback)."""
    return seeds * (len(UNSEEN[:1] if quick else UNSEEN) * len(START_IDS) + 2)


def _listed(tables: dict[str, dict[str, dict]]) -> dict[str, list[dict]]:
    return {name: list(rows.values()) for name, rows in tables.items()}


def _file_name(name: str) -> str:
    return name.split("+")[0].replace("-", "_")


# ----------------------------------------------------------------------------- 5. report
def _mm(value) -> str:
    return "-" if value is None else f"{millimetres(value):.1f}"


def _interval(c: dict, unit: str, scale: float = 1.0) -> str:
    """``-2.1 [-3.0, -1.2] walks (-40 %; lower)``: a difference, its interval, its verdict."""
    return (f"{scale * c['difference']:+.1f} [{scale * c['low']:+.1f}, {scale * c['high']:+.1f}]"
            f"{unit} ({100 * (c['ratio'] - 1):+.0f} %; {c['verdict']})")


def _title(m: dict) -> list[str]:
    lines = ["# lnhd pipeline report", ""]
    if m["quick"]:
        lines += ["*Quick run: short walks, few seeds and walks; the figures only show that the "
                  "chain works.*", ""]
    return lines


def _goals_section(m: dict) -> list[str]:
    return ["## Goals", "", "| goal | measured | met |", "| --- | --- | --- |"] + [
        f"| {g['goal']} | {g['figure']} | {'yes' if g['met'] else '**no**'} |" for g in m["goals"]]


def _integration_section(m: dict) -> list[str]:
    lines = ["", "## Knowledge integration (the LNHD start)", "",
             "| rule base | fused with | demonstrator NFRB rules | experience NFRB rules | UFRB "
             "rules | conflicts | gaps | equals rules/start/ |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for name, s in m["integration"].items():
        lines.append(f"| {name} | {s['data']} | {s['demonstration_rules']} | "
                     f"{s['experience_rules']} | {s['ufrb_rules']} | {s['conflicts']} | "
                     f"{s['gaps']} | {'yes' if s['same_as_shipped'] else 'no'} |")
    lines += ["", "NFRBs: heuristic extraction (sum) from `data/biped_demo_dd.csv` (the "
              "demonstrator) and from the pooled `data/experience/*_dd.csv` (lnhd's own walks on "
              "the scenarios that are not held out), frontal rows in the support-foot frame. "
              "UFRB: the expert's rule base fused with one NFRB after normalizing both "
              "(docs/method.md, \"Fusion\"). The *error-map UFRB* (the two error maps alone) is "
              "the comparison row and the base of every target.", "", "The starts compared below:",
              "", "| start | built from | its rules start |", "| --- | --- | --- |"]
    lines += [f"| {s['label']} | {s['sources']} | {'drawn at random' if s['init'] == 'random' else 'as built'} |"
              for s in m["starts"]]
    return lines


def _learning_section(m: dict) -> list[str]:
    labels = {s["id"]: s["label"] for s in m["starts"]}
    lines = ["", "## Learning on a new task, as a robot pays for it", "",
             f"Each start trained with fuzzy feedback on each held-out task itself, every rule "
             f"base learned, {m['seeds']} seeds, {m['task_walks']} walks per run. *Walks to the "
             f"target*: the first walk without exploration at or below {m['target_factor']} x the "
             "error-map UFRB's ZMP RMS error on that task in both planes (a run that never gets "
             f"there counts {m['task_walks'] + 1}). *Cost*: the mean over the first "
             f"{m['task_walks']} walks (exploring ones too) of each walk's mean ZMP RMS error over "
             f"the two planes; a walk that falls costs {millimetres(m['fall_cost_m']):.0f} mm. "
             "Against random: the difference of the means, its 95 % bootstrap interval (seeds "
             "resampled, paired, 10,000 times), the change of the mean and the verdict "
             "(\"no measurable difference\" when the interval holds 0).", ""]
    for task, t in m["tasks"].items():
        tx, ty = (millimetres(v) for v in t["target_m"])
        lines += [f"### {task}{' (push-type)' if t['push_type'] else ''}", "",
                  f"Target {tx:.1f} / {ty:.1f} mm.", "",
                  "| start | first walk (mm) | reached | walks to target | cost (mm) | falls | "
                  "walks against random | cost against random (mm) |",
                  "| --- | --- | --- | --- | --- | --- | --- | --- |"]
        for sid, ms in t["measures"].items():
            first = np.array([[np.nan if v is None else v for v in f] for f in ms["first"]])
            walks = censored(ms["walks"], m["task_walks"])
            c = t["against_random"].get(sid)
            lines.append(
                f"| {labels[sid]} | {millimetres(np.nanmean(first[:, 0])):.1f} / "
                f"{millimetres(np.nanmean(first[:, 1])):.1f} | "
                f"{sum(w is not None for w in ms['walks'])}/{len(ms['walks'])} | "
                f"{walks.mean():.1f} | {millimetres(np.mean(ms['cost'])):.1f} | "
                f"{sum(ms['falls'])} | {'-' if c is None else _interval(c['walks'], '')} | "
                f"{'-' if c is None else _interval(c['cost'], '', 1000)} |")
        lines.append("")
    return lines


def _fusion_section(m: dict) -> list[str]:
    lines = ["## The fused start against each single source", "",
             "Cost of the first walks (mm): the LNHD start's minus the source's, with its 95 % "
             "bootstrap interval (from the runs above).", "",
             "| task | " + " | ".join(f"against {s} only" for s in SINGLE_SOURCES) + " |",
             "| --- |" + " --- |" * len(SINGLE_SOURCES)]
    for task, t in m["tasks"].items():
        lines.append(f"| {task} | " + " | ".join(
            _interval(t["against_sources"][s]["cost"], "", 1000) for s in SINGLE_SOURCES) + " |")
    return lines


def _table(rows: list[dict]) -> list[str]:
    lines = ["| controller | sagittal (mm) | frontal (mm) | change vs error-map UFRB | "
             "difference vs error-map UFRB, 95 % interval (mm) | standing-phase error (mm) | "
             "falls |", "| --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        spread = len(r["x_mm"]) > 1
        x = f"{r['x_mean']:.1f}" + (f" +- {r['x_std']:.1f}" if spread else "")
        y = f"{r['y_mean']:.1f}" + (f" +- {r['y_std']:.1f}" if spread else "")
        st = " / ".join("-" if v != v else f"{v:.1f}" for v in r["standing_mm"])
        lines.append(f"| {r['controller']} | {x} | {y} | {100 * r['x_change']:+.0f} % / "
                     f"{100 * r['y_change']:+.0f} % | {plane_differences(r)} | {st} | "
                     f"{sum(r['fell'])}/{len(r['fell'])} |")
    return lines


def _transfer_section(m: dict) -> list[str]:
    lines = ["", "## Transfer: trained on one scenario, walked on scenarios never used", "",
             f"The LNHD start trained on `{m['training_scenario']}.yaml` for {m['trials']} walks "
             f"per run (its phase and integral rules learned), {m['seeds']} seeds; mean +- "
             "standard deviation over seeds; walks without exploration, seed k's on walk seed k "
             "(the scenario's noise seed plus k, perturbed start k), as the error map's and the "
             "start's walks; the difference is paired by walk seed. Standing-phase error: "
             "the ZMP RMS error while the robot stands (the phase channel at -1), per plane.", ""]
    for name, rows in m["unseen"].items():
        lines += [f"### {name}", ""] + _table(rows) + [""]
        for r in rows:
            if len(r["x_mm"]) > 1:
                cells = [f"{x:.1f} / {y:.1f}{' F' if f else ''}"
                         for x, y, f in zip(r["x_mm"], r["y_mm"], r["fell"])]
                lines.append(f"- {r['controller']}, per seed (sagittal / frontal mm): "
                             f"{'; '.join(cells)}")
        lines.append("")
    return lines


def _seen_section(m: dict) -> list[str]:
    if not m["seen_in_tuning"]:
        return []
    lines = ["## Scenarios walked while the learner and the knowledge were designed", "",
             "Not held out (the design looked at these), so they are no evidence of transfer.", ""]
    for name, rows in m["seen_in_tuning"].items():
        lines += [f"### {name}", ""] + _table(rows) + [""]
    return lines


def _paths_section(m: dict) -> list[str]:
    return [f"## ZMP paths ({m['shown_scenario']}, never trained on)", "",
            "![before learning](zmp_before.png)", "",
            "![after RL with numeric feedback](zmp_numeric_rl.png)", "",
            "![after RL with fuzzy feedback](zmp_fuzzy_rl.png)"]


def _phase_section(m: dict) -> list[str]:
    lines = ["", "## The learned gait-phase and integral rules", "",
             f"Consequent centre (hip-shift offset, mm) of each rule that reads the phase, at the "
             f"start and after fuzzy RL on {m['training_scenario']}, per seed. Frontal phase "
             "offsets are in the left-foot frame (positive: towards the support foot).", "",
             "| rule base | IF | start | learned, per seed |", "| --- | --- | --- | --- |"]
    for r in m["phase_rules"]:
        lines.append(f"| {r['rule_base']} | {r['when']} | {r['start_mm']:+.1f} | "
                     f"{', '.join(f'{v:+.1f}' for v in r['learned_mm'])} |")
    return lines + phase_rule_diff_lines(m["phase_rule_diffs"]) + [
        "", "![phase rules](phase_rules.png)"]


def phase_rule_diff_lines(diffs: dict[str, dict]) -> list[str]:
    """The report's tables of :func:`phase_rule_diffs`."""
    from lnhd_cli.knowledge.diff import diff_markdown

    lines = ["", "Seed 0's learned rules against the start, as `lnhd diff START LEARNED` "
             "prints them (term names: docs/learning.md, \"Names of learned terms\"):", ""]
    for name, diff in diffs.items():
        lines += [f"### {name}", "", diff_markdown(diff).rstrip("\n"), ""]
    return lines[:-1]


def _curves_section(m: dict) -> list[str]:
    return ["", "## Learning curves (each held-out task)", "",
            "![learning curves](learning_curves.png)", "",
            "PPO from scratch on the same environment: `python benchmarks/ppo.py` "
            "(`pip install -e '.[baselines]'`); its figures are in "
            "docs/learning.md, \"Against residual PPO on the same start\".", ""]


# the report's sections in order, each the metrics -> its Markdown lines
SECTIONS = (_title, _goals_section, _integration_section, _learning_section, _fusion_section,
            _transfer_section, _seen_section, _paths_section, _phase_section, _curves_section)


def report(m: dict) -> str:
    return "\n".join(line for section in SECTIONS for line in section(m))
