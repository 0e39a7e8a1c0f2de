"""Antithetic random search over the learned consequents (registered as ``random_search``).

Mania, Guy and Recht (2018), "Simple random search provides a competitive approach to
reinforcement learning" (ARS, their V1-t): the learned rules' consequent centres, each
measured in half its output's range (so a rule base in millimetres and one in radians
explore alike), are one vector theta. An update draws ``directions`` directions
delta_k ~ Normal(0, I), walks theta + noise delta_k and theta - noise delta_k, and moves

    theta <- theta + step / (b sigma_R) sum_k (R+_k - R-_k) delta_k

over the ``best`` b directions whose better walk scored highest, sigma_R the standard
deviation of those 2b walks' rewards. R is the walk's mean reinforcement: the same
feedback (fuzzy or numeric) GARIC learns from, so the two learners are judged by one
evaluation. Dividing by sigma_R makes the step the same whatever the reward's scale:
with one direction and ``step = noise / 2`` the update lands on the better walk of the
pair. Rewards that do not differ (the numeric signal of two walks that both stood) move
nothing. theta stays in the output ranges, or with ``widen`` out to the robot's hip-shift
bound in each rule base's plane (``actor.RuleBaseActor``'s room).

Every walk is a proposal of its own, not an exploration: its rules are a controller a
user may keep (the trainer keeps the best walk by default). The first walk walks the start;
the last, where a pair would not fit, walks theta. Everything random comes from the
Generator handed to the learner.
"""

from __future__ import annotations

from typing import Annotated

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationInfo, field_validator

from lnhd_cli.learning.actor import ConsequentVector, learned_actors
from lnhd_cli.learning.learner import Proposal, Settings, Task, TrainingWalk
from lnhd_cli.numerics import matmul

Positive = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
Finite = Annotated[float, Field(allow_inf_nan=False)]


class RandomSearchSettings(Settings):
    """The search's hyperparameters, in half output ranges (a command line or a sweep may set each)."""

    noise: Annotated[float, Field(gt=0.0, le=1.0)] = 0.1  # nu: the exploration of a centre
    step: Positive = 0.05  # alpha: with one direction, noise / 2 moves to the pair's better walk
    directions: Annotated[int, Field(ge=1, le=64)] = 1  # b: pairs of walks per update
    # the directions an update uses (V1-t's top b); 0: all of them
    best: Annotated[int, Field(ge=0, le=64)] = 0
    # a centre may leave its output's range, up to the robot's hip-shift bound in its plane
    widen: bool = False

    @field_validator("best")
    @classmethod
    def _best_of_the_directions(cls, best: int, info: ValidationInfo) -> int:
        directions = info.data.get("directions")
        if directions is not None and best > directions:
            raise ValueError(f"{best} is more than directions ({directions})")
        return best


class RandomSearch:
    """ARS over every learned rule base's consequent centres (see the module doc)."""

    Settings = RandomSearchSettings

    def __init__(self, task: Task, settings: RandomSearchSettings, rng: np.random.Generator):
        self.task, self.settings, self.rng = task, settings, rng
        self.actors = learned_actors(task, rng, settings.widen)
        self.space = ConsequentVector(task, self.actors)
        self.theta = self.space.start  # the search's point, in half ranges
        self.initial_rule_bases = self.space.rule_bases(self.theta)
        self.directions: list[list[float]] = []  # this update's delta_k
        self.rewards: list[float] = []  # the rewards of this update's walks, + then - per k
        self.updates: list[dict] = []  # what each update saw and did (critic.json)
        self.searching = False  # the walk proposed last is one of a pair

    # ------------------------------------------------------------------ the interface
    def propose(self, trial: int, trials: int) -> Proposal:
        pending = len(self.rewards)
        self.searching = not (trial == 1 or (pending % 2 == 0 and trial == trials))
        if not self.searching:
            theta = self.theta  # the start, and the last walk where no pair fits
            noise = 0.0
        else:
            if pending % 2 == 0:  # a new direction: its + walk
                self.directions.append(self.rng.standard_normal(len(self.theta)).tolist())
            sign = 1.0 if pending % 2 == 0 else -1.0
            noise = self.settings.noise
            theta = self.theta + sign * noise * np.array(self.directions[-1])
        median_half = float(np.median(self.space.half))
        return Proposal(self.space.rule_bases(theta), False, noise * median_half)

    def learn(self, walk: TrainingWalk) -> None:
        if not self.searching:
            return  # a walk of theta itself: nothing to compare it with
        reward = walk.mean_reward
        self.rewards.append(-1.0 if reward is None else reward)  # no ticks measured: a fall's
        if len(self.rewards) == 2 * self.settings.directions:
            self._update()

    def _update(self) -> None:
        settings = self.settings
        plus, minus = np.array(self.rewards[0::2]), np.array(self.rewards[1::2])
        deltas = np.array(self.directions)
        order = np.argsort(-np.maximum(plus, minus), kind="stable")
        used = order[:settings.best or settings.directions]
        spread = float(np.std(np.concatenate([plus[used], minus[used]])))
        if spread > 0.0:
            # numerics.matmul, not BLAS: the same bits whatever kernel the CPU picks
            move = settings.step / (len(used) * spread) * matmul(plus[used] - minus[used],
                                                                 deltas[used])
            # the limits bound a centre (walking past them walks the end), so theta stays
            # inside and no exploration is spent beyond an end
            self.theta = np.clip(self.theta + move, self.space.low, self.space.high)
        else:
            move = np.zeros_like(self.theta)
        self.updates.append({"rewards_plus": plus.tolist(), "rewards_minus": minus.tolist(),
                             "reward_spread": spread, "step_half_ranges": float(np.abs(move).max())})
        self.directions, self.rewards = [], []

    def critic(self) -> dict:
        return {"learner": "random_search", "updates": self.updates}

    def state(self) -> dict:
        return {"theta": self.theta.tolist(), "directions": self.directions,
                "rewards": self.rewards, "updates": self.updates}

    def load(self, state: dict) -> None:
        checked = _State.model_validate(state, strict=True)
        n = len(self.theta)
        if (len(checked.theta) != n or any(len(d) != n for d in checked.directions)
                or len(checked.rewards) > 2 * len(checked.directions)
                or len(checked.directions) > self.settings.directions):
            raise ValueError("the learner's state does not fit its rules and settings")
        self.theta = np.array(checked.theta)
        self.directions = [list(d) for d in checked.directions]
        self.rewards = list(checked.rewards)
        self.updates = [u.model_dump() for u in checked.updates]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class _Update(_Strict):
    rewards_plus: list[Finite]
    rewards_minus: list[Finite]
    reward_spread: Finite
    step_half_ranges: Finite


class _State(_Strict):
    theta: list[Finite]
    directions: list[list[Finite]]
    rewards: list[Finite]
    updates: list[_Update]
