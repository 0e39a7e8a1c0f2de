"""The learning agent: SAM held over a walk, a critic that knows the plant, the actor update.

GARIC's three parts, fitted to a plant whose hip shift acts through a 0.2 s
lag and a non-minimum-phase response (docs/learning.md says why and what was
measured):

- SAM (stochastic action modification): on exploring walks every rule's
  consequent centre is perturbed by delta_r ~ Normal(0, sigma), held for the
  whole walk, sigma = sigma0 exp(-r_hat) clamped to [sigma_min, sigma0], r_hat
  the walk's mean reinforcement against the critic's baseline;
- the critic (evaluation network) has two parts: a baseline b_r per rule (the
  reinforcement that rule's ticks usually get, a running mean), and the
  *response model*: per plane, the impulse response h from the learned rules'
  hip-shift command to the ZMP error, identified by ridge least squares from
  the differences between consecutive walks (the walks are deterministic, so
  the difference is the effect of the changed commands);
- the actor update turns the evaluation into a direction: with G = h * phi
  (phi_r(t) = dF/dc_r, the rule's share of the firing at tick t), the
  error's sensitivity to each centre, and the evaluation's weights
  w_t = -r'(|e_t|) / |e_t| (how much reinforcement a unit of error costs
  there), the critic predicts the best centres
  c* = c_walked - (G'WG + lambda I)^-1 G'W e, and the actor moves a fraction
  ``step`` of the way; on exploring walks, SAM's step
  ``sam_rate`` (R_r - b_r) delta_r / sigma adds the per-rule score against the
  baseline (R_r the reinforcement of the ticks rule r influences).

The numeric signal (+1 inside the support polygon) has no slope, so only SAM's
step moves it; the fuzzy evaluation has one wherever its terms change.
The settings in metres (sigma0, sigma_min, max_step, sam_rate, error_floor) are metres
on every robot: the ZMP errors they act on do not shrink or grow with the sole (measured,
docs/learning.md). ``scale_to_robot`` makes them follow the robot's sole as the start's
ranges do (``Task.scale``): a centre's by its plane's factor, the error floor by the two
factors' geometric mean, as the evaluation's. Everything random comes from the numpy
Generator handed to the agent.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Annotated, Literal, Optional

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from lnhd_cli.learning.actor import RuleBaseActor, learned_actors, with_centres
from lnhd_cli.numerics import convolve, matmul, solve
from lnhd_cli.learning.learner import Proposal, Settings, Task, TrainingWalk, mean_reinforcement
from lnhd_cli.robot.channels import Wiring

Positive = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(ge=0.0, allow_inf_nan=False)]
Fraction = Annotated[float, Field(ge=0.0, le=1.0)]


class LearnerSettings(Settings):
    """The agent's hyperparameters (the defaults; a command line or a sweep file may set each)."""

    sigma0: Positive = 0.002  # m, SAM's exploration of a rule centre at r_hat = 0
    sigma_min: Positive = 0.0005  # m
    # every second walk explores; the others walk the rules as they are
    explore_every: Annotated[int, Field(ge=1)] = 2
    step: Fraction = 0.5  # fraction of the way to the critic's predicted best centres
    max_step: Positive = 0.004  # m, most a centre moves in one update
    # s, length of the identified impulse response
    response_time: Annotated[float, Field(gt=0.0, le=10.0)] = 0.5
    ridge: Positive = 1e-2  # lambda, relative to the mean diagonal
    smoothness: NonNegative = 1.0  # weight of the response's second difference, relative likewise
    error_floor: Positive = 0.002  # m: smaller errors weigh as this much (the weights ~ 1/|e|)
    sam_rate: NonNegative = 0.002  # m per unit of reinforcement score, SAM's step
    baseline_rate: Fraction = 0.3  # how fast the critic's baselines follow the scores
    anchor_best: bool = True  # after a walk worse than the best, step from the best rules
    # the settings in metres times the robot's sole over the shipped biped's (Task.scale)
    scale_to_robot: bool = False
    # when a walk explores: "every" explore_every-th walk; "stalled" only while the response is
    # not identified yet and after a walk without exploration that did not beat the best
    explore: Literal["every", "stalled"] = "every"
    # a trust region: the most a centre moves halves after a walk worse than the best and
    # doubles (up to max_step) after one that beat it
    trust: bool = False
    # sigma also times 1 - the walk's mean reinforcement: a good walk explores less
    explore_by_reward: bool = False
    # a centre may leave its output's range, up to the robot's hip-shift bound in its plane;
    # the learned rule base's range widens to hold it
    widen: bool = False


@dataclass(frozen=True)
class UpdateParts:
    """How the last update moved each centre (m), for a look inside (benchmarks/learning_stalls.py):
    the critic's step towards its predicted best centres, SAM's step, and the move made (their
    sum clipped to ``max_step`` and to the output range, on the centres' grid)."""

    critic: np.ndarray
    sam: np.ndarray
    applied: np.ndarray


@dataclass
class WalkRecord:
    """What a walk tells the agent, one row per control tick after the first."""

    error: np.ndarray  # (T, 2) ZMP error measured after the tick's command, m
    counted: np.ndarray  # (T,) measured and after the settle: the ticks that are scored
    reward: np.ndarray  # (T,) reinforcement per tick
    slope: np.ndarray  # (T,) d reward / d |error|
    command: np.ndarray  # (T, 2) the learned rule bases' summed output per plane, m
    shares: list  # per actor: (T, n_rules) dF/dc_r in the plane's world sign
    fell: bool
    lost: int = 0  # ticks a fall took from the walk (each a reinforcement of -1)

    def mean_reward(self) -> float | None:
        return mean_reinforcement(self.reward, self.counted, self.lost)

    def to_state(self) -> dict:
        return {k: (v.tolist() if isinstance(v, np.ndarray) else
                    [s.tolist() for s in v] if k == "shares" else v)
                for k, v in self.__dict__.items()}

    @classmethod
    def from_state(cls, state: dict) -> "WalkRecord":
        return cls(**{k: (bool(v) if k == "fell" else int(v) if k == "lost"
                          else [np.array(s) for s in v] if k == "shares"
                          else np.array(v)) for k, v in state.items()})


def record_walk(walk: TrainingWalk, actors: list[RuleBaseActor], wirings: list[Wiring],
                centres: list) -> WalkRecord:
    """A :class:`WalkRecord` of a training walk: its reinforcement, and the learned rule
    bases' command and rule shares at every tick, from the channels they read."""
    command = np.zeros((len(walk.error), 2))
    shares = []
    for actor, wiring, c in zip(actors, wirings, centres):
        inputs, signs = [], []
        for row in walk.channels:
            values, sign = wiring.inputs(row)
            inputs.append(values)
            signs.append(sign)
        share = actor.engine.rule_shares(np.array(inputs)) * np.array(signs)[:, None]
        command[:, wiring.plane] += matmul(share, c)
        shares.append(share)
    return WalkRecord(walk.error, walk.counted, walk.reward, walk.slope, command, shares, walk.fell,
                      walk.lost)


class ResponseModel:
    """The impulse response from a plane's learned command to its ZMP error (ridge LS)."""

    def __init__(self, taps: int, ridge: float, smoothness: float):
        self.taps, self.ridge, self.smoothness = taps, ridge, smoothness
        self.gram = np.zeros((taps, taps))
        self.moment = np.zeros(taps)
        self.pairs = 0

    def lagged(self, signal: np.ndarray) -> np.ndarray:
        """(T, taps): column j is the signal delayed by j ticks."""
        out = np.zeros((len(signal), self.taps))
        for j in range(min(self.taps, len(signal))):  # a walk shorter than the response: fewer
            out[j:, j] = signal[:len(signal) - j]
        return out

    def add(self, command_change: np.ndarray, error_change: np.ndarray, mask: np.ndarray) -> None:
        rows = self.lagged(command_change)[mask]
        self.gram += matmul(rows.T, rows)
        self.moment += matmul(rows.T, error_change[mask])
        self.pairs += 1

    @property
    def identified(self) -> bool:
        return self.pairs > 0 and np.trace(self.gram) > 0

    def impulse(self) -> np.ndarray:
        """h, smooth: a periodic gait excites few frequencies, so the fit penalises the
        second difference of h (a lagged plant responds smoothly) besides its size."""
        scale = max(np.trace(self.gram) / self.taps, 1e-30)
        bend = np.diff(np.eye(self.taps), 2, axis=0)
        penalty = self.ridge * np.eye(self.taps) + self.smoothness * matmul(bend.T, bend)
        return solve(self.gram + scale * penalty, self.moment)

    def sensitivity(self, shares: np.ndarray) -> np.ndarray:
        """(T, n): how the error at each tick moves with each centre (h convolved with phi)."""
        h = self.impulse()
        return np.stack([convolve(shares[:, r], h)[:len(shares)] for r in range(shares.shape[1])],
                        axis=1) if shares.shape[1] else np.zeros((len(shares), 0))

    def state(self) -> dict:
        return {"gram": self.gram.tolist(), "moment": self.moment.tolist(), "pairs": self.pairs}

    def load(self, state: dict) -> None:
        self.gram, self.moment = np.array(state["gram"]), np.array(state["moment"])
        self.pairs = int(state["pairs"])


class Critic:
    """Per-rule reinforcement baselines and the per-plane response models."""

    def __init__(self, n_rules: int, taps: int, settings: LearnerSettings):
        self.settings = settings
        self.responses = [ResponseModel(taps, settings.ridge, settings.smoothness) for _ in range(2)]
        self.rule_baseline = np.full(n_rules, np.nan)
        self.walk_baseline = math.nan

    def scores(self, record: WalkRecord, influence: np.ndarray) -> np.ndarray:
        """R_r: the mean reinforcement of the counted ticks, weighted by rule r's influence
        (NaN for a rule without known influence: before the response is identified)."""
        weights = np.abs(influence) * record.counted[:, None]
        total = weights.sum(axis=0)
        return np.where(total > 0, matmul(record.reward, weights) / np.where(total > 0, total, 1.0), np.nan)

    def advantage(self, scores: np.ndarray) -> np.ndarray:
        """R_r - b_r (0 the first time and where unscored), then the baselines follow."""
        fresh = np.isnan(self.rule_baseline) & ~np.isnan(scores)
        self.rule_baseline[fresh] = scores[fresh]
        advantage = np.nan_to_num(scores - self.rule_baseline)
        self.rule_baseline += self.settings.baseline_rate * advantage
        return advantage

    def walk_advantage(self, record: WalkRecord) -> float:
        mean = record.mean_reward()
        mean = -1.0 if mean is None else mean
        if math.isnan(self.walk_baseline):
            self.walk_baseline = mean
        advantage = mean - self.walk_baseline
        self.walk_baseline += self.settings.baseline_rate * advantage
        return advantage

    def state(self) -> dict:
        return {"responses": [r.state() for r in self.responses],
                "rule_baseline": [None if math.isnan(v) else v for v in self.rule_baseline],
                "walk_baseline": None if math.isnan(self.walk_baseline) else self.walk_baseline}

    def load(self, state: dict) -> None:
        for model, s in zip(self.responses, state["responses"]):
            model.load(s)
        self.rule_baseline = np.array([np.nan if v is None else v for v in state["rule_baseline"]])
        self.walk_baseline = math.nan if state["walk_baseline"] is None else state["walk_baseline"]


class Agent:
    """Actors (the learned rule bases) and the critic; one update per walk."""

    def __init__(self, actors: list[RuleBaseActor], wirings: list[Wiring], rng: np.random.Generator,
                 settings: LearnerSettings, control_tick: float,
                 scale: tuple[float, float] = (1.0, 1.0)):
        self.actors, self.wirings, self.rng, self.settings = actors, wirings, rng, settings
        self.sizes = [a.n_rules for a in actors]
        # the plane each centre drives, in the flat order of ``centres``
        self.planes = np.concatenate([np.full(n, w.plane) for n, w in zip(self.sizes, wirings)]) \
            if actors else np.zeros(0, dtype=int)
        # a setting's metre on each centre (its plane's factor) and on the ZMP error's size
        self.unit = np.array([float(scale[0]), float(scale[1])])[self.planes]
        self.error_unit = math.sqrt(scale[0] * scale[1])
        taps = max(1, int(round(settings.response_time / control_tick)))
        self.critic = Critic(sum(self.sizes), taps, settings)
        self.centres = np.concatenate([a.centres_ for a in actors]) if actors else np.zeros(0)
        self.sigma = settings.sigma0
        self.radius = settings.max_step  # the trust region: the most a centre moves (in metres)
        self.previous: WalkRecord | None = None
        self.last_update: UpdateParts | None = None  # not state: a look inside the last update

    def split(self, flat: np.ndarray) -> list[np.ndarray]:
        return np.split(flat, np.cumsum(self.sizes)[:-1]) if self.sizes else []

    def quantize(self, flat: np.ndarray) -> np.ndarray:
        return np.concatenate([a.quantize(part) for a, part in zip(self.actors, self.split(flat))])

    def explore(self) -> np.ndarray:
        """SAM: this walk's perturbation of every centre, held over the walk."""
        noise = self.rng.normal(0.0, self.sigma, self.centres.shape) * self.unit
        return self.quantize(self.centres + noise) - self.centres

    def update(self, record: WalkRecord, walked: np.ndarray, delta: np.ndarray | None) -> None:
        """Learn from a walk of the centres ``walked`` (= centres + delta when exploring)."""
        s = self.settings
        if record.fell:
            self._learn_from_fall(record, delta)
            return
        if self.previous is not None:
            mask = record.counted & self.previous.counted
            for plane, model in enumerate(self.critic.responses):
                model.add(record.command[:, plane] - self.previous.command[:, plane],
                          record.error[:, plane] - self.previous.error[:, plane], mask)
        self.previous = record
        shares = np.concatenate(record.shares, axis=1)
        influence = np.zeros_like(shares)
        target = self.centres.copy()
        weights = -record.slope / np.maximum(np.hypot(*record.error.T),
                                             s.error_floor * self.error_unit)
        weights = np.where(record.counted, np.maximum(weights, 0.0), 0.0)
        for plane, rules, sensitivity in self._sensitivities(shares):
            influence[:, rules] = sensitivity
            if not weights.any():
                continue
            weighted = sensitivity * weights[:, None]
            normal = matmul(sensitivity.T, weighted)
            scale = s.ridge * max(np.trace(normal) / len(normal), 1e-30)
            change = -solve(normal + scale * np.eye(len(normal)),
                            matmul(weighted.T, record.error[:, plane]))
            target[rules] = walked[rules] + change
        critic_move = s.step * (target - self.centres)
        advantage = self.critic.advantage(self.critic.scores(record, influence))
        sam_move = np.zeros_like(critic_move)
        if delta is not None:  # delta / sigma carries the plane's factor
            sam_move = s.sam_rate * advantage * delta / self.sigma
        walk_advantage = self.critic.walk_advantage(record)
        self.sigma = self._sigma(walk_advantage, record)
        before = self.centres
        self.centres = self.quantize(self.centres + self._clipped(critic_move + sam_move))
        self.last_update = UpdateParts(critic_move, sam_move, self.centres - before)

    def _sigma(self, walk_advantage: float, record: WalkRecord) -> float:
        """SAM's sigma after a walk: sigma0 exp(-r_hat), with ``explore_by_reward`` times
        1 - the walk's mean reinforcement (about the mean error over 2 cm with the fuzzy
        evaluation), clamped to [sigma_min, sigma0]."""
        s = self.settings
        sigma = s.sigma0 * math.exp(-walk_advantage)
        if s.explore_by_reward:
            mean = record.mean_reward()
            sigma *= 1.0 - (-1.0 if mean is None else mean)
        return float(min(max(sigma, s.sigma_min), s.sigma0))

    def _clipped(self, move: np.ndarray) -> np.ndarray:
        """At most ``max_step`` (the trust region's radius when ``trust``; times the centre's
        plane factor) per update."""
        limit = (self.radius if self.settings.trust else self.settings.max_step) * self.unit
        return np.clip(move, -limit, limit)

    def judge(self, improved: bool) -> None:
        """The trust region after a walk without exploration: grow after one that beat the
        best, shrink after one that did not."""
        s = self.settings
        self.radius = min(2.0 * self.radius, s.max_step) if improved else \
            max(0.5 * self.radius, s.sigma_min)

    def _sensitivities(self, shares: np.ndarray):
        """Per plane whose response is identified: (plane, its rules, the error's sensitivity
        to their centres at every tick)."""
        for plane, model in enumerate(self.critic.responses):
            rules = self.planes == plane
            if rules.any() and model.identified:
                yield plane, rules, model.sensitivity(shares[:, rules])

    def _learn_from_fall(self, record: WalkRecord, delta: np.ndarray | None) -> None:
        """A fall: no linear response to identify or follow across it. The critic's baselines
        take the fall's reinforcement; after an exploring walk SAM steps away from the
        perturbation that fell (its step with the walk's advantage, negative after a fall);
        sigma follows the walk's advantage."""
        s = self.settings
        self.previous = None
        shares = np.concatenate(record.shares, axis=1)
        influence = np.zeros_like(shares)
        for _, rules, sensitivity in self._sensitivities(shares):
            influence[:, rules] = sensitivity
        self.critic.advantage(self.critic.scores(record, influence))
        walk_advantage = self.critic.walk_advantage(record)
        before = self.centres
        zero = np.zeros_like(self.centres)
        sam_move = zero
        if delta is not None:
            sam_move = s.sam_rate * walk_advantage * delta / self.sigma
            self.centres = self.quantize(self.centres + self._clipped(sam_move))
        self.sigma = self._sigma(walk_advantage, record)
        self.last_update = UpdateParts(zero, sam_move, self.centres - before)

    def state(self) -> dict:
        return {"centres": self.centres.tolist(), "sigma": self.sigma, "radius": self.radius,
                "critic": self.critic.state(),
                "previous": None if self.previous is None else self.previous.to_state()}

    def load(self, state: dict) -> None:
        self.centres = np.array(state["centres"])
        self.sigma = float(state["sigma"])
        radius = state.get("radius")
        self.radius = self.settings.max_step if radius is None else float(radius)
        self.critic.load(state["critic"])
        self.previous = None if state["previous"] is None else WalkRecord.from_state(state["previous"])


# ----------------------------------------------------------------------------- the learner
class GaricLearner:
    """The learner of docs/learning.md behind the learner interface (registered as ``garic``).

    Every ``explore_every``-th walk but the last explores (SAM), and so does the walk after
    a fall (never the same fallen rules again); after a walk without exploration that is
    worse than the best one so far (a fall is), the next update steps from the best walk's
    centres (``anchor_best``).
    """

    Settings = LearnerSettings

    def __init__(self, task: Task, settings: LearnerSettings, rng: np.random.Generator):
        self.task, self.settings = task, settings
        actors = learned_actors(task, rng, settings.widen)
        self.agent = Agent(actors, [Wiring.of(a.template) for a in actors], rng, settings,
                           task.control_tick, task.scale if settings.scale_to_robot else (1.0, 1.0))
        self.initial_rule_bases = self._rule_bases(self.agent.centres)
        self.best: tuple[float, np.ndarray] | None = None  # score and centres of the best walk
        self.explore_next = False  # the last walk fell: the next one explores
        self._walked: tuple[np.ndarray, np.ndarray | None] | None = None  # the proposed walk

    def _rule_bases(self, centres: np.ndarray) -> list:
        return with_centres(self.task, self.agent.actors, self.agent.split(centres))

    def propose(self, trial: int, trials: int) -> Proposal:
        agent = self.agent
        if self.settings.explore == "stalled":  # the start's walk first, then on demand
            planned = trial > 1 and not all(m.identified for m in agent.critic.responses)
        else:
            planned = trial % self.settings.explore_every == 0
        explored = (self.explore_next or planned) and trial < trials
        self.explore_next = False
        delta = agent.explore() if explored else None
        walked = agent.centres + delta if explored else agent.centres.copy()
        self._walked = (walked, delta)
        return Proposal(self._rule_bases(walked), explored, agent.sigma if explored else 0.0)

    def learn(self, walk: TrainingWalk) -> None:
        walked, delta = self._walked
        improved = True
        if delta is None:
            first = self.best is None
            improved = first or walk.score < self.best[0]
            if improved:
                self.best = (walk.score, walked.copy())
            elif self.settings.anchor_best:
                # worse than the best rules so far: learn on from those, not from here
                self.agent.centres = self.best[1].copy()
            if not first:
                self.agent.judge(improved)
        agent = self.agent
        self.agent.update(record_walk(walk, agent.actors, agent.wirings, agent.split(walked)),
                          walked, delta)
        # a fall, or (exploring on demand) a step that did not beat the best: explore next
        self.explore_next = walk.fell or (self.settings.explore == "stalled" and not improved)

    def critic(self) -> dict:
        return self.agent.critic.state()

    def state(self) -> dict:
        best = None if self.best is None else {"score": self.best[0],
                                               "centres": self.best[1].tolist()}
        return {**self.agent.state(), "best": best, "explore_next": self.explore_next}

    def load(self, state: dict) -> None:
        """Restore :meth:`state`; a ValueError if it is not one this learner wrote."""
        checked = _AgentState.model_validate(state, strict=True)
        checked.check_shapes(self.agent)
        self.agent.load(checked.model_dump())
        best = checked.best
        self.best = None if best is None else (best.score, np.array(best.centres, dtype=float))
        self.explore_next = checked.explore_next


Finite = Annotated[float, Field(allow_inf_nan=False)]


class _State(BaseModel):
    model_config = ConfigDict(extra="forbid")


class _ResponseState(_State):
    gram: list[list[Finite]]
    moment: list[Finite]
    pairs: Annotated[int, Field(ge=0)]


class _CriticState(_State):
    responses: Annotated[list[_ResponseState], Field(min_length=2, max_length=2)]
    rule_baseline: list[Optional[Finite]]
    walk_baseline: Optional[Finite]


class _RecordState(_State):
    error: list[Annotated[list[Finite], Field(min_length=2, max_length=2)]]
    counted: list[bool]
    reward: list[Finite]
    slope: list[Finite]
    command: list[Annotated[list[Finite], Field(min_length=2, max_length=2)]]
    shares: list[list[list[Finite]]]
    fell: bool
    lost: Annotated[int, Field(ge=0)] = 0


class _BestState(_State):
    score: Finite
    centres: list[Finite]


class _AgentState(_State):
    """What :meth:`GaricLearner.state` writes, checked before anything is restored."""

    centres: list[Finite]
    sigma: Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
    # absent in a checkpoint written before the trust region existed: max_step then
    radius: Optional[Annotated[float, Field(gt=0.0, allow_inf_nan=False)]] = None
    critic: _CriticState
    previous: Optional[_RecordState]
    best: Optional[_BestState]
    explore_next: bool

    def check_shapes(self, agent: "Agent") -> None:
        n, taps = len(agent.centres), agent.critic.responses[0].taps
        ok = (len(self.centres) == n and len(self.critic.rule_baseline) == n
              and (self.best is None or len(self.best.centres) == n)
              and all(len(r.moment) == taps and len(r.gram) == taps
                      and all(len(row) == taps for row in r.gram) for r in self.critic.responses))
        record = self.previous
        if ok and record is not None:
            ticks = len(record.error)
            ok = (all(len(getattr(record, k)) == ticks for k in ("counted", "reward", "slope",
                                                                   "command"))
                  and len(record.shares) == len(agent.sizes)
                  and all(len(share) == ticks and all(len(row) == size for row in share)
                          for share, size in zip(record.shares, agent.sizes)))
        if not ok:
            raise ValueError("the learner's state has arrays of other sizes than its rules")
