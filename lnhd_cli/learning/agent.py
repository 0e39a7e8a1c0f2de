"""The GARIC-style agent: AEN critic, internal reinforcement, SAM exploration, updates.

Per control tick t, with state x(t) and the actors' actions F(t):

- the critic (AEN, Anderson 1987) values states: y_i = sigmoid(sum_j a_ij x_j),
  v = sum_i b_i x_i + sum_i c_i y_i, the inputs scaled to about [0, 1] plus a bias;
- internal reinforcement (the paper's eq. 8): r_hat = 0 at a start state,
  r - v(t, t) at a failure, r + gamma v(t, t+1) - v(t, t) otherwise;
- critic update: b += beta r_hat x; c += beta r_hat y;
  a_ij += beta_h r_hat y_i (1 - y_i) sgn(c_i) x_j (x, y of the state being valued);
- SAM: the applied action is F' ~ Normal(F, sigma), sigma = sigma0 exp(-r_hat)
  clamped; the perturbation is s = (F' - F) / sigma (with correlated noise, the
  tick's innovation of the noise, which is s when the correlation is 0);
- actor update: every parameter p moves by eta r_hat s sgn(dv/dF) dF/dp, with
  dv/dF the sign of the finite difference of v over F between ticks.

Everything random comes from the numpy Generator handed to the agent.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lnhd_cli.learning.actor import FuzzyActor

STATE_SCALE = np.array([0.05, 0.02, 0.05, 0.02])  # X, DX, Y, DY: +-scale maps to [0, 1]
N_FEATURES = 8


def scale_state(error, change, support: int = 0) -> np.ndarray:
    """Critic inputs: (X, DX, Y, DY) scaled to about [0, 1], the support phase one-hot
    (double, left, right: the error depends on the phase), and the bias input 1."""
    raw = np.array([error[0], change[0], error[1], change[1]])
    phase = np.zeros(3)
    phase[int(support)] = 1.0
    return np.concatenate([np.clip(0.5 + 0.5 * raw / STATE_SCALE, 0.0, 1.0), phase, [1.0]])


def internal_reinforcement(r: float, v_now: float, v_next: float, *, start: bool, failure: bool,
                           gamma: float) -> float:
    """The paper's eq. 8."""
    if start:
        return 0.0
    if failure:
        return r - v_now
    return r + gamma * v_next - v_now


class Critic:
    """The AEN: a two-layer network valuing states."""

    def __init__(self, n_inputs: int, n_hidden: int, rng: np.random.Generator, beta=0.2, beta_h=0.05,
                 trace: float = 0.0):
        self.a = rng.uniform(-0.1, 0.1, size=(n_hidden, n_inputs))
        self.b = np.zeros(n_inputs)
        self.c = np.zeros(n_hidden)
        self.beta, self.beta_h = beta, beta_h
        self.trace = trace  # lambda of TD(lambda); 0 is the update of DESIGN.md
        self.reset_traces()

    def reset_traces(self):
        self._eb, self._ec, self._ea = np.zeros_like(self.b), np.zeros_like(self.c), np.zeros_like(self.a)

    def hidden(self, x: np.ndarray) -> np.ndarray:
        return 1.0 / (1.0 + np.exp(-(self.a @ x)))

    def value(self, x: np.ndarray) -> float:
        return float(self.b @ x + self.c @ self.hidden(x))

    def update(self, x: np.ndarray, r_hat: float) -> None:
        """b += beta r_hat x; c += beta r_hat y; a_ij += beta_h r_hat y_i (1 - y_i) sgn(c_i) x_j
        (with traces when ``trace`` > 0: the same terms, decayed sums over past states)."""
        y = self.hidden(x)
        sign = np.sign(self.c)
        lam = self.trace
        self._eb = lam * self._eb + x
        self._ec = lam * self._ec + y
        self._ea = lam * self._ea + np.outer(y * (1.0 - y) * sign, x)
        self.b += self.beta * r_hat * self._eb
        self.c += self.beta * r_hat * self._ec
        self.a += self.beta_h * r_hat * self._ea

    def state(self) -> dict:
        return {"a": self.a.tolist(), "b": self.b.tolist(), "c": self.c.tolist()}

    def load(self, state: dict) -> None:
        self.a, self.b, self.c = (np.array(state[k]) for k in ("a", "b", "c"))


@dataclass
class AgentSettings:
    gamma: float = 0.9
    beta: float = 0.2
    beta_h: float = 0.05
    hidden: int = 5
    sigma0: float = 0.002  # m, exploration at r_hat = 0
    sigma_min: float = 0.0002
    sigma_max_factor: float = 1.0  # sigma never above this times sigma0 (e: DESIGN.md's clamp)
    # learning rates: three times these drifted the rules off within 30 trials (measured)
    eta_out: float = 3e-5  # m per unit of r_hat s, output term centres
    eta_in: float = 6e-6  # input term centres and spreads
    eta_dob: float = 0.006
    # The variants below measured better on the biped than the DESIGN.md reconstruction
    # (value_gradient "sign", no traces, white noise), whose updates drowned in the noise of
    # a 0.2 s actuator lag: see the README's learning section.
    value_gradient: str = "none"  # "sign": GARIC's sgn(dv/dF); "none": plain SAM (REINFORCE-like)
    actor_trace: float = 0.9  # lambda of the actor's eligibility trace; 0: DESIGN.md's update
    critic_trace: float = 0.8  # lambda of the critic's TD(lambda); 0: DESIGN.md's update
    noise_correlation: float = 0.95  # rho of SAM's noise from tick to tick; 0: white noise


class GaricAgent:
    """Actors (one per plane) and one critic, learning every control tick."""

    def __init__(self, actors: list[FuzzyActor], rng: np.random.Generator,
                 settings: AgentSettings | None = None):
        self.actors = actors
        self.rng = rng
        self.settings = settings or AgentSettings()
        s = self.settings
        self.critic = Critic(N_FEATURES, s.hidden, rng, s.beta, s.beta_h, s.critic_trace)
        self.steps = {"out": s.eta_out, "in": s.eta_in, "dob": s.eta_dob}
        self.begin_trial()

    def begin_trial(self):
        self._previous = None  # (v, F) of the last tick
        self.last_r_hat = 0.0
        self._noise = np.zeros(len(self.actors))
        self._traces = [None] * len(self.actors)
        self.critic.reset_traces()

    def sigma(self, r_hat: float) -> float:
        s = self.settings
        return float(min(max(s.sigma0 * math.exp(-r_hat), s.sigma_min), s.sigma_max_factor * s.sigma0))

    def act(self, error, change, support: int = 0, explore: bool = True) -> tuple[float, float]:
        """The action for this tick from the ZMP error (X, Y), its change (DX, DY) and the
        support phase, with SAM's exploration when ``explore``."""
        x_inputs = [(error[i], change[i]) for i in range(len(self.actors))]
        outputs = [actor.forward(xi) for actor, xi in zip(self.actors, x_inputs)]
        actions = np.array([f for f, _ in outputs])
        if not explore:
            return tuple(float(a) for a in actions) + (0.0,) * (2 - len(actions))
        sigma = self.sigma(self.last_r_hat)
        rho = self.settings.noise_correlation
        unit = self.rng.normal(0.0, 1.0, size=len(actions))
        self._noise = rho * self._noise + math.sqrt(1.0 - rho * rho) * unit  # unit variance
        applied = actions + sigma * self._noise
        # the step uses this tick's innovation of the noise: for rho = 0 it is (F' - F) / sigma,
        # DESIGN.md's s; for correlated noise it is the right score (the noise level is not)
        self._pending = (scale_state(error, change, support), actions, unit, sigma,
                         [cache for _, cache in outputs])
        return tuple(float(a) for a in applied) + (0.0,) * (2 - len(applied))

    def learn(self, reward: float, error_next, change_next, support_next: int = 0,
              failure: bool = False) -> float:
        """After the tick: r_hat from the reward and the next state; update critic and actors."""
        s = self.settings
        x, actions, innovation, sigma, caches = self._pending
        x_next = scale_state(error_next, change_next, support_next)
        v_now = self.critic.value(x)
        v_next = self.critic.value(x_next)
        start = self._previous is None
        r_hat = internal_reinforcement(reward, v_now, v_next, start=start, failure=failure,
                                       gamma=s.gamma)
        for k, actor in enumerate(self.actors):
            if start:
                direction = 0.0
            elif s.value_gradient == "none":
                direction = 1.0
            else:
                previous_v, previous_actions = self._previous
                df = actions[k] - previous_actions[k]
                direction = float(np.sign(v_now - previous_v) * np.sign(df)) if df != 0 else 0.0
            perturbation = innovation[k]
            step = direction * perturbation * actor.pack(actor.gradient(caches[k]), self.steps)
            trace = self._traces[k]
            self._traces[k] = step if trace is None else s.actor_trace * trace + step
            if r_hat != 0.0:
                actor.apply(r_hat * self._traces[k])
        self.critic.update(x, r_hat)
        self._previous = (v_now, actions)
        self.last_r_hat = r_hat
        return r_hat
