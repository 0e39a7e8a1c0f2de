"""The biped as a ``gymnasium.Env``: one episode is one walk of the scenario.

- action: the two hip shifts (sagittal, frontal) in metres, within the walker's bounds
  (``±MAX_SHIFT`` on the shipped biped, in proportion to the sole on another robot);
- observation (float32): the registered channels (:data:`~lnhd_cli.robot.channels.CHANNELS`)
  in their order, clipped to their bounds (shipped: X, DX, Y, DY in m within
  ±``OBS_LIMIT``; phase; foot); ``OBSERVATION_INDEX`` maps a name to its place;
- reward: ``numeric``: +1 while the ZMP is inside the support polygon, 0 when it
  is outside, -1 at a fall; ``fuzzy``: the evaluation rule base on the ZMP
  error's magnitude (m), defuzzified into [-1, 1], and -1 at a fall;
- terminated at a fall; truncated when the walk's time is over.

With a ``base_controller`` (any controller of :mod:`lnhd_cli.robot.controllers`) the
action is a *residual* within ``±residual_bound`` (m, at most the walker's bound per
plane; None: the walker's): the walker is commanded the base controller's hip shifts
on the same tick's observation plus the action, clipped to the walker's bounds as it
clips; a zero action walks the base controller exactly as ``lnhd simulate`` does. ``walk_seed`` fixes every walk's sensor noise (``lnhd train``
walks the scenario's own seed); without it each reset draws the noise from ``np_random``.

The same :class:`FeedbackSignal` scores the walks of ``lnhd train``.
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
from lnhd_cli.robot.channels import CHANNELS, OBS_LIMIT  # noqa: F401 (OBS_LIMIT: re-exported)
from lnhd_cli.robot.scenario import Scenario
from lnhd_cli.robot.walker import Walker, shift_bounds

FEEDBACKS = ("numeric", "fuzzy")
SLOPE_STEP = 1e-6  # m, central difference of the evaluation (exact between its kinks)


class FeedbackSignal:
    """The reinforcement r per tick, numeric or from an evaluation rule base."""

    def __init__(self, kind: str = "numeric", evaluation: RuleBase | None = None):
        if kind not in FEEDBACKS:
            raise InputError(f"unknown feedback '{kind}': use numeric or fuzzy")
        if kind == "fuzzy":
            if evaluation is None:
                raise InputError("fuzzy feedback needs an evaluation rule base")
            if len(evaluation.inputs) != 1:
                raise evaluation.error(
                    f"the evaluation rule base {evaluation.name} must have one input (the ZMP "
                    f"error's magnitude); it has {', '.join(evaluation.inputs)}", ("inputs",))
            lo, hi = evaluation.output.range
            if lo < -1 or hi > 1:
                raise evaluation.error(
                    f"the evaluation output {evaluation.output.name} must lie in [-1, 1]; its "
                    f"range is [{lo:g}, {hi:g}]", ("outputs", evaluation.output.name, "range"))
        self.kind = kind
        self.engine = Engine(evaluation) if kind == "fuzzy" else None

    def __call__(self, obs) -> float:
        """The reward of one tick."""
        if obs.fell:
            return -1.0
        if self.kind == "numeric":
            return 1.0 if obs.in_support else 0.0
        value = self.engine.evaluate_one(float(np.hypot(*obs.zmp_error)))
        return 0.0 if value != value else float(value)

    def walk(self, errors: np.ndarray, in_support: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Rewards of a walk's ticks (errors (T, 2) in m) and their slope d r / d|error|.

        The numeric signal is a step at the support polygon's edge: its slope is 0
        everywhere else, so it tells a learner nothing about which way to move.
        """
        if self.kind == "numeric":
            return in_support.astype(float), np.zeros(len(errors))
        magnitude = np.hypot(errors[:, 0], errors[:, 1])
        rewards = np.nan_to_num(self.engine(magnitude[:, None]))
        up = np.nan_to_num(self.engine((magnitude + SLOPE_STEP)[:, None]))
        down = np.nan_to_num(self.engine(np.maximum(magnitude - SLOPE_STEP, 0.0)[:, None]))
        slope = (up - down) / (magnitude + SLOPE_STEP - np.maximum(magnitude - SLOPE_STEP, 0.0))
        return rewards, slope


class BipedBalanceEnv(gym.Env):
    """The walk of a scenario as an episode; see the module doc for spaces and rewards."""

    metadata = {"render_modes": []}

    def __init__(self, scenario: Scenario | None = None, feedback: str = "numeric",
                 evaluation: RuleBase | None = None, *, base_controller=None,
                 residual_bound: float | None = None, walk_seed: int | None = None):
        super().__init__()
        if residual_bound is not None and not 0.0 < residual_bound < float("inf"):
            raise InputError(f"must be a positive number of metres; it is {residual_bound:g}",
                             field="residual_bound")
        if walk_seed is not None and walk_seed < 0:
            raise InputError("must be 0 or more", field="walk_seed")
        self.scenario = scenario or Scenario()
        self.feedback = FeedbackSignal(feedback, evaluation)
        self.base_controller = base_controller
        self.walk_seed = walk_seed
        self._bound = np.array(shift_bounds(self.scenario.biped))  # per plane
        # the action's bound per plane: the walker's, or the residual's within it
        self.action_bound = (np.minimum(residual_bound, self._bound)
                             if base_controller is not None and residual_bound is not None else self._bound)
        self.action_space = spaces.Box(-self.action_bound.astype(np.float32),
                                       self.action_bound.astype(np.float32), dtype=np.float32)
        low, high = CHANNELS.bounds()
        self.observation_space = spaces.Box(low=low, high=high, dtype=np.float32)
        self.observation_index = {name: i for i, name in enumerate(CHANNELS)}
        self.walker: Walker | None = None
        self._channels = CHANNELS.reader()

    def _observe(self, obs) -> np.ndarray:
        vector = self._channels(obs)
        return np.clip(vector, self.observation_space.low, self.observation_space.high).astype(np.float32)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Start a walk. The walk's noise comes from ``self.np_random`` (seeded by ``seed``),
        so a reset without a seed draws new noise and a seeded one replays it."""
        super().reset(seed=seed)
        if self.walker is not None:
            self.walker.close()
        walk_seed = int(self.np_random.integers(0, 2**31 - 1))  # drawn either way: seeding stays
        self.walker = Walker(self.scenario, seed=walk_seed if self.walk_seed is None else self.walk_seed)
        self._channels = CHANNELS.reader()  # channels that keep state start the walk afresh
        self.last = self.walker.reset()
        if self.base_controller is not None:
            self.base_controller.reset()
        return self._observe(self.last), {"time": 0.0}

    def step(self, action):
        action = np.clip(np.asarray(action, dtype=float), -self.action_bound, self.action_bound)
        if self.base_controller is not None:
            base = np.asarray(self.base_controller(self.last), dtype=float)
            action = np.clip(base + action, -self._bound, self._bound)
        obs = self.walker.step(float(action[0]), float(action[1]))
        self.last = obs
        reward = self.feedback(obs)
        terminated = bool(obs.fell)
        truncated = bool(obs.done and not obs.fell)
        info = {"time": obs.time, "zmp_defined": obs.zmp_defined, "in_support": obs.in_support}
        if self.base_controller is not None:
            info["base_command"] = (float(base[0]), float(base[1]))
        return self._observe(obs), float(reward), terminated, truncated, info

    def close(self):
        if self.walker is not None:
            self.walker.close()
            self.walker = None


def __getattr__(name: str):
    if name == "OBSERVATION_INDEX":  # read when asked: a channel may be registered after import
        return {channel: i for i, channel in enumerate(CHANNELS)}
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
