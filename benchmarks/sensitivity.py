"""How far a walk's figures move when the last bits of its start move.

    python benchmarks/sensitivity.py [--walks 10] [--results docs/results/sensitivity.md]

For each scenario and controller: the walk from the exact start (left-right symmetric to
the last bit), and --walks walks each from a start tilted by about 1e-9 rad
(lnhd_cli.robot.walker.PERTURBATION_ANGLE; the soles some 1e-10 m out of level, a millionth
of the ZMP sensor's noise; perturbation 0 is every walk's default start): the ZMP RMS error raw
and through the 10 Hz filter of an ankle force-torque pipeline, and how much of the squared
error the largest 5 % of the ticks hold. Then the probe under other BLAS kernels and numpy
SIMD paths (the same digests), and under the C library without FMA (other digests: the
platform, see docs/biped.md, "Same walks on every machine"). ``--results FILE`` writes the
figures as a results file (docs/cli.md, "Results files").
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

SCENARIOS = ["default", "payload", "push", "dev_heavy", "dev_shove"]
CONTROLLERS = {"none": [], "expert maps": ["rules/sagittal_expert.yaml", "rules/frontal_expert.yaml"],
               "default start": None}
TOP = 0.05  # the largest share of the ticks whose part of the squared error is reported
VARIANTS = {  # environment -> what it changes below lnhd
    "OPENBLAS_CORETYPE=Prescott": "the oldest x86-64 BLAS kernel",
    "NPY_DISABLE_CPU_FEATURES=AVX2,FMA3,AVX512F,AVX512CD,AVX512_SKX": "numpy without its AVX paths",
    "GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA": "the C library's mathematics without FMA",
}


def controller_factory(name: str, scene):
    from lnhd_cli.fuzzy.rulebase import load_rule_base
    from lnhd_cli.knowledge.start import scaled_for_robot, start_for
    from lnhd_cli.robot.controllers import FuzzyController, NoController

    paths = CONTROLLERS[name]
    if paths == []:
        return NoController
    if paths is None:  # the start lnhd simulate walks
        bases = start_for(scene.biped)[0]
    else:
        bases = scaled_for_robot([load_rule_base((ROOT / p).read_text(), p) for p in paths],
                                 scene.biped)
    return lambda: FuzzyController(bases)


def top_share(walker) -> list[float]:
    """Per plane, the share of the squared (raw) ZMP error after the settle that the largest
    TOP of the ticks hold."""
    from lnhd_cli.robot.gait import SETTLE
    from lnhd_cli.robot.walker import TRAJECTORY_COLUMNS

    rows = walker.trajectory()
    col = {name: i for i, name in enumerate(TRAJECTORY_COLUMNS)}
    keep = rows[:, col["time"]] >= SETTLE
    shares = []
    for axis in "xy":
        squared = np.sort(np.nan_to_num(rows[keep, col[f"zmp_error_{axis}"]]) ** 2)[::-1]
        shares.append(float(squared[:max(1, int(TOP * len(squared)))].sum() / squared.sum()))
    return shares


def measure(walks: int) -> list[dict]:
    from lnhd_cli.robot.scenario import load_scenario
    from lnhd_cli.robot.simulate import walk

    rows = []
    for name in SCENARIOS:
        path = ROOT / "robots/scenarios" / f"{name}.yaml"
        scene = load_scenario(path.read_text(), str(path), path.parent)
        for label in CONTROLLERS:
            make = controller_factory(label, scene)
            runs = []
            for k in [None, *range(walks)]:
                walker, _ = walk(scene, make(), perturbation=k)
                m = walker.metrics()
                runs.append({"x": 1000 * m["zmp_rms_x_m"], "y": 1000 * m["zmp_rms_y_m"],
                             "fx": 1000 * m["zmp_rms_filtered_x_m"],
                             "fy": 1000 * m["zmp_rms_filtered_y_m"], "fell": m["fell"],
                             "top": top_share(walker)})
            rows.append({"scenario": name, "controller": label, "exact": runs[0], "perturbed": runs[1:]})
            print(f"{name} / {label}: exact {runs[0]['x']:.2f} / {runs[0]['y']:.2f} mm, perturbed "
                  f"{min(r['x'] for r in runs[1:]):.2f}-{max(r['x'] for r in runs[1:]):.2f} / "
                  f"{min(r['y'] for r in runs[1:]):.2f}-{max(r['y'] for r in runs[1:]):.2f} mm",
                  file=sys.stderr)
    return rows


def probes() -> dict[str, dict]:
    """The probe's digests by environment: the default, then each of VARIANTS."""
    out = {}
    for variant in ["", *VARIANTS]:
        env = dict(os.environ)
        if variant:
            key, value = variant.split("=", 1)
            env[key] = value
        done = subprocess.run([sys.executable, "-m", "lnhd_cli.experiments.results", "probe"], cwd=ROOT, env=env,
                              capture_output=True, text=True, check=True)
        out[variant] = json.loads(done.stdout)
    return out


def _pair(runs, a: str, b: str) -> str:
    from lnhd_cli.learning.measures import spread

    sa, sb = spread([r[a] for r in runs]), spread([r[b] for r in runs])
    return (f"{sa['mean']:.1f} / {sb['mean']:.1f} ({sa['low']:.1f}-{sa['high']:.1f} / "
            f"{sb['low']:.1f}-{sb['high']:.1f})")


def table(rows: list[dict], walks: int) -> str:
    lines = ["| scenario | controller | exact start | perturbed starts: mean (range) | filtered, exact "
             "| filtered, perturbed | largest 5 % of ticks |", "| --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        e, p = r["exact"], r["perturbed"]
        top = np.mean([q["top"] for q in p], axis=0)
        falls = sum(q["fell"] for q in p)
        lines.append(f"| {r['scenario']} | {r['controller']} | {e['x']:.1f} / {e['y']:.1f} | "
                     f"{_pair(p, 'x', 'y')}{f', {falls} fell' if falls else ''} | "
                     f"{e['fx']:.1f} / {e['fy']:.1f} | {_pair(p, 'fx', 'fy')} | "
                     f"{100 * top[0]:.0f} % / {100 * top[1]:.0f} % |")
    lines += ["", f"ZMP RMS error after the settle, sagittal / frontal mm. Perturbed starts: {walks} "
              "walks, each from the start tilted by a roll and a pitch of about 1e-9 rad (perturbation "
              f"0 to {walks - 1}); filtered: the error through a second-order 10 Hz Butterworth "
              "low-pass (`zmp_rms_filtered_*` in metrics.json); the last column: the share of the "
              "squared raw error held by the largest 5 % of the ticks, mean over the perturbed walks."]
    return "\n".join(lines)


def summary(rows: list[dict]) -> str:
    from lnhd_cli.learning.measures import spread

    widths = [spread([q[k] for q in r["perturbed"]]) for r in rows for k in ("x", "y")]
    ranges = [w["high"] - w["low"] for w in widths]
    filtered = [spread([q[k] for q in r["perturbed"]]) for r in rows for k in ("fx", "fy")]
    franges = [w["high"] - w["low"] for w in filtered]
    off = [abs(r["exact"][k] - spread([q[k] for q in r["perturbed"]])["mean"]) for r in rows
           for k in ("x", "y")]
    tops = [t for r in rows for q in r["perturbed"] for t in q["top"]]
    return (f"Over {len(rows)} scenario and controller pairs, a start perturbed by about 1e-9 rad moves "
            f"a walk's ZMP RMS error over a range of up to {max(ranges):.1f} mm (median "
            f"{float(np.median(ranges)):.1f} mm); the exact start's walk lies up to "
            f"{max(off):.1f} mm from the perturbed walks' mean. Through the 10 Hz filter the range "
            f"is up to {max(franges):.1f} mm (median {float(np.median(franges)):.1f} mm). The "
            f"largest 5 % of the ticks hold {100 * min(tops):.0f} % to {100 * max(tops):.0f} % of "
            "the squared raw error (the moments a sole lands and the centre of pressure jumps "
            "between the feet): the raw RMS is dominated by a few ticks, and the filtered one "
            "is reported beside it. A figure of one walk is therefore quoted as the mean over "
            "perturbed starts with its range, and a difference between two controllers on one "
            "scenario counts only where their ranges do not overlap.")


def kernels(found: dict[str, dict]) -> str:
    base = found[""]
    lines = ["| environment | changes | walks | training | platform |", "| --- | --- | --- | --- | --- |",
             f"| (none) | | {base['walks'][:12]} | {base['training'][:12]} | {base['platform'][:12]} |"]
    for variant, what in VARIANTS.items():
        d = found[variant]
        lines.append(f"| `{variant}` | {what} | " + " | ".join(
            "same" if d[k] == base[k] else d[k][:12] for k in ("walks", "training", "platform")) + " |")
    lines += ["", "The probe's digests (`python -m lnhd_cli.experiments.results probe`): its walks of every shipped "
              "scenario and its short training run. `same`: the default's digest, bit for bit."]
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--walks", type=int, default=10, help="perturbed starts per figure")
    parser.add_argument("--results", default=None, metavar="FILE")
    args = parser.parse_args()
    rows = measure(args.walks)
    found = probes()
    print(table(rows, args.walks))
    print()
    print(summary(rows))
    print()
    print(kernels(found))
    if args.results:
        from lnhd_cli.experiments.results import Block, write_results

        command = " ".join(["python benchmarks/sensitivity.py",
                            *([f"--walks {args.walks}"] if args.walks != 10 else []),
                            "--results", args.results])
        write_results(args.results, "sensitivity", command,
                      [Block("table", table(rows, args.walks)), Block("summary", summary(rows)),
                       Block("kernels", kernels(found))],
                      options={"walks": args.walks, "scenarios": SCENARIOS, "controllers": list(CONTROLLERS)},
                      sources=["benchmarks/sensitivity.py"], probes=("walks", "start"),
                      title="How far a walk's figures move when the last bits of its start move",
                      intro=__doc__.split("\n\n")[2])


if __name__ == "__main__":
    main()
