"""PPO on the biped, from scratch or as a bounded residual on the LNHD start.

    pip install torch==2.13.0   # first, a CPU build: plain torch on Linux pulls CUDA
    pip install -e '.[baselines]'

Transfer (the default): train on one scenario, walk the held-out ones.

    python benchmarks/ppo.py [--residual [--residual-bound 5]] [--walks 480] [--eval-every 24] \
        [--seed 0] [--targets targets.json] [--json ppo.json]
    python benchmarks/ppo.py --replay ppo.json --targets targets.json

Learning measured as a robot pays for it (issue 15, item 6): trained on each held-out
task itself, several seeds, the measures of the pipeline's learning measurement.

    python benchmarks/ppo.py --measure --residual [--seeds 10] [--walks 100] [--eval-every 1] \
        [--n-steps 512] [--workers 2] --json runs/ppo/residual.json --markdown runs/ppo/residual.md \
        [--compare runs/pipeline/metrics.json[:START]]
    python benchmarks/ppo.py --table runs/ppo/residual.json [runs/ppo/scratch.json] \
        [--compare runs/pipeline/metrics.json[:START]] [--markdown table.md]

Stable-Baselines3 PPO, default ``MlpPolicy``, observations normalised by
``VecNormalize``, learns on ``BipedBalanceEnv`` (one episode is one walk) with the
fuzzy reward of rules/evaluation.yaml. The policy acts in [-1, 1].

- From scratch, a rescale maps the action to the two hip shifts within the env's
  bound (+-20 mm), because a Gaussian policy with a unit initial spread would
  otherwise sit at the bound all the time.
- ``--residual``: the env's command is the LNHD start's hip shifts (rules/start/, the
  fuzzy controller on the same observation; ``--start-rules`` for others) plus the
  action times ``--residual-bound`` mm, clipped to the walker's bounds (+-20 mm on the
  shipped biped) as the walker clips. The
  last layer of the policy's mean is zeroed, so the deterministic policy starts at a
  zero residual: walk 1 is the start itself, as ``lnhd simulate`` walks it.

Transfer: every ``--eval-every`` training walks (and once before the first) the
deterministic policy walks each ``--eval`` scenario once (seed 0, the same noise
every time), with the observation statistics frozen. The table gives the sagittal /
frontal ZMP RMS error per scenario; a fall is marked ``F``. A target (x_mm, y_mm) per
scenario, from ``--target-x-mm/--target-y-mm`` or a ``--targets`` JSON file
``{"heldout_shove": [x_mm, y_mm], ...}``, gives the first evaluated walk count at
which PPO walked that scenario without a fall within both figures, and within each
on its own (0: the untrained policy already did). ``--replay`` prints an earlier
run's figures against new targets, without training.

``--measure``: for each ``--eval`` task and each of ``--seeds`` seeds, PPO learns on
that task, every walk with the task's own sensor noise (its ``seed``, as ``lnhd train``
walks). Every walk the robot makes is counted, in order: walk 1 is the deterministic
policy (an *evaluation walk*, no exploration), then ``--eval-every`` training walks
(the stochastic policy, the walks PPO learns from) and one evaluation walk, again and
again, for ``--walks`` training walks; the last walk is an evaluation walk. The curve
is written as ``lnhd train``'s (``explored`` 1 for a training walk), and measured by the
pipeline's own functions and constants (lnhd_cli.learning.measures and .pipeline):

- walks to the target: the number of the first evaluation walk without a fall at or
  below ``TARGET_FACTOR`` (0.8) x the error-map UFRB's ZMP RMS error on that task in
  both planes (the start's rule bases without phase and integral rules, walked with the
  task's noise); over the pipeline's window (its first ``TASK_WALKS`` = 10 walks, a run
  not there counting 11) and over the whole run (a run that never gets there counting
  its walks + 1);
- cost: the mean over the first ``TASK_WALKS`` walks, training and evaluation walks
  alike, of the walk's mean ZMP RMS error over the two planes; a fall costs
  ``FALL_COST`` (100 mm);
- falls during learning, in the window and over the whole run.

By default 100 training walks, an evaluation walk after each (201 walks a run, 20 times
the pipeline's 10; walks without exploration on every second walk, as the fuzzy
learner's), and ``--n-steps`` 512, about one walk of a task (420-450 ticks), so PPO
updates about as often as the fuzzy learner (after every walk) rather than once in five
walks (SB3's 2048).

The tables give per task the mean over seeds with its 95 % bootstrap interval
(seeds resampled, 10,000 resamples, percentile). ``--compare`` reads the pipeline's
``metrics.json`` (``lnhd pipeline --out DIR``: per task and start the per-seed walks to
the target, cost and falls) and gives PPO - fuzzy RL over the window both measured, with
its interval (unpaired: PPO's seeds and the learner's are different random streams),
"no measurable difference" when the interval holds 0.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import gymnasium as gym
import numpy as np

# the pipeline's measures and constants, so that the figures compare with its learning measurement
from lnhd_cli.learning.measures import (FALL_COST, NO_DIFFERENCE, RESAMPLES, learning_cost, millimetres,
                                        verdict, walks_to_target)
from lnhd_cli.learning import measures
from lnhd_cli.experiments.pipeline import TARGET_FACTOR, TASK_WALKS, censored, error_map, task_target

WALK_SEEDS = 10  # the error map's walks a target is the mean of, as lnhd pipeline's 10 seeds

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_EVAL = [f"robots/scenarios/heldout_{name}.yaml" for name in ("stride", "load", "shove", "downhill")]


# ----------------------------------------------------------------------------- set-up
def load_scenario_file(path: Path):
    from lnhd_cli.robot.scenario import load_scenario

    return load_scenario(path.read_text(), str(path), path.parent)


def resolve(path: str) -> Path:
    """A path as given, else relative to the repository (so the defaults work from anywhere)."""
    given = Path(path)
    return given if given.exists() or given.is_absolute() else ROOT / given


def load_rules(paths: list[str]):
    from lnhd_cli.fuzzy.rulebase import load_rule_base

    return [load_rule_base(resolve(p).read_text(), str(resolve(p))) for p in paths]


def start_rule_paths(given: list[str] | None) -> list[str]:
    from lnhd_cli.knowledge.start import start_paths

    return list(given) if given else start_paths()


class WalkMetrics(gym.Wrapper):
    """A walk's metrics in the info of its last tick: the vector env resets a finished walk
    before a callback sees it, so its figures are kept here."""

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        if terminated or truncated:
            info = dict(info, walk_metrics=self.env.unwrapped.walker.metrics())
        return obs, reward, terminated, truncated, info


class UnitResidual(gym.ActionWrapper):
    """Actions in [-1, 1] as the residual env's +-bound, in float64: exactly 0 stays 0."""

    def __init__(self, env):
        super().__init__(env)
        self.bound = np.asarray(env.unwrapped.action_bound, dtype=float)  # per plane
        self.action_space = gym.spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)

    def action(self, action):
        return self.bound * np.clip(np.asarray(action, dtype=float), -1.0, 1.0)


def make_env(scenario, evaluation, start=None, bound_m=None, walk_seed=None):
    """The env PPO sees: actions in [-1, 1]; with ``start`` (rule bases) a residual of at
    most ``bound_m`` on the fuzzy controller of those rules."""
    from gymnasium.wrappers import RescaleAction

    from lnhd_cli.robot.controllers import FuzzyController
    from lnhd_cli.robot.env import BipedBalanceEnv

    if start is None:
        unit = np.ones(2, dtype=np.float32)
        return WalkMetrics(RescaleAction(BipedBalanceEnv(scenario, feedback="fuzzy", evaluation=evaluation,
                                                         walk_seed=walk_seed), -unit, unit))
    env = BipedBalanceEnv(scenario, feedback="fuzzy", evaluation=evaluation,
                          base_controller=FuzzyController(start), residual_bound=bound_m,
                          walk_seed=walk_seed)
    return WalkMetrics(UnitResidual(env))


def make_model(venv, *, seed: int, n_steps: int, residual: bool):
    """SB3 PPO with its defaults but ``n_steps``; a residual policy's mean starts at exactly 0."""
    import torch
    from stable_baselines3 import PPO

    model = PPO("MlpPolicy", venv, n_steps=n_steps, seed=seed, verbose=0, device="cpu")
    if residual:
        with torch.no_grad():
            model.policy.action_net.weight.zero_()
            model.policy.action_net.bias.zero_()
    return model


def import_baselines():
    try:
        import stable_baselines3  # noqa: F401
        import torch  # noqa: F401
    except ImportError as exc:
        sys.exit(f"error: {exc.name} is missing: pip install -e '.[baselines]' (torch's CPU build first)")


def versions() -> dict:
    return {"stable_baselines3": __import__("stable_baselines3").__version__,
            "torch": __import__("torch").__version__}


def greedy_walk(model, normalizer, env) -> dict:
    """One walk of the deterministic policy (seed 0), observations normalised without updating."""
    obs, _ = env.reset(seed=0)
    while True:
        action, _ = model.predict(normalizer.normalize_obs(obs[None, :]), deterministic=True)
        obs, _, terminated, truncated, _ = env.step(action[0])
        if terminated or truncated:
            return env.unwrapped.walker.metrics()


def mm(value) -> float | None:
    return None if value is None else round(1000.0 * value, 2)


def walk_row(metrics: dict, **more) -> dict:
    """A walk of the transfer tables: its ZMP RMS errors in mm (0.01 mm) and its fall."""
    return {**more, "zmp_rms_x_mm": mm(metrics["zmp_rms_x_m"]), "zmp_rms_y_mm": mm(metrics["zmp_rms_y_m"]),
            "fell": bool(metrics["fell"])}


def method_text(args) -> str:
    start = (f"residual of at most {args.residual_bound:g} mm on the start ({', '.join(args.start_names)})"
             if args.residual else "from scratch, actions rescaled to [-1, 1]")
    return (f"stable-baselines3 PPO, MlpPolicy, VecNormalize (obs{', reward' if args.norm_reward else ''}), "
            f"n_steps {args.n_steps}, {start}")


# ----------------------------------------------------------------------------- transfer
def read_targets(args, names: list[str]) -> dict[str, list[float | None]]:
    """Targets in mm per eval scenario name, from --targets and/or --target-x-mm/--target-y-mm."""
    targets: dict[str, list[float | None]] = {}
    if args.targets:
        data = json.loads(Path(args.targets).read_text())
        if not isinstance(data, dict):
            sys.exit(f"error: {args.targets}: targets are a mapping of scenario name -> [x_mm, y_mm]")
        for key, value in data.items():
            name = Path(key).stem
            if not (isinstance(value, list) and len(value) == 2):
                sys.exit(f"error: {args.targets}: target of {key} must be [x_mm, y_mm]")
            targets[name] = [None if v is None else float(v) for v in value]
        unknown = sorted(set(targets) - set(names))
        if unknown:
            sys.exit(f"error: {args.targets}: no --eval scenario named {', '.join(unknown)} "
                     f"(scenarios: {', '.join(names)})")
    for axis, given in ((0, args.target_x_mm), (1, args.target_y_mm)):
        if not given:
            continue
        if len(given) not in (1, len(names)):
            sys.exit(f"error: give one target per --eval scenario ({len(names)}) or one for all; "
                     f"got {len(given)}")
        for name, value in zip(names, given * len(names) if len(given) == 1 else given):
            targets.setdefault(name, [None, None])[axis] = value
    return targets


def within(cell: dict, target: list[float | None], planes=(0, 1)) -> bool:
    """Whether a greedy walk (a table cell, mm) met the target without a fall."""
    if cell["fell"] or cell["zmp_rms_x_mm"] is None:
        return False
    values = (cell["zmp_rms_x_mm"], cell["zmp_rms_y_mm"])
    return all(target[i] is None or values[i] <= target[i] for i in planes)


def first_reaching(evaluations: list[dict], names: list[str], targets: dict) -> dict:
    """Per scenario with a target: the first evaluated walk count that met it (None: never)."""
    reach = {}
    for name in names:
        if name in targets:
            reach[name] = {"target_mm": targets[name], "first_walks": {
                key: next((r["walks"] for r in evaluations
                           if within(r["scenarios"][name], targets[name], planes)), None)
                for key, planes in (("both", (0, 1)), ("sagittal", (0,)), ("frontal", (1,)))}}
    return reach


def print_reach(reach: dict, walks: int) -> None:
    print(f"\n{'scenario':18s} {'target x/y mm':>14s} {'first walks, both planes':>26s} "
          f"{'sagittal':>24s} {'frontal':>24s}")
    for name, r in reach.items():
        tx, ty = ("-" if v is None else f"{v:g}" for v in r["target_mm"])
        cells = [f"{v}" if v is not None else f"not reached within {walks}"
                 for v in (r["first_walks"][k] for k in ("both", "sagittal", "frontal"))]
        print(f"{name:18s} {tx + '/' + ty:>14s} {cells[0]:>26s} {cells[1]:>24s} {cells[2]:>24s}")


def transfer_setup(args):
    """The training env (normalised), its model, the held-out envs and their targets."""
    from stable_baselines3.common.monitor import Monitor
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    evaluation = load_rules([args.evaluation])[0]
    train_scenario = load_scenario_file(resolve(args.train))
    eval_paths = [resolve(p) for p in args.eval]
    names = [p.stem for p in eval_paths]
    if len(set(names)) != len(names):
        sys.exit("error: two --eval scenarios share a name")
    start = (lambda: load_rules(args.start_rules)) if args.residual else (lambda: None)
    bound = args.residual_bound / 1000.0
    eval_envs = {name: make_env(load_scenario_file(p), evaluation, start(), bound)
                 for name, p in zip(names, eval_paths)}
    venv = VecNormalize(DummyVecEnv([lambda: Monitor(make_env(train_scenario, evaluation, start(), bound))]),
                        norm_obs=True, norm_reward=args.norm_reward)
    model = make_model(venv, seed=args.seed, n_steps=args.n_steps, residual=args.residual)
    return train_scenario, eval_envs, read_targets(args, names), venv, model


def run_transfer(args) -> None:
    """Train on --train, walk every --eval scenario greedily every --eval-every walks."""
    import torch
    from stable_baselines3.common.callbacks import BaseCallback

    torch.set_num_threads(args.threads)
    train_scenario, eval_envs, targets, venv, model = transfer_setup(args)
    names = list(eval_envs)
    started = time.perf_counter()
    evaluations, training = [], []
    eval_seconds = [0.0]

    def evaluate(walks: int):
        t0 = time.perf_counter()
        row = {"walks": walks, "ticks": int(model.num_timesteps),
               "scenarios": {name: walk_row(greedy_walk(model, venv, env)) for name, env in eval_envs.items()}}
        eval_seconds[0] += time.perf_counter() - t0
        row["wall_s"] = round(time.perf_counter() - started, 1)
        row["train_wall_s"] = round(row["wall_s"] - eval_seconds[0], 1)
        evaluations.append(row)
        print(format_row(row, names), flush=True)

    class EveryKWalks(BaseCallback):
        def _on_step(self) -> bool:
            for done, info in zip(self.locals["dones"], self.locals["infos"]):
                if not done:
                    continue
                training.append(walk_row(info["walk_metrics"], walk=len(training) + 1,
                                         ticks=int(self.num_timesteps),
                                         **{"return": float(info["episode"]["r"]) if "episode" in info else None}))
                if len(training) % args.eval_every == 0 or len(training) == args.walks:
                    evaluate(len(training))
                if len(training) >= args.walks:
                    return False
            return True

    print(f"PPO ({method_text(args)}, seed {args.seed}) on {args.train}, fuzzy reward; "
          f"greedy walks on: {', '.join(names)}", flush=True)
    print(header(names), flush=True)
    evaluate(0)
    model.learn(total_timesteps=tick_budget(train_scenario, args.walks), callback=EveryKWalks())
    total = time.perf_counter() - started
    reach = first_reaching(evaluations, names, targets)
    print(f"\n{len(training)} training walks, {model.num_timesteps} ticks, wall {total:.0f} s "
          f"(training {total - eval_seconds[0]:.0f} s, evaluation walks {eval_seconds[0]:.0f} s)")
    if reach:
        print_reach(reach, len(training))
    if args.json:
        from lnhd_cli.artifacts import write_json

        write_json(args.json, {
            "method": method_text(args), "versions": versions(), "seed": args.seed, "n_steps": args.n_steps,
            "training_scenario": args.train, "eval_scenarios": dict(zip(names, args.eval)),
            "walks": len(training), "ticks": int(model.num_timesteps), "wall_s": round(total, 1),
            "train_wall_s": round(total - eval_seconds[0], 1), "evaluations": evaluations,
            "training_walks": training, "targets": reach})


def tick_budget(scenario, walks: int) -> int:
    """A generous tick budget: the callbacks stop learning at the walk count."""
    return walks * int(np.ceil(scenario.duration * scenario.control_rate) + 10)


def replay(args) -> None:
    data = json.loads(Path(args.replay).read_text())
    names = list(data["eval_scenarios"])
    print(f"{data['method']}, seed {data['seed']}, {data['walks']} walks on {data['training_scenario']}, "
          f"wall {data['wall_s']:.0f} s (training {data['train_wall_s']:.0f} s)")
    print(header(names))
    for row in data["evaluations"]:
        print(format_row(row, names))
    reach = first_reaching(data["evaluations"], names, read_targets(args, names))
    if reach:
        print_reach(reach, data["walks"])


def header(names: list[str]) -> str:
    return f"{'walks':>5s} {'wall s':>7s} " + " ".join(f"{n[:18] + ' x/y mm':>25s}" for n in names)


def format_row(row: dict, names: list[str]) -> str:
    cells = []
    for name in names:
        c = row["scenarios"][name]
        text = "-" if c["zmp_rms_x_mm"] is None else f"{c['zmp_rms_x_mm']:.1f}/{c['zmp_rms_y_mm']:.1f}"
        cells.append(f"{text + (' F' if c['fell'] else ''):>25s}")
    return f"{row['walks']:5d} {row['wall_s']:7.1f} " + " ".join(cells)


# ----------------------------------------------------------------------------- measure: one run
def curve_row(metrics: dict, trial: int, explored: bool, ticks: int) -> dict:
    """A walk as a row of a learning curve, as ``lnhd train`` writes it (metres)."""
    return {"trial": trial, "explored": int(explored), "zmp_rms_x_m": metrics["zmp_rms_x_m"],
            "zmp_rms_y_m": metrics["zmp_rms_y_m"], "fell": int(bool(metrics["fell"])), "ticks": ticks}


def learn_on_task(job: dict) -> dict:
    """One seed's PPO on one task (plain data in and out, for a process pool): its curve, every
    walk the robot makes in order, ``explored`` 1 for a training walk (the stochastic policy),
    0 for an evaluation walk (the deterministic one)."""
    import torch
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.monitor import Monitor
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    torch.set_num_threads(job["threads"])
    scenario = load_scenario_file(Path(job["task"]))
    evaluation = load_rules([job["evaluation"]])[0]
    start = (lambda: load_rules(job["start_rules"])) if job["residual"] else (lambda: None)
    bound = job["residual_bound_mm"] / 1000.0
    eval_env = make_env(scenario, evaluation, start(), bound, walk_seed=scenario.seed)
    venv = VecNormalize(DummyVecEnv([lambda: Monitor(make_env(scenario, evaluation, start(), bound,
                                                              walk_seed=scenario.seed))]),
                        norm_obs=True, norm_reward=job["norm_reward"])
    model = make_model(venv, seed=job["seed"], n_steps=job["n_steps"], residual=job["residual"])
    curve: list[dict] = []
    started = time.perf_counter()

    def evaluate():
        curve.append(curve_row(greedy_walk(model, venv, eval_env), len(curve) + 1, False,
                               int(model.num_timesteps)))

    class Alternate(BaseCallback):
        trained = 0

        def _on_step(self) -> bool:
            for done, info in zip(self.locals["dones"], self.locals["infos"]):
                if not done:
                    continue
                self.trained += 1
                curve.append(curve_row(info["walk_metrics"], len(curve) + 1, True, int(self.num_timesteps)))
                if self.trained % job["eval_every"] == 0 or self.trained == job["walks"]:
                    evaluate()
                if self.trained >= job["walks"]:
                    return False
            return True

    evaluate()
    model.learn(total_timesteps=tick_budget(scenario, job["walks"]), callback=Alternate())
    eval_env.close()
    venv.close()
    return {"task": Path(job["task"]).stem, "seed": job["seed"], "curve": curve,
            "wall_s": round(time.perf_counter() - started, 1)}


def error_map_reference(job: dict) -> dict:
    """The error-map UFRB on the task as the pipeline walks it (its walk seeds: the task's
    noise seed plus k, the perturbed start k, for k below WALK_SEEDS) and the target: the
    mean of those walks' errors times TARGET_FACTOR (``task_target``)."""
    from lnhd_cli.experiments.pipeline import walk_seeds

    walked = walk_seeds(error_map(load_rules(job["start_rules"])),
                        {"task": load_scenario_file(Path(job["task"]))}, WALK_SEEDS)["task"]
    metrics = {k: float(np.mean([w[k] for w in walked])) for k in ("zmp_rms_x_m", "zmp_rms_y_m")}
    return dict(metrics, fell=any(w["fell"] for w in walked), walk_seeds=WALK_SEEDS,
                target_m=list(task_target(walked)))


# ----------------------------------------------------------------------------- measures
def run_measures(curve: list[dict], target) -> dict:
    """The measures of one run from its curve (lnhd_cli.learning.measures'), over the whole
    run and over the pipeline's window of its first TASK_WALKS walks."""
    window = curve[:TASK_WALKS]
    kept = [r for r in curve if not r["explored"]]
    return {"walks_to_target": walks_to_target(curve, target),
            "window_walks_to_target": walks_to_target(window, target),
            "cost_m": learning_cost(curve, TASK_WALKS), "falls": int(sum(r["fell"] for r in curve)),
            "window_falls": int(sum(r["fell"] for r in window)), "total_walks": len(curve),
            "first_m": [curve[0]["zmp_rms_x_m"], curve[0]["zmp_rms_y_m"]],
            "last_m": [kept[-1]["zmp_rms_x_m"], kept[-1]["zmp_rms_y_m"]]}


def pipeline_measures(measures: dict, walks: int) -> list[dict]:
    """A start's per-seed figures in the pipeline's metrics.json in run_measures' form."""
    return [{"walks_to_target": w, "window_walks_to_target": w if w is None or w <= TASK_WALKS else None,
             "cost_m": c, "falls": f, "window_falls": f, "total_walks": walks, "first_m": first,
             "last_m": None}
            for w, c, f, first in zip(measures["walks"], measures["cost"], measures["falls"],
                                      measures["first"])]


def bootstrap_mean(values, rng) -> list[float]:
    """[mean, low, high]: the mean over seeds and its 95 % percentile bootstrap interval."""
    values = np.asarray(values, dtype=float)
    means = values[rng.integers(0, len(values), size=(RESAMPLES, len(values)))].mean(axis=1)
    return [float(values.mean()), *(float(v) for v in np.percentile(means, [2.5, 97.5]))]


def bootstrap_unpaired(a, b, rng) -> list[float]:
    """[mean(a) - mean(b), low, high], each group's seeds resampled on their own: PPO's seed k
    and the fuzzy learner's seed k are different random streams, so nothing pairs them
    (lnhd_cli.learning.measures.bootstrap_difference pairs starts of one learner by seed)."""
    return list(measures.bootstrap_unpaired(a, b, rng))


def said(interval: list[float]) -> str:
    word = verdict(interval[1], interval[2])
    return word if word == NO_DIFFERENCE else f"PPO {word}"


def compared_figures(per_seed: list[dict]) -> dict[str, np.ndarray]:
    """The figures a comparison takes, per seed: walks to the target within the window (a run
    not there counted TASK_WALKS + 1), the cost (mm), the falls in the window."""
    return {"window_walks_to_target": censored([m["window_walks_to_target"] for m in per_seed], TASK_WALKS),
            "cost_mm": np.array([millimetres(m["cost_m"]) for m in per_seed]),
            "window_falls": np.array([m["window_falls"] for m in per_seed], dtype=float)}


COMPARED = ("window_walks_to_target", "cost_mm", "window_falls")


def summarise(per_seed: list[dict], rng) -> dict:
    """Means over seeds with their intervals; reached and falls counted; the per-seed figures."""
    figures = compared_figures(per_seed)
    own = np.array([m["total_walks"] + 1 if m["walks_to_target"] is None else m["walks_to_target"]
                    for m in per_seed], dtype=float)
    out = {key: bootstrap_mean(values, rng) for key, values in figures.items()}
    out["walks_to_target"] = bootstrap_mean(own, rng)
    out["reached"] = int(sum(m["walks_to_target"] is not None for m in per_seed))
    out["window_reached"] = int(sum(m["window_walks_to_target"] is not None for m in per_seed))
    out.update(seeds=len(per_seed), walks_per_run=per_seed[0]["total_walks"],
               falls_total=int(sum(m["falls"] for m in per_seed)),
               window_falls_total=int(sum(m["window_falls"] for m in per_seed)),
               per_seed={key: values.tolist() for key, values in figures.items()})
    for key in ("first_m", "last_m"):
        rows = [m[key] for m in per_seed if m[key] is not None]
        out[key.replace("_m", "_mm")] = (np.array([[np.nan if v is None else millimetres(v) for v in r]
                                                   for r in rows]).mean(axis=0).round(2).tolist()
                                         if rows else None)
    return out


# ----------------------------------------------------------------------------- measure: runs
ACCOUNTING = ("every walk the robot makes is counted, in order: walk 1 is the deterministic policy "
              "(an evaluation walk, no exploration), then {every} training walk(s) of the stochastic "
              "policy and one evaluation walk, repeated for {walks} training walks ({total} walks in "
              "all); walks to the target count up to the first evaluation walk at the target, training "
              "walks included; the cost covers the first {cost} walks of either kind; falls count over "
              "all walks")


def measure_jobs(args) -> list[dict]:
    settings = {"walks": args.walks, "eval_every": args.eval_every, "residual": args.residual,
                "residual_bound_mm": args.residual_bound, "start_rules": args.start_rules,
                "evaluation": str(resolve(args.evaluation)), "n_steps": args.n_steps,
                "norm_reward": args.norm_reward, "threads": args.threads}
    return [dict(settings, task=str(resolve(task)), seed=seed)
            for task in args.eval for seed in range(args.seed, args.seed + args.seeds)]


def label_of(data: dict) -> str:
    s = data["settings"]
    return f"PPO residual (+-{s['residual_bound_mm']:g} mm) on the start" if s["residual"] else "PPO from scratch"


def run_measure(args) -> None:
    """--measure: PPO trained on each task itself, --seeds seeds; JSON and Markdown tables."""
    from lnhd_cli.artifacts import write_json

    jobs = measure_jobs(args)
    tasks = list(dict.fromkeys(j["task"] for j in jobs))
    total = 1 + args.walks + -(-args.walks // args.eval_every)
    data = {"method": method_text(args), "versions": versions(), "settings": {
                k: v for k, v in jobs[0].items() if k not in ("task", "seed")},
            "seeds": list(range(args.seed, args.seed + args.seeds)),
            "accounting": ACCOUNTING.format(every=args.eval_every, walks=args.walks, total=total,
                                            cost=TASK_WALKS),
            "measures": {"target_factor": TARGET_FACTOR, "fall_cost_m": FALL_COST,
                         "window_walks": TASK_WALKS, "resamples": RESAMPLES},
            "references": {}, "runs": []}
    if args.resume and args.json and Path(args.json).exists():
        data = resumed(data, json.loads(Path(args.json).read_text()), args.json)
    done = {(r["task"], r["seed"]) for r in data["runs"]}
    todo = [j for j in jobs if (Path(j["task"]).stem, j["seed"]) not in done]
    print(f"PPO --measure ({data['method']}): {len(tasks)} tasks x {args.seeds} seeds, {total} walks "
          f"a run; {len(todo)} runs to do, {args.workers} at a time", file=sys.stderr, flush=True)
    started = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        firsts = [next(j for j in jobs if j["task"] == t) for t in tasks]
        for task, ref in zip(tasks, pool.map(error_map_reference, firsts)):
            data["references"][Path(task).stem] = ref
        for i, run in enumerate(pool.map(learn_on_task, todo), 1):
            data["runs"].append(run)
            m = run_measures(run["curve"], data["references"][run["task"]]["target_m"])
            print(f"[{i}/{len(todo)}, {time.perf_counter() - started:.0f} s] {run['task']} seed {run['seed']}: "
                  f"walks to target {m['walks_to_target'] or 'not reached'}, cost "
                  f"{millimetres(m['cost_m']):.2f} mm, falls {m['falls']}, {run['wall_s']:.0f} s",
                  file=sys.stderr, flush=True)
            if args.json:  # after every run: a long measurement can be read, or resumed
                write_json(args.json, data)
    order = [Path(t).stem for t in tasks]
    data["runs"].sort(key=lambda r: (order.index(r["task"]), r["seed"]))
    finish([data], args, write=args.json)


def resumed(fresh: dict, saved: dict, path: str) -> dict:
    """The saved runs of an earlier --json, if it measured the same way."""
    if saved.get("settings") != fresh["settings"] or saved.get("measures") != fresh["measures"]:
        sys.exit(f"error: {path}: measured with other settings; --resume needs the same ones")
    fresh["runs"] = [r for r in saved["runs"] if r["seed"] in fresh["seeds"]]
    return fresh


# ----------------------------------------------------------------------------- tables
def read_compare(spec: str) -> dict:
    """--compare METRICS_JSON[:START]: the pipeline's per-seed figures of fuzzy RL on each
    held-out task (``tasks.TASK.measures.START``; START default lnhd, the default start)."""
    path, _, start = spec.partition(":")
    try:
        data = json.loads(Path(path).read_text())
        tasks = data["tasks"]
        walks = int(data["task_walks"])
    except (OSError, ValueError, KeyError, TypeError) as exc:
        sys.exit(f"error: {path}: not an lnhd pipeline metrics.json ({type(exc).__name__}: {exc})")
    start = start or "lnhd"
    starts = sorted({s for t in tasks.values() for s in t["measures"]})
    if start not in starts:
        sys.exit(f"error: {path}: no start named {start} (starts: {', '.join(starts)})")
    if walks != TASK_WALKS:
        print(f"warning: {path}: {walks} walks a run, this code's window is {TASK_WALKS}", file=sys.stderr)
    label = next((s["label"] for s in data.get("starts", []) if s["id"] == start), start)
    return {"label": f"fuzzy RL, {label} (lnhd pipeline)", "path": path, "start": start, "tasks": {
        name: {"target_m": t["target_m"], "per_seed": pipeline_measures(t["measures"][start], walks)}
        for name, t in tasks.items()}}


def task_table(task: str, ppo: list[dict], compare: dict | None, rng) -> tuple[dict, list[str]]:
    """One task's summaries (JSON) and Markdown lines: a row per PPO file, then fuzzy RL's."""
    ref = ppo[0]["references"][task]
    target = ref["target_m"]
    rows = {label_of(data): summarise([run_measures(r["curve"], target) for r in data["runs"]
                                       if r["task"] == task], rng) for data in ppo}
    theirs = compare["tasks"].get(task) if compare else None
    if theirs:
        if not np.allclose(theirs["target_m"], target, rtol=0, atol=1e-9):
            print(f"warning: {task}: the pipeline's target {fmt_pair(theirs['target_m'])} mm is not "
                  f"this code's {fmt_pair(target)} mm", file=sys.stderr)
        fuzzy = summarise(theirs["per_seed"], rng)
        for row in rows.values():
            row["vs_fuzzy"] = {k: bootstrap_unpaired(row["per_seed"][k], fuzzy["per_seed"][k], rng)
                               for k in COMPARED}
        rows[compare["label"]] = fuzzy
    lines = [f"### {task}: error-map UFRB {fmt_pair([ref['zmp_rms_x_m'], ref['zmp_rms_y_m']])} mm, "
             f"target {fmt_pair(target)} mm", "",
             f"| start | walks a run | first walk (mm) | walks to target, first {TASK_WALKS} walks | cost, "
             f"first {TASK_WALKS} walks (mm) | falls, first {TASK_WALKS} walks | walks to target, whole run "
             "| falls, whole run | last walk without exploration (mm)"
             + (f" | walks to target, PPO - fuzzy RL | cost, PPO - fuzzy RL (mm) | falls, PPO - fuzzy RL |"
                if theirs else " |"),
             "| --- " * (9 + (3 if theirs else 0)) + "|"]
    for label, row in rows.items():
        cells = [label, str(row["walks_per_run"]), fmt_pair(row["first_mm"], mm=False),
                 f"{interval(row['window_walks_to_target'])} ({row['window_reached']}/{row['seeds']})",
                 interval(row["cost_mm"], 2), str(row["window_falls_total"]),
                 f"{interval(row['walks_to_target'])} ({row['reached']}/{row['seeds']})",
                 str(row["falls_total"]), fmt_pair(row["last_mm"], mm=False)]
        if theirs:
            cells += ([f"{interval(row['vs_fuzzy'][k], 2 if k == 'cost_mm' else 1, sign=True)}; "
                       f"{said(row['vs_fuzzy'][k])}" for k in COMPARED] if "vs_fuzzy" in row else ["-"] * 3)
        lines.append("| " + " | ".join(cells) + " |")
    return rows, lines


def interval(values: list[float], digits: int = 1, sign: bool = False) -> str:
    f = f"{{:{'+' if sign else ''}.{digits}f}}"
    return f"{f.format(values[0])} [{f.format(values[1])}, {f.format(values[2])}]"


def fmt_pair(values, mm: bool = True) -> str:
    """Two figures, in mm (given in m unless ``mm`` is False)."""
    if values is None or values[0] is None:
        return "-"
    x, y = (millimetres(v) for v in values) if mm else values
    return f"{x:.1f} / {y:.1f}"


def finish(ppo: list[dict], args, write: str | None) -> None:
    """The tables of one or more --measure results (and --compare): stdout, --markdown, JSON."""
    from lnhd_cli.artifacts import atomic_write, write_json

    rng = np.random.default_rng(0)  # the bootstrap's resamples: the same tables every time
    compare = read_compare(args.compare) if args.compare else None
    tasks = list(ppo[0]["references"])
    lines = [f"PPO trained on each task itself, {len(ppo[0]['seeds'])} seeds; mean over seeds [95 % "
             f"bootstrap interval, {RESAMPLES} resamples] (in brackets after a count: seeds that reached "
             f"the target). Target: {TARGET_FACTOR:g} x the error-map UFRB's ZMP RMS error in both planes, "
             f"on a walk without exploration; a run that does not reach it counts its walks + 1 (first "
             f"{TASK_WALKS} walks: {TASK_WALKS + 1}). Cost: the mean over the first {TASK_WALKS} walks of "
             f"each walk's mean ZMP RMS error over the two planes, a fall counting "
             f"{millimetres(FALL_COST):g} mm.", ""]
    for data in ppo:
        lines += [f"- {label_of(data)}: {data['method']}; {data['accounting']}.", ""]
    if compare:
        lines += [f"- {compare['label']}: {compare['path']}, start {compare['start']}; its differences "
                  "(PPO - fuzzy RL) over the first walks both made, with a 95 % bootstrap interval, "
                  "each side's seeds resampled on their own.", ""]
    tables = {}
    for task in tasks:
        tables[task], task_lines = task_table(task, ppo, compare, rng)
        lines += task_lines + [""]
    text = "\n".join(lines).rstrip("\n") + "\n"
    print(text, end="")
    if args.markdown:
        atomic_write(args.markdown, text)
    if write:
        for data in ppo:
            data["summary"] = {task: tables[task][label_of(data)] for task in tasks}
            data["compared_with"] = compare and {k: compare[k] for k in ("label", "path", "start")}
        write_json(write, ppo[0] if len(ppo) == 1 else {"tables": tables})


def run_table(args) -> None:
    ppo = [json.loads(Path(p).read_text()) for p in args.table]
    finish(ppo, args, write=args.json)


# ----------------------------------------------------------------------------- command line
def parse(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--walks", type=int, help="training walks (default 480; --measure: 100)")
    parser.add_argument("--eval-every", type=int, help="training walks between evaluation walks "
                        "(default 24; --measure: 1)")
    parser.add_argument("--seed", type=int, default=0, help="the (first) seed")
    parser.add_argument("--train", default="robots/scenarios/payload.yaml", help="training scenario")
    parser.add_argument("--eval", nargs="+", default=DEFAULT_EVAL, help="held-out scenarios (--measure: the tasks)")
    parser.add_argument("--evaluation", default="rules/evaluation.yaml", help="reward rule base")
    parser.add_argument("--residual", action="store_true", help="learn a residual on the start's hip shifts")
    parser.add_argument("--residual-bound", type=float, default=5.0, metavar="MM",
                        help="the residual's bound per plane, mm (default 5)")
    parser.add_argument("--start-rules", nargs="+", help="the start's rule bases (default: rules/start/)")
    parser.add_argument("--target-x-mm", type=float, action="append",
                        help="sagittal target, one per --eval scenario in order (or one for all)")
    parser.add_argument("--target-y-mm", type=float, action="append",
                        help="frontal target, one per --eval scenario in order (or one for all)")
    parser.add_argument("--targets", help="JSON file: scenario name -> [x_mm, y_mm] (null: any)")
    parser.add_argument("--n-steps", type=int, help="PPO ticks per update (default 2048; --measure: 512)")
    parser.add_argument("--norm-reward", action="store_true",
                        help="also normalise rewards in VecNormalize (default: observations only)")
    parser.add_argument("--threads", type=int, default=1, help="torch threads")
    parser.add_argument("--json", help="write every figure to this file")
    parser.add_argument("--replay", metavar="PPO_JSON",
                        help="no training: print the table of an earlier --json run against the targets given")
    parser.add_argument("--measure", action="store_true", help="train on each --eval task itself "
                        "(issue 15 item 6's measures), --seeds seeds")
    parser.add_argument("--seeds", type=int, default=10, help="--measure: seeds per task")
    parser.add_argument("--workers", type=int, default=1, help="--measure: runs at a time")
    parser.add_argument("--resume", action="store_true", help="--measure: keep the runs --json holds")
    parser.add_argument("--table", nargs="+", metavar="MEASURE_JSON",
                        help="no training: the tables of earlier --measure --json files")
    parser.add_argument("--compare", metavar="FILE[:START]", help="the pipeline's metrics.json (fuzzy RL per seed); START: its start id (default lnhd)")
    parser.add_argument("--markdown", help="write the --measure tables to this file")
    args = parser.parse_args(argv)
    for name, transfer, measure in (("walks", 480, 100), ("eval_every", 24, 1), ("n_steps", 2048, 512)):
        if getattr(args, name) is None:
            setattr(args, name, measure if args.measure else transfer)
    if min(args.walks, args.eval_every, args.seeds, args.workers, args.n_steps, args.threads) < 1:
        sys.exit("error: --walks, --eval-every, --seeds, --workers, --n-steps and --threads must be at least 1")
    if not 0 < args.residual_bound <= 20:
        sys.exit("error: --residual-bound must lie in (0, 20] mm")
    args.start_rules = [str(resolve(p)) for p in start_rule_paths(args.start_rules)]
    args.start_names = [Path(p).stem for p in args.start_rules]
    return args


def check_outputs(args) -> None:
    """Refuse, before any work, outputs whose folder does not exist and a --compare that does not read."""
    for option, path in (("--json", args.json), ("--markdown", args.markdown)):
        if path and not Path(path).resolve().parent.is_dir():
            sys.exit(f"error: {option} {path}: no such folder")
    if args.compare:
        read_compare(args.compare)


def main(argv=None):
    args = parse(argv)
    check_outputs(args)
    if args.replay:
        replay(args)
    elif args.table:
        run_table(args)
    else:
        import_baselines()
        run_measure(args) if args.measure else run_transfer(args)


if __name__ == "__main__":
    main()
