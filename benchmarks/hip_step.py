"""The plant's sign: the ZMP's response to a step of the sagittal hip shift, standing.

    python benchmarks/hip_step.py [--shift 0.01]

The biped stands (no steps); at 1 s the sagittal hip-shift command jumps from 0
to --shift (m), which the walker follows through its lag and rate limit. Prints
the ZMP's largest move against the shift's direction, when, and where it settles:
a non-minimum-phase plant first moves the wrong way.
"""

from __future__ import annotations

import argparse

import numpy as np


def main():
    from lnhd_cli.robot.scenario import Scenario
    from lnhd_cli.robot.sim import TRAJECTORY_COLUMNS, Walker

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--shift", type=float, default=0.01)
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
    print(f"ZMP change over the last 0.5 s: {1000 * np.nanmean(change[t[after] > t[-1] - 0.5]):+.1f} mm")


if __name__ == "__main__":
    main()
