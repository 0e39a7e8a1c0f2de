"""The plant's sign: the ZMP's response to a step of the sagittal hip shift, standing.

    python benchmarks/hip_step.py [--shift 0.01] [--results docs/results/hip_step.md]

The biped stands (no steps); at 1 s the sagittal hip-shift command jumps from 0
to --shift (m), which the walker follows through its lag and rate limit. Prints
the ZMP's largest move against the shift's direction, when, and where it settles:
a non-minimum-phase plant first moves the wrong way. ``--results FILE`` writes the figures
as a results file (docs/cli.md, "Results files") that docs/biped.md quotes.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent


def main():
    from lnhd_cli.robot.scenario import Scenario
    from lnhd_cli.robot.walker import TRAJECTORY_COLUMNS, Walker

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--shift", type=float, default=0.01)
    parser.add_argument("--results", default=None, metavar="FILE")
    args = parser.parse_args()
    at = 1.0
    walker = Walker(Scenario(duration=3.0, gait={"steps": 0}))
    try:
        walker.reset()
        while not walker.done:
            walker.step(args.shift if walker.k * walker.dt >= at else 0.0, 0.0)
        rows = walker.trajectory()
    finally:
        walker.close()
    col = {name: i for i, name in enumerate(TRAJECTORY_COLUMNS)}
    t, zmp = rows[:, col["time"]], rows[:, col["zmp_x"]]
    before = np.nanmean(zmp[(t > at - 0.2) & (t < at)])
    after = t >= at
    change = (zmp[after] - before) * np.sign(args.shift)
    wrong = int(np.nanargmin(change))
    print(f"hip shift step {1000 * args.shift:+.1f} mm at {at:.1f} s (standing)")
    print(f"largest ZMP move against it: {1000 * change[wrong]:+.1f} mm, "
          f"{t[after][wrong] - at:.3f} s after the step")
    settled = np.nanmean(change[t[after] > t[-1] - 0.5])
    print(f"ZMP change over the last 0.5 s: {1000 * settled:+.1f} mm")
    if args.results:
        write_step_results(args, -change[wrong], t[after][wrong] - at, settled)


def write_step_results(args, back: float, when: float, settled: float) -> None:
    sys.path.insert(0, str(ROOT))
    from lnhd_cli.experiments.results import Block, write_results

    said = (f"A {100 * args.shift:g} cm forward step of the hip-shift command (followed through "
            f"the lag and the rate limit) moves the ZMP {100 * back:.1f} cm backward within "
            f"{when:.2f} s, and it settles {100 * settled:.1f} cm forward (the mean over the "
            f"last 0.5 s): {back / args.shift:.1f} and {settled / args.shift:.2f} times the step.")
    command = " ".join(["python benchmarks/hip_step.py", *([f"--shift {args.shift:g}"]
                        if args.shift != 0.01 else []), "--results", args.results])
    write_results(args.results, "hip_step", command, [Block("step", said)],
                  options={"shift": args.shift}, sources=["benchmarks/hip_step.py"],
                  probes=("walks",), title="The plant's sign: a step of the hip shift, standing",
                  intro="The biped stands (no steps); at 1 s the sagittal hip-shift command "
                        "jumps from 0 to the step.")


if __name__ == "__main__":
    main()
