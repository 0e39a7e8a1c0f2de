"""``lnhd pipeline``: the whole method on the shipped files, ending in report.md.

1. NFRB: rules with DOBs extracted from the demonstrator's DD log, per plane;
2. UFRB: the NFRB fused with the expert rules (weighted mean, alpha 0.5);
3. the UFRB walks the training and the evaluation scenario (the LNHD gait);
4. fuzzy RL with numeric and with fuzzy feedback, from the UFRB and from a
   random start (same structure, random consequents), over several seeds,
   two processes at a time;
5. the trained controllers walk the evaluation scenario without exploration;
6. report.md: the three ZMP plots (UFRB, after numeric RL, after fuzzy RL),
   a table of ZMP RMS error per plane with the spread over seeds, and the
   trials each start needs to reach the criterion.

The criterion is the UFRB's own ZMP RMS error on the training scenario (worse
plane) times ``CRITERION_FACTOR``: how long a start takes to walk about as
well as the LNHD rule base does before any learning.
"""

from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from lnhd_cli.artifacts import atomic_write, write_json
from lnhd_cli.fuzzy.rulebase import load_rule_base
from lnhd_cli.knowledge.extract import RuleExtractor
from lnhd_cli.knowledge.fuse import fuse
from lnhd_cli.knowledge.logs import read_log
from lnhd_cli.robot.scenario import Scenario, load_scenario

ROOT = Path(__file__).resolve().parents[2]
CRITERION_FACTOR = 1.1
PLANES = ("sagittal", "frontal")


def _scenario(path: Path) -> Scenario:
    return load_scenario(path.read_text(), str(path), path.parent)


def _job(args: dict) -> dict:
    """One training run (a process of its own); returns plain data."""
    from lnhd_cli.learning.train import Trainer, evaluate

    rules = [load_rule_base(text) for text in args["rules"]]
    evaluation = load_rule_base(args["evaluation"])
    trainer = Trainer(rules, Scenario.model_validate(args["scenario"]), feedback=args["feedback"],
                      evaluation=evaluation, init=args["init"], seed=args["seed"],
                      trials=args["trials"]).fit()
    result = {key: args[key] for key in ("feedback", "init", "seed")}
    result["curve"] = trainer.curve_
    result["kept_trial"] = trainer.best_trial_
    result["learned"] = [rb.to_yaml() for rb in trainer.learned_rule_bases_]
    result["initial"] = [rb.to_yaml() for rb in trainer.initial_rule_bases_]
    if args["evaluate"]:
        eval_scenario = Scenario.model_validate(args["eval_scenario"])
        result["eval_trained"] = evaluate(trainer.learned_rule_bases_, {"eval": eval_scenario})["eval"]
    return result


def first_reaching(curve: list[dict], target: float) -> int | None:
    for row in curve:
        if not row["fell"] and row["zmp_rms_x_m"] is not None and \
                max(row["zmp_rms_x_m"], row["zmp_rms_y_m"]) <= target:
            return row["trial"]
    return None


def run_pipeline(out: Path, *, seeds: int = 5, trials: int = 30, quick: bool = False,
                 workers: int = 2, advance=None, message=print) -> dict:
    from lnhd_cli.learning.train import learning_curve_figure
    from lnhd_cli.robot.controllers import FuzzyController
    from lnhd_cli.robot.plots import zmp_figure
    from lnhd_cli.robot.sim import TRAJECTORY_COLUMNS
    from lnhd_cli.robot.simulate import walk

    rules_dir, data_dir, scen_dir = ROOT / "rules", ROOT / "data", ROOT / "robots" / "scenarios"
    train_scenario = _scenario(scen_dir / "payload.yaml")
    eval_scenario = _scenario(scen_dir / "push.yaml")
    if quick:
        train_scenario = train_scenario.with_changes(duration=2.5, gait={"steps": 3})
        eval_scenario = eval_scenario.with_changes(duration=2.5, gait={"steps": 3},
                                                   pushes=[{"at": 1.2, "duration": 0.2,
                                                            "force": [3.0, 4.0, 0.0]}])
    evaluation_text = (rules_dir / "evaluation.yaml").read_text()
    dd_path = data_dir / "biped_demo_dd.csv"

    # 1-2: NFRB and UFRB per plane
    ufrb, steps = [], {}
    for plane in PLANES:
        expert_path = rules_dir / f"{plane}_expert.yaml"
        expert = load_rule_base(expert_path.read_text(), str(expert_path))
        log = read_log(dd_path.read_text(), str(dd_path), expert)
        extractor = RuleExtractor().fit(log, expert)
        nfrb = extractor.rule_base_
        fused, report = fuse([expert, nfrb], ["expert", "data"], op="wavg", alpha=0.5)
        atomic_write(out / f"nfrb_{plane}.yaml", nfrb.to_yaml())
        atomic_write(out / f"ufrb_{plane}.yaml", fused.to_yaml())
        write_json(out / f"fuse_{plane}.json", report)
        steps[plane] = {"nfrb_rules": len(nfrb.rules), "unreached": len(extractor.report_["unreached"]),
                        "ufrb_rules": len(fused.rules), "conflicts": len(report["conflicts"]),
                        "gaps": len(report["gaps"])}
        ufrb.append(fused)
    message(f"NFRB and UFRB: {steps}")

    # 3: the LNHD gait before learning
    ufrb_train = walk(train_scenario, FuzzyController(*ufrb))[0]
    ufrb_eval_walker = walk(eval_scenario, FuzzyController(*ufrb))[0]
    ufrb_eval = ufrb_eval_walker.metrics()
    target = CRITERION_FACTOR * max(ufrb_train.metrics()["zmp_rms_x_m"],
                                    ufrb_train.metrics()["zmp_rms_y_m"])

    # 4-5: training runs
    jobs = []
    for feedback in ("numeric", "fuzzy"):
        for init in ("rules", "random"):
            for seed in range(seeds):
                jobs.append({"rules": [rb.to_yaml() for rb in ufrb], "evaluation": evaluation_text,
                             "scenario": train_scenario.model_dump(), "feedback": feedback,
                             "init": init, "seed": seed, "trials": trials,
                             "evaluate": init == "rules",
                             "eval_scenario": eval_scenario.model_dump()})
    results = []
    with ProcessPoolExecutor(max_workers=max(1, workers)) as pool:
        for result in pool.map(_job, jobs):
            results.append(result)
            if advance:
                advance(1)

    # 6: figures, tables, report
    def pick(feedback, init):
        return [r for r in results if r["feedback"] == feedback and r["init"] == init]

    table = {"UFRB, before RL": [ufrb_eval]}
    for feedback in ("numeric", "fuzzy"):
        table[f"after RL, {feedback} feedback"] = [r["eval_trained"] for r in pick(feedback, "rules")]
    summary = {}
    for name, runs in table.items():
        xs = np.array([m["zmp_rms_x_m"] for m in runs]) * 1000
        ys = np.array([m["zmp_rms_y_m"] for m in runs]) * 1000
        summary[name] = {"zmp_rms_x_mm_per_seed": xs.round(2).tolist(),
                         "zmp_rms_y_mm_per_seed": ys.round(2).tolist(),
                         "fell_per_seed": [bool(m["fell"]) for m in runs],
                         "zmp_rms_x_mm_mean": float(xs.mean()), "zmp_rms_x_mm_std": float(xs.std()),
                         "zmp_rms_y_mm_mean": float(ys.mean()), "zmp_rms_y_mm_std": float(ys.std()),
                         "falls": int(sum(m["fell"] for m in runs)), "runs": len(runs)}
    reach = {}
    for feedback in ("numeric", "fuzzy"):
        for init in ("rules", "random"):
            firsts = [first_reaching(r["curve"], target) for r in pick(feedback, init)]
            reached = [f for f in firsts if f is not None]
            reach[f"{feedback}, from {'UFRB' if init == 'rules' else 'random'}"] = {
                "per_seed": firsts, "reached": len(reached), "runs": len(firsts),
                "mean_trials_where_reached": float(np.mean(reached)) if reached else None}

    # the three ZMP paths (seed 0) on the evaluation scenario
    trajectories = {"initial": ufrb_eval_walker.trajectory()}
    for feedback in ("numeric", "fuzzy"):
        run0 = pick(feedback, "rules")[0]
        learned = [load_rule_base(text) for text in run0["learned"]]
        trajectories[feedback] = walk(eval_scenario, FuzzyController(*learned))[0].trajectory()
    zmp_figure(out / "zmp_ufrb.png", [("UFRB (LNHD), before RL", trajectories["initial"])],
               TRAJECTORY_COLUMNS, "LNHD gait before learning (evaluation scenario)")
    zmp_figure(out / "zmp_numeric_rl.png", [("after RL, numeric feedback", trajectories["numeric"])],
               TRAJECTORY_COLUMNS, "After RL with numeric feedback (seed 0, evaluation scenario)")
    zmp_figure(out / "zmp_fuzzy_rl.png", [("after RL, fuzzy feedback", trajectories["fuzzy"])],
               TRAJECTORY_COLUMNS, "After RL with fuzzy feedback (seed 0, evaluation scenario)")
    mean_curves = {}
    for feedback in ("numeric", "fuzzy"):
        for init in ("rules", "random"):
            runs = pick(feedback, init)
            length = min(len(r["curve"]) for r in runs)
            mean_curves[f"{feedback}, {'UFRB' if init == 'rules' else 'random'} start"] = [
                {"trial": t + 1,
                 "zmp_rms_x_m": float(np.mean([_v(r["curve"][t]["greedy_zmp_rms_x_m"]) for r in runs])),
                 "zmp_rms_y_m": float(np.mean([_v(r["curve"][t]["greedy_zmp_rms_y_m"]) for r in runs]))}
                for t in range(length)]
    learning_curve_figure(out / "learning_curves.png", mean_curves,
                          f"Training scenario, walks without exploration after each trial, "
                          f"mean over {seeds} seeds")
    for r in results:
        if r["init"] == "rules" and r["seed"] == 0:
            for plane, text in zip(PLANES, r["learned"]):
                atomic_write(out / f"{plane}_learned_{r['feedback']}.yaml", text)
    metrics = {"nfrb_ufrb": steps, "criterion_zmp_rms_m": target,
               "evaluation_scenario": "robots/scenarios/push.yaml" + (" (quick: shortened)" if quick else ""),
               "training_scenario": "robots/scenarios/payload.yaml" + (" (quick: shortened)" if quick else ""),
               "seeds": seeds, "trials": trials, "zmp_rms_on_evaluation": summary,
               "trials_to_criterion": reach,
               "ufrb_on_training": ufrb_train.metrics()}
    write_json(out / "metrics.json", metrics)
    atomic_write(out / "report.md", _report(metrics, quick))
    return metrics


def _v(value):
    return np.nan if value is None else value


def _report(m: dict, quick: bool) -> str:
    lines = ["# lnhd pipeline report", ""]
    if quick:
        lines += ["*Quick run (`--quick`): short walks, few seeds and trials; the figures only "
                  "show that the chain works.*", ""]
    lines += ["## Knowledge integration", "",
              "| plane | NFRB rules | cells the data never reached | UFRB rules | conflicts | gaps |",
              "| --- | --- | --- | --- | --- | --- |"]
    for plane, s in m["nfrb_ufrb"].items():
        lines.append(f"| {plane} | {s['nfrb_rules']} | {s['unreached']} | {s['ufrb_rules']} | "
                     f"{s['conflicts']} | {s['gaps']} |")
    lines += ["", "NFRB: Wang-Mendel extraction from `data/biped_demo_dd.csv` (the demonstrator "
              "walking the payload scenario). UFRB: expert rules fused with the NFRB by the weighted "
              "mean, alpha 0.5.", "",
              f"## ZMP RMS error on the evaluation scenario ({m['evaluation_scenario']})", "",
              f"Trained on {m['training_scenario']} for {m['trials']} trials; "
              f"{m['seeds']} seeds; mean +- standard deviation over seeds.", "",
              "| controller | sagittal (mm) | frontal (mm) | falls |", "| --- | --- | --- | --- |"]
    for name, s in m["zmp_rms_on_evaluation"].items():
        lines.append(f"| {name} | {s['zmp_rms_x_mm_mean']:.1f} +- {s['zmp_rms_x_mm_std']:.1f} | "
                     f"{s['zmp_rms_y_mm_mean']:.1f} +- {s['zmp_rms_y_mm_std']:.1f} | "
                     f"{s['falls']}/{s['runs']} |")
    lines += ["", "The trained rules are those of the best walk without exploration on the "
              "training scenario after any trial (the start included: `lnhd train --keep best`).",
              "", "Per seed (sagittal / frontal, mm; F: fell):", ""]
    for name, s in m["zmp_rms_on_evaluation"].items():
        cells = [f"{x:.1f} / {y:.1f}{' F' if f else ''}" for x, y, f in
                 zip(s["zmp_rms_x_mm_per_seed"], s["zmp_rms_y_mm_per_seed"], s["fell_per_seed"])]
        lines.append(f"- {name}: {'; '.join(cells)}")
    base = m["zmp_rms_on_evaluation"]["UFRB, before RL"]
    for name in ("after RL, numeric feedback", "after RL, fuzzy feedback"):
        s = m["zmp_rms_on_evaluation"][name]
        dx = 100 * (s["zmp_rms_x_mm_mean"] / base["zmp_rms_x_mm_mean"] - 1)
        dy = 100 * (s["zmp_rms_y_mm_mean"] / base["zmp_rms_y_mm_mean"] - 1)
        lines.append(f"\n{name}: {dx:+.0f} % sagittal, {dy:+.0f} % frontal against the untrained UFRB.")
    lines += ["", "## Trials to the criterion", "",
              f"Criterion: a training trial with ZMP RMS error at most "
              f"{1000 * m['criterion_zmp_rms_m']:.1f} mm in the worse plane (the untrained UFRB's own "
              f"error on the training scenario times {CRITERION_FACTOR}).", "",
              "| start | reached | mean trials (where reached) | per seed |", "| --- | --- | --- | --- |"]
    for name, r in m["trials_to_criterion"].items():
        mean = "-" if r["mean_trials_where_reached"] is None else f"{r['mean_trials_where_reached']:.1f}"
        per = ", ".join("not reached" if v is None else str(v) for v in r["per_seed"])
        lines.append(f"| {name} | {r['reached']}/{r['runs']} | {mean} | {per} |")
    lines += ["", "## ZMP paths (evaluation scenario)", "",
              "![LNHD gait before learning](zmp_ufrb.png)", "",
              "![after RL with numeric feedback](zmp_numeric_rl.png)", "",
              "![after RL with fuzzy feedback](zmp_fuzzy_rl.png)", "",
              "## Learning curves (training scenario)", "", "![learning curves](learning_curves.png)", ""]
    return "\n".join(lines)
