"""Experience becomes knowledge between walks: the paper's own loop (registered as ``experience``).

Zhou and Meng integrate indirect data (ID: state and control, with the result) by
extracting an IR from it, inverting the IR into a DR and fusing that DR with what else is
known. This learner does that between walks, with the extraction, inversion and fusion
``lnhd extract``, ``invert`` and ``fuse`` run:

1. **Every walk is an experiment.** Per learned rule base B (IF state THEN u), each counted
   tick k whose tick ``horizon`` seconds later is counted too is a row of an ID log: B's
   inputs at k, B's own output u(k) and the plane's ZMP error channel at k + n, e(k+n), in
   B's frame (a rule base with ``mirror: foot`` sees a step on the right foot reflected).
   The rest of the controller is part of the plant B acts on.
2. **An IR from all walks so far**: ``IF state AND u THEN e_next``, extracted (``method``:
   direct or heuristic matching) from the rows of every walk, over B's own terms and, for
   e_next, the terms of the first of the task's rule bases that reads the plane's error
   channel (else five evenly spaced terms over +-``error_range`` times the robot's sole
   factor in that plane).
3. **Inverted, at zero error.** The IR inverted for u (``invert``) and taken at the target
   term of e_next that holds zero error (``at_target``): IF state THEN u, the control that
   experience says brings the error to zero, with the degrees of belief the data give.
   States whose map is not monotone in u, and states where no control reached zero, get no
   rule: they are not guessed.
4. **Fused with the best walk's rules** (``fuse``, normalized, the weighted mean with
   ``alpha`` the weight of those rules): the fused rule base is B for a next walk. The
   evaluation (the walk's mean reinforcement, the reward every learner gets) decides which
   rules experience is fused with: those of the walk with the highest mean reinforcement
   so far (the anchor; at first the start). Fusing with the rules of the walk before instead
   would multiply every rule's DOB by ``alpha`` wherever the experience is silent, walk
   after walk: knowledge would fade instead of growing.

The walks alternate: the first walks the start; every second walk explores, a share
``explore`` of the anchor's rules concluding a neighbouring term of their output (one up
or one down, drawn), so that a state sees more than one control and the evaluation may
find a better anchor; the others walk the anchor fused with the experience (or explore,
when that fusion changes nothing). Every walk is a controller of its own (none is marked
as exploring: the trainer may keep any), and with numeric feedback, which rarely tells two
walks apart, the anchor stays the start. The rules stay on their output's terms: a
consequent moves a whole term at a time (on the shipped error maps 5 mm), which is what
the paper's rule bases say. With ``init: random`` each learned rule concludes a term drawn
uniformly. Everything random comes from the Generator handed to the learner.
"""

from __future__ import annotations

from typing import Annotated, Literal, Optional

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from lnhd_cli.errors import DataError, InputError, LnhdError
from lnhd_cli.fuzzy.engine import Engine
from lnhd_cli.fuzzy.rulebase import RuleBase, Variable, load_rule_base, shorthand_terms
from lnhd_cli.knowledge.extract import extract_log
from lnhd_cli.knowledge.fuse import fuse
from lnhd_cli.knowledge.invert import at_target, invert
from lnhd_cli.learning.learner import Proposal, Settings, Task, TrainingWalk
from lnhd_cli.robot.channels import CHANNELS, PLANES, Wiring
from lnhd_cli.robot.simulate import csv_text

Finite = Annotated[float, Field(allow_inf_nan=False)]
ERROR_TERMS = ["NM", "NS", "ZE", "PS", "PM"]  # e_next's terms when no rule base reads the error


class ExperienceSettings(Settings):
    """The loop's settings (a command line or a sweep file may set each)."""

    # s: the result an experiment records is the error this long after the control
    horizon: Annotated[float, Field(gt=0.0, le=2.0)] = 0.25
    # the weight of the anchor's rules in the fusion; 1 - alpha is the experience's
    alpha: Annotated[float, Field(ge=0.0, le=1.0)] = 0.5
    # share of the anchor's rules an exploring walk moves one term
    explore: Annotated[float, Field(ge=0.0, le=1.0)] = 0.3
    method: Literal["direct", "heuristic"] = "heuristic"  # the extraction's matching
    # m, +- the range of e_next's terms where no rule base of the task reads the error
    error_range: Annotated[float, Field(gt=0.0, le=1.0)] = 0.025


class _Part:
    """One learned rule base: how it is wired, its experiment log's schema, its rows."""

    def __init__(self, base: RuleBase, task: Task, settings: ExperienceSettings):
        for term, shape in base.output.terms.items():
            if shape.kind == "linear":
                raise InputError(f"{base.name}: output term {term} is linear (Takagi-Sugeno): "
                                 "the experience learner moves consequents between terms",
                                 field="rule_bases")
        self.wiring = Wiring.of(base)
        plane = PLANES[self.wiring.plane]
        self.error = next(name for name, c in CHANNELS.items() if c.plane == plane and c.logged_next)
        self.error_index = CHANNELS.index(self.error)
        self.reflect_error = self.wiring.mirrored and CHANNELS[self.error].mirrored
        self.result = f"{self.error}_next"
        error_var = next((b.inputs[self.error] for b in task.rule_bases if self.error in b.inputs),
                         None)
        if error_var is None:
            bound = settings.error_range * task.scale[self.wiring.plane]
            error_var = Variable(name=self.error, range=(-bound, bound), unit="m",
                                 terms=shorthand_terms(ERROR_TERMS, -bound, bound))
        self.result_var = Variable(name=self.result, range=error_var.range, unit=error_var.unit,
                                   terms=error_var.terms)
        # the term of e_next that holds zero error best: the target every state aims at
        self.target = max(self.result_var.terms,
                          key=lambda t: float(self.result_var.terms[t].membership(0.0)))
        control = Variable(name=base.output.name, range=base.output.range, unit=base.output.unit,
                           terms=base.output.terms)
        self.schema = RuleBase(name=f"{base.name}-experience", kind="IR", source="data",
                               inputs={**base.inputs, control.name: control},
                               output=self.result_var, inference=base.inference)
        self.columns = [*base.input_names, base.output.name, self.result]
        self.rows: list[list[float]] = []

    def record(self, walk: TrainingWalk, walked: RuleBase, ticks_ahead: int) -> int:
        """Add the walk's rows (see the module doc); returns how many."""
        engine = Engine(walked)
        channels, counted = walk.channels, walk.counted
        added = 0
        for k in range(len(channels) - ticks_ahead):
            if not (counted[k] and counted[k + ticks_ahead]):
                continue
            inputs, sign = self.wiring.inputs(channels[k])
            control = engine.evaluate_one(*inputs)  # what the walk's controller computed
            if control != control:
                continue  # no rule fired: this rule base gave no control here
            result = float(channels[k + ticks_ahead, self.error_index])
            if self.reflect_error and sign < 0:
                result = -result
            self.rows.append([*map(float, inputs), float(control), result])
            added += 1
        return added

    def log_text(self) -> str:
        return csv_text(self.columns, self.rows, {"kind": "ID", "source": "lnhd train walks"})


def changed_rules(before: RuleBase, after: RuleBase) -> tuple[int, int]:
    """The antecedent cells whose consequent differs between two rule bases (a cell one of
    them leaves uncovered counts), and those with the same consequent and another DOB."""
    said = [{cell: (b.rules[i].consequent, b.rules[i].dob) for cell, i in b.best_rules().items()}
            for b in (before, after)]
    cells = set(said[0]) | set(said[1])
    consequents = sum((said[0].get(c) or (None,))[0] != (said[1].get(c) or (None,))[0]
                      for c in cells)
    dobs = sum(c in said[0] and c in said[1] and said[0][c][0] == said[1][c][0]
               and said[0][c][1] != said[1][c][1] for c in cells)
    return int(consequents), int(dobs)


class ExperienceLearner:
    """Walks recorded as ID logs, turned into rules and fused, between walks (module doc)."""

    Settings = ExperienceSettings

    def __init__(self, task: Task, settings: ExperienceSettings, rng: np.random.Generator):
        self.task, self.settings, self.rng = task, settings, rng
        self.ticks_ahead = max(1, round(settings.horizon / task.control_tick))
        bases = [task.rule_bases[i] for i in task.learned]
        self.parts = [_Part(base, task, settings) for base in bases]
        if task.init == "random":
            bases = [self._drawn(base) for base in bases]
        self.initial_rule_bases = self.task.with_learned(bases)
        self.anchor = list(bases)  # the learned rule bases of the best walk so far
        self.anchor_reward: float | None = None  # its mean reinforcement (None: no walk yet)
        self.fused: list[RuleBase] | None = None  # the anchor fused with the experience
        self.updates: list[dict] = []  # per walk, per rule base: what experience said (critic.json)

    def _drawn(self, base: RuleBase) -> RuleBase:
        terms = base.output.term_names
        picks = self.rng.integers(0, len(terms), size=len(base.rules))
        return base.replace(rules=[rule.model_copy(update={"consequent": terms[int(k)]})
                                   for rule, k in zip(base.rules, picks)])

    def _explored(self, base: RuleBase) -> RuleBase:
        """``base`` with a share ``explore`` of its rules moved one term up or down."""
        terms = base.output.term_names
        moved = self.rng.random(len(base.rules)) < self.settings.explore
        ups = self.rng.random(len(base.rules)) < 0.5
        rules = []
        for rule, move, up in zip(base.rules, moved, ups):
            k = terms.index(rule.consequent)
            if move and len(terms) > 1:
                k = k + 1 if (up and k + 1 < len(terms)) or k == 0 else k - 1
            rules.append(rule.model_copy(update={"consequent": terms[k]}))
        return base.replace(rules=rules)

    # ------------------------------------------------------------------ the interface
    def propose(self, trial: int, trials: int) -> Proposal:
        if trial == 1:
            return Proposal(self.task.with_learned(self.anchor))
        fresh = self.fused is not None and any(
            f.to_yaml() != a.to_yaml() for f, a in zip(self.fused, self.anchor))
        explore = self.settings.explore > 0 and trial != trials and (trial % 2 == 0 or not fresh)
        if not explore:
            return Proposal(self.task.with_learned(self.fused if fresh else self.anchor))
        step = float(np.median([(b.output.range[1] - b.output.range[0])
                                / max(len(b.output.terms) - 1, 1) for b in self.anchor]))
        return Proposal(self.task.with_learned([self._explored(b) for b in self.anchor]), False, step)

    def learn(self, walk: TrainingWalk) -> None:
        walked = [walk.proposal.rule_bases[i] for i in self.task.learned]
        reward = walk.mean_reward
        reward = -1.0 if reward is None else reward  # no tick measured: a fall's
        better = self.anchor_reward is None or reward > self.anchor_reward
        if better:  # the walk the evaluation likes best is what experience is fused with
            self.anchor, self.anchor_reward = list(walked), reward
        update, fused = [], []
        for part, base, anchor in zip(self.parts, walked, self.anchor):
            rows = part.record(walk, base, self.ticks_ahead)
            said = {"rows": rows, "rows_total": len(part.rows)}
            rule_base, said = self._integrate(part, anchor, said)
            if rule_base is not None:
                said["consequents_changed"], said["dobs_changed"] = changed_rules(anchor, rule_base)
            fused.append(anchor if rule_base is None else rule_base)
            update.append(said)
        self.fused = fused
        self.updates.append({"trial": walk.trial, "reward": reward, "anchor": better,
                             "rule_bases": update})

    def _integrate(self, part: _Part, anchor: RuleBase, said: dict):
        """Extract, invert, take at zero error and fuse with ``anchor``; (fused or None, said)."""
        if not part.rows:
            return None, said
        try:
            extractor, _ = extract_log(part.log_text(), "experience", part.schema,
                                       schema_file=part.schema.name, kind="ID",
                                       method=self.settings.method)
        except DataError as exc:  # no row matched the schema's terms: nothing learned yet
            return None, {**said, "nothing_extracted": exc.message}
        ir = extractor.rule_base_
        dr, report = invert(ir, anchor.output.name)
        aimed = at_target(dr, part.result, part.target)
        said.update(ir_rules=len(ir.rules), non_monotone=len(report["non_monotone"]),
                    dr_rules=len(aimed.rules))
        if not aimed.rules:
            return None, said
        experience = anchor.replace(rules=[r.model_copy(update={"meta": None})
                                           for r in aimed.rules])
        fused, fusion = fuse([anchor, experience], ["anchor", "experience"], op="wavg",
                             alpha=self.settings.alpha)
        said["conflicts"] = len(fusion["conflicts"])
        rules = [r.model_copy(update={"meta": None}) for r in fused.rules]
        return anchor.replace(rules=rules), said

    def critic(self) -> dict:
        return {"learner": "experience", "target": {p.result: p.target for p in self.parts},
                "updates": self.updates}

    def state(self) -> dict:
        return {"rows": [p.rows for p in self.parts],
                "anchor": [b.to_yaml() for b in self.anchor], "anchor_reward": self.anchor_reward,
                "fused": None if self.fused is None else [b.to_yaml() for b in self.fused],
                "updates": self.updates}

    def load(self, state: dict) -> None:
        checked = _State.model_validate(state, strict=True)
        if len(checked.rows) != len(self.parts) or any(
                len(row) != len(p.columns) for p, rows in zip(self.parts, checked.rows)
                for row in rows):
            raise ValueError("the learner's state does not fit its rules")
        anchor = self._read(checked.anchor)
        fused = None if checked.fused is None else self._read(checked.fused)
        for part, rows in zip(self.parts, checked.rows):
            part.rows = [list(r) for r in rows]
        self.anchor, self.anchor_reward, self.fused = anchor, checked.anchor_reward, fused
        self.updates = list(checked.updates)

    def _read(self, texts: list[str]) -> list[RuleBase]:
        """Rule bases from a state, each checked against the learned one it stands for."""
        if len(texts) != len(self.parts):
            raise ValueError("the learner's state does not fit its rules")
        bases = []
        for text, base in zip(texts, [self.initial_rule_bases[i] for i in self.task.learned]):
            try:
                loaded = load_rule_base(text, "checkpoint")
            except LnhdError as exc:
                raise ValueError("the learner's state holds a rule base that does not read: "
                                 f"{exc.message}") from None
            if loaded.input_names != base.input_names or loaded.output != base.output:
                raise ValueError("the learner's state does not fit its rules")
            bases.append(loaded)
        return bases


class _State(BaseModel):
    model_config = ConfigDict(extra="forbid")

    rows: list[list[list[Finite]]]
    anchor: list[str]
    anchor_reward: Optional[Finite]
    fused: Optional[list[str]]
    updates: list[dict]
