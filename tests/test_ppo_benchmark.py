"""benchmarks/ppo.py's measures and tables (--table, no training: no SB3 or torch needed)."""

import json
import subprocess
import sys

from conftest import ROOT

SCRIPT = ROOT / "benchmarks/ppo.py"


def walk(trial, explored, x_mm, y_mm=None, fell=False):
    return {"trial": trial, "explored": int(explored), "zmp_rms_x_m": x_mm / 1000,
            "zmp_rms_y_m": (x_mm if y_mm is None else y_mm) / 1000, "fell": int(fell)}


def measured(tmp_path):
    """Two seeds of a residual run on task t (target 8 / 8 mm): seed 0 reaches it at walk 3,
    seed 1 falls on its training walk and never reaches it (its frontal error stays 9 mm);
    and a pipeline metrics.json whose fuzzy RL is at the target from walk 1 on both seeds."""
    data = {"method": "test", "settings": {"residual": True, "residual_bound_mm": 5}, "seeds": [0, 1],
            "accounting": "every walk counted",
            "references": {"t": {"zmp_rms_x_m": 0.01, "zmp_rms_y_m": 0.01, "fell": False,
                                 "target_m": [0.008, 0.008]}},
            "runs": [{"task": "t", "seed": 0, "curve": [walk(1, 0, 12), walk(2, 1, 9), walk(3, 0, 7.9)]},
                     {"task": "t", "seed": 1, "curve": [walk(1, 0, 12), walk(2, 1, 5, fell=True),
                                                        walk(3, 0, 7, 9)]}]}
    path = tmp_path / "ppo.json"
    path.write_text(json.dumps(data))
    pipeline = {"task_walks": 10, "starts": [{"id": "lnhd", "label": "LNHD start"}],
                "tasks": {"t": {"target_m": [0.008, 0.008], "measures": {"lnhd": {
                    "walks": [1, 1], "cost": [0.008, 0.008], "falls": [0, 0],
                    "first": [[0.008, 0.008], [0.008, 0.008]]}}}}}
    (tmp_path / "metrics.json").write_text(json.dumps(pipeline))
    return path


def table(*args):
    return subprocess.run([sys.executable, str(SCRIPT), "--table", *map(str, args)],
                          capture_output=True, text=True)


def cells_of(stdout: str, start: str) -> list[str]:
    line = next(line for line in stdout.splitlines() if line.startswith(f"| {start}"))
    return [c.strip() for c in line.strip("|").split("|")]


COSTS = ((12 + 9 + 7.9) / 3, (12 + 100 + 8) / 3)  # mm: seed 1's fall costs 100 mm


def test_the_measures_count_every_walk_censor_misses_and_charge_falls(tmp_path):
    path = measured(tmp_path)
    done = table(path, "--markdown", tmp_path / "t.md", "--json", tmp_path / "t.json")
    assert done.returncode == 0, done.stderr
    cells = cells_of(done.stdout, "PPO residual")
    # walks a run, first walk; within the first 10 walks seed 1 counts 11, over its run 3 + 1
    assert cells[1:3] == ["3", "12.0 / 12.0"]
    assert cells[3] == "7.0 [3.0, 11.0] (1/2)"
    assert cells[4] == f"{sum(COSTS) / 2:.2f} [{COSTS[0]:.2f}, {COSTS[1]:.2f}]"
    assert cells[5:8] == ["1", "3.5 [3.0, 4.0] (1/2)", "1"]
    assert (tmp_path / "t.md").read_text() == done.stdout
    summary = json.loads((tmp_path / "t.json").read_text())["summary"]["t"]
    assert summary["per_seed"]["window_walks_to_target"] == [3, 11] and summary["falls_total"] == 1


def test_compare_gives_the_difference_its_interval_and_says_when_it_holds_zero(tmp_path):
    path = measured(tmp_path)
    done = table(path, "--compare", f"{tmp_path / 'metrics.json'}:lnhd")
    assert done.returncode == 0, done.stderr
    cells = cells_of(done.stdout, "PPO residual")
    assert cells[9] == "+6.0 [+2.0, +10.0]; PPO higher"
    assert cells[10] == f"{sum(COSTS) / 2 - 8:+.2f} [{COSTS[0] - 8:+.2f}, {COSTS[1] - 8:+.2f}]; PPO higher"
    assert cells[11] == "+0.5 [+0.0, +1.0]; no measurable difference"
    fuzzy = cells_of(done.stdout, "fuzzy RL, LNHD start (lnhd pipeline)")
    assert fuzzy[1:6] == ["10", "8.0 / 8.0", "1.0 [1.0, 1.0] (2/2)", "8.00 [8.00, 8.00]", "0"]


def test_a_compare_file_without_the_start_is_refused_before_any_work(tmp_path):
    path = measured(tmp_path)
    done = table(path, "--compare", f"{tmp_path / 'metrics.json'}:random")
    assert done.returncode == 1
    assert done.stderr == f"error: {tmp_path / 'metrics.json'}: no start named random (starts: lnhd)\n"


def test_the_ppo_target_is_the_learners_target(tmp_path):
    """PPO's target on a task is the one benchmarks/knowledge.py gives the learners: 0.8 x the
    error map's mean error over the pipeline's ten walk seeds (noise seed + k, perturbed
    start k), so that PPO's runs stand in the learners' table."""
    import importlib.util

    sys.path.insert(0, str(ROOT / "benchmarks"))
    import knowledge

    spec = importlib.util.spec_from_file_location("ppo_benchmark", SCRIPT)
    ppo = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ppo)
    task = tmp_path / "short.yaml"
    task.write_text("lnhd: 1\nduration: 1.2\ngait: {steps: 1}\nseed: 3\n")
    start = [str(p) for p in ppo.start_rule_paths(None)]  # rules/start/, as --measure takes it
    reference = ppo.error_map_reference({"task": str(task), "start_rules": start})
    theirs = knowledge.reference(str(task))
    assert [round(1000 * t / 0.8, 9) for t in reference["target_m"]] == [
        round(v, 9) for v in theirs["metrics_mm"]]
