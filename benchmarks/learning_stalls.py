"""Why learning barely moves a good start: a look inside GARIC's walks (issue 23, item 1).

    python benchmarks/learning_stalls.py --task payload:phase --task dev_stretch:all \
        --seeds 10 --walks 10 --results docs/results/learning_stalls.md

A *task* is ``NAME[:LEARN]``: a scenario in robots/scenarios/ (or a path) and the rule
bases learned there (``phase``, as ``lnhd train`` by default, or ``all``, as the
pipeline's held-out tasks). Each seed trains the shipped start (rules/start) there with
the default learner and fuzzy feedback for ``--walks`` walks, its walks' perturbed start
the seed, as benchmarks/knowledge.py does. Per task, over every seed:

- *explored walks better*: the share of exploring walks (SAM's perturbation held over a
  walk) that scored below the walk without exploration before them (score: the mean of
  the two planes' ZMP RMS error);
- *walks without exploration that beat the best*: the share of walks after the first that
  set a new best (the others send GARIC back to the best centres, ``anchor_best``);
- *per-walk moves* (mm, mean over the learned consequents and the walks): the critic's
  step towards its predicted best centres, SAM's step, the move made (their sum clipped
  to ``max_step`` and to the output's range), and the share of consequent moves that
  ``max_step`` clipped;
- *at a range end*: the share of the learned consequents whose centre sits at an end of
  its output's range after the walk (no learner moves it further outward);
- *ticks at the hip-shift bound*: the share of scored ticks whose summed command (every
  rule base) reaches the walker's bound in a plane, and their share of the walk's squared
  ZMP error in that plane: error no rule output can still lower there by pushing further;
- *ticks faster than the rate limit*: the share of scored ticks whose command changed by
  more than the rate limit allows in one tick (the hip shift then lags the rules).
"""

from __future__ import annotations

import argparse
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))

from knowledge import load_task, task_path  # noqa: E402  (the same tasks as knowledge.py)


def run(job: dict) -> dict:
    """One training run with a look at every walk; plain data in and out."""
    from lnhd_cli.fuzzy.rulebase import load_rule_base
    from lnhd_cli.learning.train import Callback, Trainer
    from lnhd_cli.robot.controllers import FuzzyController
    from lnhd_cli.robot.scenario import Scenario
    from lnhd_cli.robot.walker import RATE_LIMIT, shift_bounds

    scenario = Scenario.model_validate(job["scenario"])
    start = [load_rule_base(Path(f).read_text()) for f in job["files"]]
    evaluation = load_rule_base((ROOT / "rules/evaluation.yaml").read_text())
    bound = np.array(shift_bounds(scenario.biped))
    tick = 1.0 / scenario.control_rate
    rate = RATE_LIMIT * np.array(scenario.biped.scale) * tick  # m per tick
    walks = []

    class Look(Callback):
        best = None

        def on_walk(self, trainer, walk):
            agent = trainer.learner_.agent
            explored = walk.proposal.explored
            row = {"trial": walk.trial, "explored": bool(explored), "score": walk.score,
                   "fell": walk.fell}
            if not explored:
                row["new_best"] = self.best is None or walk.score < self.best
                self.best = walk.score if row["new_best"] else self.best
            parts = agent.last_update
            if parts is not None:
                limit = agent.settings.max_step * agent.unit
                wanted = parts.critic + parts.sam
                row["critic_mm"] = 1000 * float(np.abs(parts.critic).mean())
                row["sam_mm"] = 1000 * float(np.abs(parts.sam).mean())
                row["applied_mm"] = 1000 * float(np.abs(parts.applied).mean())
                row["clipped"] = float(np.mean(np.abs(wanted) > limit))
            ends = []
            for actor, centres in zip(agent.actors, agent.split(agent.centres)):
                lo, hi = actor.template.output.range
                ends += (np.minimum(centres - lo, hi - centres) <= actor.quantum).tolist()
            row["at_end"] = float(np.mean(ends))
            controller = FuzzyController(walk.proposal.rule_bases)  # as the walk added them
            command = np.array([controller.command(row) for row in walk.channels])
            counted = walk.counted
            error2 = walk.error ** 2
            at_bound = np.abs(command) >= bound - 1e-12
            fast = np.abs(np.diff(command, axis=0, prepend=command[:1])) > rate + 1e-12
            row["at_bound"] = [float(at_bound[counted, p].mean()) for p in (0, 1)]
            row["at_bound_error"] = [float(error2[counted & at_bound[:, p], p].sum()
                                           / max(error2[counted, p].sum(), 1e-30)) for p in (0, 1)]
            row["fast"] = [float(fast[counted, p].mean()) for p in (0, 1)]
            walks.append(row)
            return True

    Trainer(start, scenario, feedback="fuzzy", evaluation=evaluation, learn=job["learn"],
            seed=job["seed"], trials=job["walks"], perturbation=job["seed"]).fit(
        callbacks=[Look()])
    return {"task": job["task"], "seed": job["seed"], "walks": walks}


def summary(runs: list[dict]) -> dict:
    """A task's figures over its runs (the module doc)."""
    walks = [w for r in runs for w in r["walks"]]
    better = []
    for r in runs:
        last = None
        for w in r["walks"]:
            if w["explored"] and last is not None:
                better.append(w["score"] < last)
            if not w["explored"]:
                last = w["score"]
    steady = [w["new_best"] for w in walks if not w["explored"] and w["trial"] > 1]
    updated = [w for w in walks if "critic_mm" in w]
    mean = lambda key: float(np.mean([w[key] for w in updated])) if updated else float("nan")
    per_plane = lambda key: np.mean([w[key] for w in walks], axis=0).tolist()
    return {"explored": len(better), "explored_better": float(np.mean(better)) if better else None,
            "steady": len(steady), "new_best": float(np.mean(steady)) if steady else None,
            "critic_mm": mean("critic_mm"), "sam_mm": mean("sam_mm"),
            "applied_mm": mean("applied_mm"), "clipped": mean("clipped"),
            "at_end": float(np.mean([w["at_end"] for w in walks])),
            "at_bound": per_plane("at_bound"), "at_bound_error": per_plane("at_bound_error"),
            "fast": per_plane("fast"), "falls": sum(w["fell"] for w in walks)}


def table_lines(data: dict) -> list[str]:
    pct = lambda v: "-" if v is None else f"{100 * v:.0f} %"
    planes = lambda v: f"{100 * v[0]:.1f} / {100 * v[1]:.1f} %"
    lines = ["| task (learned) | explored walks better | walks that beat the best | critic's step "
             "(mm) | SAM's step (mm) | move made (mm) | moves clipped | consequents at a range "
             "end | ticks at the hip-shift bound | their share of the squared error | ticks "
             "faster than the rate limit | falls |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for spec, s in data["summaries"].items():
        lines.append(
            f"| {spec} | {pct(s['explored_better'])} of {s['explored']} | {pct(s['new_best'])} "
            f"of {s['steady']} | {s['critic_mm']:.3f} | {s['sam_mm']:.3f} | "
            f"{s['applied_mm']:.3f} | {pct(s['clipped'])} | {pct(s['at_end'])} | "
            f"{planes(s['at_bound'])} | {planes(s['at_bound_error'])} | {planes(s['fast'])} | "
            f"{s['falls']} |")
    return lines


def write_table_results(args, data: dict, lines: list[str]) -> None:
    from lnhd_cli.experiments.results import Block, write_results

    tasks = [task_path(spec.partition(":")[0]) for spec in args.task]
    sources = ["benchmarks/learning_stalls.py", "lnhd_cli/learning/garic.py"] + [
        str(t.resolve().relative_to(ROOT)) for t in tasks if t.resolve().is_relative_to(ROOT)]
    command = " ".join(["python benchmarks/learning_stalls.py",
                        *(f"--task {t}" for t in args.task), f"--seeds {args.seeds}",
                        f"--walks {args.walks}", f"--results {args.results}"])
    write_results(args.results, Path(args.results).stem, command,
                  [Block("table", "\n".join(lines))],
                  options={"task": args.task, "seeds": args.seeds, "walks": args.walks},
                  sources=sources, title="A look inside GARIC's walks from the shipped start",
                  intro="`python benchmarks/learning_stalls.py` (its module docstring defines "
                        "every column; two figures per cell: sagittal / frontal).")


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", action="append", required=True, metavar="NAME[:LEARN]")
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--walks", type=int, default=10)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", default=None, help="every walk's figures as JSON")
    parser.add_argument("--results", default=None, help="the table as a results file")
    args = parser.parse_args(argv)
    files = sorted(str(p) for p in (ROOT / "rules/start").glob("*.yaml"))
    jobs = []
    for spec in args.task:
        name, _, learn = spec.partition(":")
        if learn not in ("", "phase", "all"):
            raise SystemExit(f"{spec}: LEARN must be phase or all")
        if "heldout_" in Path(name).name:
            raise SystemExit(f"{name}: held out; look at design tasks")
        scene = load_task(name).model_dump()
        jobs += [{"task": spec, "scenario": scene, "files": files, "learn": learn or "phase",
                  "seed": seed, "walks": args.walks} for seed in range(args.seeds)]
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        runs = list(pool.map(run, jobs))
    data = {"runs": runs, "summaries": {spec: summary([r for r in runs if r["task"] == spec])
                                        for spec in args.task}}
    if args.out:
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        Path(args.out).write_text(json.dumps(data, indent=1))
    lines = table_lines(data)
    print("\n".join(lines))
    if args.results:
        write_table_results(args, data, lines)


if __name__ == "__main__":
    main()
