"""The issue-16 goals on robots lnhd has not seen: the default walk with the start made
for each robot against no control, and 25 walks of fuzzy RL on its payload scenario.

    python benchmarks/robots.py [--robot NAME ...] [--trials 25] [--seed S ...]
                                [--set KEY=VALUE ...] [--out runs/robots] [--results FILE]

NAME is a test robot of tests/robots/ (made by robots/make_test_robots.py): its
``NAME_default.yaml`` and ``NAME_payload.yaml`` scenarios are walked with the same
commands a user types (``lnhd simulate``, ``lnhd train --seed S``), one at a time;
``biped`` is the shipped biped on robots/scenarios/default.yaml and payload.yaml. The
table gives ZMP RMS errors in mm, sagittal / frontal, the RL figures of the first seed
(default 0) with the mean reinforcement of its first and its kept walk (the fuzzy
evaluation, which the learner raises), and with several seeds each seed's change and their
mean. ``--set`` goes to
``lnhd train``. Goals: no fall in 8 steps, the start below no control in both planes; RL
at least 25 % below its start in both planes. The robots walked by default are the goal's
five and ``pry`` (issue 22: hip joints in G1's order, a knee offset, cylinder shins);
``mini`` (the shipped biped at 0.6 of its size) was made later, to check the learner's
settings against a robot of another scale. ``--results FILE`` writes the table as a
results file (docs/cli.md, "Results files"; docs/biped.md quotes
docs/results/robots.md).
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
ROBOTS = ("kid", "offset", "order", "pry", "meshfoot", "reach")
MORE = ("mini", "biped")


def lnhd(*args) -> None:
    subprocess.run([sys.executable, "-m", "lnhd_cli", "--quiet", *map(str, args)], check=True,
                   cwd=ROOT)


def walk(scenario: Path, controller: str, out: Path, perturb: int = 0) -> dict:
    lnhd("simulate", "--controller", controller, "--scenario", scenario, "--perturb", perturb,
         "--out", out)
    return json.loads((out / "metrics.json").read_text())


def walks(scenario: Path, controller: str, out: Path, count: int) -> list[dict]:
    """``count`` walks, from the perturbed starts 0 .. count - 1 (two at a time)."""
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(max_workers=2) as pool:
        return list(pool.map(lambda k: walk(scenario, controller, out.with_name(f"{out.name}-{k}"), k),
                             range(count)))


def mm(metrics: dict) -> str:
    return f"{1000 * metrics['zmp_rms_x_m']:.1f} / {1000 * metrics['zmp_rms_y_m']:.1f}"


def mean_mm(walked: list[dict]) -> str:
    """The mean over some walks, sagittal / frontal, and the range in brackets (mm)."""
    sys.path.insert(0, str(ROOT))
    from lnhd_cli.learning.measures import spread

    sx, sy = (spread([1000 * m[k] for m in walked]) for k in ("zmp_rms_x_m", "zmp_rms_y_m"))
    return (f"{sx['mean']:.1f} / {sy['mean']:.1f} ({sx['high'] - sx['low']:.1f} / "
            f"{sy['high'] - sy['low']:.1f})")


def below(start: list[dict], bare: list[dict]) -> list[str]:
    """Per plane: the start against no control over the same perturbed starts, paired
    (``lower``, ``higher`` or no measurable difference: the 95 % bootstrap interval)."""
    import numpy as np

    sys.path.insert(0, str(ROOT))
    from lnhd_cli.learning.measures import bootstrap_difference, verdict

    rng = np.random.default_rng(0)
    return [verdict(*bootstrap_difference([m[k] for m in start], [m[k] for m in bare], rng)[1:])
            for k in ("zmp_rms_x_m", "zmp_rms_y_m")]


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


DESCRIPTIONS = {"kid": "kid (9.2 kg, legs 0.32 m, 16 x 9 cm feet, arms, head)",
                "offset": "offset (numerical IK, two-box feet)",
                "order": "order (roll before yaw, cylinder feet)",
                "pry": "pry (hip pitch, roll, yaw as G1's; knee offset; cylinder shins)",
                "meshfoot": "meshfoot (mesh soles on fixed links)",
                "reach": "reach (robot file, arms held forward)",
                "mini": "mini (the shipped biped at 0.6 of its size, 0.89 kg)",
                "biped": "the shipped biped"}


def robot_files(name: str) -> list[str]:
    """The test robot's files (its URDF or robot file, scenarios, meshes): what its figures
    read besides the shipped files."""
    if name == "biped":
        return []
    folder = ROOT / "tests/robots"
    files = {p for p in folder.iterdir() if p.name.startswith(name)}
    for urdf in [p for p in files if p.suffix == ".urdf"]:
        files |= {folder / ref for ref in re.findall(r'filename="([^"]+)"', urdf.read_text())}
    return sorted(p.relative_to(ROOT).as_posix() for p in files if p.is_file())


def measure(name: str, seeds: list[int], args, out: Path) -> dict:
    start = walks(scenario(name, "default"), "fuzzy", out / f"{name}-start", args.perturbed)
    bare = walks(scenario(name, "default"), "none", out / f"{name}-none", args.perturbed)
    runs = [train(name, seed, args, out) for seed in seeds]
    return {"start": start, "bare": bare, "runs": runs,
            "changes": [change(b, a) for b, a, _ in runs]}


def row(name: str, m: dict, seeds: list[int]) -> str:
    before, after, reward = m["runs"][0]
    start, changes = m["start"], m["changes"]
    steps = min(w["steps_taken"] for w in start)
    fell = sum(w["fell"] for w in start)
    text = (f"| {DESCRIPTIONS[name]} | {mean_mm(start)} | {mean_mm(m['bare'])} | "
            f"{' / '.join(below(start, m['bare']))} | {steps}, {f'{fell} fell' if fell else 'no'} | "
            f"{mm(before)} | {mm(after)} | {percent(changes[0])} | {reward[0]:.2f} to {reward[1]:.2f} |")
    if len(seeds) > 1:
        text += "".join(f" {percent(c)} |" for c in changes)
        text += f" {percent(sum(c[k] for c in changes) / len(changes) for k in (0, 1))} |"
    return text


def header(args, seeds: list[int]) -> list[str]:
    more = "".join(f" seed {s} |" for s in seeds) + " mean |" if len(seeds) > 1 else ""
    return ["| robot | start, default walk | no control | start against no control | steps, fell | "
            f"RL start (payload) | after {args.trials} walks | change, seed {seeds[0]} | "
            f"reinforcement, seed {seeds[0]} |{more}",
            "| --- " * (9 + (len(seeds) + 1 if len(seeds) > 1 else 0)) + "|"]


def notes(found: dict[str, dict], seeds: list[int]) -> str:
    """What the table says against the goals: falls, the start against no control, a quarter."""
    lower = [n for n, m in found.items() if below(m["start"], m["bare"]) == ["lower", "lower"]]
    fell = [n for n, m in found.items() if any(w["fell"] for w in m["start"])]
    quarter = [n for n, m in found.items() if max(m["changes"][0]) <= -25]
    # a robot misses a quarter by its plane with the smaller cut
    short = {n: max(m["changes"][0]) for n, m in found.items() if n not in quarter}
    text = (f"The start walked the default scenario without a fall on {len(found) - len(fell)} "
            f"of {len(found)} robots{' (fell: ' + ', '.join(fell) + ')' if fell else ''} (every "
            f"perturbed start), below no control in both planes by more than the interval on "
            f"{len(lower)} of them{' (' + ', '.join(lower) + ')' if lower else ''}. Learning cut "
            f"the error by at least a quarter in both planes with seed {seeds[0]} on ")
    if not quarter:
        text += "none of them"
    else:
        text += f"{len(quarter)} of them ({', '.join(quarter)})"
    if short:
        others = "" if not quarter else f" on {', '.join(short)}"
        text += (f"; the smaller cut of the two planes was {min(short.values()):+.0f} % to "
                 f"{max(short.values()):+.0f} %{others}")
    return text + "."


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", action="append", default=None, choices=ROBOTS + MORE)
    parser.add_argument("--trials", type=int, default=25)
    parser.add_argument("--perturbed", type=int, default=10, help="walks of the default scenario "
                        "per controller, from the perturbed starts 0 .. N-1 (lnhd simulate --perturb)")
    parser.add_argument("--seed", action="append", type=int, default=None)
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    parser.add_argument("--out", default="runs/robots")
    parser.add_argument("--results", default=None, metavar="FILE",
                        help="write the table as a results file (docs/cli.md, \"Results files\")")
    args = parser.parse_args()
    seeds = args.seed or [0]
    out = (ROOT / args.out).resolve()
    print(f"load average: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    lines = header(args, seeds)
    print("\n".join(lines))
    found = {}
    for name in args.robot or ROBOTS:
        found[name] = measure(name, seeds, args, out)
        lines.append(row(name, found[name], seeds))
        print(lines[-1], flush=True)
    if args.results:
        write_robot_results(args, seeds, lines, notes(found, seeds))


def write_robot_results(args, seeds: list[int], lines: list[str], said: str) -> None:
    sys.path.insert(0, str(ROOT))
    from lnhd_cli.experiments.results import PROBES, Block, write_results

    robots = args.robot or list(ROBOTS)
    command = " ".join(["python benchmarks/robots.py", *(f"--robot {r}" for r in robots),
                        *(f"--seed {s}" for s in seeds), *(f"--set {k}" for k in args.set),
                        *([f"--trials {args.trials}"] if args.trials != 25 else []),
                        *([f"--perturbed {args.perturbed}"] if args.perturbed != 10 else []),
                        "--results", args.results])
    write_results(args.results, "robots", command, [Block("table", "\n".join(lines)),
                                                    Block("notes", said)],
                  options={"robots": robots, "seeds": seeds, "set": args.set, "trials": args.trials,
                           "perturbed": args.perturbed},
                  sources=["benchmarks/robots.py", *(f for r in robots for f in robot_files(r))],
                  probes=(*PROBES, "robots"),  # the test robots' walks and training
                  title="The start and learning on robots lnhd has not seen",
                  intro="ZMP RMS error in mm, sagittal / frontal: `lnhd simulate` of each "
                        "robot's default scenario with the start made for it and with "
                        f"`--controller none`, each from the perturbed starts 0 to {args.perturbed - 1} "
                        "(`--perturb`; the mean, and the range in brackets; against: the paired "
                        "difference's 95 % bootstrap interval), and `lnhd train` on its payload scenario (each "
                        "seed's change, and their mean); reinforcement: the mean fuzzy "
                        "evaluation of the first and the kept walk.")


if __name__ == "__main__":
    main()
