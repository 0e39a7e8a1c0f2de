"""``lnhd pipeline``: the whole method on the shipped files, ending in report.md.

1. integrate: per rule base of the controller (error map and gait-phase rules,
   per plane) the NFRB from the demonstrator's log, fused with the expert's
   rules into the UFRB (:mod:`lnhd_cli.knowledge.start`);
2. baselines: the error-map UFRB alone (the controller before gait-phase
   rules existed: the comparison row) and the untrained LNHD start walk every
   scenario;
3. train: fuzzy RL with numeric and with fuzzy feedback from the LNHD start
   on the training scenario over several seeds, and, for the walks-to-target
   comparison, from the expert's drafts and from random starts, a few
   processes at a time;
4. evaluate: the trained rules walk scenarios never used in training or
   tuning (``robots/scenarios/heldout_*.yaml``), without exploration;
5. report: tables per scenario and seed, the goals, ZMP plots, the learned
   phase rules, the learning curves.
"""

from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from lnhd_cli.artifacts import atomic_write, write_json
from lnhd_cli.fuzzy.rulebase import load_rule_base
from lnhd_cli.robot.scenario import Scenario, load_scenario
from lnhd_cli.shipped import shipped_path

TRAINING = "payload"
UNSEEN = ("heldout_stride", "heldout_load", "heldout_shove", "heldout_downhill")
# walked while the learner was designed (validation_*: held out until its first version
# was measured on them): reported apart, no evidence of transfer
SEEN = ("default", "push", "validation_gait", "validation_payload", "validation_push",
        "validation_slope")
PUSH_TYPE = ("heldout_shove",)
TARGET_FACTOR = 0.85  # the walks-to-target target: this times the error-map UFRB's error
RANDOM_BUDGET = 5  # the random start gets this many times the training budget
DRAFTS = ("rules/sagittal_expert_draft.yaml", "rules/frontal_expert_draft.yaml",
          "rules/sagittal_phase_expert.yaml", "rules/frontal_phase_expert.yaml")
GOAL_UNSEEN, GOAL_PUSH = 0.25, 0.40  # fractions below the error-map UFRB
QUICK = {"duration": 2.0, "gait": {"steps": 2}}
OTHER_ROWS = {  # training runs whose trained rules the scenario tables show, and their rows
    "lnhd-numeric": "after RL, numeric feedback",
    "lnhd-fuzzy": "after RL, fuzzy feedback",
    "draft": "after fuzzy RL from the expert's drafts",
    "random-phase": "after fuzzy RL from random phase rules",
    "random-all": "after fuzzy RL from random rules (until the target)",
}


def scenario_path(name: str) -> Path:
    return shipped_path(f"robots/scenarios/{name}.yaml")


def load_scenarios(names, quick: bool) -> dict[str, Scenario]:
    scenarios = {}
    for name in names:
        path = scenario_path(name)
        scene = load_scenario(path.read_text(), str(path), path.parent)
        scenarios[name] = shortened(scene) if quick else scene
    return scenarios


def shortened(scene: Scenario) -> Scenario:
    """The --quick form of a scenario: a short walk, its pushes early enough to happen."""
    return scene.with_changes(duration=min(scene.duration, QUICK["duration"]), gait=QUICK["gait"],
                              pushes=[p.model_copy(update={"at": min(p.at, 1.2)})
                                      for p in scene.pushes])


# ----------------------------------------------------------------------------- 1. integrate
def integrate(out: Path) -> tuple[list, dict]:
    """The LNHD start; writes its NFRBs, UFRBs and fusion reports; returns (UFRBs, table)."""
    from lnhd_cli.knowledge.start import build_start, start_paths

    parts = build_start()
    table = {}
    for part, shipped in zip(parts, start_paths()):
        atomic_write(out / f"nfrb_{part.name}.yaml", part.nfrb.to_yaml())
        atomic_write(out / f"ufrb_{part.name}.yaml", part.ufrb.to_yaml())
        write_json(out / f"fuse_{part.name}.json", part.fusion)
        table[part.name] = {"nfrb_rules": len(part.nfrb.rules),
                            "unreached": len(part.extraction["unreached"]),
                            "ufrb_rules": len(part.ufrb.rules),
                            "conflicts": len(part.fusion["conflicts"]),
                            "gaps": len(part.fusion["gaps"]),
                            "same_as_shipped": Path(shipped).read_text() == part.ufrb.to_yaml()}
    return [p.ufrb for p in parts], table


# ----------------------------------------------------------------------------- 3-4. jobs
def _job(args: dict) -> dict:
    """One training run in a process of its own, then its evaluation walks; plain data."""
    from lnhd_cli.learning.train import Trainer, evaluate

    rules = [load_rule_base(text) for text in args["rules"]]
    evaluation = load_rule_base(args["evaluation"])
    scenario = Scenario.model_validate(args["scenario"])
    trainer = Trainer(rules, scenario, feedback=args["feedback"], evaluation=evaluation,
                      init=args["init"], learn=args["learn"], seed=args["seed"],
                      trials=args["trials"], target=args["target"]).fit()
    result = {key: args[key] for key in ("start", "feedback", "seed")}
    result.update(curve=trainer.curve_, kept_trial=trainer.kept_trial_,
                  learned=[rb.to_yaml() for rb in trainer.learned_rule_bases_])
    if args["evaluate"]:
        scenes = {name: Scenario.model_validate(s) for name, s in args["evaluate"].items()}
        result["evaluation"] = evaluate(trainer.learned_rule_bases_, scenes)
    return result


def training_jobs(starts: dict[str, dict], scenario: Scenario, evaluation_text: str, seeds: int,
                  target: tuple[float, float], eval_scenarios: dict[str, Scenario]) -> list[dict]:
    jobs = []
    for start, spec in starts.items():
        texts = [rb.to_yaml() for rb in spec["rules"]]
        for seed in range(seeds):
            jobs.append({"start": start, "rules": texts,
                         "evaluation": evaluation_text, "scenario": scenario.model_dump(),
                         "feedback": spec["feedback"], "init": spec["init"], "learn": spec["learn"],
                         "seed": seed, "trials": spec["trials"],
                         "target": None if spec["full"] else target,
                         "evaluate": {n: s.model_dump() for n, s in eval_scenarios.items()}
                         if spec["evaluate"] else None})
    return jobs


def run_jobs(jobs: list[dict], workers: int, advance=None) -> list[dict]:
    results = []
    with ProcessPoolExecutor(max_workers=max(1, workers)) as pool:
        for result in pool.map(_job, jobs):
            results.append(result)
            if advance:
                advance(1)
    return results


# ----------------------------------------------------------------------------- 5. summaries
def _mm(metrics: list[dict], key: str) -> np.ndarray:
    return np.array([np.nan if m[key] is None else 1000 * m[key] for m in metrics])


def row(name: str, runs: list[dict], reference: dict) -> dict:
    """Mean, spread, per-seed figures and change against ``reference`` of some walks."""
    xs, ys = _mm(runs, "zmp_rms_x_m"), _mm(runs, "zmp_rms_y_m")
    rx, ry = 1000 * reference["zmp_rms_x_m"], 1000 * reference["zmp_rms_y_m"]
    return {"controller": name, "x_mm": xs.round(2).tolist(), "y_mm": ys.round(2).tolist(),
            "fell": [bool(m["fell"]) for m in runs], "x_mean": float(np.mean(xs)),
            "x_std": float(np.std(xs)), "y_mean": float(np.mean(ys)), "y_std": float(np.std(ys)),
            "x_change": float(np.mean(xs) / rx - 1), "y_change": float(np.mean(ys) / ry - 1)}


def summarize_scenarios(names, baselines: dict, results: list[dict]) -> dict:
    tables = {}
    for name in names:
        reference = baselines["error map UFRB"][name]
        rows = [row(label, [walks[name]], reference) for label, walks in baselines.items()]
        for start, label in OTHER_ROWS.items():
            runs = [r["evaluation"][name] for r in results if r["start"] == start and r.get("evaluation")]
            if runs:
                rows.append(row(label, runs, reference))
        tables[name] = rows
    return tables


def walks_to_target(results: list[dict], starts: dict[str, dict], target) -> dict:
    """Per start: the first walk without exploration that reached the target, per seed."""
    from lnhd_cli.learning.train import reached as within

    table = {}
    for start, spec in starts.items():
        runs = [r for r in results if r["start"] == start]
        firsts = [next((row["trial"] for row in r["curve"] if not row["explored"]
                        and within(row, target)), None) for r in runs]
        reached = [f for f in firsts if f is not None]
        table[start] = {"label": spec["label"], "budget": spec["trials"], "per_seed": firsts,
                        "reached": len(reached), "runs": len(runs),
                        "mean": float(np.mean(reached)) if reached else None}
    return table


def goals(unseen: dict, seen: dict, reach: dict) -> list[dict]:
    """Each goal of the learning issue, with the figure that decides it."""
    out = []
    fuzzy = {name: next(r for r in rows if r["controller"] == "after RL, fuzzy feedback")
             for name, rows in unseen.items()}
    numeric = {name: next(r for r in rows if r["controller"] == "after RL, numeric feedback")
               for name, rows in unseen.items()}
    for name, r in fuzzy.items():
        bound = GOAL_PUSH if name in PUSH_TYPE else GOAL_UNSEEN
        out.append({"goal": f"{name}: fuzzy RL at least {100 * bound:.0f} % below the error-map "
                            "UFRB in each plane, no falls",
                    "figure": f"{100 * r['x_change']:+.0f} % / {100 * r['y_change']:+.0f} %, "
                              f"{sum(r['fell'])} falls",
                    "met": r["x_change"] <= -bound and r["y_change"] <= -bound and not any(r["fell"])})
    for plane, key in (("sagittal", "x_mean"), ("frontal", "y_mean")):
        f = np.mean([fuzzy[n][key] for n in fuzzy])
        n = np.mean([numeric[n][key] for n in numeric])
        out.append({"goal": f"fuzzy feedback at least as good as numeric, {plane}, mean over "
                            "seeds and unseen scenarios",
                    "figure": f"fuzzy {f:.1f} mm, numeric {n:.1f} mm", "met": bool(f <= n)})
    lnhd, random_all = reach["lnhd-fuzzy"], reach["random-all"]
    if lnhd["mean"] is None:
        met, figure = False, "the LNHD start did not reach the target"
    elif random_all["reached"] == 0:
        met = lnhd["reached"] == lnhd["runs"]
        figure = (f"LNHD start {lnhd['mean']:.1f} walks ({lnhd['reached']}/{lnhd['runs']} seeds); "
                  f"random start never within {random_all['budget']} walks")
    else:
        met = lnhd["reached"] == lnhd["runs"] and lnhd["mean"] * 5 <= random_all["mean"]
        figure = f"LNHD start {lnhd['mean']:.1f} walks, random start {random_all['mean']:.1f}"
    out.append({"goal": "the LNHD start reaches the target in at most a fifth of the random "
                        "start's walks", "figure": figure, "met": bool(met)})
    return out


# ----------------------------------------------------------------------------- 5. figures
def phase_rule_figure(path: Path, start: list, learned: dict[str, list[list]], title: str) -> None:
    """The phase rule bases' hip shift over the step (left-foot frame), start and learned."""
    from lnhd_cli.fuzzy.engine import Engine
    from lnhd_cli.robot.plots import pyplot, save_figure

    plt = pyplot()
    phase = np.linspace(0.0, 0.999, 200)
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    planes = [(i, b) for i, b in enumerate(start) if "phase" in b.inputs]
    colours = {"numeric": "#2471a3", "fuzzy": "#c0392b"}
    for ax, (index, base) in zip(axes, planes):
        for feedback, runs in learned.items():
            curves = np.array([1000 * Engine(r[index])(phase[:, None]) for r in runs])
            for c in curves:
                ax.plot(phase, c, color=colours[feedback], lw=0.5, alpha=0.4)
            ax.plot(phase, curves.mean(axis=0), color=colours[feedback], lw=2.4,
                    label=f"after RL, {feedback} (mean; thin: seeds)")
        ax.plot(phase, 1000 * Engine(base)(phase[:, None]), color="black", lw=1.2, ls="--",
                label="start", zorder=5)  # on top: an unchanged curve hides under it
        ax.axhline(0, color="grey", lw=0.6)
        ax.set_xlabel("phase (fraction of the step; 0 = double support begins)")
        ax.set_ylabel(f"{base.output.name} offset (mm)" + (", left-foot frame" if base.output.mirror else ""))
        ax.set_title(base.name.split("+")[0])
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    save_figure(fig, path)


def phase_rule_table(start: list, learned: list[list]) -> list[dict]:
    """Per phase rule: the start's consequent centre and the learned ones (mm), per seed."""
    from lnhd_cli.fuzzy.engine import Engine

    rows = []
    for index, base in enumerate(start):
        if "phase" not in base.inputs:
            continue
        start_centres = Engine(base).rule_centre
        seeds = [Engine(run[index]).rule_centre for run in learned]
        for r, rule in enumerate(base.rules):
            rows.append({"rule_base": base.name.split("+")[0], "when": rule.antecedent["phase"],
                         "start_mm": round(1000 * float(start_centres[r]), 1),
                         "learned_mm": [round(1000 * float(s[r]), 1) for s in seeds]})
    return rows


def phase_rule_diffs(start: list, learned: list) -> dict[str, dict]:
    """Per phase rule base: ``lnhd diff`` of the start against one run's learned rules."""
    from lnhd_cli.knowledge.diff import diff_rule_bases

    return {base.name.split("+")[0]: diff_rule_bases(base, after, ("LNHD start", "after fuzzy RL"))
            for base, after in zip(start, learned) if "phase" in base.inputs}


def phase_rule_diff_lines(diffs: dict[str, dict]) -> list[str]:
    """The report's tables of :func:`phase_rule_diffs`."""
    from lnhd_cli.knowledge.diff import diff_markdown

    lines = ["", "Seed 0's learned phase rules against the start, as `lnhd diff START LEARNED` "
             "prints them (term names: docs/learning.md, \"Names of learned terms\"):", ""]
    for name, diff in diffs.items():
        lines += [f"### {name}", "", diff_markdown(diff).rstrip("\n"), ""]
    return lines[:-1]


# ----------------------------------------------------------------------------- the run
def run_pipeline(out: Path, *, seeds: int = 5, trials: int = 25, quick: bool = False,
                 workers: int = 2, advance=None, message=print) -> dict:
    """Every step above; writes report.md and metrics.json into ``out``; returns the metrics."""
    from lnhd_cli.learning.train import evaluate, learning_curve_figure
    from lnhd_cli.robot.controllers import FuzzyController
    from lnhd_cli.robot.plots import zmp_figure
    from lnhd_cli.robot.sim import TRAJECTORY_COLUMNS
    from lnhd_cli.robot.simulate import walk

    train_scene = load_scenarios([TRAINING], quick)[TRAINING]
    unseen = load_scenarios(UNSEEN[:1] if quick else UNSEEN, quick)
    seen = load_scenarios(() if quick else SEEN, quick)
    evaluation_text = shipped_path("rules/evaluation.yaml").read_text()

    start, integration = integrate(out)
    error_map = [b for b in start if "phase" not in b.inputs]
    parts = ", ".join(f"{name} {table['ufrb_rules']} rules" for name, table in integration.items())
    message(f"LNHD start: {parts}")
    everywhere = {TRAINING: train_scene, **unseen, **seen}
    baselines = {"error map UFRB": evaluate(error_map, everywhere),
                 "LNHD start, before RL": evaluate(start, everywhere)}
    reference = baselines["error map UFRB"][TRAINING]
    target = (TARGET_FACTOR * reference["zmp_rms_x_m"], TARGET_FACTOR * reference["zmp_rms_y_m"])

    drafts = [load_rule_base(shipped_path(p).read_text(), p) for p in DRAFTS]
    random_trials = trials * (1 if quick else RANDOM_BUDGET)
    starts = {
        "lnhd-fuzzy": dict(label="LNHD start, fuzzy feedback", rules=start, feedback="fuzzy",
                           init="rules", learn="phase", trials=trials, evaluate=True, full=True),
        "lnhd-numeric": dict(label="LNHD start, numeric feedback", rules=start, feedback="numeric",
                             init="rules", learn="phase", trials=trials, evaluate=True, full=True),
        "draft": dict(label="expert's drafts (no data), fuzzy", rules=drafts, feedback="fuzzy",
                      init="rules", learn="phase", trials=trials, evaluate=True, full=True),
        "random-phase": dict(label="error-map UFRB + random phase rules, fuzzy", rules=start,
                             feedback="fuzzy", init="random", learn="phase", trials=trials,
                             evaluate=True, full=True),
        "random-all": dict(label="random (every rule random, all learned), fuzzy", rules=start,
                           feedback="fuzzy", init="random", learn="all", trials=random_trials,
                           evaluate=True, full=False),
    }
    if quick:  # seconds, not minutes: only the LNHD runs walk the other scenarios
        for key in ("draft", "random-phase", "random-all"):
            starts[key]["evaluate"] = False
    jobs = training_jobs(starts, train_scene, evaluation_text, seeds, target, {**unseen, **seen})
    results = run_jobs(jobs, workers, advance)
    for r in results:
        r["learned_bases"] = [load_rule_base(text) for text in r["learned"]]

    unseen_tables = summarize_scenarios(unseen, baselines, results)
    seen_tables = summarize_scenarios(seen, baselines, results)
    reach = walks_to_target(results, starts, target)
    by_feedback = {fb: [r for r in results if r["start"] == f"lnhd-{fb}"] for fb in ("numeric", "fuzzy")}
    phase_table = phase_rule_table(start, [r["learned_bases"] for r in by_feedback["fuzzy"]])

    # figures: one unseen push-type scenario before and after, the phase rules, the curves
    shown = "heldout_shove" if "heldout_shove" in unseen else next(iter(unseen))
    scene = unseen[shown]
    zmp_figure(out / "zmp_before.png",
               [("error-map UFRB", walk(scene, FuzzyController(error_map))[0].trajectory()),
                ("LNHD start", walk(scene, FuzzyController(start))[0].trajectory())],
               TRAJECTORY_COLUMNS, f"Before learning ({shown}, never trained on)")
    for feedback, runs in by_feedback.items():
        zmp_figure(out / f"zmp_{feedback}_rl.png",
                   [(f"after RL, {feedback} feedback",
                     walk(scene, FuzzyController(runs[0]["learned_bases"]))[0].trajectory())],
                   TRAJECTORY_COLUMNS, f"After RL with {feedback} feedback (seed 0, {shown})")
    phase_rule_figure(out / "phase_rules.png", start,
                      {fb: [r["learned_bases"] for r in runs] for fb, runs in by_feedback.items()},
                      f"Gait-phase rules before and after {trials} training walks")
    curves = {}
    for key, spec in starts.items():
        runs = [r for r in results if r["start"] == key]
        length = max(len(r["curve"]) for r in runs)
        # a run that stopped at the target drops out of the mean from then on
        curves[spec["label"]] = [
            {"trial": t + 1, "explored": max(r["curve"][t]["explored"] for r in going),
             "zmp_rms_x_m": float(np.mean([_v(r["curve"][t]["zmp_rms_x_m"]) for r in going])),
             "zmp_rms_y_m": float(np.mean([_v(r["curve"][t]["zmp_rms_y_m"]) for r in going]))}
            for t in range(length) for going in [[r for r in runs if len(r["curve"]) > t]]]
    learning_curve_figure(out / "learning_curves.png", curves,
                          f"{TRAINING} (training), walks without exploration, mean over {seeds} seeds "
                          "(runs stop at the target where it ends them)",
                          reference=reference)
    for feedback, runs in by_feedback.items():
        for base, text in zip(start, runs[0]["learned"]):
            atomic_write(out / f"learned_{feedback}" / f"{_file_name(base.name)}.yaml", text)

    metrics = {"integration": integration, "training_scenario": TRAINING, "quick": quick,
               "seeds": seeds, "trials": trials, "target_zmp_rms_m": list(target),
               "target_factor": TARGET_FACTOR, "baselines_on_training": {
                   k: v[TRAINING] for k, v in baselines.items()},
               "unseen": unseen_tables, "seen_in_tuning": seen_tables, "walks_to_target": reach,
               "phase_rules": phase_table, "shown_scenario": shown,
               "phase_rule_diffs": phase_rule_diffs(start, by_feedback["fuzzy"][0]["learned_bases"])}
    metrics["goals"] = goals(unseen_tables, seen_tables, reach)
    write_json(out / "metrics.json", metrics)
    atomic_write(out / "report.md", report(metrics))
    return metrics


def _file_name(name: str) -> str:
    return name.split("+")[0].replace("-", "_")


def _v(value):
    return np.nan if value is None else value


def _table(rows: list[dict]) -> list[str]:
    lines = ["| controller | sagittal (mm) | frontal (mm) | change vs error-map UFRB | falls |",
             "| --- | --- | --- | --- | --- |"]
    for r in rows:
        spread = len(r["x_mm"]) > 1
        x = f"{r['x_mean']:.1f}" + (f" +- {r['x_std']:.1f}" if spread else "")
        y = f"{r['y_mean']:.1f}" + (f" +- {r['y_std']:.1f}" if spread else "")
        lines.append(f"| {r['controller']} | {x} | {y} | {100 * r['x_change']:+.0f} % / "
                     f"{100 * r['y_change']:+.0f} % | {sum(r['fell'])}/{len(r['fell'])} |")
    return lines


def report(m: dict) -> str:
    lines = ["# lnhd pipeline report", ""]
    if m["quick"]:
        lines += ["*Quick run (`--quick`): short walks, few seeds and walks; the figures only show "
                  "that the chain works.*", ""]
    lines += ["## Goals", "", "| goal | measured | met |", "| --- | --- | --- |"]
    lines += [f"| {g['goal']} | {g['figure']} | {'yes' if g['met'] else '**no**'} |" for g in m["goals"]]
    lines += ["", "## Knowledge integration (the LNHD start)", "",
              "| rule base | NFRB rules | cells the data never reached | UFRB rules | conflicts | "
              "gaps | equals rules/start/ |", "| --- | --- | --- | --- | --- | --- | --- |"]
    for name, s in m["integration"].items():
        lines.append(f"| {name} | {s['nfrb_rules']} | {s['unreached']} | {s['ufrb_rules']} | "
                     f"{s['conflicts']} | {s['gaps']} | {'yes' if s['same_as_shipped'] else 'no'} |")
    lines += ["", "NFRB: Wang-Mendel extraction from `data/biped_demo_dd.csv` (the demonstrator "
              "walking the payload scenario; frontal phase rules read in the left-foot frame). "
              "UFRB: each expert rule base fused with its NFRB by the weighted mean, alpha 0.5. "
              "The *error-map UFRB* is the controller without gait-phase rules: the comparison row.",
              "", f"## ZMP RMS error on scenarios never used in training or tuning", "",
              f"Trained on `{m['training_scenario']}.yaml` for {m['trials']} walks per run; "
              f"{m['seeds']} seeds; mean +- standard deviation over seeds; walks without "
              "exploration.", ""]
    for name, rows in m["unseen"].items():
        lines += [f"### {name}", ""] + _table(rows) + [""]
        for r in rows:
            if len(r["x_mm"]) > 1:
                cells = [f"{x:.1f} / {y:.1f}{' F' if f else ''}"
                         for x, y, f in zip(r["x_mm"], r["y_mm"], r["fell"])]
                lines.append(f"- {r['controller']}, per seed (sagittal / frontal mm): "
                             f"{'; '.join(cells)}")
        lines.append("")
    lines += ["## Scenarios walked while the learner was designed", "",
              "Not held out (the design looked at these), so they are no evidence of transfer.", ""]
    for name, rows in m["seen_in_tuning"].items():
        lines += [f"### {name}", ""] + _table(rows) + [""]
    tx, ty = (1000 * v for v in m["target_zmp_rms_m"])
    lines += ["## Walks to a fixed target", "",
              f"Target: a walk without exploration on the training scenario with ZMP RMS error at "
              f"most {tx:.1f} mm sagittal and {ty:.1f} mm frontal ({m['target_factor']} x the "
              "error-map UFRB's own error there). Every walk counts, exploring or not.", "",
              "| start | budget (walks) | reached | mean walks (where reached) | per seed |",
              "| --- | --- | --- | --- | --- |"]
    for r in m["walks_to_target"].values():
        mean = "-" if r["mean"] is None else f"{r['mean']:.1f}"
        per = ", ".join("-" if v is None else str(v) for v in r["per_seed"])
        lines.append(f"| {r['label']} | {r['budget']} | {r['reached']}/{r['runs']} | {mean} | {per} |")
    lines += ["", "PPO from scratch on the same environment: `python benchmarks/ppo.py` "
              "(`pip install -e '.[baselines]'`); its figures are in the README.", "",
              f"## ZMP paths ({m['shown_scenario']}, never trained on)", "",
              "![before learning](zmp_before.png)", "",
              "![after RL with numeric feedback](zmp_numeric_rl.png)", "",
              "![after RL with fuzzy feedback](zmp_fuzzy_rl.png)", "",
              "## The learned gait-phase rules", "",
              "Consequent centre (hip-shift offset, mm) of each phase rule, at the start and after "
              "fuzzy RL, per seed. Frontal offsets are in the left-foot frame (positive: towards "
              "the support foot).", "", "| rule base | IF phase is | start | learned, per seed |",
              "| --- | --- | --- | --- |"]
    for r in m["phase_rules"]:
        lines.append(f"| {r['rule_base']} | {r['when']} | {r['start_mm']:+.1f} | "
                     f"{', '.join(f'{v:+.1f}' for v in r['learned_mm'])} |")
    lines += phase_rule_diff_lines(m["phase_rule_diffs"])
    lines += ["", "![phase rules](phase_rules.png)", "",
              "## Learning curves (training scenario)", "", "![learning curves](learning_curves.png)", ""]
    return "\n".join(lines)
