"""The action selection network (ASN): a balance rule base with learnable consequents.

GARIC's ASN is the rule base itself seen as a network. Here its learnable
parameters are the consequent centres c_r, one per rule, and the rule base is
evaluated by the project's engine with the ``wavg`` defuzzifier (GARIC's local
mean of maximum): F = sum_r s_r c_r / sum_r s_r, s_r the rule's firing strength
times its DOB. The engine gives dF/dc_r = s_r / sum s (``Engine.rule_shares``),
so no fuzzy logic is written twice.

A learned rule base is written back in the same format: where a rule's centre
has moved, its consequent term moves with it, and :func:`~lnhd_cli.fuzzy.relabel.relabel`
names every consequent by its place on the start's output scale (rules on one
value share a term). Centres are kept on a grid of ``QUANTUM`` of the output
range, so the file states them exactly and walks exactly as the learner walked them.
"""

from __future__ import annotations

import math

import numpy as np

from lnhd_cli.fuzzy.engine import Engine
from lnhd_cli.fuzzy.operators import DEFUZZIFIERS, WEIGHTED_AVERAGE
from lnhd_cli.fuzzy.relabel import relabel
from lnhd_cli.fuzzy.rulebase import Inference, RuleBase, Variable

QUANTUM = 1e-6  # of the output range, rounded down to a power of ten: a learned centre's grid


def as_wavg(base: RuleBase) -> RuleBase:
    """The rule base with the ``wavg`` defuzzifier the learner differentiates."""
    if DEFUZZIFIERS[base.inference.defuzzifier].weighted_mean:
        return base
    settings = base.inference.model_dump(by_alias=True)
    settings["defuzzifier"] = WEIGHTED_AVERAGE.name
    return base.replace(inference=Inference(**settings))


class RuleBaseActor:
    """One balance rule base as an ASN: ``centres_`` are its rules' consequent centres.

    ``room`` (m, > 0): a centre may leave its output's range up to +-room (never less than
    the range), and the rule base written then has its output's range widened to the
    centres it holds (docs/learning.md, "Room past a range's end"); None keeps every
    centre in the range."""

    def __init__(self, base: RuleBase, room: float | None = None):
        self.room = room
        self._adopt(as_wavg(base))
        if not DEFUZZIFIERS[base.inference.defuzzifier].weighted_mean:
            # walked with wavg, each rule says what the rule base's own defuzzifier says where
            # that rule alone fires (its consequent's centroid, not its peak): the map walks
            # as given, not harder at its ends (docs/learning.md, "The learner")
            self._adopt(self.rule_base(Engine(base).alone()))

    def _adopt(self, template: RuleBase) -> None:
        self.template = template
        self.engine = Engine(self.template)
        lo, hi = self.template.output.range
        self.quantum = 10.0 ** math.floor(math.log10(QUANTUM * (hi - lo)))  # a decimal grid
        # where a centre may go: the range, or out to the room on either side
        self.limits = (lo, hi) if self.room is None else (min(lo, -self.room), max(hi, self.room))
        self.initial_centres = self.quantize(self.engine.rule_centre.copy())
        self.centres_ = self.initial_centres.copy()


    @property
    def n_rules(self) -> int:
        return self.engine.n_rules

    def quantize(self, centres: np.ndarray) -> np.ndarray:
        lo, hi = self.limits
        return np.round(np.round(np.clip(centres, lo, hi) / self.quantum) * self.quantum, 12)

    def rule_base(self, centres: np.ndarray | None = None, *, meta: dict | None = None,
                  source: str | None = None) -> RuleBase:
        """The rule base with rule centres ``centres`` (default: ``centres_``)."""
        centres = self.quantize(self.centres_ if centres is None else np.asarray(centres))
        base = self.template
        out = base.output
        lo, hi = out.range
        widened = bool(centres.size) and (centres.min() < lo or centres.max() > hi)
        if widened:
            # the range widens to the centres past its ends, no further
            lo, hi = min(lo, float(centres.min())), max(hi, float(centres.max()))
            out = Variable(name=out.name, range=(lo, hi), unit=out.unit, terms=out.terms,
                           mirror=out.mirror)
        terms = dict(out.terms)
        rules = []
        for r, rule in enumerate(base.rules):
            term = rule.consequent
            centre = float(centres[r])
            # a shoulder's centre moves with a widened end: such a rule is moved back
            if centre == float(self.initial_centres[r]) and (
                    not widened or out.terms[term].centre(lo, hi)
                    == base.output.terms[term].centre(*base.output.range)):
                rules.append(rule)
                continue
            name = f"{term}_{r + 1}"  # a term of its own until relabel names it
            while name in terms:
                name += "_"
            moved = out.terms[term].moved_to(centre, lo, hi)
            terms[name] = type(moved)(moved.kind, tuple(self._round(v) for v in moved.params))
            rules.append(rule.model_copy(update={"consequent": name}))
        output = out.with_terms(terms)
        changes = {"output": output, "rules": rules}
        if meta is not None:
            changes["meta"] = meta
        if source is not None:
            changes["source"] = source
        return relabel(base.replace(**changes), self.template)

    def _round(self, value: float) -> float:
        return float(np.round(np.round(value / self.quantum) * self.quantum, 12))

    def randomized(self, rng: np.random.Generator) -> np.ndarray:
        """The random-start baseline: every rule's centre drawn uniformly on the output range."""
        lo, hi = self.template.output.range
        return self.quantize(rng.uniform(lo, hi, size=self.n_rules))



def start_actors(rule_bases: list[RuleBase], init: str, rng: np.random.Generator,
                 rooms: list[float | None] | None = None) -> list[RuleBaseActor]:
    """One actor per rule base a learner adjusts, at its start: the rules' own centres
    (``init`` "rules") or centres drawn uniformly on the output range ("random"), in order;
    ``rooms``: each one's room past its range (:class:`RuleBaseActor`), default none."""
    rooms = rooms or [None] * len(rule_bases)
    actors = [RuleBaseActor(base, room) for base, room in zip(rule_bases, rooms)]
    if init == "random":
        for actor in actors:
            actor.centres_ = actor.randomized(rng)
    return actors


def rooms_for(task, bases: list[RuleBase]) -> list[float]:
    """Each rule base's room past its range when a learner widens: the robot's hip-shift bound
    in the plane it drives (``Task.shift_bound``)."""
    from lnhd_cli.robot.channels import Wiring

    return [task.shift_bound[Wiring.of(base).plane] for base in bases]


def learned_actors(task, rng: np.random.Generator, widen: bool = False) -> list[RuleBaseActor]:
    """The actors of the rule bases ``task`` learns (``Task.learned``, in order) at its start
    (``Task.init``); ``widen``: each with room past its range out to the robot's hip-shift
    bound in its plane (:func:`rooms_for`)."""
    bases = [task.rule_bases[i] for i in task.learned]
    return start_actors(bases, task.init, rng, rooms_for(task, bases) if widen else None)


def with_centres(task, actors: list[RuleBaseActor], centres: list[np.ndarray]) -> list[RuleBase]:
    """Every rule base of ``task`` (a :class:`~lnhd_cli.learning.learner.Task`), the learned
    ones (one actor each, in order) with the given consequent centres."""
    return task.with_learned([actor.rule_base(part) for actor, part in zip(actors, centres)])


class ConsequentVector:
    """The learned rule bases' consequent centres as one vector, each centre in half its
    output's range about the range's middle (so a rule base in millimetres and one in
    radians move alike): what the episodic learners (random_search, cmaes) search. A
    point's centres are bounded by each actor's limits (the output range, or the room past
    it): a step past them walks the end (actor.quantize)."""

    def __init__(self, task, actors: list[RuleBaseActor]):
        self.task, self.actors = task, actors
        self.sizes = [a.n_rules for a in actors]
        ranges = [a.template.output.range for a in actors]
        self.middle = np.concatenate([np.full(n, (lo + hi) / 2) for n, (lo, hi) in
                                      zip(self.sizes, ranges)])
        self.half = np.concatenate([np.full(n, (hi - lo) / 2) for n, (lo, hi) in
                                    zip(self.sizes, ranges)])
        self.low = self.normalised(np.concatenate([np.full(n, a.limits[0]) for n, a in
                                                   zip(self.sizes, actors)]))
        self.high = self.normalised(np.concatenate([np.full(n, a.limits[1]) for n, a in
                                                    zip(self.sizes, actors)]))
        self.start = self.normalised(np.concatenate([a.centres_ for a in actors]))

    def normalised(self, centres: np.ndarray) -> np.ndarray:
        """Centres (their outputs' units) as a point of the vector."""
        return (centres - self.middle) / self.half

    def rule_bases(self, point: np.ndarray) -> list[RuleBase]:
        """Every rule base of the task, the learned ones with ``point``'s centres (bounded)."""
        centres = self.middle + self.half * np.clip(point, self.low, self.high)
        return with_centres(self.task, self.actors, np.split(centres, np.cumsum(self.sizes)[:-1]))
