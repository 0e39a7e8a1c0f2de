"""benchmarks/ppo.py's measures and tables (--table, no training: no SB3 or torch needed)."""

import json
import subprocess
import sys

from conftest import ROOT

SCRIPT = ROOT / "benchmarks/ppo.py"


def walk(n, kind, x, y=None, fell=False):
    return {"walk": n, "kind": kind, "zmp_rms_x_mm": x, "zmp_rms_y_mm": x if y is None else y, "fell": fell}


def measured(tmp_path):
    """Two seeds of a residual run on task t (target 8 / 8 mm): seed 0 reaches it at walk 3,
    seed 1 falls on its training walk and never reaches it (the frontal plane misses)."""
    data = {"method": "test", "settings": {"residual": True, "residual_bound_mm": 5}, "seeds": [0, 1],
            "accounting": "every walk counted",
            "references": {"t": {"zmp_rms_x_mm": 10.0, "zmp_rms_y_mm": 10.0, "fell": False,
                                 "target_mm": [8.0, 8.0]}},
            "runs": [{"task": "t", "seed": 0, "walks": [walk(1, "eval", 12), walk(2, "train", 9),
                                                        walk(3, "eval", 7.9)]},
                     {"task": "t", "seed": 1, "walks": [walk(1, "eval", 12), walk(2, "train", 5, fell=True),
                                                        walk(3, "eval", 7, 9)]}]}
    path = tmp_path / "ppo.json"
    path.write_text(json.dumps(data))
    fuzzy = {"results": [{"start": "lnhd", "task": "t", "seed": s, "curve": [
        {"x_mm": 8.0, "y_mm": 8.0, "explored": 0, "fell": 0},
        {"x_mm": 8.0, "y_mm": 8.0, "explored": 1, "fell": 0}]} for s in (0, 1)]}
    (tmp_path / "fuzzy.json").write_text(json.dumps(fuzzy))
    return path


def table(*args):
    return subprocess.run([sys.executable, str(SCRIPT), "--table", *map(str, args)],
                          capture_output=True, text=True)


def test_the_measures_count_every_walk_censor_misses_and_charge_falls(tmp_path):
    path = measured(tmp_path)
    done = table(path, "--markdown", tmp_path / "t.md", "--json", tmp_path / "t.json")
    assert done.returncode == 0, done.stderr
    row = next(line for line in done.stdout.splitlines() if line.startswith("| PPO residual"))
    cells = [c.strip() for c in row.strip("|").split("|")]
    # walks a run, first walk, reached, walks to target (3 and the censored 3 + 1), cost, falls
    cost = ((12 + 9 + 7.9) / 3 + (12 + 100 + 8) / 3) / 2
    assert cells[1:7] == ["3", "12.0 / 12.0", "1/2", "3.5 [3.0, 4.0]",
                          f"{cost:.2f} [{(12 + 9 + 7.9) / 3:.2f}, {(12 + 100 + 8) / 3:.2f}]", "1"]
    assert (tmp_path / "t.md").read_text() == done.stdout
    summary = json.loads((tmp_path / "t.json").read_text())["summary"]["t"]
    assert summary["per_seed"]["walks_to_target"] == [3, 4] and summary["falls_total"] == 1


def test_compare_gives_the_difference_its_interval_and_says_when_it_holds_zero(tmp_path):
    path = measured(tmp_path)
    done = table(path, "--compare", f"{tmp_path / 'fuzzy.json'}:lnhd")
    assert done.returncode == 0, done.stderr
    row = next(line for line in done.stdout.splitlines() if line.startswith("| PPO residual"))
    cells = [c.strip() for c in row.strip("|").split("|")]
    assert cells[8] == "+2.5 [+2.0, +3.0]; PPO higher"
    assert cells[10] == "+0.5 [+0.0, +1.0]; no measurable difference"
    fuzzy = next(line for line in done.stdout.splitlines() if line.startswith("| fuzzy RL from lnhd"))
    assert "| 2/2 | 1.0 [1.0, 1.0] | 8.00 [8.00, 8.00] | 0 |" in fuzzy


def test_a_compare_file_without_the_start_is_refused_before_any_work(tmp_path):
    path = measured(tmp_path)
    done = table(path, "--compare", f"{tmp_path / 'fuzzy.json'}:random")
    assert done.returncode == 1
    assert done.stderr == f"error: {tmp_path / 'fuzzy.json'}: no start named random (starts: lnhd)\n"
