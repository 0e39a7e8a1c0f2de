"""The figures of ``lnhd pipeline`` that docs/ quote, as a results file
(``OUT/results.md``, read from the run's metrics; docs/cli.md, "Results files").

Blocks: ``goals`` (the goals and whether they were met), ``time`` (the run's wall time: a
machine block), ``learning`` and ``learning-notes`` (every start trained on each held-out
task: the LNHD start against random), ``fusion`` (the fused start against each single
source), ``transfer`` and ``transfer-notes`` (trained on one scenario, walked on the
held-out ones).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from lnhd_cli.learning.measures import NO_DIFFERENCE, millimetres
from lnhd_cli.experiments.results import PROBES, Block, write_results

# the modules whose code writes these figures (beyond what the fingerprint's probe walks)
SOURCES = ["lnhd_cli/experiments/pipeline.py", "lnhd_cli/experiments/pipeline_results.py",
           "lnhd_cli/learning/measures.py"]
TIME_GOAL = "time"


def _ids(m: dict) -> tuple[str, str]:
    """The default start's id (the first) and the random start's (the one drawn at random)."""
    return m["starts"][0]["id"], next(s["id"] for s in m["starts"] if s["init"] == "random")


def _censored(walks: list, budget: int) -> np.ndarray:
    return np.array([budget + 1 if w is None else w for w in walks], dtype=float)


def _pair(values) -> str:
    return " / ".join(f"{v:.1f}" for v in values)


def _first(measures: dict) -> str:
    first = np.array([[np.nan if v is None else v for v in f] for f in measures["first"]])
    return _pair(1000 * np.nanmean(first, axis=0))


def _difference(c: dict, scale: float, ratio: str) -> str:
    """``-9.4 [-10.0, -8.6] (x0.10)``: the difference of the means, its interval, and the
    ratio (or the verdict where the interval holds 0)."""
    said = NO_DIFFERENCE if c["verdict"] == NO_DIFFERENCE else ratio
    return (f"{scale * c['difference']:+.1f} [{scale * c['low']:+.1f}, {scale * c['high']:+.1f}] "
            f"({said})")


def _cost_change(c: dict) -> str:
    return f"{100 * (c['ratio'] - 1):+.0f} %"


def learning_block(m: dict) -> Block:
    """Per held-out task: the LNHD start and random rules trained on it, and their difference."""
    lnhd, random = _ids(m)
    budget = m["task_walks"]
    lines = ["| task | LNHD start: first walk (mm) | walks to target | cost (mm) | random: first "
             "walk | walks | cost | falls (random) | walks, LNHD - random | cost, LNHD - random "
             "(mm) |", "| --- |" + " --- |" * 9]
    for task, t in m["tasks"].items():
        mine, theirs = t["measures"][lnhd], t["measures"][random]
        c = t["against_random"][lnhd]
        cells = [f"{task}{' (push-type)' if t['push_type'] else ''}", _first(mine),
                 f"{_censored(mine['walks'], budget).mean():.1f}",
                 f"{millimetres(np.mean(mine['cost'])):.1f}", _first(theirs),
                 f"{_censored(theirs['walks'], budget).mean():.1f}",
                 f"{millimetres(np.mean(theirs['cost'])):.1f}", str(sum(theirs["falls"])),
                 _difference(c["walks"], 1, f"x{c['walks']['ratio']:.2f}"),
                 _difference(c["cost"], 1000, _cost_change(c["cost"]))]
        lines.append("| " + " | ".join(cells) + " |")
    return Block("learning", "\n".join(lines))


def learning_notes(m: dict) -> Block:
    """Falls during learning, and where the LNHD start was at the target from its first walk."""
    lnhd, random = _ids(m)
    tasks = m["tasks"]
    walks = sum(len(t["measures"][lnhd]["falls"]) for t in tasks.values()) * m["task_walks"]
    mine = {task: sum(t["measures"][lnhd]["falls"]) for task, t in tasks.items()}
    theirs = {task: sum(t["measures"][random]["falls"]) for task, t in tasks.items()}
    first = [task for task, t in tasks.items() if all(w == 1 for w in t["measures"][lnhd]["walks"])]

    def falls(counts: dict) -> str:
        total = sum(counts.values())
        where = ", ".join(f"{n} on {task}" for task, n in counts.items() if n)
        return f"fell {total} times ({where})" if total else "never fell"

    text = (f"No run from the LNHD start fell (0 of {walks} walks)" if not sum(mine.values())
            else f"The LNHD start {falls(mine)} in {walks} walks")
    text += f"; random rules {falls(theirs)}. "
    text += (f"The LNHD start reached the target at its first walk on every seed on "
             f"{', '.join(first)}." if first else
             "On no task did the LNHD start reach the target at its first walk on every seed.")
    return Block("learning-notes", text)


def fusion_block(m: dict) -> Block:
    """Cost of the LNHD start minus each single source's, per task, with its interval."""
    sources = list(next(iter(m["tasks"].values()))["against_sources"])
    labels = {s["id"]: s["label"] for s in m["starts"]}
    lines = ["| task | " + " | ".join(labels[s] for s in sources) + " |",
             "| --- |" + " --- |" * len(sources)]
    for task, t in m["tasks"].items():
        lines.append(f"| {task} | " + " | ".join(
            _difference(t["against_sources"][s]["cost"], 1000,
                        _cost_change(t["against_sources"][s]["cost"])) for s in sources) + " |")
    return Block("fusion", "\n".join(lines))


def _rows(rows: list[dict]) -> dict[str, dict]:
    """A transfer table's rows by what they are: error-map, before, fuzzy, numeric."""
    names = {"error-map UFRB": "error-map", "LNHD start, before learning": "before"}
    return {names.get(r["controller"], r["controller"].split()[1]): r for r in rows}


def _change(r: dict) -> str:
    return f"{_pair((r['x_mean'], r['y_mean']))} ({100 * r['x_change']:+.0f} % / {100 * r['y_change']:+.0f} %)"


def plane_differences(r: dict) -> str:
    """A row's paired differences from the error map per plane, ``-3.1 [-4.0, -2.2]`` (mm),
    ``no measurable difference`` where the interval holds 0; ``-`` for a row without them."""
    if "x_difference" not in r:
        return "-"
    return " / ".join(f"{d['difference']:+.1f} [{d['low']:+.1f}, {d['high']:+.1f}]"
                      + (f" ({NO_DIFFERENCE})" if d["verdict"] == NO_DIFFERENCE else "")
                      for d in (r["x_difference"], r["y_difference"]))


def transfer_block(m: dict) -> Block:
    """Per held-out scenario: the error map, the start, after fuzzy RL on the training
    scenario (means over the walk seeds), the paired difference after RL - error map with
    its interval, and the standing-phase error."""
    lines = [f"| scenario | error-map UFRB | LNHD start, before learning | after fuzzy RL on "
             f"{m['training_scenario']} | after RL - error map (mm) | standing-phase error: "
             "error map -> after RL |", "| --- |" + " --- |" * 5]
    for name, rows in m["unseen"].items():
        r = _rows(rows)
        lines.append(f"| {name} | {_pair((r['error-map']['x_mean'], r['error-map']['y_mean']))} | "
                     f"{_change(r['before'])} | {_change(r['fuzzy'])} | "
                     f"{plane_differences(r['fuzzy'])} | "
                     f"{_pair(r['error-map']['standing_mm'])} -> {_pair(r['fuzzy']['standing_mm'])} mm |")
    lines += ["", f"Means over {m['seeds']} walk seed{'s' * (m['seeds'] != 1)} (walk seed k: the scenario's noise seed "
              "plus k and the perturbed start k; the learned rules of seed k walk walk seed k); "
              "the difference is paired by walk seed, with its 95 % bootstrap interval."]
    return Block("transfer", "\n".join(lines))


def transfer_notes(m: dict) -> Block:
    """Numeric against fuzzy feedback, falls, and how many seeds' rules learning changed."""
    tables = [_rows(rows) for rows in m["unseen"].values()]
    mean = {f: (np.mean([t[f]["x_mean"] for t in tables]), np.mean([t[f]["y_mean"] for t in tables]))
            for f in ("fuzzy", "numeric")}
    fell = sum(sum(t[f]["fell"]) for t in tables for f in ("fuzzy", "numeric"))
    seeds = len(tables[0]["fuzzy"]["fell"])
    changed = sum(any(r["learned_mm"][s] != r["start_mm"] for r in m["phase_rules"])
                  for s in range(seeds))
    text = (f"Numeric feedback: {_pair(mean['numeric'])} mm over the {len(tables)} held-out "
            f"scenario{'s' * (len(tables) != 1)}, against fuzzy {_pair(mean['fuzzy'])} mm. "
            f"{'No run fell' if not fell else f'{fell} walks fell'}. Fuzzy RL on "
            f"{m['training_scenario']} changed the phase and integral rules in {changed} of "
            f"{seeds} seeds.")
    return Block("transfer-notes", text)


def goal_blocks(m: dict) -> list[Block]:
    """The goals table (the run's wall time aside) and the wall time, a machine block."""
    rows = [f"| {g['goal']} | {g['figure']} | {'yes' if g['met'] else '**no**'} |"
            for g in m["goals"] if g["id"] != TIME_GOAL]
    timed = [f"{g['goal'][:1].upper()}{g['goal'][1:]}: {g['figure']} ({'met' if g['met'] else 'not met'})."
             for g in m["goals"] if g["id"] == TIME_GOAL]
    return [Block("goals", "\n".join(["| goal | measured | met |", "| --- | --- | --- |", *rows])),
            Block("time", " ".join(timed) or "No time measured.", machine=True)]


def pipeline_blocks(m: dict) -> list[Block]:
    return [*goal_blocks(m), learning_block(m), learning_notes(m), fusion_block(m),
            transfer_block(m), transfer_notes(m)]


def write_pipeline_results(path: Path, m: dict, command: str) -> None:
    """``results.md`` of a pipeline run with the metrics ``m``, made by ``command``."""
    options = {k: m[k] for k in ("quick", "seeds", "task_walks", "trials")}
    quick = "Quick run: the figures only show that the chain works. " if m["quick"] else ""
    # a quick run's figures are never quoted: its fingerprint leaves out the probe's walks and
    # training run (5 s, half a quick run's time); a full run's rests on the whole probe
    probes = ("engine", "start") if m["quick"] else tuple(PROBES)
    write_results(path, "pipeline", command, pipeline_blocks(m), options=options, sources=SOURCES,
                  probes=probes,
                  title="The figures of `lnhd pipeline`",
                  intro=f"{quick}Seeds: {m['seeds']}; walks on each held-out task: "
                        f"{m['task_walks']}; walks on {m['training_scenario']}: {m['trials']}. ZMP RMS errors "
                        "sagittal / frontal in mm. `report.md` beside it has every start's row, "
                        "interval and plot.")
