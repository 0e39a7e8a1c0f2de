"""The learner interface: learners chosen by name, their settings from the command line and a
sweep file, callbacks, and a trainer that assumes nothing of a learner's updates."""

import json

import pytest

from lnhd_cli.fuzzy.rulebase import load_rule_base
from lnhd_cli.learning.learner import LEARNERS, FixedRules, Settings, learner_settings
from lnhd_cli.learning.train import Callback, TrainingOptions, build_trainer
from lnhd_cli.robot.scenario import Scenario

from conftest import ROOT

START = [load_rule_base((ROOT / "rules/start" / f"{n}.yaml").read_text())
         for n in ("sagittal", "frontal", "sagittal_phase", "frontal_phase")]
SHORT = Scenario(duration=2.0, gait={"steps": 2}, payload={"mass": 0.3, "offset": [0.03, 0, 0]})
SHORT_YAML = "lnhd: 1\nduration: 2.0\ngait: {steps: 2}\npayload: {mass: 0.3, offset: [0.03, 0, 0]}\n"


class Pairs(Settings):
    every: int = 2


class LearnsInPairs(FixedRules):
    """A test learner that updates once per two walks (the trainer must not care)."""

    Settings = Pairs

    def __init__(self, task, settings, rng):
        super().__init__(task, settings, rng)
        self.every, self.pending, self.updates = settings.every, [], 0

    def learn(self, walk):
        self.pending.append(walk.trial)
        if len(self.pending) == self.every:
            self.updates, self.pending = self.updates + 1, []

    def state(self):
        return {"pending": self.pending, "updates": self.updates}

    def load(self, state):
        self.pending, self.updates = list(state["pending"]), int(state["updates"])


def test_the_fixed_learner_walks_its_start_every_time(run, tmp_path):
    scenario = tmp_path / "short.yaml"
    scenario.write_text(SHORT_YAML)
    out = tmp_path / "fixed"
    result = run("--quiet", "train", "--learner", "fixed", "--trials", "2", "--scenario", scenario,
                 "--out", out)
    assert result.exit_code == 0, result.stderr
    rows = (out / "learning_curve.csv").read_text().splitlines()[1:]
    assert len(rows) == 2 and len({row.split(",", 1)[1] for row in rows}) == 1  # the same walk
    assert json.loads((out / "critic.json").read_text()) == {}
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["kept_trial"] == 1
    before, after = metrics["evaluation"]["training"]["initial"], \
        metrics["evaluation"]["training"]["trained"]
    assert (before["zmp_rms_x_m"], before["zmp_rms_y_m"]) == (after["zmp_rms_x_m"],
                                                              after["zmp_rms_y_m"])


def test_a_registered_learner_is_chosen_by_name_and_may_update_when_it_likes(monkeypatch,
                                                                              tmp_path):
    monkeypatch.setitem(LEARNERS, "pairs", "test_learner:LearnsInPairs")
    seen = []

    class Watch(Callback):
        def on_training_start(self, trainer):
            seen.append("start")

        def on_walk(self, trainer, walk):
            seen.append(walk.trial)
            return walk.trial < 2  # stop after the second walk

        def on_training_end(self, trainer):
            seen.append("end")

    options = TrainingOptions(feedback="numeric", trials=4, learner="pairs", settings={"every": 2})
    trainer = build_trainer(START, SHORT, options).fit(callbacks=[Watch()])
    assert seen == ["start", 1, 2, "end"] and len(trainer.curve_) == 2
    assert (trainer.learner_.updates, trainer.learner_.pending) == (1, [])
    # resumed from a checkpoint, the learner's own state comes back
    path = tmp_path / "checkpoint.json"
    build_trainer(START, SHORT, {**options.__dict__, "trials": 3}).fit(checkpoint=path)
    resumed = build_trainer(START, SHORT, options).fit(checkpoint=path, resume=True)
    assert len(resumed.curve_) == 4 and resumed.learner_.updates == 2  # walks 1-2 and 3-4
    assert resumed.learner_.pending == []


def test_settings_are_checked_against_the_learner(monkeypatch):
    assert learner_settings("garic", {"sigma0": 0.003, "explore_every": 3}).sigma0 == 0.003
    with pytest.raises(Exception, match="settings sigma0: Input should be greater than 0"):
        learner_settings("garic", {"sigma0": 0})
    with pytest.raises(Exception, match=r"settings every: not a setting of the fixed learner "
                                        r"\(its settings: none\)"):
        learner_settings("fixed", {"every": 2})


def test_explore_every_walk_but_the_last(run, tmp_path):
    """explore_every 1: no walk but the last is a candidate to keep (the best is the last)."""
    scenario = tmp_path / "short.yaml"
    scenario.write_text(SHORT_YAML)
    out = tmp_path / "t"
    result = run("--quiet", "train", "--trials", "2", "--scenario", scenario, "--set",
                 "explore_every=1", "--set", "sigma0=0.003", "--out", out)
    assert result.exit_code == 0, result.stderr
    explored = [row.split(",")[1] for row in
                (out / "learning_curve.csv").read_text().splitlines()[1:]]
    assert explored == ["1", "0"]
    assert json.loads((out / "metrics.json").read_text())["kept_trial"] == 2


def test_a_sweep_file_sets_the_learner_and_its_errors_are_located(run, tmp_path):
    from lnhd_cli.experiments import sweep as sw

    (tmp_path / "short.yaml").write_text("lnhd: 1\nduration: 1.0\ngait: {steps: 2}\n")
    text = ("lnhd: 1\ntrials: 1\ntrain: short.yaml\nevaluate: [short.yaml]\n"
            "learner: {sigma0: 0.003, step: 0.25}\n")
    plan = sw.load_sweep(text, "s.yaml", tmp_path)
    assert {job.learner["sigma0"] for job in sw.jobs(plan)} == {0.003}
    default = sw.load_sweep(text.replace("learner: {sigma0: 0.003, step: 0.25}\n", ""), "s.yaml",
                            tmp_path)
    job = next(sw.jobs(default))
    assert job.learner is None  # points without it keep their fingerprints
    for bad, where, message in (("learner: {sigma0: -1}", "5:11", "learner.sigma0: Input should "
                                                                 "be greater than 0"),
                                ("learner: {sigmo: 1}", "5:11", "learner.sigmo: unknown field"),
                                ("learner: {anchor_best: 2}", "5:11",
                                 "learner.anchor_best: expected true or false, got 2")):
        path = tmp_path / "sweep.yaml"
        path.write_text(text.replace("learner: {sigma0: 0.003, step: 0.25}", bad))
        result = run("sweep", path, "--out", tmp_path / "out")
        assert (result.exit_code, result.stderr) == (2, f"error: {path}:{where}: {message}\n")
    # a learner chosen by name, with its settings under settings:, as lnhd train --learner --set
    named = sw.load_sweep(text.replace("learner: {sigma0: 0.003, step: 0.25}",
                                       "learner: fixed"), "s.yaml", tmp_path)
    assert {(job.learner_name, job.learner) for job in sw.jobs(named)} == {("fixed", None)}
    garic = sw.load_sweep(text.replace("learner: {sigma0: 0.003, step: 0.25}",
                                       "learner: garic\nsettings: {sigma0: 0.004}"), "s.yaml", tmp_path)
    assert {(job.learner_name, job.learner["sigma0"]) for job in sw.jobs(garic)} == {("garic", 0.004)}
    assert next(sw.jobs(garic)).fingerprint != next(sw.jobs(plan)).fingerprint
    for bad, where, message in (("learner: cma", "5:1", "learner: must be garic or fixed, not 'cma'"),
                                ("learner: garic\nsettings: {sigmo: 1}", "6:12",
                                 "settings.sigmo: unknown field"),
                                ("learner: {sigma0: 0.1}\nsettings: {step: 1}", "6:1",
                                 "settings: give the learner's settings here or as a mapping "
                                 "under learner:, not both")):
        path = tmp_path / "sweep.yaml"
        path.write_text(text.replace("learner: {sigma0: 0.003, step: 0.25}", bad))
        result = run("sweep", path, "--out", tmp_path / "out")
        assert (result.exit_code, result.stderr) == (2, f"error: {path}:{where}: {message}\n")


def test_the_learner_docs_show_is_the_shipped_one():
    import inspect

    from lnhd_cli.learning import learner

    section = (ROOT / "docs/extending.md").read_text().split("## A new learner", 1)[1].split("\n## ", 1)[0]
    blocks = [b.split("```", 1)[0].strip() for b in section.split("```python\n")[1:]]
    assert len(blocks) == 2 and blocks[0].startswith("class FixedRules")
    source = inspect.getsource(learner)
    assert all(block in source for block in blocks)
