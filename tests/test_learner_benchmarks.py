"""benchmarks/learners.py: its learner specs and when it reuses a run (the runs themselves are
benchmarks/knowledge.py's, walked by hand)."""

import json

import pytest
import shutil
import sys

from conftest import ROOT

sys.path.insert(0, str(ROOT / "benchmarks"))

import learners  # noqa: E402


def test_a_learner_spec_names_a_label_a_learner_and_its_settings():
    assert learners.parse_learner("garic") == ("garic", "garic", [])
    assert learners.parse_learner("wide=garic:widen=true,max_step=0.008") == (
        "wide", "garic", ["widen=true", "max_step=0.008"])
    assert learners.parse_learner("random_search:noise=0.2") == (
        "random_search", "random_search", ["noise=0.2"])


def test_a_run_is_reused_only_with_the_same_arguments_on_the_same_code(tmp_path):
    path = tmp_path / "garic.json"
    wanted = {"task": ["payload"], "start": ["lnhd=rules/start"], "seeds": 2, "walks": 3,
              "learner": "garic", "set": [], "heldout": False}
    code = learners.code_digest("garic")
    assert len(code) == 64 and code == learners.code_digest("garic")
    assert not learners.same_run(path, wanted, code)  # nothing there
    path.write_text(json.dumps({"args": {**wanted, "workers": 1, "out": str(path)}}))
    assert not learners.same_run(path, wanted, code)  # no stamp: made on unknown code
    path.with_suffix(".code").write_text(code)
    assert learners.same_run(path, wanted, code)  # the workers do not matter
    assert not learners.same_run(path, {**wanted, "seeds": 3}, code)
    assert not learners.same_run(path, wanted, "0" * 64)


def test_a_change_to_one_learners_module_is_news_to_its_runs_only(tmp_path, monkeypatch):
    shutil.copytree(ROOT / "lnhd_cli", tmp_path / "lnhd_cli")
    (tmp_path / "benchmarks").mkdir()
    shutil.copy(ROOT / "benchmarks/knowledge.py", tmp_path / "benchmarks")
    monkeypatch.setattr(learners, "ROOT", tmp_path)
    names = ("garic", "fixed", "random_search")
    before = {n: learners.code_digest(n) for n in names}
    assert len(set(before.values())) == 3
    with open(tmp_path / "lnhd_cli/learning/garic.py", "a") as garic:
        garic.write("\n")
    after = {n: learners.code_digest(n) for n in names}
    assert after["garic"] != before["garic"]
    assert (after["fixed"], after["random_search"]) == (before["fixed"], before["random_search"])
    with open(tmp_path / "lnhd_cli/learning/learner.py", "a") as registry:
        registry.write("\n")  # the registry's own module: news to every learner's runs
    assert all(learners.code_digest(n) != after[n] for n in names)


def _run(learner, start, task, seed, walks_to_target, walks=10, fell=False):
    """A run whose walks are above the target (12 mm) until ``walks_to_target`` (None: never)."""
    curve = [{"x_mm": 7.0 if walks_to_target and k + 1 >= walks_to_target else 12.0,
              "y_mm": 7.0 if walks_to_target and k + 1 >= walks_to_target else 12.0,
              "explored": 0, "fell": int(fell and k == 0)} for k in range(walks)]
    return {"start": f"{learner}-{start}", "task": task, "seed": seed, "curve": curve}


def test_the_goals_count_tasks_by_median_walks_and_by_a_third_of_randoms():
    tasks = {"easy": (2, 11), "hard": (None, None)}  # walks from lnhd and from random per seed
    results = [_run("garic", start, task, seed, pair[i])
               for task, pair in tasks.items() for i, start in enumerate(("lnhd", "random"))
               for seed in range(10)]
    results[0]["curve"][0]["fell"] = 1  # one fall from lnhd on easy
    data = {"args": {"walks": 10}, "results": results,
            "references": {task: {"metrics_mm": [10.0, 10.0]} for task in tasks}}
    lines = learners.goal_lines(data, ["garic"], "lnhd")
    assert lines[:4] == ["| task | garic |", "| --- | --- |",
                         "| easy | 2 (>10), x0.18 lower, 1 falls |",
                         "| hard | >10 (>10), x1.00 no measurable difference |"]
    assert lines[-1] == ("- garic: median at most 5 on 1 of 2, at most 1/3 of random's on 1 of 2, "
                         "1 falls from lnhd.")


def test_the_goals_hold_each_learners_rules_against_no_control():
    """With the tasks walked without control, a second table: the rules each learner holds
    after its walks (its last walk without exploration) against no control, per plane."""
    tasks = {"easy": (2, 11), "hard": (None, None)}
    results = [_run("garic", start, task, seed, pair[i])
               for task, pair in tasks.items() for i, start in enumerate(("lnhd", "random"))
               for seed in range(10)]
    for run in results:
        if run["start"] == "garic-lnhd" and run["task"] == "easy":
            run["curve"][-1].update(explored=1, x_mm=50.0)  # an exploring last walk is not held
    data = {"args": {"walks": 10}, "results": results,
            "references": {task: {"metrics_mm": [10.0, 10.0]} for task in tasks}}
    bare = {"easy": [[10.0, 10.0]] * 10, "hard": [[11.0, 13.0]] * 5 + [[11.0, 100.0]] * 5}
    lines = learners.goal_lines(data, ["garic"], "lnhd", bare=bare)
    table = lines[lines.index("| task | no control | garic |"):]
    assert table[:4] == ["| task | no control | garic |", "| --- | --- | --- |",
                         "| easy | 10.0 / 10.0 | 7.0 / 7.0 (both lower) |",
                         "| hard | 11.0 / 56.5 | 12.0 / 12.0 (higher / lower) |"]
    assert lines[-1] == ("- garic: median at most 5 on 1 of 2, at most 1/3 of random's on 1 of 2, "
                         "0 falls from lnhd, not worse than no control on 1 of 2.")


def test_ppo_runs_join_the_learners_table_measured_as_they_are():
    """benchmarks/ppo.py --measure runs become a start of their own: cut to the learners'
    walks, millimetres, the training walks marked as exploring; other runs are refused."""
    data = {"args": {"walks": 2}, "starts": [{"name": "garic"}], "results": [],
            "references": {"benchmarks/heldout2/wide.yaml": {"metrics_mm": [10.0, 10.0]}}}
    walks = [{"trial": k + 1, "explored": k % 2, "zmp_rms_x_m": 0.009, "zmp_rms_y_m": None,
              "fell": 0} for k in range(3)]
    ppo = {"settings": {"residual": True}, "runs": [{"task": "wide", "seed": 4, "curve": walks}]}
    learners.add_ppo(data, ppo)
    assert data["starts"][-1] == {"name": "ppo_residual"}
    assert data["results"] == [{"start": "ppo_residual", "task": "benchmarks/heldout2/wide.yaml",
                                "seed": 4, "curve": [
                                    {"x_mm": 9.0, "y_mm": None, "explored": 0, "fell": 0},
                                    {"x_mm": 9.0, "y_mm": None, "explored": 1, "fell": 0}]}]
    for bad, message in (({**ppo, "settings": {"residual": False}}, "not of a residual"),
                         ({**ppo, "runs": [dict(ppo["runs"][0], task="slow")]},
                          "its tasks and the learners' differ: slow, wide")):
        with pytest.raises(SystemExit, match=message):
            learners.add_ppo(dict(data, starts=[], results=[]), bad)
