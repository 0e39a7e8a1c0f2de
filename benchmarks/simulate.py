"""Ticks per second of the full controlled walking loop against bare stepSimulation
of the same robot, side by side in one run.

    python benchmarks/simulate.py [--seconds 7]

"Full loop": gait targets, IK for both legs, motor commands, stepSimulation,
contact ZMP, fall checks, logging, and the fuzzy controller at 60 Hz.
Target: the controlled loop at no less than half the bare physics rate.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def bare(seconds: float) -> float:
    from lnhd_cli.robot.scenario import Scenario
    from lnhd_cli.robot.sim import Walker

    walker = Walker(Scenario(duration=seconds))
    try:
        walker.reset()
        # the walker's own world, stepped without its control loop (no public handle exists)
        p, cid = walker._p, walker._client
        steps = int(round(seconds / walker.dt))
        start = time.perf_counter()
        for _ in range(steps):
            p.stepSimulation(physicsClientId=cid)
        elapsed = time.perf_counter() - start
    finally:
        walker.close()
    return steps / elapsed


def controlled(seconds: float, kind: str) -> float:
    from lnhd_cli.fuzzy.rulebase import load_rule_base
    from lnhd_cli.robot.controllers import make_controller
    from lnhd_cli.robot.scenario import Scenario
    from lnhd_cli.robot.simulate import walk

    rules = [load_rule_base((ROOT / "rules/start" / f"{n}.yaml").read_text())  # the default start
             for n in ("sagittal", "frontal", "sagittal_phase", "frontal_phase")]
    scenario = Scenario(duration=seconds, payload={"mass": 0.3, "offset": [0.03, 0, 0]})
    start = time.perf_counter()
    walker, _ = walk(scenario, make_controller(kind, rules if kind == "fuzzy" else None))
    elapsed = time.perf_counter() - start
    return walker.k / elapsed


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=7.0)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    rows = {"bare stepSimulation": max(bare(args.seconds) for _ in range(args.repeats))}
    for kind in ("none", "fuzzy"):
        rows[f"full loop, controller {kind}"] = max(controlled(args.seconds, kind)
                                                   for _ in range(args.repeats))
    base = rows["bare stepSimulation"]
    print(f"{'loop':32s} {'physics ticks/s':>16s} {'/ bare':>8s} {'x real time':>12s}")
    for name, rate in rows.items():
        print(f"{name:32s} {rate:16,.0f} {rate / base:8.2f} {rate / 240:12.1f}")


if __name__ == "__main__":
    main()
