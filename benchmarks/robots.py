"""The issue-16 goals on robots lnhd has not seen: the default walk with the start made
for each robot against no control, and 25 walks of fuzzy RL on its payload scenario.

    python benchmarks/robots.py [--robot NAME ...] [--trials 25] [--out runs/robots]

NAME is a test robot of tests/robots/ (made by robots/make_test_robots.py): its
``NAME_default.yaml`` and ``NAME_payload.yaml`` scenarios are walked with the same
commands a user types (``lnhd simulate``, ``lnhd train``), one at a time; the table
gives ZMP RMS errors in mm, sagittal / frontal. Goals: no fall in 8 steps, the start
below no control in both planes; RL at least 25 % below its start in both planes.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
ROBOTS = ("kid", "offset", "order", "meshfoot", "reach")


def lnhd(*args) -> None:
    subprocess.run([sys.executable, "-m", "lnhd_cli", "--quiet", *map(str, args)], check=True,
                   cwd=ROOT)


def walk(scenario: Path, controller: str, out: Path) -> dict:
    lnhd("simulate", "--controller", controller, "--scenario", scenario, "--out", out)
    return json.loads((out / "metrics.json").read_text())


def mm(metrics: dict) -> str:
    return f"{1000 * metrics['zmp_rms_x_m']:.1f} / {1000 * metrics['zmp_rms_y_m']:.1f}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", action="append", default=None, choices=ROBOTS)
    parser.add_argument("--trials", type=int, default=25)
    parser.add_argument("--out", default="runs/robots")
    args = parser.parse_args()
    out = (ROOT / args.out).resolve()
    print(f"load average: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    print("| robot | start, default walk | no control | steps, fell | RL start (payload) | "
          f"after {args.trials} walks | change |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for name in args.robot or ROBOTS:
        default = ROOT / "tests/robots" / f"{name}_default.yaml"
        start = walk(default, "fuzzy", out / f"{name}-start")
        bare = walk(default, "none", out / f"{name}-none")
        lnhd("train", "--scenario", ROOT / "tests/robots" / f"{name}_payload.yaml", "--trials",
             args.trials, "--out", out / f"{name}-train")
        trained = json.loads((out / f"{name}-train/metrics.json").read_text())["evaluation"]
        before, after = trained["training"]["initial"], trained["training"]["trained"]
        change = " / ".join(f"{100 * (after[k] / before[k] - 1):+.0f} %"
                            for k in ("zmp_rms_x_m", "zmp_rms_y_m"))
        print(f"| {name} | {mm(start)} | {mm(bare)} | {start['steps_taken']}, "
              f"{'fell' if start['fell'] else 'no'} | {mm(before)} | {mm(after)} | {change} |",
              flush=True)


if __name__ == "__main__":
    main()
