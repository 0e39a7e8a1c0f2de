"""CMA-ES over the learned consequents, with a diagonal covariance (registered as ``cmaes``).

The evolution strategy humanoid walk optimisation commonly uses (Hansen 2016, "The CMA
Evolution Strategy: A Tutorial"), in its separable form (Ros and Hansen 2008, "A Simple
Modification in CMA-ES Achieving Linear Time and Space Complexity"): the learned rules'
consequent centres, each in half its output's range as ``random_search`` measures them,
are one vector. A generation samples ``population`` points m + sigma sqrt(C) z, z ~
Normal(0, I), walks each once, and moves the mean to the weighted mean of the better half
(by the walk's mean reinforcement: the same fuzzy or numeric feedback GARIC learns from),
adapting the step size sigma by the evolution path's length and the diagonal C by the
steps that paid. ``sigma`` starts at a share of the half ranges; a point past the output
ranges (or, with ``widen``, past the robot's hip-shift bound) is walked and learned from at
the nearest end.

Written here rather than taken from the ``cma`` package: cma's sampling, recombination and
eigendecomposition call BLAS and LAPACK, whose kernels differ in the last bit from machine
to machine, and a walk moved by one bit is another walk (docs/biped.md, "Same walks on every
machine"). This one is elementwise, its sums in a fixed order.

Every walk is a proposal of its own, not an exploration. The first walk walks the start
(the mean); the last, where no whole generation fits, walks the mean. Everything random
comes from the Generator handed to the learner.
"""

from __future__ import annotations

import math
from typing import Annotated

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from lnhd_cli.learning.actor import ConsequentVector, learned_actors
from lnhd_cli.learning.learner import Proposal, Settings, Task, TrainingWalk

Finite = Annotated[float, Field(allow_inf_nan=False)]


class CmaesSettings(Settings):
    """The strategy's hyperparameters (a command line or a sweep may set each)."""

    sigma: Annotated[float, Field(gt=0.0, le=1.0)] = 0.1  # the first step, in half output ranges
    population: Annotated[int, Field(ge=2, le=64)] = 4  # lambda: walks per generation
    # a centre may leave its output's range, up to the robot's hip-shift bound in its plane
    widen: bool = False


def _weighted_sum(weights, vectors) -> np.ndarray:
    """sum_i w_i v_i, added in order (elementwise: no BLAS)."""
    total = np.zeros_like(vectors[0])
    for weight, vector in zip(weights, vectors):
        total = total + weight * vector
    return total


def _norm(vector: np.ndarray) -> float:
    return math.sqrt(math.fsum((vector * vector).tolist()))


class Cmaes:
    """Separable CMA-ES over every learned rule base's consequent centres (the module doc)."""

    Settings = CmaesSettings

    def __init__(self, task: Task, settings: CmaesSettings, rng: np.random.Generator):
        self.task, self.settings, self.rng = task, settings, rng
        self.actors = learned_actors(task, rng, settings.widen)
        self.space = ConsequentVector(task, self.actors)
        self.low, self.high = self.space.low, self.space.high
        n = len(self.low)
        self.mean = self.space.start
        self.initial_rule_bases = self.space.rule_bases(self.mean)
        self.sigma = settings.sigma
        self.variances = np.ones(n)  # the diagonal of C
        self.path_sigma, self.path_c = np.zeros(n), np.zeros(n)
        self.generation = 0
        self.samples: list[list[float]] = []  # this generation's z, one per walk so far
        self.rewards: list[float] = []
        self.updates: list[dict] = []  # what each generation saw and did (critic.json)
        self.sampling = False  # the walk proposed last is one of a generation
        self._constants(n)

    def _constants(self, n: int) -> None:
        """The strategy's parameters for n dimensions and the population (the tutorial's
        defaults; c1 and c_mu times (n + 2) / 3, the separable form's)."""
        lam = self.settings.population
        mu = lam // 2
        raw = [math.log(mu + 0.5) - math.log(i + 1) for i in range(mu)]
        self.weights = [w / math.fsum(raw) for w in raw]
        mu_eff = 1.0 / math.fsum(w * w for w in self.weights)
        self.mu, self.mu_eff = mu, mu_eff
        self.c_sigma = (mu_eff + 2) / (n + mu_eff + 5)
        self.d_sigma = 1 + 2 * max(0.0, math.sqrt((mu_eff - 1) / (n + 1)) - 1) + self.c_sigma
        self.c_c = (4 + mu_eff / n) / (n + 4 + 2 * mu_eff / n)
        separable = (n + 2) / 3
        self.c_1 = min(1.0, separable * 2 / ((n + 1.3) ** 2 + mu_eff))
        self.c_mu = min(1 - self.c_1, separable * 2 * (mu_eff - 2 + 1 / mu_eff) / ((n + 2) ** 2 + mu_eff))
        self.expected_norm = math.sqrt(n) * (1 - 1 / (4 * n) + 1 / (21 * n * n))

    # ------------------------------------------------------------------ the vector
    def _point(self, z) -> np.ndarray:
        return self.mean + self.sigma * np.sqrt(self.variances) * np.asarray(z)

    # ------------------------------------------------------------------ the interface
    def propose(self, trial: int, trials: int) -> Proposal:
        left = trials - trial + 1  # this walk and those after it
        fits = len(self.samples) > 0 or left >= self.settings.population
        self.sampling = trial > 1 and fits
        if not self.sampling:
            point, size = self.mean, 0.0
        else:
            z = self.rng.standard_normal(len(self.mean)).tolist()
            self.samples.append(z)
            point = self._point(z)
            size = self.sigma * float(np.median(np.sqrt(self.variances) * self.space.half))
        return Proposal(self.space.rule_bases(point), False, size)

    def learn(self, walk: TrainingWalk) -> None:
        if not self.sampling:
            return  # a walk of the mean: nothing to rank it with
        reward = walk.mean_reward
        self.rewards.append(-1.0 if reward is None else reward)  # no ticks measured: a fall's
        if len(self.rewards) == self.settings.population:
            self._update()

    def _update(self) -> None:
        # the steps as walked: a point past the limits was walked at the nearest end
        steps = [(np.clip(self._point(z), self.low, self.high) - self.mean) / self.sigma
                 for z in self.samples]
        order = sorted(range(len(steps)), key=lambda k: -self.rewards[k])[:self.mu]
        best = [steps[k] for k in order]
        step = _weighted_sum(self.weights, best)  # in C's metric
        whitened = step / np.sqrt(self.variances)
        self.mean = np.clip(self.mean + self.sigma * step, self.low, self.high)
        self.path_sigma = ((1 - self.c_sigma) * self.path_sigma
                           + math.sqrt(self.c_sigma * (2 - self.c_sigma) * self.mu_eff) * whitened)
        length = _norm(self.path_sigma)
        self.generation += 1
        # the path's length unbiased for its start at 0: past the threshold, sigma is growing
        # fast and the covariance's path update pauses (the tutorial's h_sigma)
        unbiased = length / math.sqrt(1 - (1 - self.c_sigma) ** (2 * self.generation))
        h_sigma = 1.0 if unbiased < (1.4 + 2 / (len(step) + 1)) * self.expected_norm else 0.0
        self.path_c = ((1 - self.c_c) * self.path_c
                       + h_sigma * math.sqrt(self.c_c * (2 - self.c_c) * self.mu_eff) * step)
        rank_mu = _weighted_sum(self.weights, [s * s for s in best])
        self.variances = ((1 - self.c_1 - self.c_mu) * self.variances
                          + self.c_1 * (self.path_c * self.path_c
                                        + (1 - h_sigma) * self.c_c * (2 - self.c_c) * self.variances)
                          + self.c_mu * rank_mu)
        sigma = self.sigma * math.exp(self.c_sigma / self.d_sigma * (length / self.expected_norm - 1))
        self.updates.append({"rewards": list(self.rewards), "sigma": self.sigma,
                             "step_half_ranges": float(np.abs(self.sigma * step).max())})
        self.sigma = sigma
        self.samples, self.rewards = [], []

    def critic(self) -> dict:
        return {"learner": "cmaes", "updates": self.updates}

    def state(self) -> dict:
        return {"mean": self.mean.tolist(), "sigma": self.sigma, "variances": self.variances.tolist(),
                "path_sigma": self.path_sigma.tolist(), "path_c": self.path_c.tolist(),
                "generation": self.generation, "samples": self.samples, "rewards": self.rewards,
                "updates": self.updates}

    def load(self, state: dict) -> None:
        checked = _State.model_validate(state, strict=True)
        n = len(self.mean)
        if (any(len(v) != n for v in (checked.mean, checked.variances, checked.path_sigma,
                                      checked.path_c, *checked.samples))
                or len(checked.rewards) != len(checked.samples)
                or len(checked.samples) > self.settings.population
                or checked.sigma <= 0 or min(checked.variances) <= 0):
            raise ValueError("the learner's state does not fit its rules and settings")
        self.mean, self.sigma = np.array(checked.mean), checked.sigma
        self.variances = np.array(checked.variances)
        self.path_sigma, self.path_c = np.array(checked.path_sigma), np.array(checked.path_c)
        self.generation = checked.generation
        self.samples, self.rewards = [list(z) for z in checked.samples], list(checked.rewards)
        self.updates = [u.model_dump() for u in checked.updates]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class _Update(_Strict):
    rewards: list[Finite]
    sigma: Finite
    step_half_ranges: Finite


class _State(_Strict):
    mean: list[Finite]
    sigma: Finite
    variances: list[Finite]
    path_sigma: list[Finite]
    path_c: list[Finite]
    generation: int
    samples: list[list[Finite]]
    rewards: list[Finite]
    updates: list[_Update]
