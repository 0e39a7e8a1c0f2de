"""The biped as a ``gymnasium.Env``: one episode is one walk of the scenario.

- action: the two hip shifts (sagittal, frontal) in metres, within ``±MAX_SHIFT``;
- observation (float32): X, DX, Y, DY (m) and the support phase
  (0 double, 0.5 left foot only, 1 right foot only), X and Y clipped to ±0.2 m;
- reward: ``numeric``: +1 while the ZMP is inside the support polygon, 0 when it
  is outside, -1 at a fall; ``fuzzy``: the evaluation rule base on the ZMP
  error's magnitude (m), defuzzified into [-1, 1], and -1 at a fall;
- terminated at a fall; truncated when the walk's time is over.

The learning agent and any outside RL agent use this one environment.
"""

from __future__ import annotations

import numpy as np

try:
    import gymnasium as gym
    from gymnasium import spaces
except ImportError as exc:  # pragma: no cover - gymnasium is a dependency
    raise ImportError("the biped environment needs gymnasium: pip install gymnasium") from exc

from lnhd_cli.errors import InputError
from lnhd_cli.fuzzy.engine import Engine
from lnhd_cli.fuzzy.rulebase import RuleBase
from lnhd_cli.robot.scenario import Scenario
from lnhd_cli.robot.sim import MAX_SHIFT, Walker

OBS_LIMIT = 0.2


class FeedbackSignal:
    """The reinforcement r at each tick, numeric or from an evaluation rule base."""

    def __init__(self, kind: str = "numeric", evaluation: RuleBase | None = None):
        if kind not in ("numeric", "fuzzy"):
            raise InputError(f"unknown feedback '{kind}': use numeric or fuzzy")
        if kind == "fuzzy":
            if evaluation is None:
                raise InputError("fuzzy feedback needs an evaluation rule base")
            if len(evaluation.inputs) != 1:
                raise InputError(f"the evaluation rule base {evaluation.name} must have one input "
                                 f"(the ZMP error's magnitude); it has {', '.join(evaluation.inputs)}")
            lo, hi = evaluation.output.range
            if lo < -1 or hi > 1:
                raise InputError(f"the evaluation output {evaluation.output.name} must lie in "
                                 f"[-1, 1]; its range is [{lo}, {hi}]")
        self.kind = kind
        self.engine = Engine(evaluation) if kind == "fuzzy" else None

    def __call__(self, obs, in_support: bool) -> float:
        if obs.fell:
            return -1.0
        if self.kind == "numeric":
            return 1.0 if in_support else 0.0
        value = self.engine.evaluate_one(float(np.hypot(*obs.zmp_error)))
        return 0.0 if value != value else float(value)


class BipedBalanceEnv(gym.Env):
    metadata = {"render_modes": []}

    def __init__(self, scenario: Scenario | None = None, feedback: str = "numeric",
                 evaluation: RuleBase | None = None):
        super().__init__()
        self.scenario = scenario or Scenario()
        self.feedback = FeedbackSignal(feedback, evaluation)
        self.action_space = spaces.Box(-MAX_SHIFT, MAX_SHIFT, shape=(2,), dtype=np.float32)
        self.observation_space = spaces.Box(
            low=np.array([-OBS_LIMIT] * 4 + [0.0], dtype=np.float32),
            high=np.array([OBS_LIMIT] * 4 + [1.0], dtype=np.float32), dtype=np.float32)
        self.walker: Walker | None = None
        self._seed = self.scenario.seed

    def _observe(self, obs) -> np.ndarray:
        vector = np.array([obs.zmp_error[0], obs.zmp_error_change[0], obs.zmp_error[1],
                           obs.zmp_error_change[1], obs.support / 2.0])
        return np.clip(vector, self.observation_space.low, self.observation_space.high).astype(np.float32)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None:
            self._seed = seed
        if self.walker is not None:
            self.walker.close()
        self.walker = Walker(self.scenario, seed=self._seed)
        self.last = self.walker.reset()
        return self._observe(self.last), {"time": 0.0}

    def step(self, action):
        action = np.clip(np.asarray(action, dtype=float), -MAX_SHIFT, MAX_SHIFT)
        obs = self.walker.step(float(action[0]), float(action[1]))
        self.last = obs
        in_support = bool(self.walker.record.rows[-1][-1])
        reward = self.feedback(obs, in_support)
        terminated = bool(obs.fell)
        truncated = bool(obs.done and not obs.fell)
        info = {"time": obs.time, "zmp_defined": obs.zmp_defined}
        return self._observe(obs), float(reward), terminated, truncated, info

    def close(self):
        if self.walker is not None:
            self.walker.close()
            self.walker = None
