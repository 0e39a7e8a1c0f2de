"""What ``lnhd train`` asks of a learner, the records the two exchange, and the learners it knows.

A learner is made from a :class:`Task` (every rule base the controller walks, which of
them the learner may change, how they start), its settings (a :class:`Settings` model)
and the numpy Generator it draws every random number from. The trainer then asks it,
walk after walk:

- ``propose(trial, trials)``: a :class:`Proposal`, the rule bases of walk ``trial``
  (1-based, of ``trials``) and whether that walk explores;
- ``learn(walk)``: the :class:`TrainingWalk` record of that walk; the learner updates
  when and how it likes (after every walk, after several, never);
- ``state()`` and ``load(state)``: everything the learner has learned, as JSON data (no
  NaN or infinity), written to the checkpoint after every walk and read back by
  a resumed run; ``load`` raises ValueError on a state it did not write.

It also holds ``initial_rule_bases`` (the rules it starts from: "before learning") and
gives ``critic()``, JSON data on how it judges the walks, written to critic.json.

A learner is registered in :data:`LEARNERS` by name (``lnhd train`` chooses it by that
name); its ``Settings`` are set from the command line and a sweep file's ``learner:``.
docs/extending.md, "A new learner", adds one.
"""

from __future__ import annotations

import importlib
import math
import re
from dataclasses import dataclass
from typing import Iterable, Mapping, Protocol

import numpy as np
from pydantic import BaseModel, ConfigDict

from lnhd_cli.errors import InputError
from lnhd_cli.fuzzy.rulebase import RuleBase
from lnhd_cli.learning.measures import zmp_score

FALL_SCORE = 1.0  # m: what a fallen walk scores at least; no walk that stands comes near it


def score(metrics: dict) -> float:
    """Lower is better: the mean of the two planes' ZMP RMS error (m). A walk that fell (or
    measured no ZMP) scores ``FALL_SCORE`` times (1 + the share of its planned steps it did
    not take): below every walk that stood, a later fall above an earlier one."""
    if metrics["fell"] or metrics["zmp_rms_x_m"] is None:
        planned = max(metrics["steps_planned"], 1)
        return FALL_SCORE * (1.0 + (planned - min(metrics["steps_taken"], planned)) / planned)
    return zmp_score(metrics["zmp_rms_x_m"], metrics["zmp_rms_y_m"])


@dataclass(frozen=True)
class Task:
    """What every learner is handed."""

    rule_bases: tuple[RuleBase, ...]  # every rule base the controller walks, in the user's order
    learned: tuple[int, ...]  # the indices of those the learner may change
    init: str  # "rules": start from them; "random": the changed rules' consequents drawn at random
    control_tick: float  # s, the balance controller's period
    # the robot's sole over the shipped biped's, sagittal and frontal (``Robot.scale``), for a
    # learner whose settings in metres follow the robot as the start's ranges do
    scale: tuple[float, float] = (1.0, 1.0)
    # m, the robot's hip-shift bound per plane (sagittal, frontal): how far past its range's
    # end a learner that widens may take a consequent
    shift_bound: tuple[float, float] = (0.02, 0.02)

    def with_learned(self, learned: list[RuleBase]) -> list[RuleBase]:
        """Every rule base the controller walks, the learned ones (in ``learned``'s order)
        replaced by ``learned``."""
        bases = list(self.rule_bases)
        for index, base in zip(self.learned, learned):
            bases[index] = base
        return bases


@dataclass(frozen=True)
class Proposal:
    """The rule bases of the next walk, as a learner proposes them."""

    rule_bases: list[RuleBase]  # every rule base, in the task's order
    explored: bool = False  # a trial for learning, not the learner's answer: never kept as best
    exploration: float = 0.0  # the size of the exploration (m) for the learning curve


@dataclass
class TrainingWalk:
    """What a walk tells a learner: one row per control tick at which a command was given."""

    trial: int  # 1-based
    proposal: Proposal
    metrics: dict  # the walk's figures (Walker.metrics)
    channels: np.ndarray  # (T, n) the channels at each tick (CHANNELS' order), before its command
    error: np.ndarray  # (T, 2) ZMP error measured after the tick's command, m
    counted: np.ndarray  # (T,) the ticks that are scored: measured and after the settle, the fall
    reward: np.ndarray  # (T,) reinforcement per tick; -1 at a fall
    slope: np.ndarray  # (T,) d reward / d |error|
    lost: int = 0  # the ticks a fall took from the walk; each counts as a reinforcement of -1

    @property
    def fell(self) -> bool:
        return bool(self.metrics["fell"])

    @property
    def mean_reward(self) -> float | None:
        """The walk's mean reinforcement over its counted ticks and the ticks a fall lost."""
        return mean_reinforcement(self.reward, self.counted, self.lost)

    @property
    def score(self) -> float:
        return score(self.metrics)


def mean_reinforcement(reward: np.ndarray, counted: np.ndarray, lost: int = 0) -> float | None:
    """The mean of ``reward`` over the counted ticks, the ``lost`` ticks of a fall counting -1."""
    if not lost:
        return float(reward[counted].mean()) if counted.any() else None
    return float((reward[counted].sum() - lost) / (counted.sum() + lost))


class Learner(Protocol):
    """The interface of a learner (see the module doc); constructed as ``cls(task, settings, rng)``."""

    Settings: type["Settings"]
    initial_rule_bases: list[RuleBase]

    def propose(self, trial: int, trials: int) -> Proposal: ...

    def learn(self, walk: TrainingWalk) -> None: ...

    def state(self) -> dict: ...

    def load(self, state: dict) -> None: ...

    def critic(self) -> dict: ...


class Settings(BaseModel):
    """A learner's hyperparameters: fields with defaults and their bounds (pydantic)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    def state(self) -> dict:
        return self.model_dump()


class NoSettings(Settings):
    """The settings of a learner that has none."""


# ----------------------------------------------------------------------------- learners
class FixedRules:
    """The smallest learner: it walks its start every time and learns nothing (a baseline)."""

    Settings = NoSettings

    def __init__(self, task: Task, settings: NoSettings, rng: np.random.Generator):
        from lnhd_cli.learning.actor import learned_actors, with_centres

        actors = learned_actors(task, rng)
        self.initial_rule_bases = with_centres(task, actors, [a.centres_ for a in actors])

    def propose(self, trial: int, trials: int) -> Proposal:
        return Proposal(self.initial_rule_bases)

    def learn(self, walk: TrainingWalk) -> None:
        pass

    def state(self) -> dict:
        return {}

    def load(self, state: dict) -> None:
        if state != {}:
            raise ValueError("the fixed learner keeps no state")

    def critic(self) -> dict:
        return {}


LEARNERS = {  # name -> "module:class"; imported when chosen
    "garic": "lnhd_cli.learning.garic:GaricLearner",
    "fixed": "lnhd_cli.learning.learner:FixedRules",
    "random_search": "lnhd_cli.learning.random_search:RandomSearch",
    "experience": "lnhd_cli.learning.experience:ExperienceLearner",
    "cmaes": "lnhd_cli.learning.cmaes:Cmaes",
}
DEFAULT_LEARNER = "garic"


def learner_names() -> str:
    """The registered learners' names as an error message lists them ("a, b or c")."""
    names = list(LEARNERS)
    return f"{', '.join(names[:-1])} or {names[-1]}" if len(names) > 1 else names[0]


def learner_class(name: str) -> type:
    """The learner registered as ``name``."""
    if name not in LEARNERS:
        raise InputError(f"must be {learner_names()}, not '{name}'", field="learner")
    module, _, attribute = LEARNERS[name].partition(":")
    return getattr(importlib.import_module(module), attribute)


def learner_settings(name: str, given: Mapping | Settings | None = None) -> Settings:
    """The settings of learner ``name``: its defaults with ``given`` (a mapping of setting
    names to values) applied, each checked against the setting's type and bounds."""
    from lnhd_cli import yamlio

    model = learner_class(name).Settings
    if isinstance(given, Settings):
        if not isinstance(given, model):
            raise InputError(f"are {type(given).__name__}, not the {name} learner's",
                             field="settings")
        return given
    given = dict(given or {})
    for key in given:
        if key not in model.model_fields:
            known = ", ".join(model.model_fields) or "none"
            raise InputError(f"{key}: not a setting of the {name} learner (its settings: {known})",
                             field="settings")
    try:
        return yamlio.validate(model, given, {}, file=None, error=InputError)
    except InputError as exc:
        raise InputError(exc.message, field="settings") from None


_WHOLE = re.compile(r"^[+-]?[0-9]+$")


def parse_settings(pairs: Iterable[str]) -> dict:
    """``KEY=VALUE`` texts as a mapping: ``true``/``false``, numbers by the one number rule
    (a whole number stays whole), anything else text for the setting to refuse."""
    from lnhd_cli.errors import FuzzyNumberError
    from lnhd_cli.fuzzy.numbers import read_number

    settings: dict = {}
    for pair in pairs:
        key, equals, text = pair.partition("=")
        key = key.strip()
        if not equals or not key:
            raise InputError(f"{pair}: give KEY=VALUE", field="settings")
        if key in settings:
            raise InputError(f"{key}: given twice", field="settings")
        value: object = text.strip()
        if value in ("true", "false"):
            value = value == "true"
        else:
            try:
                number = read_number(text)
            except FuzzyNumberError:
                number = math.nan  # not a number: the setting's type says what it wants
            if number is None:
                raise InputError(f"{key}: give a value after '='", field="settings")
            if not math.isnan(number):
                value = int(text) if _WHOLE.match(text.strip()) else number
        settings[key] = value
    return settings
