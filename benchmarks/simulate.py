"""Ticks per second of the full controlled walking loop against bare stepSimulation
of the same robot, side by side in one run.

    python benchmarks/simulate.py [--seconds 7] [--repeats 7] [--robot URDF|ROBOT.yaml ...]
                                  [--against DIR]

"Full loop": a whole walk as ``lnhd simulate`` runs it: world set-up, gait targets,
IK for both legs, motor commands, stepSimulation, contact ZMP, support polygon, fall
checks, logging, and the fuzzy controller at 60 Hz (the default start, scaled to the
robot's sole). The payload scenario, 7 s. Bare: stepSimulation alone on the same
world. A round runs the three loops of a robot once each, in turn (the order reversed
every other round), so that they see the same load on a shared machine; the load
average is printed with the figures. Per loop: its fastest wall-clock rate, that
rate over the fastest bare one, the same in CPU time of the process (less moved by
other processes), and the medians over the rounds of each round's wall and CPU
ratio (a loop against the same round's bare run: the steadiest figures when the load
drifts). ``--against DIR`` measures another copy of lnhd's code (a checkout, or
``git archive main | tar -x -C DIR``) side by side: each round runs in this tree's
worker process, then in DIR's (swapped every other round), and both are printed.
Default robot: the shipped biped; give more with --robot (tests/robots/ holds some).
Target: the controlled loop at no less than 0.7 of the bare physics rate.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _scenario(robot: str, seconds: float):
    from lnhd_cli.robot.biped import load_robot
    from lnhd_cli.robot.scenario import Scenario

    mass = 0.3 * load_robot(robot).mass / 4.1  # the payload scenario's share of the mass
    return Scenario(robot=robot, duration=seconds, payload={"mass": mass, "offset": [0.03, 0, 0]})


def bare(robot: str, seconds: float) -> tuple[float, float]:
    from lnhd_cli.robot.walker import Walker

    walker = Walker(_scenario(robot, seconds))
    try:
        walker.reset()
        # the walker's own world, stepped without its control loop (no public handle exists)
        p, cid = walker._p, walker._client
        steps = int(round(seconds / walker.dt))
        start, cpu = time.perf_counter(), time.process_time()
        for _ in range(steps):
            p.stepSimulation(physicsClientId=cid)
        elapsed, cpu = time.perf_counter() - start, time.process_time() - cpu
    finally:
        walker.close()
    return steps / elapsed, steps / cpu


def controlled(robot: str, seconds: float, kind: str) -> tuple[float, float]:
    from lnhd_cli.fuzzy.rulebase import load_rule_base
    from lnhd_cli.knowledge.start import scaled_for_robot, start_paths
    from lnhd_cli.robot.controllers import make_controller
    from lnhd_cli.robot.biped import load_robot
    from lnhd_cli.robot.simulate import walk

    model = load_robot(robot)
    rules = scaled_for_robot([load_rule_base(Path(p).read_text()) for p in start_paths()], model)
    scenario = _scenario(robot, seconds)
    start, cpu = time.perf_counter(), time.process_time()
    walker, _ = walk(scenario, make_controller(kind, rules if kind == "fuzzy" else None,
                                               scale=model.scale))
    elapsed, cpu = time.perf_counter() - start, time.process_time() - cpu
    return walker.k / elapsed, walker.k / cpu


LOOPS = ("bare stepSimulation", "full loop, controller none", "full loop, controller fuzzy")


def one_round(robot: str, seconds: float, reverse: bool) -> dict[str, tuple[float, float]]:
    """Every loop once, in turn (reversed if ``reverse``): loop -> (wall rate, CPU rate)."""
    loops = {LOOPS[0]: lambda: bare(robot, seconds),
             LOOPS[1]: lambda: controlled(robot, seconds, "none"),
             LOOPS[2]: lambda: controlled(robot, seconds, "fuzzy")}
    order = list(reversed(LOOPS)) if reverse else list(LOOPS)
    return {name: loops[name]() for name in order}


def worker() -> None:
    """Rounds on request: a line ``ROBOT SECONDS REVERSE`` in, one JSON line out."""
    for line in sys.stdin:
        robot, seconds, reverse = line.split()
        print(json.dumps(one_round(robot, float(seconds), reverse == "1")), flush=True)


class Worker:
    """This script as a worker process on the code of ``tree`` (its lnhd_cli imported)."""

    def __init__(self, tree: Path):
        env = {**os.environ, "PYTHONPATH": str(tree)}
        self.process = subprocess.Popen([sys.executable, __file__, "--worker"], cwd=tree, env=env,
                                        stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)

    def round(self, robot: str, seconds: float, reverse: bool) -> dict:
        self.process.stdin.write(f"{robot} {seconds} {int(reverse)}\n")
        self.process.stdin.flush()
        return {k: tuple(v) for k, v in json.loads(self.process.stdout.readline()).items()}

    def close(self) -> None:
        self.process.stdin.close()
        self.process.wait()


def measure(robot: str, seconds: float, repeats: int, trees: list[Path]) -> dict:
    """tree -> loop -> its (wall rate, CPU rate) per round. Every round runs in each tree's
    worker in turn, the order of the trees and of the loops swapped every other round."""
    workers = {tree: Worker(tree) for tree in trees}
    rounds = {tree: {name: [] for name in LOOPS} for tree in trees}
    try:
        for r in range(repeats):
            for tree in (trees if r % 2 == 0 else trees[::-1]):
                for name, rate in workers[tree].round(robot, seconds, r % 2 == 1).items():
                    rounds[tree][name].append(rate)
    finally:
        for w in workers.values():
            w.close()
    return rounds


def report(label: str, rounds: dict) -> None:
    bare_rounds = rounds[LOOPS[0]]
    base_wall, base_cpu = (max(r[i] for r in bare_rounds) for i in (0, 1))
    for name in LOOPS:
        runs = rounds[name]
        wall, cpu = (max(r[i] for r in runs) for i in (0, 1))
        # each round's loop against the same round's bare run, median over the rounds
        medians = [statistics.median(r[i] / b[i] for r, b in zip(runs, bare_rounds))
                   for i in (0, 1)]
        print(f"{label:24s} {name:28s} {wall:8,.0f} {wall / base_wall:7.2f} "
              f"{cpu / base_cpu:10.2f} {medians[0]:7.2f} {medians[1]:7.2f} {wall / 240:7.1f}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=7.0)
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--robot", action="append", default=None,
                        help="URDF or robot file (several allowed; default: the shipped biped)")
    parser.add_argument("--against", default=None, help="another copy of lnhd's code to measure "
                        "side by side")
    parser.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        return worker()
    robots = [str(Path(r).resolve()) for r in args.robot or [ROOT / "robots/urdf/biped.urdf"]]
    trees = [ROOT] + ([Path(args.against).resolve()] if args.against else [])
    print(f"load average before: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    print(f"{'robot, code':24s} {'loop':28s} {'ticks/s':>8s} {'/ bare':>7s} {'CPU / bare':>10s} "
          f"{'median':>7s} {'CPU med':>7s} {'x real':>7s}")
    for robot in robots:
        rounds = measure(robot, args.seconds, args.repeats, trees)
        for tree in trees:
            label = Path(robot).stem + ("" if tree == ROOT else f", {tree.name}")
            report(label, rounds[tree])
    print(f"load average after: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")


if __name__ == "__main__":
    main()
