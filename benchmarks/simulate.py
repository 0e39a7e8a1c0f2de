"""Ticks per second of the full controlled walking loop against bare stepSimulation
of the same robot, side by side in one run.

    python benchmarks/simulate.py [--seconds 7] [--repeats 5] [--robot URDF|ROBOT.yaml ...]

"Full loop": a whole walk as ``lnhd simulate`` runs it: world set-up, gait targets,
IK for both legs, motor commands, stepSimulation, contact ZMP, support polygon, fall
checks, logging, and the fuzzy controller at 60 Hz (the default start, scaled to the
robot's sole). The payload scenario, 7 s. Bare: stepSimulation alone on the same
world. The three loops of a robot run in turn, ``--repeats`` times, and each keeps
its fastest run, so that they see the same load on a shared machine; the load
average is printed with the figures. Wall-clock rates, the same ratios in CPU time
of this process (less moved by other processes), and the median over the rounds of
each round's CPU ratio (a loop against the bare run just before it: the steadiest
figure when the load drifts). Default robot: the shipped
biped; give more with --robot (tests/robots/ holds some).
Target: the controlled loop at no less than 0.7 of the bare physics rate.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _scenario(robot: str, seconds: float):
    from lnhd_cli.robot.legs import load_robot
    from lnhd_cli.robot.scenario import Scenario

    mass = 0.3 * load_robot(robot).mass / 4.1  # the payload scenario's share of the mass
    return Scenario(robot=robot, duration=seconds, payload={"mass": mass, "offset": [0.03, 0, 0]})


def bare(robot: str, seconds: float) -> tuple[float, float]:
    from lnhd_cli.robot.sim import Walker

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
    from lnhd_cli.robot.legs import load_robot
    from lnhd_cli.robot.simulate import walk

    model = load_robot(robot)
    rules = scaled_for_robot([load_rule_base(Path(p).read_text()) for p in start_paths()], model)
    scenario = _scenario(robot, seconds)
    start, cpu = time.perf_counter(), time.process_time()
    walker, _ = walk(scenario, make_controller(kind, rules if kind == "fuzzy" else None,
                                               scale=model.scale))
    elapsed, cpu = time.perf_counter() - start, time.process_time() - cpu
    return walker.k / elapsed, walker.k / cpu


def measure(robot: str, seconds: float, repeats: int) -> dict[str, list[tuple[float, float]]]:
    """loop -> its (wall rate, CPU rate) per round; a round runs every loop once, in turn."""
    loops = {"bare stepSimulation": lambda: bare(robot, seconds),
             "full loop, controller none": lambda: controlled(robot, seconds, "none"),
             "full loop, controller fuzzy": lambda: controlled(robot, seconds, "fuzzy")}
    rounds = {name: [] for name in loops}
    for _ in range(repeats):
        for name, run in loops.items():
            rounds[name].append(run())
    return rounds


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=7.0)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--robot", action="append", default=None,
                        help="URDF or robot file (several allowed; default: the shipped biped)")
    args = parser.parse_args()
    robots = args.robot or [str(ROOT / "robots/urdf/biped.urdf")]
    print(f"load average before: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    print(f"{'robot':16s} {'loop':30s} {'ticks/s':>8s} {'/ bare':>7s} {'CPU / bare':>10s} "
          f"{'median':>7s} {'x real time':>11s}")
    for robot in robots:
        rounds = measure(robot, args.seconds, args.repeats)
        bare_rounds = rounds["bare stepSimulation"]
        base_wall, base_cpu = (max(r[i] for r in bare_rounds) for i in (0, 1))
        for name, runs in rounds.items():
            wall, cpu = (max(r[i] for r in runs) for i in (0, 1))
            # the ratio of each round's loop to the same round's bare run, median over rounds
            median = statistics.median(r[1] / b[1] for r, b in zip(runs, bare_rounds))
            print(f"{Path(robot).stem:16s} {name:30s} {wall:8,.0f} {wall / base_wall:7.2f} "
                  f"{cpu / base_cpu:10.2f} {median:7.2f} {wall / 240:11.1f}")
    print(f"load average after: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")


if __name__ == "__main__":
    main()
