"""Learning that survives a fall: a fallen walk is scored, recorded, checkpointed with finite
numbers only, learned from, and training goes on; --resume after a fall is the same run."""

import json
import math

import pytest

from lnhd_cli.fuzzy.rulebase import load_rule_base
from lnhd_cli.learning.learner import FALL_SCORE, score
from lnhd_cli.learning.train import Trainer
from lnhd_cli.robot.scenario import Scenario

from conftest import ROOT

START = [load_rule_base((ROOT / "rules/start" / f"{n}.yaml").read_text())
         for n in ("sagittal", "frontal", "sagittal_phase", "frontal_phase")]
EVALUATION = load_rule_base((ROOT / "rules/evaluation.yaml").read_text())
# a sideways shove at 0.8 s that no rule base here survives: every walk falls at about 1.1 s
SHOVE = "lnhd: 1\nduration: 2.0\ngait: {steps: 2}\npushes: [{link: trunk, force: [0, 15, 0], at: 0.8, duration: 0.2}]\n"


def _finite_everywhere(out):
    """Every JSON artifact parses without NaN or infinities; no CSV cell is one."""
    def refuse(constant):
        raise ValueError(f"{constant} in an artifact")

    for path in out.rglob("*.json"):
        json.loads(path.read_text(), parse_constant=refuse)
    for path in out.rglob("*.csv"):
        cells = {cell.lower() for line in path.read_text().splitlines() for cell in line.split(",")}
        assert not cells & {"inf", "-inf", "nan"}, path


def test_a_fall_scores_below_every_walk_that_stands():
    standing = {"fell": False, "zmp_rms_x_m": 0.5, "zmp_rms_y_m": 0.3, "steps_planned": 8,
                "steps_taken": 8}
    early = {"fell": True, "zmp_rms_x_m": 0.01, "zmp_rms_y_m": 0.01, "steps_planned": 8,
             "steps_taken": 2}
    late = dict(early, steps_taken=6)
    assert score(standing) == pytest.approx(0.4)
    assert score(standing) < FALL_SCORE < score(late) < score(early)
    assert score(early) == pytest.approx(1.75) and math.isfinite(score(dict(early, zmp_rms_x_m=None)))


def test_a_run_whose_every_walk_falls_writes_its_curve_and_exits_0_or_1(run, tmp_path):
    scenario = tmp_path / "shove.yaml"
    scenario.write_text(SHOVE)
    args = ["train", "--scenario", scenario, "--init", "random", "--learn", "all", "--trials", "2",
            "--seed", "2"]
    result = run(*args, "--out", tmp_path / "a")
    assert result.exit_code == 0, result.stderr
    assert result.stderr.endswith("2 of 2 training walks fell (walk 1, 2); the trained rules "
                                  "fell on training\n")
    curve = (tmp_path / "a/learning_curve.csv").read_text().splitlines()
    assert [row.split(",")[5] for row in curve[1:]] == ["1", "1"]
    assert all(float(row.split(",")[4]) < -0.3 for row in curve[1:])  # the lost ticks count -1
    _finite_everywhere(tmp_path / "a")
    checkpoint = json.loads((tmp_path / "a/checkpoint.json").read_text())
    assert checkpoint["best"]["score"] > FALL_SCORE
    failed = run(*args, "--fail-on-fall", "--out", tmp_path / "b")
    assert (failed.exit_code, failed.stderr.splitlines()[-1]) == (
        1, "error: 2 of 2 training walks fell (walk 1, 2); the trained rules fell on training")
    assert (tmp_path / "b/learning_curve.csv").read_text() == "\n".join(curve) + "\n"
    _finite_everywhere(tmp_path / "b")


def test_after_a_fall_the_critic_learns_the_next_walk_explores_and_resume_is_the_same(tmp_path):
    scenario = Scenario(duration=2.0, gait={"steps": 2}, pushes=[
        {"link": "trunk", "force": [0, 15, 0], "at": 0.8, "duration": 0.2}])  # SHOVE
    settings = {"explore_every": 3}  # by the schedule only walk 3 would explore; it is the last

    def trainer():
        return Trainer(START, scenario, evaluation=EVALUATION, learn="all", trials=3, seed=5,
                       settings=settings)

    straight = trainer().fit()
    assert [r["explored"] for r in straight.curve_] == [0, 1, 0]  # walk 2 explores: 1 fell
    assert all(r["fell"] for r in straight.curve_)
    agent = straight.learner_.agent
    assert math.isfinite(agent.critic.walk_baseline)  # the fallen walks reached the critic
    first, last = straight.curve_[0], straight.curve_[2]
    assert (first["zmp_rms_x_m"], first["zmp_rms_y_m"]) != (last["zmp_rms_x_m"],
                                                            last["zmp_rms_y_m"])  # moved away
    done = []

    def killed_after_one(n):
        done.append(n)
        if len(done) == 1:
            raise KeyboardInterrupt  # once the first (fallen) walk's checkpoint is written

    with pytest.raises(KeyboardInterrupt):
        trainer().fit(checkpoint=tmp_path / "checkpoint.json", advance=killed_after_one)
    resumed = trainer().fit(checkpoint=tmp_path / "checkpoint.json", resume=True)
    assert resumed.curve_ == straight.curve_ and resumed.kept_trial_ == straight.kept_trial_
    assert [r.to_yaml() for r in resumed.learned_rule_bases_] == \
        [r.to_yaml() for r in straight.learned_rule_bases_]
    assert resumed.checkpoint() == straight.checkpoint()
