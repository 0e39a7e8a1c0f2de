"""``lnhd train``: walks of fuzzy reinforcement learning on the biped.

A trial is one walk of the training scenario with the current rules (with
SAM's held exploration on every ``explore_every``-th walk), followed by one
update of the critic and the actors (:mod:`lnhd_cli.learning.agent`). After
every trial the whole learning state is written atomically to
``checkpoint.json``; ``resume`` continues from it to the same result as an
uninterrupted run.
"""

from __future__ import annotations

import hashlib
import json
import math
from pathlib import Path

import numpy as np

from lnhd_cli.artifacts import atomic_write, write_json
from lnhd_cli.errors import InputError
from lnhd_cli.fuzzy.rulebase import RuleBase
from lnhd_cli.knowledge.diff import learning_diff
from lnhd_cli.learning.actor import RuleBaseActor
from lnhd_cli.learning.agent import Agent, LearnerSettings, record_walk
from lnhd_cli.robot.channels import Wiring
from lnhd_cli.robot.controllers import FuzzyController
from lnhd_cli.robot.env import FEEDBACKS, FeedbackSignal
from lnhd_cli.robot.scenario import Scenario

CURVE_COLUMNS = ["trial", "explored", "zmp_rms_x_m", "zmp_rms_y_m", "mean_reward", "fell", "steps",
                 "sigma_m"]
INITS = ("rules", "random")
LEARNS = ("phase", "all")
KEEPS = ("best", "last")
TRAINING_FILES = ("learning_curve.csv", "critic.json", "metrics.json", "learning_curve.png",
                  "rules_diff.md")


def score(metrics: dict) -> float:
    """Lower is better: the mean of the two planes' ZMP RMS error; a fall is worst."""
    if metrics["fell"] or metrics["zmp_rms_x_m"] is None:
        return math.inf
    return 0.5 * (metrics["zmp_rms_x_m"] + metrics["zmp_rms_y_m"])


def reached(metrics: dict, target: tuple[float, float] | None) -> bool:
    """A walk without a fall at or below the target ZMP RMS error in both planes."""
    return (target is not None and not metrics["fell"] and metrics["zmp_rms_x_m"] is not None
            and metrics["zmp_rms_x_m"] <= target[0] and metrics["zmp_rms_y_m"] <= target[1])


def reads_phase(base: RuleBase) -> bool:
    return "phase" in base.inputs


class Trainer:
    """Hyperparameters in ``__init__``; :meth:`fit` trains; results in attributes ending in ``_``.

    ``learn``: ``phase`` adjusts the rule bases that read the gait phase and keeps
    the others as they are; ``all`` adjusts every rule base. ``init="random"``
    draws the adjusted rules' consequent centres uniformly (the baseline start).
    """

    def __init__(self, rule_bases: list[RuleBase], scenario: Scenario, *, feedback: str = "fuzzy",
                 evaluation: RuleBase | None = None, init: str = "rules", learn: str = "phase",
                 seed: int = 0, trials: int = 25, keep: str = "best",
                 target: tuple[float, float] | None = None,
                 settings: LearnerSettings | None = None):
        self.rule_bases = rule_bases
        self.scenario = scenario
        self.feedback = feedback
        self.evaluation = evaluation
        self.init = init
        self.learn = learn
        self.seed = seed
        self.trials = trials
        self.keep = keep
        self.target = target  # (sagittal, frontal) ZMP RMS in m: stop once a walk is within both
        self.settings = settings or LearnerSettings()

    # ------------------------------------------------------------------ set-up
    def validate(self) -> None:
        """Every check that needs no walk: run before anything is written."""
        for name, value, allowed in (("--feedback", self.feedback, FEEDBACKS),
                                     ("--init", self.init, INITS), ("--learn", self.learn, LEARNS),
                                     ("--keep", self.keep, KEEPS)):
            if value not in allowed:
                raise InputError(f"{name}: unknown value '{value}': use {' or '.join(allowed)}")
        if not isinstance(self.trials, int) or self.trials < 1:
            raise InputError("must be at least 1", field="trials")
        if self.seed < 0:
            raise InputError("--seed must be 0 or more")
        if self.target is not None and not all(math.isfinite(t) and t > 0 for t in self.target):
            raise InputError("--target-zmp-rms must be a positive number of metres")
        if not self.rule_bases:
            raise InputError("train needs at least one balance rule base (--rules)")
        for base in self.rule_bases:
            Wiring.of(base)
        FeedbackSignal(self.feedback, self.evaluation)
        if not self._learned():
            raise InputError("--learn phase: no rule base reads the phase channel; give one "
                             "(for example rules/sagittal_phase_expert.yaml) or use --learn all")

    def _learned(self) -> list[int]:
        """Indices of the rule bases ``learn`` adjusts."""
        return [i for i, b in enumerate(self.rule_bases) if self.learn == "all" or reads_phase(b)]

    def _fingerprint(self) -> str:
        parts = [rb.to_yaml() for rb in self.rule_bases]
        parts += [self.scenario.model_dump_json(), self.feedback, self.init, self.learn,
                  str(self.seed), self.keep, str(self.target), json.dumps(self.settings.state(), sort_keys=True),
                  self.evaluation.to_yaml() if self.evaluation else ""]
        return hashlib.sha256("\n".join(parts).encode()).hexdigest()

    def _build(self):
        self.validate()
        rng = np.random.default_rng(np.random.SeedSequence(self.seed))
        walk_seed = int(rng.integers(0, 2**31 - 1))
        learned = self._learned()
        actors = [RuleBaseActor(self.rule_bases[i]) for i in learned]
        if self.init == "random":
            for actor in actors:
                actor.centres_ = actor.randomized(rng)
        agent = Agent(actors, [Wiring.of(a.template) for a in actors], rng, self.settings,
                      1.0 / self.scenario.control_rate)
        return rng, walk_seed, learned, agent

    def rule_bases_for(self, learned: list[int], agent: Agent, centres: np.ndarray,
                       meta=None) -> list[RuleBase]:
        """All rule bases, the learned ones with the given centres (flat, in actor order)."""
        bases = list(self.rule_bases)
        for index, actor, part in zip(learned, agent.actors, agent.split(centres)):
            bases[index] = actor.rule_base(part, meta=meta, source="learned" if meta else None)
        return bases

    # ------------------------------------------------------------------ training
    def fit(self, checkpoint: Path | None = None, resume: bool = False, advance=None) -> "Trainer":
        """Walk and learn for ``trials`` walks (fewer when ``target`` is reached); sets
        ``curve_``, ``learned_rule_bases_``, ``initial_rule_bases_``, ``kept_trial_``,
        ``walks_to_target_`` and ``agent_``."""
        from lnhd_cli.robot.simulate import walk

        rng, walk_seed, learned, agent = self._build()
        feedback = FeedbackSignal(self.feedback, self.evaluation)
        self.initial_rule_bases_ = self.rule_bases_for(learned, agent, agent.centres)
        fingerprint = self._fingerprint()
        curve: list[dict] = []
        best = None  # (score, trial, centres) of the best walk without exploration
        if resume:
            state = self._read_checkpoint(checkpoint, fingerprint)
            try:
                agent.load(state["agent"])
                rng.bit_generator.state = state["rng"]
                curve = list(state["curve"])
                best = (float(state["best"]["score"]), int(state["best"]["trial"]),
                        np.array(state["best"]["centres"], dtype=float))
                last_walked = np.array(state["last_walked"], dtype=float)
                if best[2].shape != agent.centres.shape or last_walked.shape != agent.centres.shape:
                    raise ValueError("centres of another shape")
            except (KeyError, TypeError, ValueError, IndexError, AttributeError):
                raise InputError("--resume: not a checkpoint of lnhd train (damaged or foreign)",
                                 file=str(checkpoint)) from None
            if advance:
                advance(len(curve))
        self.walks_to_target_ = next((r["trial"] for r in curve if not r["explored"]
                                      and reached(r, self.target)), None)
        for trial in range(len(curve), self.trials):
            if self.walks_to_target_ is not None:
                break
            explored = (trial + 1) % self.settings.explore_every == 0 and trial < self.trials - 1
            delta = agent.explore() if explored else None
            walked = agent.centres + delta if explored else agent.centres.copy()
            bases = self.rule_bases_for(learned, agent, walked)
            walker, ticks = walk(self.scenario, FuzzyController(bases), seed=walk_seed)
            metrics = walker.metrics()
            record = record_walk(ticks, agent.actors, agent.wirings, agent.split(walked), feedback,
                                 metrics)
            row = {"trial": trial + 1, "explored": int(explored), "zmp_rms_x_m": metrics["zmp_rms_x_m"],
                   "zmp_rms_y_m": metrics["zmp_rms_y_m"],
                   "mean_reward": float(record.reward[record.counted].mean()) if record.counted.any() else None,
                   "fell": int(metrics["fell"]), "steps": metrics["steps_taken"],
                   "sigma_m": agent.sigma if explored else 0.0}
            curve.append(row)
            if not explored:
                if reached(metrics, self.target):
                    self.walks_to_target_ = trial + 1  # the loop stops after this walk
                if best is None or score(metrics) < best[0]:
                    best = (score(metrics), trial + 1, walked.copy())
                elif self.settings.anchor_best:
                    # worse than the best rules so far: learn on from those, not from here
                    agent.centres = best[2].copy()
            last_walked = walked
            agent.update(record, walked, delta)
            if checkpoint is not None:
                write_json(checkpoint, {
                    "fingerprint": fingerprint, "curve": curve, "agent": agent.state(),
                    "rng": rng.bit_generator.state, "last_walked": last_walked.tolist(),
                    "best": {"score": best[0], "trial": best[1], "centres": best[2].tolist()}})
            if advance:
                advance(1)
        self.agent_ = agent
        self.curve_ = curve
        last = curve[-1]
        kept = best if self.keep == "best" else (None, last["trial"], last_walked)
        self.kept_trial_ = kept[1]
        meta = {"trained_from": [b.name for b in self.rule_bases], "init": self.init,
                "learn": self.learn, "feedback": self.feedback, "trials": len(curve),
                "seed": self.seed, "kept": self.keep, "kept_trial": kept[1]}
        self.learned_rule_bases_ = self.rule_bases_for(learned, agent, kept[2], meta=meta)
        self.learned_indices_ = learned
        return self

    def _read_checkpoint(self, checkpoint: Path | None, fingerprint: str) -> dict:
        if checkpoint is None or not checkpoint.exists():
            raise InputError(f"--resume: no checkpoint at {checkpoint}")
        try:
            state = json.loads(checkpoint.read_text())
            ok = isinstance(state, dict) and {"fingerprint", "curve", "agent", "rng", "best",
                                           "last_walked"} <= set(state)
        except (ValueError, UnicodeDecodeError):
            ok = False
        if not ok:
            raise InputError("--resume: not a checkpoint of lnhd train (damaged or foreign)",
                             file=str(checkpoint))
        if state["fingerprint"] != fingerprint:
            raise InputError("--resume: the checkpoint was made by another configuration "
                             "(rules, scenario, feedback, init, learn, seed or settings differ)",
                             file=str(checkpoint))
        return state


def write_training(out: Path, trainer: Trainer, rule_files: list[str],
                   scenarios: dict[str, Scenario]) -> tuple[dict, dict]:
    """A fitted trainer's artifacts in ``out``: every rule base (as ``rule_files``, in the
    order given), the learned ones' diff against their start, the learning curve, the
    critic, metrics with the initial and trained rules walked on ``scenarios``, and the
    plot. Returns (before, after) metrics."""
    for name, base in zip(rule_files, trainer.learned_rule_bases_):
        atomic_write(out / name, base.to_yaml())
    atomic_write(out / "rules_diff.md", learning_diff([
        (rule_files[i], trainer.rule_bases[i], trainer.learned_rule_bases_[i])
        for i in trainer.learned_indices_]))
    atomic_write(out / "learning_curve.csv", curve_csv(trainer.curve_))
    write_json(out / "critic.json", trainer.agent_.critic.state())
    before = evaluate(trainer.initial_rule_bases_, scenarios)
    after = evaluate(trainer.learned_rule_bases_, scenarios)
    t = trainer
    target = None if t.target is None else list(t.target)
    write_json(out / "metrics.json", {
        "trials": len(t.curve_), "kept": t.keep, "kept_trial": t.kept_trial_,
        "target_zmp_rms_m": target, "walks_to_target": t.walks_to_target_,
        "feedback": t.feedback, "init": t.init, "learn": t.learn, "seed": t.seed,
        "learned_rule_bases": [rule_files[i] for i in t.learned_indices_],
        "evaluation": {name: {"initial": before[name], "trained": after[name]} for name in scenarios}})
    learning_curve_figure(out / "learning_curve.png", {f"{t.feedback}, init {t.init}": t.curve_},
                          f"Learning curve ({t.feedback} feedback, seed {t.seed}), walks without "
                          "exploration")
    return before, after


def evaluate(rule_bases: list[RuleBase], scenarios: dict[str, Scenario]) -> dict[str, dict]:
    """Walk each scenario with the rule bases as they are, no exploration."""
    from lnhd_cli.robot.simulate import walk

    return {name: walk(scenario, FuzzyController(rule_bases))[0].metrics()
            for name, scenario in scenarios.items()}


def curve_csv(curve: list[dict]) -> str:
    from lnhd_cli.robot.simulate import csv_text

    return csv_text(CURVE_COLUMNS, ([row[c] for c in CURVE_COLUMNS] for row in curve))


def learning_curve_figure(path: Path, curves: dict[str, list[dict]], title: str,
                          reference: dict | None = None) -> None:
    """ZMP RMS error per plane over the trials' walks without exploration."""
    from lnhd_cli.robot.plots import pyplot, save_figure

    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    for label, curve in curves.items():
        rows = [r for r in curve if not r.get("explored")]
        trials = [r["trial"] for r in rows]
        for ax, key in ((axes[0], "zmp_rms_x_m"), (axes[1], "zmp_rms_y_m")):
            ax.plot(trials, [1000 * (r[key] if r[key] is not None else np.nan) for r in rows],
                    marker=".", label=label)
    for ax, name, key in ((axes[0], "sagittal", "zmp_rms_x_m"), (axes[1], "frontal", "zmp_rms_y_m")):
        if reference is not None:
            ax.axhline(1000 * reference[key], color="grey", linestyle=":", linewidth=1)
        ax.set_xlabel("walk")
        ax.set_ylabel(f"{name} ZMP RMS error (mm)")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    save_figure(fig, path)
