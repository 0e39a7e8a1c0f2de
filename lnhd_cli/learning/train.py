"""``lnhd train``: trials of fuzzy reinforcement learning on the biped environment.

A trial is one walk of the scenario in :class:`BipedBalanceEnv`. After every
trial the whole learning state (actors, critic, the Generator's state, the
learning curve) is written atomically to ``checkpoint.json``; ``resume``
continues from it to the same result as an uninterrupted run.
"""

from __future__ import annotations

import hashlib
import json
import math
from pathlib import Path

import numpy as np

from lnhd_cli.artifacts import write_json
from lnhd_cli.errors import InputError, WorkError
from lnhd_cli.fuzzy.rulebase import RuleBase
from lnhd_cli.learning.actor import FuzzyActor
from lnhd_cli.learning.agent import AgentSettings, GaricAgent
from lnhd_cli.robot.controllers import FuzzyController
from lnhd_cli.robot.env import BipedBalanceEnv
from lnhd_cli.robot.scenario import Scenario

CURVE_COLUMNS = ["trial", "zmp_rms_x_m", "zmp_rms_y_m", "return", "fell", "steps",
                 "greedy_zmp_rms_x_m", "greedy_zmp_rms_y_m", "greedy_fell"]


def run_trial(env: BipedBalanceEnv, agent: GaricAgent, seed: int) -> dict:
    """One learning walk; returns its learning-curve row."""
    obs, _ = env.reset(seed=seed)
    agent.begin_trial()
    total, done = 0.0, False
    while not done:
        action = agent.act((obs[0], obs[2]), (obs[1], obs[3]), int(round(obs[4] * 2)))
        obs, reward, terminated, truncated, _ = env.step(np.array(action))
        agent.learn(reward, (obs[0], obs[2]), (obs[1], obs[3]), int(round(obs[4] * 2)),
                    failure=terminated)
        total += reward
        done = terminated or truncated
    m = env.walker.metrics()
    return {"zmp_rms_x_m": m["zmp_rms_x_m"], "zmp_rms_y_m": m["zmp_rms_y_m"], "return": total,
            "fell": int(m["fell"]), "steps": m["steps_taken"]}


def greedy_walk(env: BipedBalanceEnv, agent: GaricAgent, seed: int) -> dict:
    """The actors as they are, without exploration or learning; returns the walk's metrics."""
    obs, _ = env.reset(seed=seed)
    done = False
    while not done:
        action = agent.act((obs[0], obs[2]), (obs[1], obs[3]), explore=False)
        obs, _, terminated, truncated, _ = env.step(np.array(action))
        done = terminated or truncated
    return env.walker.metrics()


def greedy_score(metrics: dict) -> float:
    """Lower is better: the mean of the two planes' ZMP RMS error; a fall is worst."""
    if metrics["fell"] or metrics["zmp_rms_x_m"] is None:
        return math.inf
    return 0.5 * (metrics["zmp_rms_x_m"] + metrics["zmp_rms_y_m"])


def criterion_met(row: dict, target: float | None) -> bool:
    return (target is not None and not row["fell"] and row["zmp_rms_x_m"] is not None
            and max(row["zmp_rms_x_m"], row["zmp_rms_y_m"]) <= target)


class Trainer:
    """Hyperparameters in ``__init__``; :meth:`fit` trains; results in attributes ending in ``_``."""

    def __init__(self, rule_bases: list[RuleBase], scenario: Scenario, *, feedback: str = "fuzzy",
                 evaluation: RuleBase | None = None, init: str = "rules", seed: int = 0,
                 trials: int = 20, target_zmp_rms: float | None = None,
                 keep: str = "best", settings: AgentSettings | None = None):
        self.rule_bases = rule_bases
        self.scenario = scenario
        self.feedback = feedback
        self.evaluation = evaluation
        self.init = init
        self.seed = seed
        self.trials = trials
        self.target_zmp_rms = target_zmp_rms
        self.keep = keep  # "best": the rules of the best greedy walk (start included); "last"
        self.settings = settings or AgentSettings()

    def _fingerprint(self) -> str:
        parts = [rb.to_yaml() for rb in self.rule_bases]
        parts += [self.scenario.model_dump_json(), self.feedback, self.init, str(self.seed),
                  str(self.target_zmp_rms), self.keep,
                  json.dumps(self.settings.__dict__, sort_keys=True),
                  self.evaluation.to_yaml() if self.evaluation else ""]
        return hashlib.sha256("\n".join(parts).encode()).hexdigest()

    def _build(self):
        if self.init not in ("rules", "random"):
            raise InputError(f"unknown --init '{self.init}': use rules or random")
        if len(self.rule_bases) not in (1, 2):
            raise InputError("train takes one or two rule bases (sagittal, then frontal)")
        if self.trials < 1:
            raise InputError("--trials must be at least 1")
        if self.keep not in ("best", "last"):
            raise InputError(f"unknown --keep '{self.keep}': use best or last")
        rng = np.random.default_rng(self.seed)
        actors = [FuzzyActor(rb) for rb in self.rule_bases]
        if self.init == "random":
            for actor in actors:
                actor.randomize_consequents(rng)
        self.initial_rule_bases_ = [a.to_rule_base(source=rb.source) if self.init == "random" else rb
                                    for a, rb in zip(actors, self.rule_bases)]
        agent = GaricAgent(actors, rng, self.settings)
        env = BipedBalanceEnv(self.scenario, self.feedback, self.evaluation)
        return rng, agent, env

    def fit(self, checkpoint: Path | None = None, resume: bool = False, advance=None) -> "Trainer":
        rng, agent, env = self._build()
        curve: list[dict] = []
        start = 0
        fingerprint = self._fingerprint()
        greedy_seed = self.seed * 100_003 + 99_991  # the same noise for every greedy walk
        best = None  # (score, trial, actor parameters)
        if resume:
            if checkpoint is None or not checkpoint.exists():
                raise InputError(f"--resume: no checkpoint at {checkpoint}")
            state = json.loads(checkpoint.read_text())
            if state["fingerprint"] != fingerprint:
                raise InputError(f"--resume: {checkpoint} was made by another configuration "
                                 "(rules, scenario, feedback, init, seed or settings differ)")
            for actor, params in zip(agent.actors, state["actors"]):
                actor.load_parameters(params)
            agent.critic.load(state["critic"])
            rng.bit_generator.state = state["rng"]
            curve = state["curve"]
            best = (state["best"]["score"], state["best"]["trial"], state["best"]["actors"])
            start = len(curve)
            if advance:
                advance(start)
        self.trials_to_criterion_ = next((row["trial"] for row in curve if row["criterion"]), None)
        try:
            if best is None:
                initial = greedy_walk(env, agent, greedy_seed)
                best = (greedy_score(initial), 0, [a.parameters() for a in agent.actors])
            for trial in range(start, self.trials):
                if self.trials_to_criterion_ is not None:
                    break
                row = run_trial(env, agent, seed=self.seed * 100_003 + trial)
                greedy = greedy_walk(env, agent, greedy_seed)
                row = {"trial": trial + 1, **row, "criterion": criterion_met(row, self.target_zmp_rms),
                       "greedy_zmp_rms_x_m": greedy["zmp_rms_x_m"],
                       "greedy_zmp_rms_y_m": greedy["zmp_rms_y_m"], "greedy_fell": int(greedy["fell"])}
                curve.append(row)
                if greedy_score(greedy) < best[0]:
                    best = (greedy_score(greedy), trial + 1, [a.parameters() for a in agent.actors])
                if row["criterion"] and self.trials_to_criterion_ is None:
                    self.trials_to_criterion_ = trial + 1
                if checkpoint is not None:
                    write_json(checkpoint, {
                        "fingerprint": fingerprint, "curve": curve,
                        "actors": [a.parameters() for a in agent.actors],
                        "critic": agent.critic.state(), "rng": rng.bit_generator.state,
                        "best": {"score": best[0], "trial": best[1], "actors": best[2]}})
                if advance:
                    advance(1)
        finally:
            env.close()
        self.agent_ = agent
        self.curve_ = curve
        self.best_trial_ = best[1]
        kept = []
        for actor, params in zip(agent.actors, best[2] if self.keep == "best" else
                                 [a.parameters() for a in agent.actors]):
            copy = FuzzyActor(actor.template)
            copy.load_parameters(params)
            kept.append(copy)
        self.learned_rule_bases_ = [
            a.to_rule_base(meta={"trained_from": rb.name, "init": self.init, "feedback": self.feedback,
                                 "trials": len(curve), "seed": self.seed, "kept": self.keep,
                                 "kept_trial": best[1] if self.keep == "best" else len(curve)})
            for a, rb in zip(kept, self.rule_bases)]
        return self


def evaluate(rule_bases: list[RuleBase], scenarios: dict[str, Scenario]) -> dict[str, dict]:
    """Walk each scenario with the rule bases as they are, no exploration."""
    from lnhd_cli.robot.simulate import walk

    results = {}
    for name, scenario in scenarios.items():
        walker, _ = walk(scenario, FuzzyController(*_two(rule_bases)))
        results[name] = walker.metrics()
    return results


def _two(rule_bases):
    if len(rule_bases) == 2:
        return rule_bases
    raise WorkError("evaluation walks need a sagittal and a frontal rule base")


def curve_csv(curve: list[dict]) -> str:
    lines = [",".join(CURVE_COLUMNS)]
    for row in curve:
        cells = [str(row["trial"]), _num(row["zmp_rms_x_m"]), _num(row["zmp_rms_y_m"]),
                 _num(row["return"]), str(row["fell"]), str(row["steps"]),
                 _num(row["greedy_zmp_rms_x_m"]), _num(row["greedy_zmp_rms_y_m"]),
                 str(row["greedy_fell"])]
        lines.append(",".join(cells))
    return "\n".join(lines) + "\n"


def _num(value) -> str:
    from lnhd_cli.fuzzy.numbers import format_number

    return "" if value is None or (isinstance(value, float) and math.isnan(value)) else format_number(value)


def learning_curve_figure(path: Path, curves: dict[str, list[dict]], title: str) -> None:
    from lnhd_cli.robot.plots import _pyplot, save_figure

    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    for label, curve in curves.items():
        trials = [r["trial"] for r in curve]
        for ax, key in ((axes[0], "zmp_rms_x_m"), (axes[1], "zmp_rms_y_m")):
            ax.plot(trials, [1000 * (r[key] if r[key] is not None else np.nan) for r in curve],
                    marker=".", label=label)
    for ax, name in ((axes[0], "sagittal"), (axes[1], "frontal")):
        ax.set_xlabel("trial")
        ax.set_ylabel(f"{name} ZMP RMS error (mm)")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    save_figure(fig, path)
