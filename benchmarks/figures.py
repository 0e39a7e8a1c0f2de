"""Figures of README.md and docs/ that no command of lnhd writes itself, as results files
(docs/cli.md, "Results files"): each walks with the commands a user types.

    python benchmarks/figures.py biped [--out docs/results/biped.md]
    python benchmarks/figures.py training [--out docs/results/training.md]

``biped``: ``lnhd simulate`` of the shipped scenarios default, payload and push with each
controller the README compares (no control, the demonstrator, the expert's error maps, all
six expert rule bases, the default start), each from the perturbed starts 0 to 9
(``--perturb``): the mean ZMP RMS error after the settle and its range.
``training``: the two ``lnhd train`` runs docs/learning.md describes: random rules that
fall on push.yaml, and the names of the expert's gait-phase rules after learning.

Then ``python -m lnhd_cli.experiments.results refresh README.md docs/*.md`` copies the new figures into
the files that quote them.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from lnhd_cli.experiments.results import Block, write_results  # noqa: E402

SCENARIOS = {"default": "default (8 steps of 5 cm)", "payload": "payload (0.3 kg, 3 cm ahead)",
             "push": "push (0.5 kg payload, 5 N shove, noise)"}
EXPERT_MAPS = ["rules/sagittal_expert.yaml", "rules/frontal_expert.yaml"]
EXPERT_ALL = sorted(p.relative_to(ROOT).as_posix() for p in (ROOT / "rules").glob("*_expert.yaml"))
# column heading -> (the options of lnhd simulate it walks with, as the legend says them)
CONTROLLERS = {
    "none": (["--controller", "none"], "`--controller none`"),
    "demo": (["--controller", "demo"], "`--controller demo`, the demonstrator"),
    "expert maps": ([a for path in EXPERT_MAPS for a in ("--rules", path)],
                    "`--rules rules/sagittal_expert.yaml rules/frontal_expert.yaml`, the "
                    "expert's error maps"),
    "expert, all six": ([a for path in EXPERT_ALL for a in ("--rules", path)],
                        "`--rules rules/*_expert.yaml`, the maps with the expert's gait-phase "
                        "drafts and integral rules"),
    "default start": ([], "no `--rules`: the LNHD start in `rules/start/`"),
}


def simulate(scenario: str, options: list[str], out: Path) -> dict:
    """One ``lnhd simulate`` as a user types it; its metrics."""
    subprocess.run([sys.executable, "-m", "lnhd_cli", "--quiet", "simulate", *options,
                    "--scenario", f"robots/scenarios/{scenario}.yaml", "--out", str(out)],
                   check=True, cwd=ROOT)
    return json.loads((out / "metrics.json").read_text())


PERTURBED = 10  # walks per cell: perturbed starts 0 .. PERTURBED - 1 (lnhd simulate --perturb)


def _cell(walks: list[dict]) -> str:
    """``mean x / mean y (range x / range y)`` over a cell's walks, mm."""
    from lnhd_cli.learning.measures import spread

    sx, sy = (spread([1000 * m[k] for m in walks]) for k in ("zmp_rms_x_m", "zmp_rms_y_m"))
    return (f"{sx['mean']:.1f} / {sy['mean']:.1f} ({sx['high'] - sx['low']:.1f} / "
            f"{sy['high'] - sy['low']:.1f})")


def biped_blocks() -> list[Block]:
    """The README's table of controllers on the shipped scenarios, and what the walks did."""
    from concurrent.futures import ThreadPoolExecutor

    rows, walks = [], []
    with tempfile.TemporaryDirectory() as tmp, ThreadPoolExecutor(max_workers=2) as pool:
        for scenario, label in SCENARIOS.items():
            cells = []
            for k, (options, _) in enumerate(CONTROLLERS.values()):
                cell = list(pool.map(lambda p: simulate(scenario, [*options, "--perturb", str(p)],
                                                        Path(tmp) / f"{scenario}-{k}-{p}"),
                                     range(PERTURBED)))
                walks += cell
                cells.append(_cell(cell))
            rows.append(f"| {label} | " + " | ".join(cells) + " |")
    table = ["| scenario | " + " | ".join(CONTROLLERS) + " |",
             "| --- |" + " --- |" * len(CONTROLLERS), *rows]
    fell = sum(bool(m["fell"]) for m in walks)
    short = sum(m["steps_taken"] < m["steps_planned"] for m in walks)
    note = (f"{'No run fell' if not fell else f'{fell} of {len(walks)} runs fell'}; "
            f"{'every run took all its steps' if not short else f'{short} runs took fewer steps than planned'} "
            f"({walks[0]['steps_planned']}).")
    legend = ("ZMP RMS error sagittal / frontal (mm): the mean over the walks from the perturbed "
              f"starts 0 to {PERTURBED - 1} (`--perturb K`, the spawn pose tilted by about 1e-9 rad), "
              "in brackets their range (largest - smallest); perturbed start 0 is `lnhd simulate`'s "
              "own. Columns: " + "; ".join(f"{name}: {said}" for name, (_, said) in CONTROLLERS.items()))
    return [Block("table", "\n".join(table) + "\n\n" + legend + ". " + note)]


FALL = ["--scenario", "robots/scenarios/push.yaml", "--init", "random", "--learn", "all",
        "--trials", "3", "--seed", "2"]
NAMES = [*(a for path in EXPERT_ALL for a in ("--rules", path)), "--scenario",
         "robots/scenarios/payload.yaml", "--trials", "25", "--seed", "0"]


def train(options: list[str], out: Path) -> Path:
    """One ``lnhd train`` as a user types it; its folder."""
    subprocess.run([sys.executable, "-m", "lnhd_cli", "--quiet", "train", *options, "--out",
                    str(out)], check=True, cwd=ROOT)
    return out


def said(options: list[str]) -> str:
    """A command as docs/learning.md prints it (the expert's six files as the shell glob)."""
    words = " ".join(options)
    words = words.replace(" ".join(a for path in EXPERT_ALL for a in ("--rules", path)),
                          "--rules rules/*_expert.yaml")
    return f"lnhd train {words} --out OUT"


def fall_block(out: Path) -> Block:
    import csv

    with open(train(FALL, out) / "learning_curve.csv", newline="") as handle:
        curve = list(csv.DictReader(handle))
    planned = json.loads((out / "metrics.json").read_text())["evaluation"]["training"]["initial"][
        "steps_planned"]
    fell = [row for row in curve if row["fell"] == "1"]
    steps = sorted({int(row["steps"]) for row in fell})
    return Block("fall", f"`{said(FALL)}` falls on {len(fell)} of its {len(curve)} walks"
                         + (f" (at step {' or '.join(map(str, steps))} of {planned})" if fell else "")
                         + " and writes its learning curve.")


def names_block(out: Path) -> Block:
    """The learned sagittal gait-phase rules: per rule, its consequent's name and centre."""
    from lnhd_cli.fuzzy.engine import Engine
    from lnhd_cli.fuzzy.rulebase import load_rule_base

    learned = load_rule_base((train(NAMES, out) / "rules/sagittal_phase_expert.yaml").read_text())
    centres = Engine(learned).rule_centre
    shown = [f"{rule.antecedent['phase']} `{rule.consequent}` {1000 * c:+.2f}"
             for rule, c in zip(learned.rules, centres)]
    shared = {}
    for rule in learned.rules:
        shared.setdefault(rule.consequent, []).append(rule.antecedent["phase"])
    sharing = [f"{' and '.join(phases)} share `{term}`" for term, phases in shared.items()
               if len(phases) > 1]
    return Block("names", f"The learned `sagittal_phase_expert.yaml` of `{said(NAMES)}` reads, "
                          f"per phase: {', '.join(shown)} mm"
                          + (f" ({'; '.join(sharing)})" if sharing else "") + ".")


def training_blocks() -> list[Block]:
    with tempfile.TemporaryDirectory() as tmp:
        return [fall_block(Path(tmp) / "fall"), names_block(Path(tmp) / "names")]


FIGURES = {"biped": (biped_blocks, "The biped with each controller (`lnhd simulate`)",
                     "ZMP RMS error sagittal / frontal (mm) after the 0.6 s settle, each `lnhd "
                     "simulate --scenario robots/scenarios/SCENARIO.yaml --out DIR` with the "
                     "options the column's name stands for."),
           "training": (training_blocks, "Two training runs (`lnhd train`)",
                        "What docs/learning.md says of two runs of `lnhd train`.")}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("figures", choices=list(FIGURES))
    parser.add_argument("--out", default=None, help="default: docs/results/FIGURES.md")
    args = parser.parse_args()
    out = Path(args.out) if args.out else ROOT / "docs/results" / f"{args.figures}.md"
    command = f"python benchmarks/figures.py {args.figures}"
    blocks, title, intro = FIGURES[args.figures]
    write_results(out, args.figures, command, blocks(), options={},
                  sources=["benchmarks/figures.py"], title=title, intro=intro)
    print(f"wrote {out}", file=sys.stderr)


if __name__ == "__main__":
    main()
