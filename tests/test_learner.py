"""The learner interface: learners chosen by name, their settings from the command line and a
sweep file, callbacks, and a trainer that assumes nothing of a learner's updates."""

import json

import numpy as np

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
    for bad, where, message in (("learner: cma", "5:1", "learner: must be garic, fixed, random_search, experience or cmaes, not 'cma'"),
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


# ----------------------------------------------------------------------------- random search
def _search(**settings):
    from lnhd_cli.learning.learner import Task
    from lnhd_cli.learning.random_search import RandomSearch

    task = Task(tuple(START), (2, 3), "rules", 0.01)
    return RandomSearch(task, RandomSearch.Settings(**settings), np.random.default_rng(3))


def _walk_with_reward(trial, proposal, reward):
    from lnhd_cli.learning.learner import TrainingWalk

    ticks = 4
    return TrainingWalk(trial, proposal, {"fell": False}, np.zeros((ticks, 1)),
                        np.zeros((ticks, 2)), np.ones(ticks, bool), np.full(ticks, reward),
                        np.zeros(ticks))


def _consequent_centres(learner, proposal):
    return np.concatenate([learner.actors[k].engine.__class__(proposal.rule_bases[i]).rule_centre
                           for k, i in enumerate(learner.task.learned)])


def test_random_search_walks_the_start_then_pairs_and_lands_on_the_better_walk():
    """One direction and step = noise / 2: theta moves to the better walk of the pair; the
    first walk and a last walk where no pair fits walk theta itself."""
    learner = _search(noise=0.1, step=0.05)
    start = learner.propose(1, 6)
    learner.learn(_walk_with_reward(1, start, 0.5))
    assert learner.theta.tolist() == learner.space.normalised(_consequent_centres(learner, start)).tolist()
    plus = learner.propose(2, 6)
    learner.learn(_walk_with_reward(2, plus, 0.2))
    minus = learner.propose(3, 6)
    learner.learn(_walk_with_reward(3, minus, 0.4))  # the - walk is the better one
    assert [plus.exploration, minus.exploration, start.exploration] == [0.0015, 0.0015, 0.0]
    walked_minus = _consequent_centres(learner, minus)
    assert np.abs(learner.space.middle + learner.space.half * learner.theta - walked_minus).max() < 1e-6
    assert len(learner.critic()["updates"]) == 1
    for trial in (4, 5):  # a pair still fits: walks 4 and 5
        learner.learn(_walk_with_reward(trial, learner.propose(trial, 6), 0.1))
        assert learner.searching
    last = learner.propose(6, 6)
    assert last.exploration == 0.0 and not learner.searching
    assert not any(p.explored for p in (start, plus, minus, last))  # each may be kept


def test_random_search_moves_nothing_when_the_rewards_do_not_differ():
    learner = _search()
    learner.learn(_walk_with_reward(1, learner.propose(1, 4), 1.0))
    before = learner.theta.copy()
    for trial in (2, 3):
        learner.learn(_walk_with_reward(trial, learner.propose(trial, 4), 1.0))
    assert learner.theta.tolist() == before.tolist()
    assert learner.critic()["updates"][0]["reward_spread"] == 0.0


def test_random_search_uses_the_best_directions_and_its_state_resumes():
    learner, twin = _search(directions=3, best=2), _search(directions=3, best=2)
    rewards = [0.3, 0.1, 0.0, 0.05, 0.9, 0.2, 0.6]  # the start, then (+, -) for three directions
    before = learner.theta.copy()
    for trial, reward in enumerate(rewards, 1):
        proposal = learner.propose(trial, 12)
        if trial == 7:
            deltas = np.array(learner.directions)
        learner.learn(_walk_with_reward(trial, proposal, reward))
        if trial == 4:  # mid-update: a checkpoint, the Generator with it
            twin.load(json.loads(json.dumps(learner.state())))
            twin.rng.bit_generator.state = learner.rng.bit_generator.state
    for trial, reward in enumerate(rewards[4:], 5):
        twin.learn(_walk_with_reward(trial, twin.propose(trial, 12), reward))
    assert twin.state() == learner.state()
    (update,) = learner.critic()["updates"]
    assert (update["rewards_plus"], update["rewards_minus"]) == ([0.1, 0.05, 0.2], [0.0, 0.9, 0.6])
    # the update used the two directions whose better walk scored best: 2 (0.9) and 3 (0.6)
    spread = np.std([0.05, 0.9, 0.2, 0.6])
    assert update["reward_spread"] == pytest.approx(spread)
    expected = before + 0.05 / (2 * spread) * ((0.05 - 0.9) * deltas[1] + (0.2 - 0.6) * deltas[2])
    assert learner.theta == pytest.approx(np.clip(expected, -1, 1))
    with pytest.raises(ValueError, match="does not fit"):
        twin.load({**learner.state(), "theta": [0.0]})
    with pytest.raises(ValueError):
        twin.load({**learner.state(), "theta": "far"})


# ----------------------------------------------------------------------------- CMA-ES
def _cmaes(**settings):
    from lnhd_cli.learning.cmaes import Cmaes
    from lnhd_cli.learning.learner import Task

    task = Task(tuple(START), (2, 3), "rules", 0.01)
    return Cmaes(task, Cmaes.Settings(**settings), np.random.default_rng(5))


def test_cmaes_walks_the_mean_first_and_last_and_generations_between():
    """Walk 1 is the start; then whole generations of ``population`` samples; a last walk
    where no whole generation fits walks the mean; none is an exploration (each may be kept)."""
    learner = _cmaes(population=3)
    proposals = []
    for trial in range(1, 7):
        proposals.append(learner.propose(trial, 6))
        assert learner.sampling == (trial in (2, 3, 4))
        learner.learn(_walk_with_reward(trial, proposals[-1], 0.1 * trial))
    assert len(learner.critic()["updates"]) == 1 and learner.samples == []
    assert [p.exploration > 0 for p in proposals] == [False, True, True, True, False, False]
    assert not any(p.explored for p in proposals)
    start = learner.space.normalised(_consequent_centres(learner, proposals[0]))
    assert np.abs(start - learner.space.normalised(np.concatenate(
        [a.centres_ for a in learner.actors]))).max() < 1e-9


def test_cmaes_with_two_samples_moves_the_mean_to_the_better_one():
    """Population 2: one parent of weight 1, so the mean lands on the better walk's point."""
    learner = _cmaes(population=2)
    learner.learn(_walk_with_reward(1, learner.propose(1, 9), 0.5))
    worse = learner.propose(2, 9)
    learner.learn(_walk_with_reward(2, worse, 0.2))
    better = learner.propose(3, 9)
    walked = learner.space.normalised(_consequent_centres(learner, better))
    learner.learn(_walk_with_reward(3, better, 0.4))
    assert np.abs(learner.mean - walked).max() < 1e-6
    assert learner.critic()["updates"][0]["rewards"] == [0.2, 0.4]


def test_cmaes_climbs_a_known_reward_and_its_state_resumes():
    """A reward peaked 0.3 half ranges from the start in every centre (inside the ranges):
    80 walks take the mean most of the way; a checkpoint mid-generation (the Generator with
    it) resumes to the same state as the uninterrupted search."""
    learner, twin = _cmaes(population=6), _cmaes(population=6)
    target = np.clip(learner.mean + 0.3, -0.95, 0.95)

    def reward(proposal):
        return float(-np.mean((learner.space.normalised(_consequent_centres(learner, proposal))
                               - target) ** 2))

    start_distance = np.linalg.norm(learner.mean - target)
    for trial in range(1, 81):
        proposal = learner.propose(trial, 80)
        learner.learn(_walk_with_reward(trial, proposal, reward(proposal)))
        if trial == 5:  # walks 2 to 7 are the first generation
            twin.load(json.loads(json.dumps(learner.state())))
            twin.rng.bit_generator.state = learner.rng.bit_generator.state
    assert np.linalg.norm(learner.mean - target) < 0.3 * start_distance
    assert len(learner.critic()["updates"]) == 13
    for trial in range(6, 81):
        proposal = twin.propose(trial, 80)
        twin.learn(_walk_with_reward(trial, proposal, reward(proposal)))
    assert twin.state() == learner.state()
    with pytest.raises(ValueError, match="does not fit"):
        twin.load({**learner.state(), "mean": [0.0]})
    with pytest.raises(ValueError):
        twin.load({**learner.state(), "sigma": "wide"})


def test_cmaes_trains_from_the_command_line(run, tmp_path):
    scenario = tmp_path / "short.yaml"
    scenario.write_text(SHORT_YAML)
    out = tmp_path / "cma"
    result = run("--quiet", "train", "--learner", "cmaes", "--trials", "4", "--set",
                 "population=3", "--scenario", scenario, "--out", out)
    assert result.exit_code == 0, result.stderr
    rows = [row.split(",") for row in (out / "learning_curve.csv").read_text().splitlines()[1:]]
    assert [row[1] for row in rows] == ["0"] * 4
    assert [float(row[-1]) > 0 for row in rows] == [False, True, True, True]
    assert len(json.loads((out / "critic.json").read_text())["updates"]) == 1
    refused = run("--quiet", "train", "--learner", "cmaes", "--set", "population=1",
                  "--scenario", scenario, "--out", tmp_path / "no")
    assert (refused.exit_code, refused.stderr) == (
        2, "error: --set population: Input should be greater than or equal to 2\n")
    assert not (tmp_path / "no").exists()


def test_random_search_trains_from_the_command_line(run, tmp_path):
    scenario = tmp_path / "short.yaml"
    scenario.write_text(SHORT_YAML)
    out = tmp_path / "ars"
    result = run("--quiet", "train", "--learner", "random_search", "--trials", "4", "--set",
                 "noise=0.2", "--scenario", scenario, "--out", out)
    assert result.exit_code == 0, result.stderr
    rows = [row.split(",") for row in (out / "learning_curve.csv").read_text().splitlines()[1:]]
    assert [row[1] for row in rows] == ["0"] * 4
    assert [float(row[-1]) for row in rows] == [0.0, 0.003, 0.003, 0.0]
    assert len(json.loads((out / "critic.json").read_text())["updates"]) == 1
    refused = run("--quiet", "train", "--learner", "random_search", "--set", "noise=2",
                  "--scenario", scenario, "--out", tmp_path / "no")
    assert (refused.exit_code, refused.stderr) == (
        2, "error: --set noise: Input should be less than or equal to 1\n")
    refused = run("--quiet", "train", "--learner", "random_search", "--set", "best=2",
                  "--scenario", scenario, "--out", tmp_path / "no")
    assert (refused.exit_code, refused.stderr) == (
        2, "error: --set best: 2 is more than directions (1)\n")
    assert not (tmp_path / "no").exists()


def test_garic_tells_how_its_last_update_moved_each_centre():
    """critic + SAM, clipped to max_step and the output range, is the move made (what
    benchmarks/learning_stalls.py reads)."""
    seen = []

    class Look(Callback):
        def on_walk(self, trainer, walk):
            agent = trainer.learner_.agent
            seen.append((walk.proposal.explored, agent.centres.copy(), agent.last_update))

    options = TrainingOptions(feedback="fuzzy", trials=3, learn="all")
    evaluation = load_rule_base((ROOT / "rules/evaluation.yaml").read_text())
    trainer = build_trainer(START, SHORT, options, evaluation=evaluation).fit(callbacks=[Look()])
    agent = trainer.learner_.agent
    limit = trainer.settings_.max_step * agent.unit
    before = np.concatenate([a.initial_centres for a in agent.actors])
    assert [explored for explored, _, _ in seen] == [False, True, False]
    critic_moved = False
    for explored, after, parts in seen:
        assert explored or not parts.sam.any()  # SAM steps only after an exploring walk
        np.testing.assert_allclose(after - parts.applied, before, atol=1e-12)
        # the sum clipped to max_step, then to the output's range on the centres' grid
        wanted = np.clip(parts.critic + parts.sam, -limit, limit)
        np.testing.assert_allclose(parts.applied, agent.quantize(before + wanted) - before,
                                   atol=1e-12)
        critic_moved = critic_moved or bool(parts.critic.any())
        before = after
    assert critic_moved  # the critic identified the response and stepped


# ----------------------------------------------------------------------------- room past a range's end
PHASE_TEXT = (ROOT / "rules/start/sagittal_phase.yaml").read_text()


def test_a_centre_with_room_widens_its_range_to_it_and_walks_as_written():
    from lnhd_cli.fuzzy.engine import Engine
    from lnhd_cli.knowledge.diff import diff_markdown, diff_rule_bases
    from lnhd_cli.learning.actor import RuleBaseActor

    base = load_rule_base(PHASE_TEXT)
    assert base.output.range == (-0.015, 0.015)
    actor = RuleBaseActor(base, room=0.02)
    assert actor.limits == (-0.02, 0.02) and RuleBaseActor(base).limits == (-0.015, 0.015)
    centres = actor.initial_centres.copy()
    centres[0], centres[4] = 0.0183, 0.025  # past the end; past the room
    learned = actor.rule_base(centres)
    assert learned.output.range == (-0.015, 0.02)  # to the centres, no further
    assert Engine(learned).rule_centre.tolist() == [0.0183, 0.005, 0.005, 0.01, 0.02]
    again = load_rule_base(learned.to_yaml())  # the file states the centres exactly
    assert Engine(again).rule_centre.tolist() == [0.0183, 0.005, 0.005, 0.01, 0.02]
    assert "range [-15.00, 15.00] in A, [-15.00, 20.00] in B" in diff_markdown(diff_rule_bases(base, again))
    # without room the same centres stop at the range's end and the range stays
    kept = RuleBaseActor(base).rule_base(centres)
    assert kept.output.range == (-0.015, 0.015)
    assert Engine(kept).rule_centre.tolist() == [0.015, 0.005, 0.005, 0.01, 0.015]


def test_a_shoulder_keeps_its_centre_when_the_range_widens():
    """A shoulder's mean of maximum runs to the range's end: where the range widens, the rule
    on it is closed and moved back, so an unchanged rule walks as before."""
    from lnhd_cli.fuzzy.engine import Engine
    from lnhd_cli.learning.actor import RuleBaseActor

    text = PHASE_TEXT.replace("PB: tri(0.01, 0.015, 0.015)", "PB: ramp(0.01, 0.015)")
    actor = RuleBaseActor(load_rule_base(text), room=0.02)
    centres = actor.initial_centres.copy()
    assert centres.tolist() == [0.015, 0.005, 0.005, 0.01, 0.015]
    centres[1] = -0.0172  # rule 2 past the lower end; rules 1 and 5 stay on PB
    learned = load_rule_base(actor.rule_base(centres).to_yaml())
    assert learned.output.range == (-0.0172, 0.015)
    assert Engine(learned).rule_centre.tolist() == [0.015, -0.0172, 0.005, 0.01, 0.015]


def test_widen_lets_a_learner_take_a_centre_to_the_robots_hip_shift_bound(run, tmp_path):
    from lnhd_cli.learning.learner import Task
    from lnhd_cli.learning.random_search import RandomSearch

    task = Task(tuple(START), (2, 3), "rules", 0.01, shift_bound=(0.02, 0.012))
    wide = RandomSearch(task, RandomSearch.Settings(widen=True), np.random.default_rng(0))
    assert [a.limits for a in wide.actors] == [(-0.02, 0.02), (-0.015, 0.015)]  # frontal: 12 mm
    narrow = RandomSearch(task, RandomSearch.Settings(), np.random.default_rng(0))
    assert [a.limits for a in narrow.actors] == [(-0.015, 0.015)] * 2
    wide.theta[:] = 5.0  # far past every end: walked at the limits
    walked = wide.space.rule_bases(wide.theta)
    assert walked[2].output.range == (-0.015, 0.02) and walked[3].output.range == (-0.015, 0.015)
    scenario = tmp_path / "short.yaml"
    scenario.write_text(SHORT_YAML)
    result = run("--quiet", "train", "--set", "widen=true", "--trials", "2", "--scenario",
                 scenario, "--out", tmp_path / "garic")
    assert result.exit_code == 0, result.stderr
    assert '"widen": true' in (tmp_path / "garic/metrics.json").read_text()
    from lnhd_cli.learning.garic import GaricLearner

    garic = GaricLearner(task, GaricLearner.Settings(widen=True), np.random.default_rng(0))
    assert [a.limits for a in garic.agent.actors] == [(-0.02, 0.02), (-0.015, 0.015)]
