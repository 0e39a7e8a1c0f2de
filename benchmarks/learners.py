"""Learners compared from the same start on the same tasks (issue 23, items 2 to 4).

    python benchmarks/learners.py --task payload --task dev_stretch --task dev_lift \
        --task dev_nudge --task dev_descent --start lnhd=rules/start \
        --learner garic --learner random_search --seeds 10 --walks 10 \
        --out runs/learners --results docs/results/learners.md

Each ``--learner`` is ``NAME`` or ``LABEL=NAME[:KEY=VALUE,...]`` (a registered learner and
settings, as ``lnhd train --learner NAME --set KEY=VALUE``). Per learner this runs
``benchmarks/knowledge.py learn`` (every start, task and seed, fuzzy feedback, walks never
stopped early) into ``OUT/LABEL.json``, reusing a file made with the same arguments on the
same code (``OUT/LABEL.code``: a digest of lnhd_cli, but the other learners' modules, and
knowledge.py), then
``table`` per start: each learner against the first one from that start (walks to the
target, cost of the first walks, falls, last walk; 95 % bootstrap intervals, seeds
paired). The columns are defined in benchmarks/knowledge.py. With a start labelled
``random`` beside others (the held-out comparison of docs/learning.md), a ``goals-START``
block per other start holds issue 23's goals on walks to the target, each learner against
itself from the random start (``goal_lines``), and the goal against no control: the rules
each learner holds after its walks against every task walked without control on the
reference's ten walk seeds (``no_control``, walked anew each time: 80 short walks).
``--ppo JSON`` adds the runs of
``benchmarks/ppo.py --measure --residual`` on the same tasks as a row of the first start's
block, measured as the learners are (its first ``--walks`` walks, every one counted).
"""

from __future__ import annotations

import argparse
import contextlib
import hashlib
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))

import knowledge  # noqa: E402  (the runs and the table are knowledge.py's)


def parse_learner(spec: str) -> tuple[str, str, list[str]]:
    """``LABEL=NAME:K=V,...`` as (label, name, ["K=V", ...])."""
    label, equals, rest = spec.partition("=")
    if not equals or ":" in label:
        label, rest = "", spec
    name, _, settings = rest.partition(":")
    pairs = [p for p in settings.split(",") if p]
    return label or name, name, pairs


def learn_args(args, name: str, pairs: list[str], out: Path) -> list[str]:
    argv = ["learn", *(a for t in args.task for a in ("--task", t)),
            *(a for s in args.start for a in ("--start", s)), "--seeds", str(args.seeds),
            "--walks", str(args.walks), "--workers", str(args.workers), "--learner", name,
            *(a for p in pairs for a in ("--set", p)), "--out", str(out)]
    return argv + (["--heldout"] if args.heldout else [])


def code_digest(learner: str) -> str:
    """A digest of every source a run of ``learner`` rests on: the library but the other
    learners' modules (imported only when chosen), and benchmarks/knowledge.py."""
    from lnhd_cli.learning import learner as registry

    module = lambda name: registry.LEARNERS[name].partition(":")[0]
    mine = {module(learner), registry.__name__}  # the registry's module is everyone's
    others = {ROOT / (module(n).replace(".", "/") + ".py") for n in registry.LEARNERS
              if module(n) not in mine}
    digest = hashlib.sha256()
    for path in sorted((ROOT / "lnhd_cli").rglob("*.py")) + [ROOT / "benchmarks/knowledge.py"]:
        if path not in others:
            digest.update(str(path.relative_to(ROOT)).encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()


def same_run(path: Path, wanted: dict, code: str) -> bool:
    """Was ``path`` written by ``knowledge.py learn`` with these arguments (workers aside)
    on this code (its ``.code`` file beside it)?"""
    stamp = path.with_suffix(".code")
    if not path.exists() or not stamp.exists() or stamp.read_text() != code:
        return False
    made = json.loads(path.read_text())["args"]
    return all(made.get(k) == v for k, v in wanted.items())


GOAL_MEDIAN = 5  # issue 23: median walks to the target from a knowledge start at most this
GOAL_SHARE = 1 / 3  # and at most this share of a random start's walks (interval excluding 0)
GOAL_TASKS = 6  # on at least this many of the eight held-out tasks


def no_control_walk(job: tuple[str, int]) -> list[float]:
    """The task walked without control on walk seed ``k`` (the task's noise seed plus k, the
    perturbed start k, as the error map's reference walks): ZMP RMS (mm) per plane, a fall
    counting knowledge.FALL_COST_MM in both."""
    from lnhd_cli.robot.controllers import NoController
    from lnhd_cli.robot.simulate import walk

    task, k = job
    scene = knowledge.load_task(task)
    walker, _ = walk(scene, NoController(), seed=scene.seed + k, perturbation=k)
    m = walker.metrics()
    if m["fell"] or m["zmp_rms_x_m"] is None or m["zmp_rms_y_m"] is None:
        return [knowledge.FALL_COST_MM] * 2
    return [1000 * m["zmp_rms_x_m"], 1000 * m["zmp_rms_y_m"]]


def no_control(tasks: list[str], seeds: int, workers: int) -> dict[str, list[list[float]]]:
    """Each task without control, walk seeds 0 .. seeds - 1 (:func:`no_control_walk`)."""
    from concurrent.futures import ProcessPoolExecutor

    jobs = [(task, k) for task in tasks for k in range(seeds)]
    with ProcessPoolExecutor(max_workers=workers) as pool:
        walked = list(pool.map(no_control_walk, jobs))
    return {task: [w for (t, _), w in zip(jobs, walked) if t == task] for task in tasks}


def held_errors(run: dict, walks: int) -> list[float]:
    """The error (mm per plane) of the rules a run holds after ``walks`` walks: its last walk
    among them without exploration (a fall, or an unmeasured plane, counts
    knowledge.FALL_COST_MM)."""
    held = [w for w in run["curve"][:walks] if not w["explored"]][-1]
    if held["fell"] or held["x_mm"] is None or held["y_mm"] is None:
        return [knowledge.FALL_COST_MM] * 2
    return [held["x_mm"], held["y_mm"]]


def goal_lines(data: dict, labels: list[str], start: str, against: str = "random",
               bare: dict[str, list[list[float]]] | None = None) -> list[str]:
    """Issue 23's goals for each learner from ``start`` against the same learner from the
    random start ``against``: per task the median walks to the target (a run that never got
    there counts as walks + 1, shown as ``>W``), the ratio of the mean walks with the paired
    bootstrap interval of their difference, and the falls; then per learner how many tasks
    meet each goal. ``data`` is the merged runs, starts named ``LABEL-START``. With ``bare``
    (:func:`no_control`), a second table: the error of the rules each learner holds after
    the walks (:func:`held_errors`) against the task without control, unpaired intervals."""
    from lnhd_cli.learning.measures import bootstrap_difference, bootstrap_unpaired, verdict

    rng = np.random.default_rng(0)
    walks = data["args"]["walks"]
    tasks = list(data["references"])

    def per_run(label: str, which: str, task: str) -> list[dict]:
        target = [0.8 * v for v in data["references"][task]["metrics_mm"]]
        runs = sorted((r for r in data["results"] if r["task"] == task
                       and r["start"] == f"{label}-{which}"), key=lambda r: r["seed"])
        return [knowledge.measures(r, target, walks, 10, knowledge.FALL_COST_MM) for r in runs]

    def median(values) -> str:
        m = float(np.median(values))
        return f">{walks}" if m > walks else f"{m:g}"

    lines = [f"| task | {' | '.join(labels)} |", "| --- |" + " --- |" * len(labels)]
    met = {label: {"median": 0, "share": 0, "falls": 0} for label in labels}
    for task in tasks:
        cells = []
        for label in labels:
            mine, theirs = per_run(label, start, task), per_run(label, against, task)
            a = np.array([m["walks"] for m in mine], float)
            b = np.array([m["walks"] for m in theirs], float)
            _, low, high = bootstrap_difference(a, b, rng)
            ratio = a.mean() / b.mean()
            falls = sum(m["falls"] for m in mine)
            met[label]["median"] += float(np.median(a)) <= GOAL_MEDIAN
            met[label]["share"] += ratio <= GOAL_SHARE and high < 0
            met[label]["falls"] += falls
            cells.append(f"{median(a)} ({median(b)}), x{ratio:.2f} {verdict(low, high)}"
                         + (f", {falls} falls" if falls else ""))
        lines.append(f"| {Path(task).stem} | {' | '.join(cells)} |")
    lines += ["", f"Per cell: median walks to the target from {start} ({against} in brackets), "
              f"the ratio of the mean walks and its verdict (95 % bootstrap interval, seeds "
              f"paired), falls during learning from {start}. Goals (issue 23): a median of at "
              f"most {GOAL_MEDIAN} walks from {start} on at least {GOAL_TASKS} of {len(tasks)} "
              f"tasks, at most 1/3 of {against}'s walks (interval excluding 0) on at least "
              f"{GOAL_TASKS}, 0 falls.", ""]
    not_worse = {label: 0 for label in labels}
    if bare is not None:
        lines += [f"| task | no control | {' | '.join(labels)} |",
                  "| --- | --- |" + " --- |" * len(labels)]
        for task in tasks:
            none = np.array(bare[task], float)
            cells = [f"{none[:, 0].mean():.1f} / {none[:, 1].mean():.1f}"]
            for label in labels:
                held = np.array([held_errors(r, walks) for r in data["results"]
                                 if r["task"] == task and r["start"] == f"{label}-{start}"], float)
                words = [verdict(*bootstrap_unpaired(held[:, i], none[:, i], rng)[1:])
                         for i in (0, 1)]
                not_worse[label] += "higher" not in words
                cells.append(f"{held[:, 0].mean():.1f} / {held[:, 1].mean():.1f} ("
                             + ("both " + words[0] if words[0] == words[1] else " / ".join(words))
                             + ")")
            lines.append(f"| {Path(task).stem} | {' | '.join(cells)} |")
        lines += ["", f"Per cell: ZMP RMS error (mm, sagittal / frontal, mean over seeds) of "
                  f"the task walked without control ({len(none)} walk seeds) and of the rules "
                  f"each learner holds after {walks} walks from {start} (its last walk without "
                  f"exploration), with the verdict of their difference per plane (95 % "
                  f"bootstrap interval, each side's seeds resampled on their own; a fall "
                  f"counts {knowledge.FALL_COST_MM:g} mm). Goal (issue 23): no task worse "
                  f"than no control.", ""]
    for label in labels:
        m = met[label]
        lines.append(f"- {label}: median at most {GOAL_MEDIAN} on {m['median']} of {len(tasks)}, "
                     f"at most 1/3 of {against}'s on {m['share']} of {len(tasks)}, "
                     f"{m['falls']} falls from {start}"
                     + (f", not worse than no control on {not_worse[label]} of {len(tasks)}"
                        if bare is not None else "") + ".")
    return lines


PPO_LABEL = "ppo_residual"


def add_ppo(data: dict, ppo: dict) -> None:
    """benchmarks/ppo.py --measure runs (a residual on the start) as a start of ``data``
    named PPO_LABEL, each run's curve cut to the learners' walks: every walk counted, its
    training walks as exploring ones, measured against the learners' own targets."""
    if not ppo.get("settings", {}).get("residual"):
        raise SystemExit("--ppo: the runs are not of a residual on the start (--residual)")
    walks = data["args"]["walks"]
    tasks = {Path(t).stem: t for t in data["references"]}
    missing = sorted({r["task"] for r in ppo["runs"]} ^ set(tasks))
    if missing:
        raise SystemExit(f"--ppo: its tasks and the learners' differ: {', '.join(missing)}")
    data["starts"].append({"name": PPO_LABEL})
    for run in ppo["runs"]:
        curve = [{"x_mm": None if w["zmp_rms_x_m"] is None else 1000 * w["zmp_rms_x_m"],
                  "y_mm": None if w["zmp_rms_y_m"] is None else 1000 * w["zmp_rms_y_m"],
                  "explored": int(w["explored"]), "fell": int(w["fell"])}
                 for w in run["curve"][:walks]]
        data["results"].append({"start": PPO_LABEL, "task": tasks[run["task"]],
                                "seed": run["seed"], "curve": curve})


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", action="append", required=True)
    parser.add_argument("--start", action="append", required=True)
    parser.add_argument("--learner", action="append", required=True, metavar="[LABEL=]NAME[:K=V,...]")
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--walks", type=int, default=10)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--heldout", action="store_true")
    parser.add_argument("--out", required=True, help="folder of the runs, one file per learner")
    parser.add_argument("--results", default=None, help="the tables as a results file")
    parser.add_argument("--ppo", default=None, metavar="JSON",
                        help="runs of benchmarks/ppo.py --measure --residual on the same tasks: a "
                             "row PPO_LABEL in the first start's block, against the first learner")
    args = parser.parse_args(argv)
    learners = [parse_learner(s) for s in args.learner]
    labels = [label for label, _, _ in learners]
    if len(set(labels)) != len(labels):
        raise SystemExit(f"learners labelled twice: {labels}")
    out = Path(args.out)
    files = {}
    for label, name, pairs in learners:
        code = code_digest(name)
        path = out / f"{label}.json"
        wanted = {"task": args.task, "start": args.start, "seeds": args.seeds,
                  "walks": args.walks, "learner": name, "set": pairs, "heldout": args.heldout}
        if same_run(path, wanted, code):
            print(f"{label}: {path} made with these arguments on this code, reused",
                  file=sys.stderr)
        else:
            path.with_suffix(".code").unlink(missing_ok=True)
            with contextlib.redirect_stdout(sys.stderr):  # its table: ours comes below
                knowledge.main(learn_args(args, name, pairs, path))
            path.with_suffix(".code").write_text(code)
        files[label] = path
    starts = [s.partition("=")[0] for s in args.start]
    blocks, lines = [], []
    for start in starts:
        data = knowledge.merged_runs([f"{label}={path}" for label, path in files.items()])
        if args.ppo and start == starts[0]:
            add_ppo(data, json.loads(Path(args.ppo).read_text()))
        # one start's runs, each learner's renamed to its label (several starts: LABEL-START)
        keep = {f"{label}-{start}" if len(starts) > 1 else label: label for label in files}
        if args.ppo and start == starts[0]:
            keep[PPO_LABEL] = PPO_LABEL
        data["starts"] = [dict(s, name=keep[s["name"]]) for s in data["starts"] if s["name"] in keep]
        data["results"] = [dict(r, start=keep[r["start"]]) for r in data["results"]
                           if r["start"] in keep]
        table = knowledge.table_lines(data, labels[0], 0.8, 10, knowledge.FALL_COST_MM)
        text = "\n".join(f"\n**{line[4:]}**\n" if line.startswith("\n## ") else line
                         for line in table).strip()
        blocks.append((start, text))
        lines += [f"\n# start {start}: learners against {labels[0]}", *table]
    if "random" in starts and len(starts) > 1:
        data = knowledge.merged_runs([f"{label}={path}" for label, path in files.items()])
        bare = no_control(list(data["references"]), args.seeds, args.workers)
        for start in starts:
            if start != "random":
                goals = goal_lines(data, labels, start, bare=bare)
                blocks.append((f"goals-{start}", "\n".join(goals)))
                lines += [f"\n# goals from {start} against random", *goals]
    print("\n".join(lines))
    if args.results:
        from lnhd_cli.experiments.results import Block, write_results

        tasks = [knowledge.task_path(t) for t in args.task]
        from lnhd_cli.learning.learner import LEARNERS

        # every learner's module: the probes walk and train the default one only
        modules = sorted({LEARNERS[name].partition(":")[0] for _, name, _ in learners})
        sources = ["benchmarks/learners.py", "benchmarks/knowledge.py",
                   *(m.replace(".", "/") + ".py" for m in modules)] + [
            str(t.resolve().relative_to(ROOT)) for t in tasks if t.resolve().is_relative_to(ROOT)]
        command = " ".join(["python benchmarks/learners.py", *(f"--task {t}" for t in args.task),
                            *(f"--start {s}" for s in args.start),
                            *(f"--learner {s}" for s in args.learner), f"--seeds {args.seeds}",
                            f"--walks {args.walks}", *(["--heldout"] if args.heldout else []),
                            f"--out {args.out}", *([f"--ppo {args.ppo}"] if args.ppo else []),
                            f"--results {args.results}"])
        if args.ppo:
            sources.append("benchmarks/ppo.py")
        write_results(args.results, Path(args.results).stem, command,
                      [Block(start, text) for start, text in blocks],
                      options={"task": args.task, "start": args.start, "learner": args.learner,
                               "seeds": args.seeds, "walks": args.walks,
                               **({"ppo": args.ppo} if args.ppo else {})},
                      sources=sources, title="Learners compared from the same start",
                      intro=f"`python benchmarks/learners.py` (benchmarks/knowledge.py's runs "
                            f"and columns); one block per start, every learner against "
                            f"{labels[0]} from that start; ZMP RMS error in mm, sagittal / "
                            f"frontal.")


if __name__ == "__main__":
    main()
