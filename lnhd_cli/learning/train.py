"""``lnhd train``: walks of fuzzy reinforcement learning on the biped.

A trial is one walk of the training scenario with the rule bases the learner
proposes (:mod:`lnhd_cli.learning.learner`; the default learner,
:mod:`lnhd_cli.learning.garic`, explores on every ``explore_every``-th walk),
whose record the learner then takes. After every trial the whole learning state
is written atomically to ``checkpoint.json``; ``resume`` continues from it to
the same result as an uninterrupted run. Callbacks (:class:`Callback`, as
Stable-Baselines3's) see the start, every walk and the end of training.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Annotated, Literal, Mapping, Optional

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from lnhd_cli.artifacts import atomic_write, write_json
from lnhd_cli.errors import InputError
from lnhd_cli.fuzzy.rulebase import RuleBase
from lnhd_cli.knowledge.diff import learning_diff
from lnhd_cli.learning.learner import (DEFAULT_LEARNER, Proposal, Settings, Task, TrainingWalk,
                                       learner_class, learner_settings, score)
from lnhd_cli.robot.channels import CHANNELS, Wiring
from lnhd_cli.robot.controllers import FuzzyController
from lnhd_cli.robot.env import FEEDBACKS, FeedbackSignal
from lnhd_cli.robot.gait import SETTLE
from lnhd_cli.robot.scenario import Scenario

__all__ = ["Trainer", "TrainingOptions", "build_trainer", "Callback", "ProgressCallback",
           "CheckpointCallback", "score", "reached", "write_training", "evaluate",
           "record_kept_walk"]

CURVE_COLUMNS = ["trial", "explored", "zmp_rms_x_m", "zmp_rms_y_m", "mean_reward", "fell", "steps",
                 "sigma_m"]
INITS = ("rules", "random")
LEARNS = ("phase", "all")
KEEPS = ("best", "last")
TRAINING_FILES = ("learning_curve.csv", "critic.json", "metrics.json", "learning_curve.png",
                  "rules_diff.md")
DAMAGED = "not a checkpoint of lnhd train (damaged or foreign)"


def reached(metrics: dict, target: tuple[float, float] | None) -> bool:
    """A walk without a fall at or below the target ZMP RMS error in both planes."""
    from lnhd_cli.learning.measures import within

    return target is not None and within(metrics, target)


def reads_phase(base: RuleBase) -> bool:
    return "phase" in base.inputs


# ----------------------------------------------------------------------------- callbacks
class Callback:
    """Hooks of a training run, as Stable-Baselines3's callbacks: override what you need.
    ``on_walk`` returning False stops training after that walk."""

    def on_training_start(self, trainer: "Trainer") -> None:
        pass

    def on_walk(self, trainer: "Trainer", walk: TrainingWalk) -> bool:
        return True

    def on_training_end(self, trainer: "Trainer") -> None:
        pass


class CheckpointCallback(Callback):
    """Writes the whole learning state to ``path`` (atomically) after every walk."""

    def __init__(self, path: Path):
        self.path = path

    def on_walk(self, trainer: "Trainer", walk: TrainingWalk) -> bool:
        write_json(self.path, trainer.checkpoint())
        return True


class ProgressCallback(Callback):
    """Calls ``advance(n)`` for the walks done: those a resumed run found, then one per walk."""

    def __init__(self, advance):
        self.advance = advance

    def on_training_start(self, trainer: "Trainer") -> None:
        if trainer.curve_:
            self.advance(len(trainer.curve_))

    def on_walk(self, trainer: "Trainer", walk: TrainingWalk) -> bool:
        self.advance(1)
        return True


# ----------------------------------------------------------------------------- settings
def check_options(options) -> None:
    """The checks of a training run's choices that need neither rules nor a walk (``options``:
    a :class:`TrainingOptions` or a :class:`Trainer`): errors name the field."""
    o = options
    for field, value, allowed in (("feedback", o.feedback, FEEDBACKS), ("init", o.init, INITS),
                                  ("learn", o.learn, LEARNS), ("keep", o.keep, KEEPS)):
        if value not in allowed:
            raise InputError(f"must be {' or '.join(allowed)}, not '{value}'", field=field)
    if not isinstance(o.trials, int) or o.trials < 1:
        raise InputError("must be at least 1", field="trials")
    if o.seed < 0:
        raise InputError("must be 0 or more", field="seed")
    if isinstance(o.perturbation, bool) or not isinstance(o.perturbation, int) or o.perturbation < 0:
        raise InputError("must be a whole number of 0 or more", field="perturbation")
    if o.target is not None and not all(math.isfinite(t) and t > 0 for t in o.target):
        raise InputError("must be a positive number of metres", field="target")
    learner_settings(o.learner, o.settings)


@dataclass(frozen=True)
class TrainingOptions:
    """Every choice of a training run besides its rule bases, scenario and evaluation rules,
    as plain data (a job of the pipeline or a sweep carries it)."""

    feedback: str = "fuzzy"
    init: str = "rules"
    learn: str = "phase"
    seed: int = 0
    trials: int = 25
    keep: str = "best"
    target: tuple[float, float] | None = None
    learner: str = DEFAULT_LEARNER
    settings: Mapping | None = None  # the learner's settings that differ from its defaults
    perturbation: int = 0  # which perturbed start every walk has (lnhd_cli.robot.walker.Walker)

    def check(self) -> None:
        """:func:`check_options`: what can be checked before any file is read."""
        check_options(self)


def build_trainer(rule_bases: list[RuleBase], scenario: Scenario,
                  options: TrainingOptions | Mapping | None = None, *,
                  evaluation: RuleBase | None = None) -> "Trainer":
    """The one place a :class:`Trainer` is made from settings (``lnhd train``, the pipeline,
    a sweep): ``options`` a :class:`TrainingOptions` or a mapping of its fields."""
    if not isinstance(options, TrainingOptions):
        options = TrainingOptions(**dict(options or {}))
    return Trainer(rule_bases, scenario, evaluation=evaluation, **asdict(options))


# ----------------------------------------------------------------------------- training
@dataclass
class _Kept:
    """A walk's rule bases the trainer may write at the end: the best, or the last."""

    trial: int
    rule_bases: list[RuleBase]
    score: float = math.nan


class Trainer:
    """Hyperparameters in ``__init__``; :meth:`fit` trains; results in attributes ending in ``_``.

    ``learn``: ``phase`` adjusts the rule bases that read the gait phase and keeps
    the others as they are; ``all`` adjusts every rule base. ``init="random"``
    draws the adjusted rules' consequent centres uniformly (the baseline start).
    ``learner`` names a registered learner (:data:`~lnhd_cli.learning.learner.LEARNERS`);
    ``settings`` are its settings, or a mapping of those that differ from its defaults.
    """

    def __init__(self, rule_bases: list[RuleBase], scenario: Scenario, *, feedback: str = "fuzzy",
                 evaluation: RuleBase | None = None, init: str = "rules", learn: str = "phase",
                 seed: int = 0, trials: int = 25, keep: str = "best",
                 target: tuple[float, float] | None = None, learner: str = DEFAULT_LEARNER,
                 settings: Settings | Mapping | None = None, perturbation: int = 0):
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
        self.learner = learner
        self.settings = settings
        self.perturbation = perturbation  # the perturbed start of every walk (sim.Walker)

    # ------------------------------------------------------------------ set-up
    def validate(self) -> None:
        """Every check that needs no walk: run before anything is written."""
        check_options(self)
        if not self.rule_bases:
            raise InputError("must hold at least one balance rule base", field="rule_bases")
        for base in self.rule_bases:
            Wiring.of(base)
        FeedbackSignal(self.feedback, self.evaluation)
        if not self._learned():
            raise InputError("phase: no rule base reads the phase channel; give one (for example "
                             "rules/sagittal_phase_expert.yaml) or set it to all", field="learn")

    def _learned(self) -> list[int]:
        """Indices of the rule bases ``learn`` adjusts."""
        return [i for i, b in enumerate(self.rule_bases) if self.learn == "all" or reads_phase(b)]

    def _fingerprint(self, settings: Settings) -> str:
        parts = [rb.to_yaml() for rb in self.rule_bases]
        parts += [self.scenario.model_dump_json(), self.feedback, self.init, self.learn,
                  str(self.seed), self.keep, str(self.target), self.learner,
                  json.dumps(settings.state(), sort_keys=True),
                  self.evaluation.to_yaml() if self.evaluation else "", str(self.perturbation)]
        return hashlib.sha256("\n".join(parts).encode()).hexdigest()

    def _start(self) -> None:
        """A fresh learning state: the Generator, the learner, an empty curve."""
        self.validate()
        settings = learner_settings(self.learner, self.settings)
        self.rng_ = np.random.default_rng(np.random.SeedSequence(self.seed))
        # The training walks' sensor noise is the scenario's own (its seed), so `lnhd simulate`
        # of the written rules walks what the learner walked. The stream's first number once
        # seeded that noise; it is still drawn, so a seed's learning stays what it was.
        self.rng_.integers(0, 2**31 - 1)
        self.walk_seed_ = self.scenario.seed
        self.learned_indices_ = self._learned()
        from lnhd_cli.robot.walker import shift_bounds

        task = Task(tuple(self.rule_bases), tuple(self.learned_indices_), self.init,
                    1.0 / self.scenario.control_rate, self.scenario.biped.scale,
                    shift_bounds(self.scenario.biped))
        self.settings_ = settings
        self.learner_ = learner_class(self.learner)(task, settings, self.rng_)
        self.initial_rule_bases_ = list(self.learner_.initial_rule_bases)
        self.fingerprint_ = self._fingerprint(settings)
        self.feedback_ = FeedbackSignal(self.feedback, self.evaluation)
        self.curve_: list[dict] = []
        self.best_: _Kept | None = None  # the best walk without exploration
        self.last_: _Kept | None = None

    def fit(self, checkpoint: Path | None = None, resume: bool = False, advance=None,
            callbacks: list[Callback] = ()) -> "Trainer":
        """Walk and learn for ``trials`` walks (fewer when ``target`` is reached or a callback
        stops it); sets ``curve_``, ``learned_rule_bases_``, ``initial_rule_bases_``,
        ``kept_trial_``, ``walks_to_target_`` and ``learner_``. ``checkpoint``: the file the
        state is written to after every walk (and read from when ``resume``); ``advance(n)``:
        progress."""
        self._start()
        if resume:
            self._restore(self._read_checkpoint(checkpoint), checkpoint)
        hooks = list(callbacks) + ([CheckpointCallback(checkpoint)] if checkpoint else []) + (
            [ProgressCallback(advance)] if advance else [])
        self.walks_to_target_ = next((r["trial"] for r in self.curve_ if not r["explored"]
                                      and reached(r, self.target)), None)
        for hook in hooks:
            hook.on_training_start(self)
        while len(self.curve_) < self.trials and self.walks_to_target_ is None:
            walk = self._walk()
            if any([hook.on_walk(self, walk) is False for hook in hooks]):  # every hook runs
                break
        for hook in hooks:
            hook.on_training_end(self)
        self._conclude()
        return self

    def _walk(self) -> TrainingWalk:
        """One trial: the learner's proposal walked, recorded in the curve, kept if best,
        and handed to the learner."""
        from lnhd_cli.robot.simulate import walk

        trial = len(self.curve_) + 1
        proposal = self.learner_.propose(trial, self.trials)
        walker, ticks = walk(self.scenario, FuzzyController(proposal.rule_bases),
                             perturbation=self.perturbation)
        record = observe(trial, proposal, walker, ticks, self.feedback_)
        metrics = record.metrics
        self.curve_.append({"trial": trial, "explored": int(proposal.explored),
                            "zmp_rms_x_m": metrics["zmp_rms_x_m"],
                            "zmp_rms_y_m": metrics["zmp_rms_y_m"],
                            "mean_reward": record.mean_reward, "fell": int(metrics["fell"]),
                            "steps": metrics["steps_taken"], "sigma_m": proposal.exploration})
        if not proposal.explored:
            if reached(metrics, self.target):
                self.walks_to_target_ = trial  # the loop stops after this walk
            if self.best_ is None or record.score < self.best_.score:
                self.best_ = _Kept(trial, proposal.rule_bases, record.score)
        self.last_ = _Kept(trial, proposal.rule_bases)
        self.learner_.learn(record)
        return record

    def _conclude(self) -> None:
        kept = self.best_ if self.keep == "best" and self.best_ is not None else self.last_
        self.kept_trial_ = kept.trial
        meta = {"trained_from": [b.name for b in self.rule_bases], "init": self.init,
                "learn": self.learn, "feedback": self.feedback, "trials": len(self.curve_),
                "seed": self.seed, "kept": self.keep, "kept_trial": kept.trial}
        learned = set(self.learned_indices_)
        self.learned_rule_bases_ = [base.replace(meta=meta, source="learned") if i in learned
                                    else base for i, base in enumerate(kept.rule_bases)]

    # ------------------------------------------------------------------ checkpoints
    def checkpoint(self) -> dict:
        """The whole learning state as JSON data (what ``resume`` restores)."""
        def kept(k: _Kept | None, **more):
            return None if k is None else {"trial": k.trial, "rules": [b.to_yaml() for b in
                                                                       k.rule_bases], **more}

        return {"fingerprint": self.fingerprint_, "curve": self.curve_,
                "agent": self.learner_.state(), "rng": self.rng_.bit_generator.state,
                "best": kept(self.best_, score=None if self.best_ is None else self.best_.score),
                "last_walked": kept(self.last_)}

    def _restore(self, state: dict, checkpoint: Path) -> None:
        """The learning state of a checkpoint, every field checked before any is used."""
        try:
            checked = _Checkpoint.model_validate(state, strict=True)
            checked.check()
            best, last = self._kept(checked.best), self._kept(checked.last_walked)
            if best is not None and checked.curve[best.trial - 1].explored:
                raise ValueError("the best walk explored")
            self.learner_.load(state["agent"])
            self.rng_.bit_generator.state = checked.rng.model_dump()
        except (ValueError, KeyError, TypeError, IndexError, InputError):
            raise InputError(DAMAGED, file=str(checkpoint)) from None
        self.curve_ = [row.model_dump() for row in checked.curve]
        self.best_, self.last_ = best, last

    def _kept(self, data: "_KeptState | None") -> _Kept | None:
        """A kept walk's rule bases, which must be this run's rule bases (names, variables)."""
        from lnhd_cli.fuzzy.rulebase import load_rule_base

        if data is None:
            return None
        bases = [load_rule_base(text) for text in data.rules]
        if [(b.name, b.input_names, b.output.name) for b in bases] != \
                [(b.name, b.input_names, b.output.name) for b in self.rule_bases]:
            raise ValueError("rule bases of another run")
        return _Kept(data.trial, bases, math.nan if data.score is None else data.score)

    def _read_checkpoint(self, checkpoint: Path | None) -> dict:
        if checkpoint is None or not checkpoint.exists():
            raise InputError("no checkpoint to resume from", file=str(checkpoint))
        try:
            state = json.loads(checkpoint.read_text())
            ok = isinstance(state, dict) and {"fingerprint", "curve", "agent", "rng", "best",
                                           "last_walked"} <= set(state)
        except (ValueError, UnicodeDecodeError):
            ok = False
        if not ok:
            raise InputError(DAMAGED, file=str(checkpoint))
        if state["fingerprint"] != self.fingerprint_:
            raise InputError("made by another configuration: the rules, scenario, feedback, "
                             "init, learn, seed, keep, target, learner or its settings differ",
                             file=str(checkpoint))
        return state


# ----------------------------------------------------------------------------- checkpoint file
Finite = Annotated[float, Field(allow_inf_nan=False)]
Metres = Annotated[float, Field(ge=0.0, allow_inf_nan=False)]
Trial = Annotated[int, Field(ge=1, le=10**9)]
Flag = Annotated[int, Field(ge=0, le=1)]  # 0 or 1 (strict: not true or false)


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class _CurveRow(_Strict):
    trial: Trial
    explored: Flag
    zmp_rms_x_m: Optional[Metres]
    zmp_rms_y_m: Optional[Metres]
    mean_reward: Optional[Annotated[float, Field(ge=-1.0, le=1.0)]]
    fell: Flag
    steps: Annotated[int, Field(ge=0, le=10**6)]
    sigma_m: Metres


class _KeptState(_Strict):
    trial: Trial
    rules: list[str]
    score: Optional[Finite] = None


class _PCG64(_Strict):
    state: Annotated[int, Field(ge=0, lt=2**128)]
    inc: Annotated[int, Field(ge=0, lt=2**128)]


class _RngState(_Strict):
    bit_generator: Literal["PCG64"]
    state: _PCG64
    has_uint32: Flag
    uinteger: Annotated[int, Field(ge=0, lt=2**32)]


class _Checkpoint(_Strict):
    """checkpoint.json as :meth:`Trainer.checkpoint` writes it (the learner checks ``agent``)."""

    fingerprint: str
    curve: list[_CurveRow]
    agent: dict
    rng: _RngState
    best: Optional[_KeptState]
    last_walked: Optional[_KeptState]

    def check(self) -> None:
        """The parts must agree: walks numbered 1, 2, ..., kept walks among them."""
        if [row.trial for row in self.curve] != list(range(1, len(self.curve) + 1)):
            raise ValueError("the walks are not numbered 1, 2, ...")
        if (self.last_walked is None) != (not self.curve):
            raise ValueError("no last walk")
        for kept in (self.best, self.last_walked):
            if kept is not None and kept.trial > len(self.curve):
                raise ValueError("a kept walk that was not walked")
        if self.last_walked is not None and self.last_walked.trial != len(self.curve):
            raise ValueError("the last walk is not the last")


def observe(trial: int, proposal: Proposal, walker, ticks, feedback: FeedbackSignal) -> TrainingWalk:
    """The :class:`TrainingWalk` record of a walk's (observation, command) ticks.

    A fall is scored: its tick counts with a reinforcement of -1, and so does every tick
    the walk would still have had (``lost``): the robot lies on the ground until the end.
    """
    observations = [obs for obs, _ in ticks]
    after = observations[1:]
    error = np.array([o.zmp_error for o in after])
    counted = np.array([o.zmp_defined and o.time >= SETTLE for o in after])
    in_support = np.array([o.in_support for o in after])
    reward, slope = feedback.walk(error, in_support)
    metrics = walker.metrics()
    lost = 0
    if metrics["fell"]:
        reward[-1], counted[-1] = -1.0, True
        lost = max(0, math.ceil((len(walker.plan.time) - 1) / walker.substeps) - len(after))
    return TrainingWalk(trial, proposal, metrics, CHANNELS.of_walk(observations)[:-1], error,
                        counted, reward, slope, lost)


def rule_file_names(paths: list[str]) -> list[str]:
    """Where the trained rule bases go, one per rule file given: ``rules/STEM.yaml`` (``:`` in
    a stem written ``_``; ``stdin`` for ``-``), all numbered ``rules/K_STEM.yaml`` when two
    would share a name, so no rule base is written over another."""
    stems = ["stdin" if p == "-" else Path(p).stem.replace(":", "_") for p in paths]
    if len(set(stems)) != len(stems):
        stems = [f"{k + 1}_{stem}" for k, stem in enumerate(stems)]
    return [f"rules/{stem}.yaml" for stem in stems]


def earlier_rule_files(out: Path, rule_files: list[str]) -> list[Path]:
    """The rule files in ``out/rules/`` that an earlier run into ``out`` wrote (its manifest
    lists them) and this run will not write: :func:`write_training` removes them, so
    ``lnhd simulate --rules OUT/rules/*.yaml`` walks this run's rule bases only. A rule file
    there that no earlier run wrote is refused (it is not ours to remove)."""
    folder = out / "rules"
    if not folder.is_dir():
        return []
    ours, stale = _earlier_outputs(out), []
    for path in sorted(folder.glob("*.yaml")):  # what the shell's OUT/rules/*.yaml matches
        name = f"rules/{path.name}"
        if path.name.startswith(".") or not path.is_file() or name in rule_files:
            continue
        if name not in ours:
            raise InputError("no earlier lnhd train into this folder wrote it, and a walk of "
                             "the folder's rules/*.yaml would take it in: move it away or train "
                             "into another folder", file=str(path))
        stale.append(path)
    return stale


def _earlier_outputs(out: Path) -> set[str]:
    """The outputs the lnhd manifest in ``out`` lists (none without a readable one)."""
    try:
        return {str(name) for name in json.loads((out / "manifest.json").read_text())["outputs"]}
    except (OSError, ValueError, UnicodeDecodeError, KeyError, TypeError):
        return set()


def write_training(out: Path, trainer: Trainer, rule_files: list[str],
                   scenarios: dict[str, Scenario], replaces: list[Path] = ()) -> tuple[dict, dict]:
    """A fitted trainer's artifacts in ``out``: every rule base (as ``rule_files``, in the
    order given; the earlier outputs ``replaces`` removed first), the learned ones' diff
    against their start, the learning curve, the critic, metrics with the initial and trained
    rules walked on ``scenarios``, and the plot. Returns (before, after) metrics."""
    for path in replaces:
        path.unlink(missing_ok=True)
    for name, base in zip(rule_files, trainer.learned_rule_bases_):
        atomic_write(out / name, base.to_yaml())
    atomic_write(out / "rules_diff.md", learning_diff([
        (rule_files[i], trainer.rule_bases[i], trainer.learned_rule_bases_[i])
        for i in trainer.learned_indices_]))
    atomic_write(out / "learning_curve.csv", curve_csv(trainer.curve_))
    write_json(out / "critic.json", trainer.learner_.critic())
    before = evaluate(trainer.initial_rule_bases_, scenarios)
    after = evaluate(trainer.learned_rule_bases_, scenarios)
    t = trainer
    target = None if t.target is None else list(t.target)
    write_json(out / "metrics.json", {
        "trials": len(t.curve_), "kept": t.keep, "kept_trial": t.kept_trial_,
        "target_zmp_rms_m": target, "walks_to_target": t.walks_to_target_,
        "feedback": t.feedback, "init": t.init, "learn": t.learn, "seed": t.seed,
        "walk_seed": t.walk_seed_, "learner": t.learner,
        "learner_settings": t.settings_.state(),
        "learned_rule_bases": [rule_files[i] for i in t.learned_indices_],
        "evaluation": {name: {"initial": before[name], "trained": after[name]} for name in scenarios}})
    learning_curve_figure(out / "learning_curve.png", {f"{t.feedback}, init {t.init}": t.curve_},
                          f"Learning curve ({t.feedback} feedback, seed {t.seed}), walks without "
                          "exploration")
    return before, after


def record_kept_walk(trainer: Trainer, path: str, scenario: str = "the training scenario") -> dict:
    """The DD log of the kept rules' walk (without exploration) on the training scenario
    into ``path`` (``-``: standard output): experience as data for ``lnhd extract``, the
    same log ``lnhd simulate --rules OUT/rules/*.yaml --record-dd`` records on that
    scenario (``scenario`` names it in the log's source line). Returns the walk's metrics."""
    from lnhd_cli.robot.simulate import record_logs, walk

    walker, ticks = walk(trainer.scenario, FuzzyController(trainer.learned_rule_bases_),
                         perturbation=trainer.perturbation)
    record_logs(ticks, dd=path, id_=None, source=(
        f"lnhd train on {scenario}, the kept walk ({trainer.kept_trial_} of "
        f"{len(trainer.curve_)}), seed {trainer.seed}, learn {trainer.learn}, init {trainer.init}"))
    return walker.metrics()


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
