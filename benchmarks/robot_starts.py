"""Which shipped start learns further on robots lnhd has not seen (docs/biped.md, "A start
for another robot"):

    python benchmarks/robot_starts.py --seeds 10 --out runs/robot_starts

For each test robot (tests/robots/, made by robots/make_test_robots.py) and each start, the
start scaled to the robot's sole as `lnhd simulate` and `lnhd train` scale it, then
`lnhd train --scenario tests/robots/NAME_payload.yaml --trials 25 --seed S` from it. The
starts: `experience`, the default start of the shipped biped (rules/start/, its phase and
integral rules from lnhd's experience on that biped), and `without` (every part the expert's
rules fused with the demonstrator's data, rules/start_without_experience/, what any other
robot walks). Per robot: the first walk and the kept rules' walk (ZMP RMS error in mm,
sagittal / frontal, means over seeds), the change, and the difference without - experience
of the kept walk per plane with its 95 % bootstrap interval (seeds paired, 10,000
resamples, percentile: lnhd_cli.learning.measures, as the pipeline); "no measurable
difference" when it holds 0.
"""

from __future__ import annotations

import argparse
import csv
import json
import subprocess
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
ROBOTS = ("kid", "offset", "order", "pry", "meshfoot", "reach")
STARTS = {"experience": "rules/start", "without": "rules/start_without_experience"}


def prepare(out: Path, start: str, robot: str) -> Path:
    """The start's rule bases scaled to the robot, as files for lnhd train --rules."""
    sys.path.insert(0, str(ROOT))
    from lnhd_cli.artifacts import atomic_write
    from lnhd_cli.fuzzy.rulebase import load_rule_base
    from lnhd_cli.knowledge.start import EXPERT_SOURCES, scaled_for_robot
    from lnhd_cli.robot.scenario import load_scenario

    scenario = ROOT / f"tests/robots/{robot}_payload.yaml"
    scene = load_scenario(scenario.read_text(), str(scenario), scenario.parent)
    files = [ROOT / STARTS[start] / f"{name}.yaml" for name in EXPERT_SOURCES]
    bases = [load_rule_base(f.read_text(), str(f)) for f in files]
    folder = out / start / robot
    for name, base in zip(EXPERT_SOURCES, scaled_for_robot(bases, scene.biped)):
        atomic_write(folder / f"{name}.yaml", base.to_yaml())
    return folder


def train(job: tuple[str, str, int, int, str]) -> dict:
    start, robot, seed, trials, out = job
    folder = Path(out) / start / robot
    rules = [arg for f in sorted(folder.glob("*.yaml")) for arg in ("--rules", str(f))]
    run = folder / f"train_{seed}"
    subprocess.run(["lnhd", "--quiet", "train", *rules, "--scenario",
                    str(ROOT / f"tests/robots/{robot}_payload.yaml"), "--trials", str(trials),
                    "--seed", str(seed), "--out", str(run)], check=True, capture_output=True)
    curve = list(csv.DictReader(open(run / "learning_curve.csv")))
    kept = json.loads((run / "metrics.json").read_text())["kept_trial"]

    def mm(row):
        return [1000 * float(row["zmp_rms_x_m"]), 1000 * float(row["zmp_rms_y_m"])]
    return {"start": start, "robot": robot, "seed": seed, "first_mm": mm(curve[0]),
            "kept_mm": mm(curve[kept - 1]), "falls": sum(int(r["fell"]) for r in curve)}


def interval(without: np.ndarray, experience: np.ndarray, rng) -> str:
    """without - experience, paired by seed, with the pipeline's bootstrap and verdict."""
    sys.path.insert(0, str(ROOT))
    from lnhd_cli.learning.measures import bootstrap_difference, verdict

    d, lo, hi = bootstrap_difference(without, experience, rng)
    return f"{d:+.1f} [{lo:+.1f}, {hi:+.1f}] ({verdict(lo, hi)})"


def table(runs: list[dict], robots) -> str:
    rng = np.random.default_rng(0)
    lines = ["| robot | first walk: experience / without | kept: experience / without | "
             "change: experience / without | kept, without - experience: sagittal | frontal | falls |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for robot in robots:
        per = {s: sorted((r for r in runs if r["robot"] == robot and r["start"] == s),
                         key=lambda r: r["seed"]) for s in STARTS}
        first = {s: np.array([r["first_mm"] for r in per[s]]) for s in STARTS}
        kept = {s: np.array([r["kept_mm"] for r in per[s]]) for s in STARTS}
        change = {s: 100 * (kept[s] / first[s] - 1).mean(axis=0) for s in STARTS}

        def pair(a):
            return f"{a[0]:.1f} / {a[1]:.1f}"
        cells = [f"{pair(first['experience'].mean(0))}; {pair(first['without'].mean(0))}",
                 f"{pair(kept['experience'].mean(0))}; {pair(kept['without'].mean(0))}",
                 f"{change['experience'][0]:+.0f} % / {change['experience'][1]:+.0f} %; "
                 f"{change['without'][0]:+.0f} % / {change['without'][1]:+.0f} %"]
        cells += [interval(kept["without"][:, k], kept["experience"][:, k], rng) for k in (0, 1)]
        falls = sum(r["falls"] for s in STARTS for r in per[s])
        lines.append(f"| {robot} | " + " | ".join(cells) + f" | {falls} |")
    return "\n".join(lines)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--robot", action="append", choices=ROBOTS)
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--trials", type=int, default=25)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", default="runs/robot_starts")
    parser.add_argument("--again", action="store_true",
                        help="no training: the table of the runs OUT/runs.json holds")
    parser.add_argument("--results", metavar="FILE", help="also write the table as a results "
                        "file (docs/cli.md, \"Results files\")")
    args = parser.parse_args(argv)
    robots = args.robot or list(ROBOTS)
    out = Path(args.out)
    if args.again:
        runs = json.loads((out / "runs.json").read_text())
    else:
        for start in STARTS:
            for robot in robots:
                prepare(out, start, robot)
        jobs = [(s, r, seed, args.trials, str(out)) for seed in range(args.seeds)
                for r in robots for s in STARTS]
        with ProcessPoolExecutor(args.workers) as pool:
            runs = list(pool.map(train, jobs))
        (out / "runs.json").write_text(json.dumps(runs, indent=1))
    text = table(runs, robots)
    print(text)
    if args.results:
        write_start_results(args, robots, text)


def write_start_results(args, robots: list[str], text: str) -> None:
    sys.path.insert(0, str(ROOT))
    from lnhd_cli.experiments.results import PROBES, Block, write_results

    command = " ".join(["python benchmarks/robot_starts.py", *(f"--robot {r}" for r in args.robot or []),
                        f"--seeds {args.seeds}", *([f"--trials {args.trials}"] if args.trials != 25 else []),
                        f"--out {args.out}", f"--results {args.results}"])
    robot_files = [str(p.relative_to(ROOT)) for r in robots
                   for p in sorted((ROOT / "tests/robots").glob(f"{r}*")) if p.is_file()]
    write_results(args.results, "robot_starts", command, [Block("table", text)],
                  options={"robots": robots, "seeds": args.seeds, "trials": args.trials},
                  sources=["benchmarks/robot_starts.py", *robot_files],
                  probes=(*PROBES, "robots"),  # the test robots' walks and training
                  title="Which shipped start learns further on robots lnhd has not seen",
                  intro="ZMP RMS error in mm, sagittal / frontal, means over seeds: the first "
                        "walk and the kept rules' walk of `lnhd train` on each robot's payload "
                        "scenario (25 walks), from each start scaled to the robot.")


if __name__ == "__main__":
    main()
