"""The issue-16 goals on robots lnhd has not seen: the default walk with the start made
for each robot against no control, and 25 walks of fuzzy RL on its payload scenario.

    python benchmarks/robots.py [--robot NAME ...] [--trials 25] [--seed S ...]
                                [--set KEY=VALUE ...] [--out runs/robots]

NAME is a test robot of tests/robots/ (made by robots/make_test_robots.py): its
``NAME_default.yaml`` and ``NAME_payload.yaml`` scenarios are walked with the same
commands a user types (``lnhd simulate``, ``lnhd train --seed S``), one at a time;
``biped`` is the shipped biped on robots/scenarios/default.yaml and payload.yaml. The
table gives ZMP RMS errors in mm, sagittal / frontal, the RL figures of the first seed
(default 0) with the mean reinforcement of its first and its kept walk (the fuzzy
evaluation, which the learner raises), and with several seeds each seed's change and their
mean. ``--set`` goes to
``lnhd train``. Goals: no fall in 8 steps, the start below no control in both planes; RL
at least 25 % below its start in both planes. The five robots walked by default are the
goal's; ``mini`` (the shipped biped at 0.6 of its size) was made later, to check the
learner's settings against a robot of another scale.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
ROBOTS = ("kid", "offset", "order", "meshfoot", "reach")
MORE = ("mini", "biped")


def lnhd(*args) -> None:
    subprocess.run([sys.executable, "-m", "lnhd_cli", "--quiet", *map(str, args)], check=True,
                   cwd=ROOT)


def walk(scenario: Path, controller: str, out: Path) -> dict:
    lnhd("simulate", "--controller", controller, "--scenario", scenario, "--out", out)
    return json.loads((out / "metrics.json").read_text())


def mm(metrics: dict) -> str:
    return f"{1000 * metrics['zmp_rms_x_m']:.1f} / {1000 * metrics['zmp_rms_y_m']:.1f}"


def scenario(name: str, kind: str) -> Path:
    if name == "biped":
        return ROOT / "robots/scenarios" / f"{kind}.yaml"
    return ROOT / "tests/robots" / f"{name}_{kind}.yaml"


def train(name: str, seed: int, args, out: Path) -> tuple[dict, dict, tuple[float, float]]:
    """The training scenario's ZMP RMS errors before and after ``args.trials`` walks, and
    the mean reinforcement (what the learner raises) of the first walk and the kept one."""
    folder = out / f"{name}-train" if seed == 0 else out / f"{name}-train-seed{seed}"
    lnhd("train", "--scenario", scenario(name, "payload"), "--trials", args.trials, "--seed", seed,
         *[a for pair in args.set for a in ("--set", pair)], "--out", folder)
    metrics = json.loads((folder / "metrics.json").read_text())
    with open(folder / "learning_curve.csv", newline="") as curve:
        reward = {int(row["trial"]): float(row["mean_reward"]) for row in csv.DictReader(curve)}
    trained = metrics["evaluation"]["training"]
    return trained["initial"], trained["trained"], (reward[1], reward[metrics["kept_trial"]])


def change(before: dict, after: dict) -> list[float]:
    return [100 * (after[k] / before[k] - 1) for k in ("zmp_rms_x_m", "zmp_rms_y_m")]


def percent(values) -> str:
    return " / ".join(f"{v:+.0f} %" for v in values)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", action="append", default=None, choices=ROBOTS + MORE)
    parser.add_argument("--trials", type=int, default=25)
    parser.add_argument("--seed", action="append", type=int, default=None)
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    parser.add_argument("--out", default="runs/robots")
    args = parser.parse_args()
    seeds = args.seed or [0]
    out = (ROOT / args.out).resolve()
    print(f"load average: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    more = "".join(f" seed {s} |" for s in seeds) + " mean |" if len(seeds) > 1 else ""
    print("| robot | start, default walk | no control | steps, fell | RL start (payload) | "
          f"after {args.trials} walks | change | reinforcement |{more}")
    print("| --- " * (8 + (len(seeds) + 1 if len(seeds) > 1 else 0)) + "|")
    for name in args.robot or ROBOTS:
        start = walk(scenario(name, "default"), "fuzzy", out / f"{name}-start")
        bare = walk(scenario(name, "default"), "none", out / f"{name}-none")
        runs = [train(name, seed, args, out) for seed in seeds]
        before, after, reward = runs[0]
        changes = [change(b, a) for b, a, _ in runs]
        row = (f"| {name} | {mm(start)} | {mm(bare)} | {start['steps_taken']}, "
               f"{'fell' if start['fell'] else 'no'} | {mm(before)} | {mm(after)} | "
               f"{percent(changes[0])} | {reward[0]:.2f} to {reward[1]:.2f} |")
        if len(seeds) > 1:
            row += "".join(f" {percent(c)} |" for c in changes)
            row += f" {percent(sum(c[k] for c in changes) / len(changes) for k in (0, 1))} |"
        print(row, flush=True)


if __name__ == "__main__":
    main()
