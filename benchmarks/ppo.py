"""PPO from scratch on the biped: walks to a ZMP error on held-out scenarios.

    pip install torch==2.13.0   # first, a CPU build: plain torch on Linux pulls CUDA
    pip install -e '.[baselines]'
    python benchmarks/ppo.py [--walks 480] [--eval-every 24] [--seed 0] \
        [--targets targets.json] [--json ppo.json]
    python benchmarks/ppo.py --replay ppo.json --targets targets.json

Stable-Baselines3 PPO, default ``MlpPolicy``, observations normalised by
``VecNormalize``, learns on ``BipedBalanceEnv`` (one episode is one walk of the
training scenario, by default robots/scenarios/payload.yaml) with the fuzzy
reward of rules/evaluation.yaml. The policy acts in [-1, 1]; a rescale maps that
to the two hip shifts within the env's bound, because a Gaussian policy with a
unit initial spread would otherwise sit at the bound all the time.

Every ``--eval-every`` training walks (and once before the first) the
deterministic policy walks each ``--eval`` scenario once (seed 0, the same
noise every time), with the observation statistics frozen. The table gives
the sagittal / frontal ZMP RMS error per scenario; a fall is marked ``F``.
A target (x_mm, y_mm) per scenario, from ``--target-x-mm/--target-y-mm`` or a
``--targets`` JSON file ``{"heldout_shove": [x_mm, y_mm], ...}``, gives the first
evaluated walk count at which PPO walked that scenario without a fall within
both figures, and within each on its own (0: the untrained policy already did).
``--replay`` prints an earlier run's figures against new targets, without
training. One run takes about 15-25 min on 2 shared cores (torch on one thread).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_EVAL = [f"robots/scenarios/heldout_{name}.yaml" for name in ("stride", "load", "shove", "downhill")]


def load_scenario_file(path: Path):
    from lnhd_cli.robot.scenario import load_scenario

    return load_scenario(path.read_text(), str(path), path.parent)


def resolve(path: str) -> Path:
    """A path as given, else relative to the repository (so the defaults work from anywhere)."""
    given = Path(path)
    return given if given.exists() or given.is_absolute() else ROOT / given


def make_env(scenario, evaluation):
    """The env PPO sees: actions in [-1, 1], walk metrics in the info of a walk's last tick."""
    import gymnasium as gym
    from gymnasium.wrappers import RescaleAction

    from lnhd_cli.robot.env import BipedBalanceEnv

    class WalkMetrics(gym.Wrapper):
        # the vector env resets a finished walk before a callback sees it, so keep its figures here
        def step(self, action):
            obs, reward, terminated, truncated, info = self.env.step(action)
            if terminated or truncated:
                info = dict(info, walk_metrics=self.env.unwrapped.walker.metrics())
            return obs, reward, terminated, truncated, info

    unit = np.ones(2, dtype=np.float32)
    return WalkMetrics(RescaleAction(BipedBalanceEnv(scenario, feedback="fuzzy", evaluation=evaluation),
                                     -unit, unit))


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


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--walks", type=int, default=480, help="training walks")
    parser.add_argument("--eval-every", type=int, default=24, help="training walks between evaluations")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--train", default="robots/scenarios/payload.yaml", help="training scenario")
    parser.add_argument("--eval", nargs="+", default=DEFAULT_EVAL, help="held-out scenarios")
    parser.add_argument("--evaluation", default="rules/evaluation.yaml", help="reward rule base")
    parser.add_argument("--target-x-mm", type=float, action="append",
                        help="sagittal target, one per --eval scenario in order (or one for all)")
    parser.add_argument("--target-y-mm", type=float, action="append",
                        help="frontal target, one per --eval scenario in order (or one for all)")
    parser.add_argument("--targets", help="JSON file: scenario name -> [x_mm, y_mm] (null: any)")
    parser.add_argument("--n-steps", type=int, default=2048, help="PPO ticks per update")
    parser.add_argument("--norm-reward", action="store_true",
                        help="also normalise rewards in VecNormalize (default: observations only)")
    parser.add_argument("--threads", type=int, default=1, help="torch threads")
    parser.add_argument("--json", help="write every figure to this file")
    parser.add_argument("--replay", metavar="PPO_JSON",
                        help="no training: print the table of an earlier --json run against the targets given")
    args = parser.parse_args()
    if args.walks < 1 or args.eval_every < 1:
        sys.exit("error: --walks and --eval-every must be at least 1")
    if args.replay:
        replay(args)
        return

    try:
        import torch
        from stable_baselines3 import PPO
        from stable_baselines3.common.callbacks import BaseCallback
        from stable_baselines3.common.monitor import Monitor
        from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize
    except ImportError as exc:
        sys.exit(f"error: {exc.name} is missing: pip install -e '.[baselines]' (torch's CPU build first)")

    from lnhd_cli.fuzzy.rulebase import load_rule_base

    torch.set_num_threads(args.threads)
    evaluation_path = resolve(args.evaluation)
    evaluation = load_rule_base(evaluation_path.read_text(), str(evaluation_path))
    train_path = resolve(args.train)
    train_scenario = load_scenario_file(train_path)
    eval_paths = [resolve(p) for p in args.eval]
    names = [p.stem for p in eval_paths]
    if len(set(names)) != len(names):
        sys.exit("error: two --eval scenarios share a name")
    eval_envs = {name: make_env(load_scenario_file(p), evaluation) for name, p in zip(names, eval_paths)}
    targets = read_targets(args, names)

    venv = VecNormalize(DummyVecEnv([lambda: Monitor(make_env(train_scenario, evaluation))]),
                        norm_obs=True, norm_reward=args.norm_reward)
    model = PPO("MlpPolicy", venv, n_steps=args.n_steps, seed=args.seed, verbose=0, device="cpu")

    started = time.perf_counter()
    evaluations, training = [], []
    eval_seconds = [0.0]

    def evaluate(walks: int):
        t0 = time.perf_counter()
        row = {"walks": walks, "ticks": int(model.num_timesteps), "scenarios": {}}
        for name, env in eval_envs.items():
            m = greedy_walk(model, venv, env)
            row["scenarios"][name] = {"zmp_rms_x_mm": mm(m["zmp_rms_x_m"]),
                                      "zmp_rms_y_mm": mm(m["zmp_rms_y_m"]), "fell": bool(m["fell"])}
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
                m = info["walk_metrics"]
                training.append({"walk": len(training) + 1, "return": float(info["episode"]["r"])
                                 if "episode" in info else None, "ticks": int(self.num_timesteps),
                                 "zmp_rms_x_mm": mm(m["zmp_rms_x_m"]), "zmp_rms_y_mm": mm(m["zmp_rms_y_m"]),
                                 "fell": bool(m["fell"])})
                if len(training) % args.eval_every == 0 or len(training) == args.walks:
                    evaluate(len(training))
                if len(training) >= args.walks:
                    return False
            return True

    print(f"PPO (SB3 MlpPolicy, VecNormalize obs{' + reward' if args.norm_reward else ''}, "
          f"n_steps {args.n_steps}, seed {args.seed}) on {args.train}, fuzzy reward; "
          f"greedy walks on: {', '.join(names)}", flush=True)
    print(header(names), flush=True)
    evaluate(0)
    # a generous tick budget: the callback stops learning at the walk count
    budget = args.walks * int(np.ceil(train_scenario.duration * train_scenario.control_rate) + 10)
    model.learn(total_timesteps=budget, callback=EveryKWalks())
    total = time.perf_counter() - started

    reach = first_reaching(evaluations, names, targets)
    print(f"\n{len(training)} training walks, {model.num_timesteps} ticks, wall {total:.0f} s "
          f"(training {total - eval_seconds[0]:.0f} s, evaluation walks {eval_seconds[0]:.0f} s)")
    if reach:
        print_reach(reach, len(training))

    if args.json:
        from lnhd_cli.artifacts import write_json

        write_json(args.json, {
            "method": "stable-baselines3 PPO, MlpPolicy, VecNormalize (obs"
                      + (", reward" if args.norm_reward else "") + "), actions rescaled to [-1, 1]",
            "versions": {"stable_baselines3": __import__("stable_baselines3").__version__,
                         "torch": torch.__version__},
            "seed": args.seed, "n_steps": args.n_steps, "training_scenario": args.train,
            "eval_scenarios": dict(zip(names, args.eval)), "walks": len(training),
            "ticks": int(model.num_timesteps), "wall_s": round(total, 1),
            "train_wall_s": round(total - eval_seconds[0], 1), "evaluations": evaluations,
            "training_walks": training, "targets": reach})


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


if __name__ == "__main__":
    main()
