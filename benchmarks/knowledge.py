"""Does knowledge pay? Starts compared by what learning costs a robot (issue 15, phase A).

    python benchmarks/knowledge.py learn --task dev_side --task dev_shove \
        --start lnhd=rules/start --start random=rules/start:random:all \
        --seeds 10 --walks 12 --out runs/knowledge/first.json
    python benchmarks/knowledge.py table runs/knowledge/first.json --against random
    python benchmarks/knowledge.py table base=runs/k2/base.json trust=runs/k2/trust.json --against base-lnhd
    python benchmarks/knowledge.py walk --task dev_side --start lnhd=rules/start

A *start* is ``NAME=DIR[:INIT[:LEARN]]``: every ``*.yaml`` balance rule base in DIR
(sorted), ``INIT`` rules|random (default rules), ``LEARN`` phase|all (default all).
A *task* is a scenario name in robots/scenarios/ (or a path). Experience logs are made by
``bash data/record_experience.sh`` (``lnhd train --record-dd``); ``build`` makes a start
from the expert's rule bases and pooled logs, ``walk`` walks starts, ``learn`` and ``table``
compare them.

``learn``: per start, task and seed, ``lnhd train``'s learner (fuzzy feedback) trained
on the task itself for ``--walks`` walks, never stopped early. Per run:

- walks to the target: the first walk without exploration at or below the target in
  both planes; the target is ``--target-factor`` (0.8) x the error-map UFRB's ZMP RMS
  error on that task (rules/start/sagittal.yaml + frontal.yaml, a walk without
  exploration). A run that never gets there counts as ``--walks`` + 1 (censored; the
  table says how many reached);
- cost: the mean over the first ``--cost-walks`` (10) walks, exploring ones included, of
  the walk's mean ZMP RMS error over the two planes (mm); a walk that falls costs
  ``--fall-cost`` (100 mm) instead;
- falls during learning.

``table``: per task, each start's means and, against the ``--against`` start, the
difference of the means with its 95 % bootstrap interval (seeds resampled, paired by
seed, 10,000 resamples, percentile interval); "no measurable difference" when the
interval holds 0.

Walks are deterministic for the same code and seed; the learner is the library's.
Design tasks only: robots/scenarios/heldout_*.yaml are refused unless --heldout.
"""

from __future__ import annotations

import argparse
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
FALL_COST_MM = 100.0


# ----------------------------------------------------------------------------- set-up
def task_path(task: str) -> Path:
    path = Path(task)
    if path.suffix in (".yaml", ".yml"):
        return path
    return ROOT / "robots" / "scenarios" / f"{task}.yaml"


def load_task(task: str):
    from lnhd_cli.robot.scenario import load_scenario

    path = task_path(task)
    return load_scenario(path.read_text(), str(path), path.parent)


def parse_start(spec: str) -> dict:
    name, _, rest = spec.partition("=")
    parts = rest.split(":")
    folder = parts[0]
    init = parts[1] if len(parts) > 1 and parts[1] else "rules"
    learn = parts[2] if len(parts) > 2 and parts[2] else "all"
    files = sorted(str(p) for p in (ROOT / folder).glob("*.yaml")) if (ROOT / folder).is_dir() \
        else [str(ROOT / f) for f in folder.split(",")]
    if not files:
        raise SystemExit(f"start {name}: no rule bases in {folder}")
    return {"name": name, "files": files, "init": init, "learn": learn,
            "texts": [Path(f).read_text() for f in files]}


def rule_bases(texts: list[str]):
    from lnhd_cli.fuzzy.rulebase import load_rule_base

    return [load_rule_base(t) for t in texts]


def error_map_texts() -> list[str]:
    return [(ROOT / f"rules/start/{n}.yaml").read_text() for n in ("sagittal", "frontal")]


def walk_split(bases, scenario, seed=None, perturbation=0) -> dict:
    """A walk without exploration: ZMP RMS (mm) over all scored ticks, while standing
    (phase -1) and while walking, the standing share of the scored time, the fall."""
    from lnhd_cli.learning.measures import phase_split
    from lnhd_cli.robot.controllers import FuzzyController
    from lnhd_cli.robot.gait import SETTLE
    from lnhd_cli.robot.simulate import walk

    walker, ticks = walk(scenario, FuzzyController(bases), seed=seed, perturbation=perturbation)
    split = phase_split(ticks, SETTLE)
    metrics = walker.metrics()
    after = [o for o, _ in ticks][1:]
    error = np.array([o.zmp_error for o in after])
    standing = np.array([o.zmp_defined and o.time >= SETTLE and o.phase < 0 for o in after])
    mm = lambda pair: [None if v is None else 1000 * v for v in pair]
    return {"all_mm": mm([metrics["zmp_rms_x_m"], metrics["zmp_rms_y_m"]]),
            "standing_mm": mm(split["standing_m"]), "walking_mm": mm(split["walking_m"]),
            "standing_mean_mm": (1000 * error[standing].mean(axis=0)).tolist() if standing.any() else None,
            "standing_share": split["standing_share"], "fell": bool(metrics["fell"]),
            "metrics_mm": mm([metrics["zmp_rms_x_m"], metrics["zmp_rms_y_m"]])}


# ----------------------------------------------------------------------------- one run
def run(job: dict) -> dict:
    """One training run on the task, plain data in and out."""
    from lnhd_cli.learning.train import Trainer
    from lnhd_cli.robot.scenario import Scenario
    from lnhd_cli.fuzzy.rulebase import load_rule_base

    scenario = Scenario.model_validate(job["scenario"])
    evaluation = load_rule_base((ROOT / "rules/evaluation.yaml").read_text())
    trainer = Trainer(rule_bases(job["texts"]), scenario, feedback="fuzzy", evaluation=evaluation,
                      init=job["init"], learn=job["learn"], seed=job["seed"],
                      trials=job["walks"], learner=job.get("learner", "garic"),
                      settings=job.get("settings"), perturbation=job["seed"]).fit()
    out = {k: job[k] for k in ("start", "task", "seed")}
    out["curve"] = [{"x_mm": None if r["zmp_rms_x_m"] is None else 1000 * r["zmp_rms_x_m"],
                     "y_mm": None if r["zmp_rms_y_m"] is None else 1000 * r["zmp_rms_y_m"],
                     "explored": r["explored"], "fell": r["fell"]} for r in trainer.curve_]
    if job.get("final_split"):
        out["final"] = walk_split(trainer.learned_rule_bases_, scenario, perturbation=job["seed"])
    if job.get("keep_rules"):
        out["learned"] = [b.to_yaml() for b in trainer.learned_rule_bases_]
    return out


def reference(task: str, seeds: int = 10) -> dict:
    """The error-map UFRB on the task (the target's base): the mean of its walks on walk
    seeds 0 .. seeds - 1 (the task's noise seed plus k, the perturbed start k), as the
    pipeline's; ``walks`` holds each."""
    scene = load_task(task)
    bases = rule_bases(error_map_texts())
    walked = [walk_split(bases, scene, seed=scene.seed + k, perturbation=k) for k in range(seeds)]
    mean = {key: [float(np.mean([w[key][i] for w in walked])) for i in (0, 1)]
            for key in ("all_mm", "standing_mm", "walking_mm", "metrics_mm")
            if all(w[key] is not None and None not in w[key] for w in walked)}
    return {**walked[0], **mean, "standing_share": float(np.mean([w["standing_share"] for w in walked])),
            "fell": any(w["fell"] for w in walked), "walks": walked}


# ----------------------------------------------------------------------------- measures
def measures(result: dict, target_mm, walks: int, cost_walks: int, fall_cost: float) -> dict:
    """The library's measures (lnhd_cli.learning.measures) of one run's curve."""
    from lnhd_cli.learning.measures import learning_cost, walks_to_target

    curve = [{"trial": i + 1, "explored": r["explored"], "fell": r["fell"],
              "zmp_rms_x_m": None if r["x_mm"] is None else r["x_mm"] / 1000,
              "zmp_rms_y_m": None if r["y_mm"] is None else r["y_mm"] / 1000}
             for i, r in enumerate(result["curve"])]
    first = walks_to_target(curve, [t / 1000 for t in target_mm])
    return {"walks": first if first is not None else walks + 1, "reached": first is not None,
            "cost": 1000 * learning_cost(curve, cost_walks, fall_cost / 1000),
            "falls": int(sum(r["fell"] for r in curve)),
            "first_mm": [result["curve"][0]["x_mm"], result["curve"][0]["y_mm"]],
            "last_mm": [result["curve"][-1]["x_mm"], result["curve"][-1]["y_mm"]]}


# ----------------------------------------------------------------------------- commands
def cmd_learn(args) -> None:
    from lnhd_cli.learning.learner import parse_settings

    starts = [parse_start(s) for s in args.start]
    for task in args.task:
        if "heldout_" in Path(task).name and not args.heldout:
            raise SystemExit(f"{task}: held out; design on the other tasks (or --heldout)")
    tasks = {t: load_task(t) for t in args.task}
    jobs = [{"start": s["name"], "texts": s["texts"], "init": s["init"], "learn": s["learn"],
             "task": t, "scenario": scene.model_dump(), "seed": seed, "walks": args.walks,
             "final_split": args.final_split, "keep_rules": args.keep_rules,
             "learner": args.learner, "settings": parse_settings(args.set)}
            for t, scene in tasks.items() for s in starts for seed in range(args.seeds)]
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        refs = dict(zip(tasks, pool.map(reference, list(tasks), [args.seeds] * len(tasks))))
        results = []
        for i, r in enumerate(pool.map(run, jobs), 1):
            results.append(r)
            print(f"\r{i}/{len(jobs)}", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    data = {"args": {k: v for k, v in vars(args).items() if k != "func"},
            "starts": [{k: s[k] for k in ("name", "files", "init", "learn")} for s in starts],
            "references": refs, "results": results}
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(data, indent=1))
    print_table(data, args.against or starts[-1]["name"], args.target_factor, args.cost_walks,
                args.fall_cost)


def print_table(data: dict, against: str, factor: float, cost_walks: int, fall_cost: float) -> None:
    print("\n".join(table_lines(data, against, factor, cost_walks, fall_cost)))


def table_lines(data: dict, against: str, factor: float, cost_walks: int, fall_cost: float) -> list[str]:
    """The ``table`` command's Markdown: per task a heading line and a table."""
    from lnhd_cli.learning.measures import bootstrap_difference, verdict  # the pipeline's

    lines = []
    print = lines.append  # noqa: A001 (the table below was printed line by line)
    rng = np.random.default_rng(0)
    walks = data["args"]["walks"]
    names = [s["name"] for s in data["starts"]]
    for task, ref in data["references"].items():
        target = [factor * v for v in ref["metrics_mm"]]
        print(f"\n## {task}: error-map UFRB {ref['metrics_mm'][0]:.1f} / {ref['metrics_mm'][1]:.1f} mm, "
              f"target {target[0]:.1f} / {target[1]:.1f} mm; standing {ref['standing_share']:.0%} of the "
              f"scored time at {ref['standing_mm'][0]:.1f} / {ref['standing_mm'][1]:.1f} mm")
        per = {}
        for name in names:
            runs = sorted((r for r in data["results"] if r["task"] == task and r["start"] == name),
                          key=lambda r: r["seed"])
            per[name] = [measures(r, target, walks, cost_walks, fall_cost) for r in runs]
        print("| start | first walk (mm) | reached | walks to target | cost, first "
              f"{cost_walks} walks (mm) | falls | last walk (mm) | walks vs {against} | cost vs {against} |")
        print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
        base = per[against]
        for name in names:
            m = per[name]
            w = np.array([x["walks"] for x in m], float)
            c = np.array([x["cost"] for x in m])
            first = np.array([x["first_mm"] for x in m], float).mean(axis=0)
            last = np.array([[np.nan if v is None else v for v in x["last_mm"]] for x in m]).mean(axis=0)
            cells = []
            if name != against:
                for mine, theirs in ((w, np.array([x["walks"] for x in base], float)),
                                     (c, np.array([x["cost"] for x in base]))):
                    d, lo, hi = bootstrap_difference(mine, theirs, rng)
                    rel = d / theirs.mean()
                    cells.append(f"{d:+.1f} [{lo:+.1f}, {hi:+.1f}] ({rel:+.0%}; {verdict(lo, hi)})")
            else:
                cells = ["-", "-"]
            print(f"| {name} | {first[0]:.1f} / {first[1]:.1f} | {sum(x['reached'] for x in m)}/{len(m)} | "
                  f"{w.mean():.1f} | {c.mean():.1f} | {sum(x['falls'] for x in m)} | "
                  f"{last[0]:.1f} / {last[1]:.1f} | {cells[0]} | {cells[1]} |")
    return lines


def merged_runs(files: list[str]) -> dict:
    """Several ``learn`` files as one: ``NAME=FILE`` renames that file's starts to NAME (one
    start) or NAME-START (several), so that runs of other learner settings, each its own
    file, compare in one table. The references (targets) are the first file's: every file
    must have walked the same tasks with the same code for the error maps."""
    data: dict | None = None
    for spec in files:
        prefix, _, path = spec.rpartition("=") if "=" in spec else ("", "", spec)
        part = json.loads(Path(path).read_text())
        several = len(part["starts"]) > 1

        def renamed(name: str) -> str:
            return name if not prefix else f"{prefix}-{name}" if several else prefix
        starts = [dict(start, name=renamed(start["name"])) for start in part["starts"]]
        results = [dict(run, start=renamed(run["start"])) for run in part["results"]]
        if data is None:
            data = dict(part, starts=starts, results=results)
        else:
            data["starts"] += starts
            data["results"] += results
    return data


def cmd_table(args) -> None:
    data = merged_runs(args.file)
    against = args.against or data["starts"][-1]["name"]
    lines = table_lines(data, against, args.target_factor, args.cost_walks, args.fall_cost)
    print("\n".join(lines))
    if args.results:
        write_table_results(args, data, against, lines)


def write_table_results(args, data: dict, against: str, lines: list[str]) -> None:
    """The table as a results file (docs/cli.md, "Results files"): the code's fingerprint,
    this script and the tasks' files among its sources (a task outside the shipped files is
    not in the fingerprint's inputs)."""
    sys.path.insert(0, str(ROOT))
    from lnhd_cli.experiments.results import Block, write_results

    tasks = [task_path(t) for t in data["args"]["task"]]
    sources = ["benchmarks/knowledge.py"] + [str(t.resolve().relative_to(ROOT)) for t in tasks
                                             if t.resolve().is_relative_to(ROOT)]
    learn = data["args"]
    runs = []  # the learn command of each file, as its args record it
    for spec in args.file:
        part = json.loads(Path(spec.rpartition("=")[2]).read_text())["args"]
        runs.append(" ".join(["python benchmarks/knowledge.py learn",
                              *(f"--task {t}" for t in part["task"]),
                              *(f"--start {s}" for s in part["start"]),
                              *(f"--set {kv}" for kv in part.get("set") or []),
                              f"--seeds {part['seeds']}", f"--walks {part['walks']}",
                              f"--out {part['out']}"]))
    command = " && ".join([*runs, " ".join(["python benchmarks/knowledge.py table", *args.file,
                                            f"--against {against}",
                                            f"--results {args.results}"])])
    # each task's heading (printed after a blank line) as a bold line apart from its table,
    # so that a quote of the block sits inside any section of a document
    text = "\n".join(f"\n**{line[4:]}**\n" if line.startswith("\n## ") else line
                     for line in lines).strip()
    write_results(args.results, Path(args.results).stem, command, [Block("table", text)],
                  options={"learn": {k: learn[k] for k in ("task", "start", "seeds", "walks",
                                                          "target_factor", "cost_walks",
                                                          "fall_cost")},
                           "against": against},
                  sources=sources, title="Starts compared by what learning costs a robot",
                  intro="`python benchmarks/knowledge.py learn` then `table` (its module "
                        "docstring defines every column); ZMP RMS error in mm, sagittal / "
                        "frontal.")


def pooled_log(files: list[str]) -> str:
    """Several DD logs with the same columns as one (metadata of the first)."""
    texts = [Path(f).read_text() for f in files]
    head = [l for l in texts[0].splitlines() if l.startswith("#")]
    header = next(l for l in texts[0].splitlines() if not l.startswith("#"))
    body = []
    for t in texts:
        lines = [l for l in t.splitlines() if not l.startswith("#")]
        if lines[0] != header:
            raise SystemExit("logs with other columns")
        body += lines[1:]
    return "\n".join(head + [header] + body) + "\n"


def residual_log(text: str, bases) -> str:
    """The log with the given rule bases' outputs taken off each plane's command: what the
    other parts of the controller added."""
    import csv
    import io

    from lnhd_cli.fuzzy.engine import Engine
    from lnhd_cli.robot.channels import CHANNEL_NAMES, Wiring

    lines = text.splitlines()
    meta = [l for l in lines if l.startswith("#")]
    rows = list(csv.reader(l for l in lines if not l.startswith("#")))
    header, body = rows[0], rows[1:]
    col = {n: i for i, n in enumerate(header)}
    parts = [(Engine(b), Wiring.of(b)) for b in bases]
    plane_col = [col["swing"], col["sway"]]
    out = []
    for row in body:
        channels = [float(row[col[n]]) for n in CHANNEL_NAMES]
        values = list(row)
        for engine, wiring in parts:
            inputs, sign = wiring.inputs(channels)
            v = engine.evaluate_one(*inputs)
            if v == v:
                c = plane_col[wiring.plane]
                values[c] = repr(float(values[c]) - sign * v)
        out.append(",".join(values))
    return "\n".join(meta + [",".join(header)] + out) + "\n"


def cmd_build(args) -> None:
    """A start: per expert part, the NFRB of the pooled logs, alone or fused with the expert."""
    from lnhd_cli.fuzzy.rulebase import load_rule_base
    from lnhd_cli.knowledge.extract import RuleExtractor
    from lnhd_cli.knowledge.fuse import fuse
    from lnhd_cli.knowledge.logs import read_log_in_frame

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    sources = [pooled_log(group.split(",")) for group in args.log]
    if args.minus:
        minus = rule_bases([Path(f).read_text() for f in args.minus.split(",")])
        sources = [residual_log(t, minus) for t in sources]
    for path in sorted(Path(args.expert).glob("*.yaml")):
        expert = load_rule_base(path.read_text(), str(path))
        if args.only and path.stem not in args.only.split(","):
            (out / path.name).write_text(expert.to_yaml())
            continue
        nfrbs = []
        for text in sources:
            log = read_log_in_frame(text, "pooled", expert)
            nfrbs.append(RuleExtractor(method=args.method, aggregate=args.aggregate,
                                       threshold=args.threshold).fit(log, expert).rule_base_)
        bases = ([expert] if args.with_expert else []) + nfrbs
        if len(bases) == 1:
            result = bases[0]
        else:
            labels = (["expert"] if args.with_expert else []) + [f"data{i}" for i in range(len(nfrbs))]
            kwargs = {"alpha": args.alpha} if args.op == "wavg" and len(bases) == 2 else {}
            if args.op == "wavg" and len(bases) > 2:
                kwargs = {"weights": [1.0] * len(bases)}
            result, report = fuse(bases, labels, op=args.op, fill="nearest" if args.fill else None,
                                  normalize=args.normalize, **kwargs)
        (out / path.name).write_text(result.to_yaml())
        print(f"{path.stem}: {len(result.rules)} rules", file=sys.stderr)


def cmd_walk(args) -> None:
    starts = [parse_start(s) for s in args.start]
    print("| task | start | all (mm) | walking (mm) | standing (mm) | standing mean (mm) | share | fell |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for task in args.task:
        if "heldout_" in Path(task).name and not args.heldout:
            raise SystemExit(f"{task}: held out")
        scene = load_task(task)
        for s in starts:
            bases = rule_bases(s["texts"])
            if args.as_learned:
                from lnhd_cli.learning.actor import as_wavg
                bases = [as_wavg(b) for b in bases]
            w = walk_split(bases, scene)
            f = lambda v: "-" if v is None or v[0] is None else f"{v[0]:.1f} / {v[1]:.1f}"
            print(f"| {task} | {s['name']} | {f(w['all_mm'])} | {f(w['walking_mm'])} | "
                  f"{f(w['standing_mm'])} | {f(w['standing_mean_mm'])} | {w['standing_share']:.2f} | "
                  f"{w['fell']} |", flush=True)


def transfer_run(job: dict) -> dict:
    """Train on job["train"] (learn phase, 25 walks by default), walk the kept rules on each task."""
    from lnhd_cli.fuzzy.rulebase import load_rule_base
    from lnhd_cli.learning.train import Trainer
    from lnhd_cli.robot.scenario import Scenario

    scenario = Scenario.model_validate(job["scenario"])
    evaluation = load_rule_base((ROOT / "rules/evaluation.yaml").read_text())
    trainer = Trainer(rule_bases(job["texts"]), scenario, feedback="fuzzy", evaluation=evaluation,
                      learn="phase", seed=job["seed"], trials=job["walks"], learner=job["learner"],
                      settings=job["settings"], perturbation=job["seed"]).fit()
    scenes = {t: Scenario.model_validate(s) for t, s in job["tasks"].items()}
    walks = {t: walk_split(trainer.learned_rule_bases_, scene, seed=scene.seed + job["seed"],
                           perturbation=job["seed"]) for t, scene in scenes.items()}
    return {"seed": job["seed"], "kept_trial": trainer.kept_trial_, "walks": walks,
            "changed": [a.to_yaml() != b.to_yaml() for a, b in
                        zip(trainer.learned_rule_bases_, trainer.initial_rule_bases_)]}


def cmd_transfer(args) -> None:
    """The pipeline's transfer table on design tasks: the start trained on --train, walked on
    each --task without exploration; change against the error map per plane, standing error."""
    from lnhd_cli.learning.learner import parse_settings

    start = parse_start(args.start)
    tasks = {t: load_task(t) for t in args.task}
    for t in args.task:
        if "heldout_" in Path(t).name:
            raise SystemExit(f"{t}: held out")
    jobs = [{"texts": start["texts"], "scenario": load_task(args.train).model_dump(), "seed": seed,
             "walks": args.walks, "learner": args.learner, "settings": parse_settings(args.set),
             "tasks": {t: s.model_dump() for t, s in tasks.items()}} for seed in range(args.seeds)]
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        refs = dict(zip(tasks, pool.map(reference, list(tasks), [args.seeds] * len(tasks))))
        befores = dict(zip(tasks, pool.map(walk_split, [rule_bases(start["texts"])] * len(tasks),
                                           list(tasks.values()))))
        results = list(pool.map(transfer_run, jobs))
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps({"args": {k: v for k, v in vars(args).items() if k != "func"},
                               "references": refs, "before": befores, "results": results}, indent=1))
    changed = sum(any(r["changed"]) for r in results)
    print(f"{args.start} trained {args.walks} walks on {args.train}, {args.seeds} seeds "
          f"(rules changed in {changed}); kept walk mean {np.mean([r['kept_trial'] for r in results]):.1f}")
    print("| task | error map (mm) | before: change | after: change (mm) | after: change | "
          "standing after (mm) | falls |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for t in tasks:
        ref = np.array(refs[t]["all_mm"])
        before = np.array(befores[t]["all_mm"])
        after = np.array([r["walks"][t]["all_mm"] for r in results], float)
        standing = np.array([r["walks"][t]["standing_mm"] for r in results], float)
        falls = sum(r["walks"][t]["fell"] for r in results)
        ch = lambda v: f"{100 * (v[0] / ref[0] - 1):+.0f} / {100 * (v[1] / ref[1] - 1):+.0f} %"
        print(f"| {t} | {ref[0]:.1f} / {ref[1]:.1f} | {ch(before)} | {after.mean(0)[0]:.1f} / "
              f"{after.mean(0)[1]:.1f} | {ch(after.mean(0))} | {standing.mean(0)[0]:.1f} / "
              f"{standing.mean(0)[1]:.1f} | {falls} |")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(required=True)
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--target-factor", type=float, default=0.8)
    common.add_argument("--cost-walks", type=int, default=10)
    common.add_argument("--fall-cost", type=float, default=FALL_COST_MM)
    common.add_argument("--against", default=None, help="the start the others are compared with")
    learn = sub.add_parser("learn", parents=[common])
    learn.add_argument("--task", action="append", required=True)
    learn.add_argument("--start", action="append", required=True)
    learn.add_argument("--seeds", type=int, default=10)
    learn.add_argument("--walks", type=int, default=12)
    learn.add_argument("--workers", type=int, default=2)
    learn.add_argument("--out", required=True)
    learn.add_argument("--heldout", action="store_true")
    learn.add_argument("--final-split", action="store_true", help="walk the kept rules once more, "
                       "split into standing and walking error")
    learn.add_argument("--keep-rules", action="store_true")
    learn.add_argument("--learner", default="garic", help="the learner (lnhd train --learner)")
    learn.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                       help="a learner setting (lnhd train --set), repeated")
    learn.set_defaults(func=cmd_learn)
    transfer = sub.add_parser("transfer")
    transfer.add_argument("--start", required=True)
    transfer.add_argument("--train", default="payload")
    transfer.add_argument("--task", action="append", required=True)
    transfer.add_argument("--seeds", type=int, default=10)
    transfer.add_argument("--walks", type=int, default=25)
    transfer.add_argument("--workers", type=int, default=2)
    transfer.add_argument("--learner", default="garic")
    transfer.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    transfer.add_argument("--out", required=True)
    transfer.set_defaults(func=cmd_transfer)
    table = sub.add_parser("table", parents=[common])
    table.add_argument("file", nargs="+", metavar="[NAME=]FILE",
                       help="learn files; NAME= renames the file's starts (several files: one table)")
    table.add_argument("--results", metavar="FILE",
                       help="also write the table as a results file (docs/cli.md, \"Results files\")")
    table.set_defaults(func=cmd_table)
    walk = sub.add_parser("walk", parents=[common])
    walk.add_argument("--task", action="append", required=True)
    walk.add_argument("--start", action="append", required=True)
    walk.add_argument("--heldout", action="store_true")
    walk.add_argument("--as-learned", action="store_true", help="every rule base with wavg, as the "
                      "learner walks it (--learn all)")
    walk.set_defaults(func=cmd_walk)
    build = sub.add_parser("build")
    build.add_argument("--expert", required=True, help="folder of the expert's rule bases (the schemas)")
    build.add_argument("--log", action="append", default=[], help="comma-separated DD logs pooled "
                       "into one source; repeat for several sources")
    build.add_argument("--with-expert", action="store_true")
    build.add_argument("--op", default="wavg")
    build.add_argument("--method", default="direct")
    build.add_argument("--aggregate", default="sum")
    build.add_argument("--threshold", type=float, default=0.5)
    build.add_argument("--fill", action="store_true")
    build.add_argument("--normalize", action="store_true")
    build.add_argument("--minus", default=None, help="comma-separated rule bases whose outputs are "
                       "taken off the logs' commands before extraction")
    build.add_argument("--alpha", type=float, default=0.5)
    build.add_argument("--only", default=None, help="parts built from the logs; the others stay the expert's")
    build.add_argument("--out", required=True)
    build.set_defaults(func=cmd_build)
    args = parser.parse_args(argv)
    args.func(args)


if __name__ == "__main__":
    main()
