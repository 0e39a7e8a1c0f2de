"""Unitree's G1 as its maker ships it (issue 22, items 4 and 5), under PyBullet's defaults and
under the simulation a robot file states for it:

    LNHD_G1=PATH/g1_29dof_lock_waist_rev_1_0.urdf python benchmarks/g1.py [--urdf PATH]
        [--out runs/g1] [--perturbed 4] [--trials 25] [--seed 1] [--no-training]

PATH is G1's URDF in a checkout of github unitreerobotics/unitree_ros
(robots/g1_description, with its meshes); nothing is downloaded. For each simulation in
SIMULATIONS the benchmark writes ``OUT/NAME/g1.yaml`` (a robot file: the URDF and
``simulation:``, docs/formats.md "Robot files"; none for PyBullet's defaults) and two
scenarios beside it: ``default.yaml`` (robots/scenarios/default.yaml on G1) and
``payload.yaml`` (issue 22's task: 2.5 kg, 7.5 % of G1's mass, 5 cm ahead, 3 cm right and
15 cm above the pelvis; 8 steps of 8 cm in 0.6 s). Each is walked with the start lnhd picks
for G1 and with ``--controller none`` from the perturbed starts 0 .. N-1 (``lnhd simulate
--perturb``), the commands a user types. The table: ZMP RMS error in mm, sagittal /
frontal (mean, and the range in brackets), the start against no control (paired 95 %
bootstrap interval), the shortest distance the start walked of the plan's ((steps - 1) x
step length) and the falls of each; then ``lnhd train --feedback fuzzy --trials T --seed S`` on the payload task under
TRAIN_SIMULATION. Goals (issue 22): no fall, at least 95 % of the distance, at most 20 % of
the sole's length (sagittal) and 35 % of its width (frontal), below no control in both
planes; learning at least 25 % below its start per plane. docs/biped.md ("A full-size
humanoid from its maker") quotes the table with the commit it was measured on (G1 is not
in the repository, so no results file can be checked against it).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))
import robots  # noqa: E402  (lnhd simulate and lnhd train as a user runs them, the table's cells)

# name -> (position gain, solver iterations); None: no robot file, PyBullet's defaults
SIMULATIONS = {"pybullet": None, "gain0.6-iter300": (0.6, 300), "gain1-iter1000": (1.0, 1000)}
DESCRIPTIONS = {"pybullet": "PyBullet's defaults (gain 0.1, 50 iterations)",
                "gain0.6-iter300": "gain 0.6, 300 iterations",
                "gain1-iter1000": "gain 1, 1000 iterations"}
TRAIN_SIMULATION = "gain0.6-iter300"
PAYLOAD = {"gait": {"steps": 8, "step_length": 0.08, "step_time": 0.6, "double_support": 0.1},
           "duration": 8.0, "payload": {"mass": 2.5, "offset": [0.05, -0.03, 0.15]}}
GOAL_SOLE = (0.20, 0.35)  # the ZMP RMS goal: this share of the sole's length and width
GOAL_DISTANCE = 0.95
GOAL_CUT = -25.0  # %, learning per plane


def prepare(urdf: Path, name: str, out: Path) -> dict[str, Path]:
    """The robot file and the two scenarios of simulation ``name`` in ``out/name``."""
    folder = out / name
    folder.mkdir(parents=True, exist_ok=True)
    robot = str(urdf)
    if SIMULATIONS[name] is not None:
        gain, iterations = SIMULATIONS[name]
        (folder / "g1.yaml").write_text(yaml.safe_dump(
            {"lnhd": 1, "urdf": str(urdf),
             "simulation": {"position_gain": gain, "solver_iterations": iterations}},
            sort_keys=False))
        robot = "g1.yaml"
    default = yaml.safe_load((ROOT / "robots/scenarios/default.yaml").read_text())
    scenes = {"default": {**default, "robot": robot},
              "payload": {**default, **PAYLOAD, "robot": robot}}
    paths = {}
    for kind, scene in scenes.items():
        paths[kind] = folder / f"{kind}.yaml"
        paths[kind].write_text(f"# G1, {kind} (benchmarks/g1.py)\n" + yaml.safe_dump(scene, sort_keys=False))
    return paths


def planned(path: Path) -> float:
    gait = yaml.safe_load(path.read_text())["gait"]
    return (gait["steps"] - 1) * gait["step_length"]


def row(name: str, kind: str, start: list[dict], bare: list[dict], plan: float) -> str:
    share = min(w["distance_walked_m"] for w in start) / plan
    falls = " / ".join(str(sum(w["fell"] for w in walked)) for walked in (start, bare))
    return (f"| {DESCRIPTIONS[name]} | {kind} | {robots.mean_mm(start)} | {robots.mean_mm(bare)} "
            f"| {' / '.join(robots.below(start, bare))} | {100 * share:.0f} % | {falls} |")


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--urdf", default=os.environ.get("LNHD_G1"),
                        help="G1's URDF (default: $LNHD_G1)")
    parser.add_argument("--out", default="runs/g1")
    parser.add_argument("--perturbed", type=int, default=4)
    parser.add_argument("--trials", type=int, default=25)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--no-training", action="store_true")
    args = parser.parse_args(argv)
    if not args.urdf or not Path(args.urdf).is_file():
        raise SystemExit("G1's URDF: give --urdf PATH or set LNHD_G1 (g1_29dof_lock_waist_rev_1_0.urdf "
                         "of github unitreerobotics/unitree_ros, robots/g1_description)")
    urdf, out = Path(args.urdf).resolve(), (ROOT / args.out).resolve()
    found = subprocess.run([sys.executable, "-m", "lnhd_cli", "robot", str(urdf), "--json"],
                           capture_output=True, text=True)
    if found.returncode:
        raise SystemExit(found.stderr.strip())  # lnhd robot's one line: what it could not find
    info = json.loads(found.stdout)
    length, width = info["foot_size_m"]
    goal = (1000 * GOAL_SOLE[0] * length, 1000 * GOAL_SOLE[1] * width)
    lines = ["| simulation | scenario | start | no control | start against no control | "
             "distance (start) | falls: start / no control |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    print("\n".join(lines), flush=True)
    paths = {}
    for name in SIMULATIONS:
        paths[name] = prepare(urdf, name, out)
        for kind, path in paths[name].items():
            start = robots.walks(path, "fuzzy", out / name / f"{kind}-start", args.perturbed)
            bare = robots.walks(path, "none", out / name / f"{kind}-none", args.perturbed)
            lines.append(row(name, kind, start, bare, planned(path)))
            print(lines[-1], flush=True)
    said = [f"G1: {info['mass_kg']:.1f} kg, a {length:.3f} x {width:.3f} m sole: the goal is at "
            f"most {goal[0]:.0f} / {goal[1]:.0f} mm, at least {100 * GOAL_DISTANCE:.0f} % of "
            f"the distance, no fall, below no control in both planes."]
    if not args.no_training:
        folder = out / TRAIN_SIMULATION / "train"
        robots.lnhd("train", "--scenario", paths[TRAIN_SIMULATION]["payload"], "--feedback",
                    "fuzzy", "--trials", args.trials, "--seed", args.seed, "--out", folder)
        metrics = json.loads((folder / "metrics.json").read_text())
        trained = metrics["evaluation"]["training"]
        before, after = trained["initial"], trained["trained"]
        cut = robots.change(before, after)
        said.append(f"`lnhd train --feedback fuzzy --trials {args.trials} --seed {args.seed}` on "
                    f"the payload task ({DESCRIPTIONS[TRAIN_SIMULATION]}): {robots.mm(before)} "
                    f"mm before, {robots.mm(after)} mm after ({robots.percent(cut)}; the goal: "
                    f"{GOAL_CUT:+.0f} % or less in each plane), walk {metrics['kept_trial']} "
                    f"kept.")
    print("\n" + "\n\n".join(said))


if __name__ == "__main__":
    main()
