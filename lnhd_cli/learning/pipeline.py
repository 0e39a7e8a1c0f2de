"""``lnhd pipeline``: the whole method on the shipped files, ending in report.md.

1. integrate: per rule base of the controller (error map and gait-phase rules,
   per plane) the NFRB from the demonstrator's log, fused with the expert's
   rules into the UFRB (:mod:`lnhd_cli.knowledge.start`);
2. baselines: the error-map UFRB alone (the controller before gait-phase
   rules existed: the comparison row) and the untrained LNHD start walk every
   scenario;
3. train: fuzzy RL with numeric and with fuzzy feedback from the LNHD start
   on the training scenario over several seeds, and, for the walks-to-target
   comparison, from the expert's drafts and from random starts, a few
   processes at a time;
4. evaluate: the trained rules walk scenarios never used in training or
   tuning (``robots/scenarios/heldout_*.yaml``), without exploration;
5. report: tables per scenario and seed, the goals, ZMP plots, the learned
   phase rules, the learning curves.

Each step is a function of its own, called in turn by :func:`run_pipeline`. What
varies is data: the starts of training runs (:func:`plan_starts`, a
:class:`Start` each), the goals (:data:`GOALS`, functions giving
:class:`Goal` values with ids) and the report's sections (:data:`SECTIONS`,
functions of the metrics giving Markdown lines); a new start, goal or section is
one entry there.
"""

from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from lnhd_cli.artifacts import atomic_write, write_json
from lnhd_cli.fuzzy.rulebase import RuleBase, load_rule_base
from lnhd_cli.learning.measures import millimetres
from lnhd_cli.robot.scenario import Scenario, load_scenario
from lnhd_cli.shipped import shipped_path

TRAINING = "payload"
UNSEEN = ("heldout_stride", "heldout_load", "heldout_shove", "heldout_downhill")
# walked while the learner was designed (validation_*: held out until its first version
# was measured on them): reported apart, no evidence of transfer
SEEN = ("default", "push", "validation_gait", "validation_payload", "validation_push",
        "validation_slope")
PUSH_TYPE = ("heldout_shove",)
TARGET_FACTOR = 0.85  # the walks-to-target target: this times the error-map UFRB's error
RANDOM_BUDGET = 5  # the random start gets this many times the training budget
DRAFTS = ("rules/sagittal_expert_draft.yaml", "rules/frontal_expert_draft.yaml",
          "rules/sagittal_phase_expert.yaml", "rules/frontal_phase_expert.yaml")
GOAL_UNSEEN, GOAL_PUSH = 0.25, 0.40  # fractions below the error-map UFRB
QUICK = {"duration": 2.0, "gait": {"steps": 2}}
BASELINES = {"error-map": "error map UFRB", "lnhd-start": "LNHD start, before RL"}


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
def integrate(out: Path) -> tuple[list, dict]:
    """The LNHD start; writes its NFRBs, UFRBs and fusion reports; returns (UFRBs, table)."""
    from lnhd_cli.knowledge.start import build_start, start_paths

    parts = build_start()
    table = {}
    for part, shipped in zip(parts, start_paths()):
        atomic_write(out / f"nfrb_{part.name}.yaml", part.nfrb.to_yaml())
        atomic_write(out / f"ufrb_{part.name}.yaml", part.ufrb.to_yaml())
        write_json(out / f"fuse_{part.name}.json", part.fusion)
        table[part.name] = {"nfrb_rules": len(part.nfrb.rules),
                            "unreached": len(part.extraction["unreached"]),
                            "ufrb_rules": len(part.ufrb.rules),
                            "conflicts": len(part.fusion["conflicts"]),
                            "gaps": len(part.fusion["gaps"]),
                            "same_as_shipped": Path(shipped).read_text() == part.ufrb.to_yaml()}
    return [p.ufrb for p in parts], table


def error_map(start: list[RuleBase]) -> list[RuleBase]:
    """The start without its gait-phase rules: the comparison row."""
    return [b for b in start if "phase" not in b.inputs]


# ----------------------------------------------------------------------------- 2. baselines
def walk_baselines(start: list[RuleBase], scenarios: Scenarios) -> dict[str, dict[str, dict]]:
    """Baseline id -> scenario -> the walk's metrics, for the rules before any learning."""
    from lnhd_cli.learning.train import evaluate

    rules = {"error-map": error_map(start), "lnhd-start": start}
    return {key: evaluate(rules[key], scenarios.everywhere) for key in BASELINES}


def walks_target(baselines: dict) -> tuple[float, float]:
    """The walks-to-target target: TARGET_FACTOR times the error-map UFRB's error."""
    reference = baselines["error-map"][TRAINING]
    return (TARGET_FACTOR * reference["zmp_rms_x_m"], TARGET_FACTOR * reference["zmp_rms_y_m"])


# ----------------------------------------------------------------------------- 3-4. training
@dataclass(frozen=True)
class Start:
    """Where training runs begin (one per seed) and how they learn.

    ``row``: the row of the scenario tables that shows its trained rules (None: not
    shown); ``evaluate``: its trained rules walk the evaluation scenarios;
    ``to_target``: its runs stop at the walks-to-target target.
    """

    id: str
    label: str
    rules: list[RuleBase]
    feedback: str
    trials: int
    init: str = "rules"
    learn: str = "phase"
    evaluate: bool = True
    to_target: bool = False
    row: str | None = None


def plan_starts(start: list[RuleBase], trials: int, quick: bool) -> list[Start]:
    """The LNHD start with both feedbacks, and for the walks-to-target comparison the
    expert's drafts and random starts (the latter given RANDOM_BUDGET times the walks).
    Their order is that of every table and figure."""
    drafts = [load_rule_base(shipped_path(p).read_text(), p) for p in DRAFTS]
    random_trials = trials * (1 if quick else RANDOM_BUDGET)
    walked = not quick  # seconds, not minutes: only the LNHD runs walk the other scenarios
    return [
        Start("lnhd-numeric", "LNHD start, numeric feedback", start, "numeric", trials,
              row="after RL, numeric feedback"),
        Start("lnhd-fuzzy", "LNHD start, fuzzy feedback", start, "fuzzy", trials,
              row="after RL, fuzzy feedback"),
        Start("draft", "expert's drafts (no data), fuzzy", drafts, "fuzzy", trials,
              evaluate=walked, row="after fuzzy RL from the expert's drafts"),
        Start("random-phase", "error-map UFRB + random phase rules, fuzzy", start, "fuzzy",
              trials, init="random", evaluate=walked,
              row="after fuzzy RL from random phase rules"),
        Start("random-all", "random (every rule random, all learned), fuzzy", start, "fuzzy",
              random_trials, init="random", learn="all", evaluate=walked, to_target=True,
              row="after fuzzy RL from random rules (until the target)"),
    ]


@dataclass(frozen=True)
class TrainingJob:
    """One training run as plain data, for a process of its own."""

    start: str
    rules: list[str]  # YAML
    evaluation: str  # fuzzy feedback's rule base, YAML
    scenario: dict
    feedback: str
    init: str
    learn: str
    seed: int
    trials: int
    target: tuple[float, float] | None
    evaluate: dict[str, dict] | None  # scenarios its trained rules walk


@dataclass
class TrainingRun:
    """What a training run gives back: its curve, the rules kept and their walks."""

    start: str
    feedback: str
    seed: int
    curve: list[dict]
    kept_trial: int
    learned: list[str]  # YAML
    evaluation: dict[str, dict] | None = None  # scenario -> metrics of the trained rules
    learned_bases: list[RuleBase] = field(default_factory=list)  # loaded where it is read


def train_run(job: TrainingJob) -> TrainingRun:
    """One training run in a process of its own, then its evaluation walks; plain data."""
    from lnhd_cli.learning.train import TrainingOptions, build_trainer, evaluate

    rules = [load_rule_base(text) for text in job.rules]
    evaluation = load_rule_base(job.evaluation)
    scenario = Scenario.model_validate(job.scenario)
    options = TrainingOptions(feedback=job.feedback, init=job.init, learn=job.learn,
                              seed=job.seed, trials=job.trials, target=job.target)
    trainer = build_trainer(rules, scenario, options, evaluation=evaluation).fit()
    run = TrainingRun(job.start, job.feedback, job.seed, trainer.curve_, trainer.kept_trial_,
                      [rb.to_yaml() for rb in trainer.learned_rule_bases_])
    if job.evaluate:
        scenes = {name: Scenario.model_validate(s) for name, s in job.evaluate.items()}
        run.evaluation = evaluate(trainer.learned_rule_bases_, scenes)
    return run


def training_jobs(starts: list[Start], scenarios: Scenarios, evaluation_text: str, seeds: int,
                  target: tuple[float, float]) -> list[TrainingJob]:
    evaluate = {n: s.model_dump() for n, s in scenarios.evaluated.items()}
    return [TrainingJob(start.id, [rb.to_yaml() for rb in start.rules], evaluation_text,
                        scenarios.training.model_dump(), start.feedback, start.init,
                        start.learn, seed, start.trials, target if start.to_target else None,
                        evaluate if start.evaluate else None)
            for start in starts for seed in range(seeds)]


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


def row(name: str, runs: list[dict], reference: dict) -> dict:
    """Mean, spread, per-seed figures and change against ``reference`` of some walks."""
    xs, ys = _mm_array(runs, "zmp_rms_x_m"), _mm_array(runs, "zmp_rms_y_m")
    rx, ry = millimetres(reference["zmp_rms_x_m"]), millimetres(reference["zmp_rms_y_m"])
    return {"controller": name, "x_mm": xs.round(2).tolist(), "y_mm": ys.round(2).tolist(),
            "fell": [bool(m["fell"]) for m in runs], "x_mean": float(np.mean(xs)),
            "x_std": float(np.std(xs)), "y_mean": float(np.mean(ys)), "y_std": float(np.std(ys)),
            "x_change": float(np.mean(xs) / rx - 1), "y_change": float(np.mean(ys) / ry - 1)}


def scenario_tables(names, baselines: dict, runs: list[TrainingRun],
                    starts: list[Start]) -> dict[str, dict[str, dict]]:
    """Scenario -> row id (a baseline's or a start's) -> :func:`row`, against the error map."""
    shown = [s for s in starts if s.row]
    tables = {}
    for name in names:
        reference = baselines["error-map"][name]
        rows = {key: row(BASELINES[key], [baselines[key][name]], reference) for key in BASELINES}
        for start in shown:
            walks = [r.evaluation[name] for r in runs if r.start == start.id and r.evaluation]
            if walks:
                rows[start.id] = row(start.row, walks, reference)
        tables[name] = rows
    return tables


def walks_to_target(runs: list[TrainingRun], starts: list[Start], target) -> dict:
    """Per start: the first walk without exploration that reached the target, per seed."""
    from lnhd_cli.learning.train import reached as within

    table = {}
    for start in starts:
        mine = [r for r in runs if r.start == start.id]
        firsts = [next((row["trial"] for row in r.curve if not row["explored"]
                        and within(row, target)), None) for r in mine]
        reached = [f for f in firsts if f is not None]
        table[start.id] = {"label": start.label, "budget": start.trials, "per_seed": firsts,
                           "reached": len(reached), "runs": len(mine),
                           "mean": float(np.mean(reached)) if reached else None}
    return table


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
            rows.append({"rule_base": base.name.split("+")[0], "when": rule.antecedent["phase"],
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

    unseen: dict[str, dict[str, dict]]  # scenario -> row id -> row
    seen: dict[str, dict[str, dict]]
    reach: dict[str, dict]  # start id -> walks to target
    phase_rules: list[dict]
    phase_rule_diffs: dict[str, dict]  # seed 0's learned phase rules against the start


def measure(start: list[RuleBase], scenarios: Scenarios, baselines: dict,
            runs: list[TrainingRun], starts: list[Start], target) -> Measured:
    fuzzy = [r.learned_bases for r in runs if r.start == "lnhd-fuzzy"]
    return Measured(scenario_tables(scenarios.unseen, baselines, runs, starts),
                    scenario_tables(scenarios.seen, baselines, runs, starts),
                    walks_to_target(runs, starts, target), phase_rule_table(start, fuzzy),
                    phase_rule_diffs(start, fuzzy[0]))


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


def unseen_goals(m: Measured) -> list[Goal]:
    """Per unseen scenario: fuzzy RL well below the error-map UFRB in each plane, no falls."""
    goals = []
    for name, rows in m.unseen.items():
        r = rows["lnhd-fuzzy"]
        bound = GOAL_PUSH if name in PUSH_TYPE else GOAL_UNSEEN
        goals.append(Goal(
            f"unseen-{name}", f"{name}: fuzzy RL at least {100 * bound:.0f} % below the "
            "error-map UFRB in each plane, no falls",
            f"{100 * r['x_change']:+.0f} % / {100 * r['y_change']:+.0f} %, {sum(r['fell'])} falls",
            r["x_change"] <= -bound and r["y_change"] <= -bound and not any(r["fell"])))
    return goals


def feedback_goals(m: Measured) -> list[Goal]:
    """Fuzzy feedback at least as good as numeric, per plane, over seeds and unseen scenarios."""
    goals = []
    for plane, key in (("sagittal", "x_mean"), ("frontal", "y_mean")):
        f = np.mean([rows["lnhd-fuzzy"][key] for rows in m.unseen.values()])
        n = np.mean([rows["lnhd-numeric"][key] for rows in m.unseen.values()])
        goals.append(Goal(f"fuzzy-feedback-{plane}", f"fuzzy feedback at least as good as "
                          f"numeric, {plane}, mean over seeds and unseen scenarios",
                          f"fuzzy {f:.1f} mm, numeric {n:.1f} mm", bool(f <= n)))
    return goals


def target_goal(m: Measured) -> list[Goal]:
    """The LNHD start reaches the target in at most a fifth of the random start's walks."""
    lnhd, random_all = m.reach["lnhd-fuzzy"], m.reach["random-all"]
    if lnhd["mean"] is None:
        met, figure = False, "the LNHD start did not reach the target"
    elif random_all["reached"] == 0:
        met = lnhd["reached"] == lnhd["runs"]
        figure = (f"LNHD start {lnhd['mean']:.1f} walks ({lnhd['reached']}/{lnhd['runs']} seeds); "
                  f"random start never within {random_all['budget']} walks")
    else:
        met = lnhd["reached"] == lnhd["runs"] and lnhd["mean"] * 5 <= random_all["mean"]
        figure = f"LNHD start {lnhd['mean']:.1f} walks, random start {random_all['mean']:.1f}"
    return [Goal("walks-to-target", "the LNHD start reaches the target in at most a fifth of "
                 "the random start's walks", figure, bool(met))]


GOALS = (unseen_goals, feedback_goals, target_goal)


def goals(m: Measured) -> list[Goal]:
    """Each goal of the learning issue (:data:`GOALS`), with the figure that decides it."""
    return [goal for check in GOALS for goal in check(m)]


# ----------------------------------------------------------------------------- 5. figures
def phase_rule_figure(path: Path, start: list, learned: dict[str, list[list]], title: str) -> None:
    """The phase rule bases' hip shift over the step (left-foot frame), start and learned."""
    from lnhd_cli.fuzzy.engine import Engine
    from lnhd_cli.robot.plots import pyplot, save_figure

    plt = pyplot()
    phase = np.linspace(0.0, 0.999, 200)
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    planes = [(i, b) for i, b in enumerate(start) if "phase" in b.inputs]
    colours = {"numeric": "#2471a3", "fuzzy": "#c0392b"}
    for ax, (index, base) in zip(axes, planes):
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
    axes[0].legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    save_figure(fig, path)


def shown_scenario(unseen: dict[str, Scenario]) -> str:
    """The unseen scenario the ZMP figures walk: a push-type one where there is one."""
    return "heldout_shove" if "heldout_shove" in unseen else next(iter(unseen))


def _by_feedback(runs: list[TrainingRun]) -> dict[str, list[TrainingRun]]:
    """The LNHD start's runs per feedback, numeric first."""
    return {fb: [r for r in runs if r.start == f"lnhd-{fb}"] for fb in ("numeric", "fuzzy")}


def draw_figures(out: Path, start: list[RuleBase], scenarios: Scenarios, runs: list[TrainingRun],
                 starts: list[Start], reference: dict, seeds: int, trials: int) -> None:
    """One unseen push-type scenario walked before and after, the phase rules, the curves."""
    from lnhd_cli.learning.train import learning_curve_figure
    from lnhd_cli.robot.controllers import FuzzyController
    from lnhd_cli.robot.plots import zmp_figure
    from lnhd_cli.robot.sim import TRAJECTORY_COLUMNS
    from lnhd_cli.robot.simulate import walk

    shown = shown_scenario(scenarios.unseen)
    scene = scenarios.unseen[shown]
    zmp_figure(out / "zmp_before.png",
               [("error-map UFRB", walk(scene, FuzzyController(error_map(start)))[0].trajectory()),
                ("LNHD start", walk(scene, FuzzyController(start))[0].trajectory())],
               TRAJECTORY_COLUMNS, f"Before learning ({shown}, never trained on)")
    by_feedback = _by_feedback(runs)
    for feedback, mine in by_feedback.items():
        zmp_figure(out / f"zmp_{feedback}_rl.png",
                   [(f"after RL, {feedback} feedback",
                     walk(scene, FuzzyController(mine[0].learned_bases))[0].trajectory())],
                   TRAJECTORY_COLUMNS, f"After RL with {feedback} feedback (seed 0, {shown})")
    phase_rule_figure(out / "phase_rules.png", start,
                      {fb: [r.learned_bases for r in mine] for fb, mine in by_feedback.items()},
                      f"Gait-phase rules before and after {trials} training walks")
    learning_curve_figure(out / "learning_curves.png", mean_curves(runs, starts),
                          f"{TRAINING} (training), walks without exploration, mean over {seeds} seeds "
                          "(runs stop at the target where it ends them)",
                          reference=reference)


def mean_curves(runs: list[TrainingRun], starts: list[Start]) -> dict[str, list[dict]]:
    """Per start: the learning curve averaged over its seeds (a run that stopped at the
    target drops out of the mean from then on)."""
    curves = {}
    for start in starts:
        mine = [r for r in runs if r.start == start.id]
        length = max(len(r.curve) for r in mine)
        curves[start.label] = [
            {"trial": t + 1, "explored": max(r.curve[t]["explored"] for r in going),
             "zmp_rms_x_m": float(np.mean([_v(r.curve[t]["zmp_rms_x_m"]) for r in going])),
             "zmp_rms_y_m": float(np.mean([_v(r.curve[t]["zmp_rms_y_m"]) for r in going]))}
            for t in range(length) for going in [[r for r in mine if len(r.curve) > t]]]
    return curves


def write_learned(out: Path, start: list[RuleBase], runs: list[TrainingRun]) -> None:
    """The rules the LNHD start learned with each feedback (seed 0)."""
    for feedback, mine in _by_feedback(runs).items():
        for base, text in zip(start, mine[0].learned):
            atomic_write(out / f"learned_{feedback}" / f"{_file_name(base.name)}.yaml", text)


# ----------------------------------------------------------------------------- the run
def run_pipeline(out: Path, *, seeds: int = 5, trials: int = 25, quick: bool = False,
                 workers: int = 2, advance=None, message=print) -> dict:
    """Every step above; writes report.md and metrics.json into ``out``; returns the metrics."""
    scenarios = Scenarios.shipped(quick)
    start, integration = integrate(out)
    parts = ", ".join(f"{name} {table['ufrb_rules']} rules" for name, table in integration.items())
    message(f"LNHD start: {parts}")
    baselines = walk_baselines(start, scenarios)
    target = walks_target(baselines)
    starts = plan_starts(start, trials, quick)
    evaluation_text = shipped_path("rules/evaluation.yaml").read_text()
    runs = run_jobs(training_jobs(starts, scenarios, evaluation_text, seeds, target), workers,
                    advance)
    measured = measure(start, scenarios, baselines, runs, starts, target)
    draw_figures(out, start, scenarios, runs, starts, baselines["error-map"][TRAINING], seeds,
                 trials)
    write_learned(out, start, runs)
    metrics = {"integration": integration, "training_scenario": TRAINING, "quick": quick,
               "seeds": seeds, "trials": trials, "target_zmp_rms_m": list(target),
               "target_factor": TARGET_FACTOR, "baselines_on_training": {
                   BASELINES[k]: v[TRAINING] for k, v in baselines.items()},
               "unseen": _listed(measured.unseen), "seen_in_tuning": _listed(measured.seen),
               "walks_to_target": measured.reach, "phase_rules": measured.phase_rules,
               "shown_scenario": shown_scenario(scenarios.unseen),
               "phase_rule_diffs": measured.phase_rule_diffs,
               "goals": [g.as_json() for g in goals(measured)]}
    write_json(out / "metrics.json", metrics)
    atomic_write(out / "report.md", report(metrics))
    return metrics


def _listed(tables: dict[str, dict[str, dict]]) -> dict[str, list[dict]]:
    return {name: list(rows.values()) for name, rows in tables.items()}


def _file_name(name: str) -> str:
    return name.split("+")[0].replace("-", "_")


def _v(value):
    return np.nan if value is None else value


# ----------------------------------------------------------------------------- 5. report
def _table(rows: list[dict]) -> list[str]:
    lines = ["| controller | sagittal (mm) | frontal (mm) | change vs error-map UFRB | falls |",
             "| --- | --- | --- | --- | --- |"]
    for r in rows:
        spread = len(r["x_mm"]) > 1
        x = f"{r['x_mean']:.1f}" + (f" +- {r['x_std']:.1f}" if spread else "")
        y = f"{r['y_mean']:.1f}" + (f" +- {r['y_std']:.1f}" if spread else "")
        lines.append(f"| {r['controller']} | {x} | {y} | {100 * r['x_change']:+.0f} % / "
                     f"{100 * r['y_change']:+.0f} % | {sum(r['fell'])}/{len(r['fell'])} |")
    return lines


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
             "| rule base | NFRB rules | cells the data never reached | UFRB rules | conflicts | "
             "gaps | equals rules/start/ |", "| --- | --- | --- | --- | --- | --- | --- |"]
    for name, s in m["integration"].items():
        lines.append(f"| {name} | {s['nfrb_rules']} | {s['unreached']} | {s['ufrb_rules']} | "
                     f"{s['conflicts']} | {s['gaps']} | {'yes' if s['same_as_shipped'] else 'no'} |")
    return lines + [
        "", "NFRB: Wang-Mendel extraction from `data/biped_demo_dd.csv` (the demonstrator "
        "walking the payload scenario; frontal phase rules read in the left-foot frame). "
        "UFRB: each expert rule base fused with its NFRB by the weighted mean, alpha 0.5. "
        "The *error-map UFRB* is the controller without gait-phase rules: the comparison row."]


def _unseen_section(m: dict) -> list[str]:
    lines = ["", "## ZMP RMS error on scenarios never used in training or tuning", "",
             f"Trained on `{m['training_scenario']}.yaml` for {m['trials']} walks per run; "
             f"{m['seeds']} seeds; mean +- standard deviation over seeds; walks without "
             "exploration.", ""]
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
    lines = ["## Scenarios walked while the learner was designed", "",
             "Not held out (the design looked at these), so they are no evidence of transfer.", ""]
    for name, rows in m["seen_in_tuning"].items():
        lines += [f"### {name}", ""] + _table(rows) + [""]
    return lines


def _target_section(m: dict) -> list[str]:
    tx, ty = (1000 * v for v in m["target_zmp_rms_m"])
    lines = ["## Walks to a fixed target", "",
             f"Target: a walk without exploration on the training scenario with ZMP RMS error at "
             f"most {tx:.1f} mm sagittal and {ty:.1f} mm frontal ({m['target_factor']} x the "
             "error-map UFRB's own error there). Every walk counts, exploring or not.", "",
             "| start | budget (walks) | reached | mean walks (where reached) | per seed |",
             "| --- | --- | --- | --- | --- |"]
    for r in m["walks_to_target"].values():
        mean = "-" if r["mean"] is None else f"{r['mean']:.1f}"
        per = ", ".join("-" if v is None else str(v) for v in r["per_seed"])
        lines.append(f"| {r['label']} | {r['budget']} | {r['reached']}/{r['runs']} | {mean} | {per} |")
    return lines + ["", "PPO from scratch on the same environment: `python benchmarks/ppo.py` "
                    "(`pip install -e '.[baselines]'`); its figures are in the README."]


def _paths_section(m: dict) -> list[str]:
    return ["", f"## ZMP paths ({m['shown_scenario']}, never trained on)", "",
            "![before learning](zmp_before.png)", "",
            "![after RL with numeric feedback](zmp_numeric_rl.png)", "",
            "![after RL with fuzzy feedback](zmp_fuzzy_rl.png)"]


def _phase_section(m: dict) -> list[str]:
    lines = ["", "## The learned gait-phase rules", "",
             "Consequent centre (hip-shift offset, mm) of each phase rule, at the start and after "
             "fuzzy RL, per seed. Frontal offsets are in the left-foot frame (positive: towards "
             "the support foot).", "", "| rule base | IF phase is | start | learned, per seed |",
             "| --- | --- | --- | --- |"]
    for r in m["phase_rules"]:
        lines.append(f"| {r['rule_base']} | {r['when']} | {r['start_mm']:+.1f} | "
                     f"{', '.join(f'{v:+.1f}' for v in r['learned_mm'])} |")
    return lines + phase_rule_diff_lines(m["phase_rule_diffs"]) + [
        "", "![phase rules](phase_rules.png)"]


def phase_rule_diff_lines(diffs: dict[str, dict]) -> list[str]:
    """The report's tables of :func:`phase_rule_diffs`."""
    from lnhd_cli.knowledge.diff import diff_markdown

    lines = ["", "Seed 0's learned phase rules against the start, as `lnhd diff START LEARNED` "
             "prints them (term names: docs/learning.md, \"Names of learned terms\"):", ""]
    for name, diff in diffs.items():
        lines += [f"### {name}", "", diff_markdown(diff).rstrip("\n"), ""]
    return lines[:-1]


def _curves_section(m: dict) -> list[str]:
    return ["", "## Learning curves (training scenario)", "",
            "![learning curves](learning_curves.png)", ""]


# the report's sections in order, each the metrics -> its Markdown lines
SECTIONS = (_title, _goals_section, _integration_section, _unseen_section, _seen_section,
            _target_section, _paths_section, _phase_section, _curves_section)


def report(m: dict) -> str:
    return "\n".join(line for section in SECTIONS for line in section(m))
