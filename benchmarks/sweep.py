"""Speed of ``lnhd sweep`` with 1 and with 2 local workers on the same grid, and whether
the results are the same.

    python benchmarks/sweep.py [--points 12] [--trials 3] [--duration 7]

The grid: the shipped knowledge's starts (expert only, data only, and fused by
the operators below), each walked on a held-out scenario, trained for a few
walks on it and walked again: every point the same work, as in a real sweep.
The times include what runs once (the summary and its figure).
Goal: with 2 workers on 2 free cores, at least 1.7 times as fast as with 1.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
OPS = ["mean", "max", "min", "prod", "probsum", "geometric", "lukasiewicz", "boundedsum",
       "harmonic", "quadratic"]


def timed(spec: Path, out: Path, workers: int) -> float:
    from lnhd_cli.experiments.sweep import load_sweep, run_sweep

    plan = load_sweep(spec.read_text(), str(spec), spec.parent)
    start = time.perf_counter()
    run_sweep(plan, out, workers=workers)
    return time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=12, help="points of the grid (2 to 12)")
    parser.add_argument("--trials", type=int, default=3, help="walks of learning per point")
    parser.add_argument("--duration", type=float, default=7.0, help="s of every walk")
    args = parser.parse_args()
    ops = OPS[:max(0, args.points - 2)]
    with tempfile.TemporaryDirectory() as scratch:
        folder = Path(scratch)
        scenario = ROOT / "robots/scenarios/heldout_load.yaml"
        (folder / "walk.yaml").write_text(scenario.read_text().replace(
            "duration: 7.0", f"duration: {args.duration}").replace(
            "../urdf/biped.urdf", str(ROOT / "robots/urdf/biped.urdf")))
        spec = folder / "sweep.yaml"
        spec.write_text(f"lnhd: 1\nsweep:\n  op: [{', '.join(ops or ['mean'])}]\n"
                        f"  sources: [expert, data{', both' if ops else ''}]\ntrials: {args.trials}\n"
                        "train: walk.yaml\nevaluate: [walk.yaml]\n")
        one = timed(spec, folder / "one", 1)
        two = timed(spec, folder / "two", 2)
        same = (folder / "one/results.csv").read_bytes() == (folder / "two/results.csv").read_bytes()
        points = len(ops) + 2
    print(f"{points} points, each {args.trials + 2} walks of {args.duration:g} s")
    print(f"1 worker:  {one:6.1f} s")
    print(f"2 workers: {two:6.1f} s")
    print(f"speed-up:  {one / two:.2f}x (goal: at least 1.7x on 2 free cores)")
    print(f"results.csv identical: {'yes' if same else 'NO'}")


if __name__ == "__main__":
    main()
