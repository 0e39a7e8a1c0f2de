"""The GARIC-style agent's pieces against hand-worked numbers, and short training runs."""

import json

import numpy as np
import pytest

from lnhd_cli.fuzzy.engine import Engine
from lnhd_cli.fuzzy.rulebase import load_rule_base
from lnhd_cli.learning.actor import FuzzyActor
from lnhd_cli.learning.agent import Critic, internal_reinforcement
from lnhd_cli.learning.train import Trainer
from lnhd_cli.robot.env import FeedbackSignal
from lnhd_cli.robot.scenario import Scenario

from conftest import ROOT, rule_base_text

TWO = {"L": "tri(0, 0, 1)", "H": "tri(0, 1, 1)"}
OUT = {"Lo": "tri(0, 0, 1)", "Hi": "tri(0, 1, 1)"}


def test_internal_reinforcement_in_its_three_cases():
    assert internal_reinforcement(0.5, 2.0, 3.0, start=True, failure=False, gamma=0.9) == 0.0
    assert internal_reinforcement(-1.0, 2.0, 3.0, start=False, failure=True, gamma=0.9) == -3.0
    assert internal_reinforcement(0.5, 2.0, 3.0, start=False, failure=False, gamma=0.9) == \
        pytest.approx(0.5 + 0.9 * 3.0 - 2.0)


def test_one_critic_update_by_hand():
    critic = Critic(2, 1, np.random.default_rng(0), beta=0.2, beta_h=0.05)
    critic.a, critic.b, critic.c = np.array([[0.5, -0.5]]), np.array([0.1, 0.2]), np.array([0.3])
    x = np.array([1.0, 0.5])
    y = 1 / (1 + np.exp(-0.25))  # sigmoid(0.5 * 1 - 0.5 * 0.5)
    assert critic.value(x) == pytest.approx(0.1 + 0.1 + 0.3 * y)
    critic.update(x, 0.5)
    assert critic.b == pytest.approx([0.1 + 0.2 * 0.5 * 1.0, 0.2 + 0.2 * 0.5 * 0.5])
    assert critic.c == pytest.approx([0.3 + 0.2 * 0.5 * y])
    step = 0.05 * 0.5 * y * (1 - y) * 1.0  # sgn(c) = +1
    assert critic.a == pytest.approx(np.array([[0.5 + step * 1.0, -0.5 + step * 0.5]]))


def two_rule_actor():
    return FuzzyActor(load_rule_base(rule_base_text(
        {"X": (0, 1, TWO)}, ("u", (0, 1, OUT)), ["IF X is L THEN u is Lo", "IF X is H THEN u is Hi"])))


def test_one_actor_gradient_step_on_a_two_rule_base():
    actor = two_rule_actor()
    f, cache = actor.forward((0.25,))
    assert f == pytest.approx(0.25)  # (0.75 * 0 + 0.25 * 1) / 1
    g = actor.gradient(cache)
    assert g["out_centres"] == pytest.approx([0.75, 0.25])
    assert g["dob"] == pytest.approx([0.75 * (0 - 0.25), 0.25 * (1 - 0.25)])
    # L: falling side, d = .25, sR = 1: dmu/db = 1, dmu/dsR = .25; dF/dmu_L = (0 - .25) / 1
    # H: rising side, d = -.75, sL = 1: dmu/db = -1, dmu/dsL = .75; dF/dmu_H = (1 - .25) / 1
    assert g["centres"][0] == pytest.approx([-0.25, -0.75])
    assert g["right"][0] == pytest.approx([-0.0625, 0.0])
    assert g["left"][0] == pytest.approx([0.0, 0.5625])
    actor.apply(actor.pack(g, {"out": 0.1, "in": 0.1, "dob": 0.1}))
    assert actor.out_centres == pytest.approx([0.075, 1.0])  # Hi clipped to the range
    assert actor.dob == pytest.approx([1 - 0.01875, 1.0])
    assert actor.centres[0] == pytest.approx([0.0, 0.925])
    assert actor.right[0][0] == pytest.approx(0.99375) and actor.left[0][1] == pytest.approx(1.05625)
    assert actor.left[0][0] == 0.0 and actor.right[0][1] == 0.0  # open shoulders stay open


def test_actor_gradient_matches_finite_differences():
    actor = FuzzyActor(load_rule_base((ROOT / "rules/sagittal_expert.yaml").read_text()))
    rng = np.random.default_rng(2)
    actor.dob = rng.uniform(0.3, 1.0, len(actor.dob))
    x = (0.0061, -0.0023)
    _, cache = actor.forward(x)
    analytic = actor.pack(actor.gradient(cache), {"out": 1.0, "in": 1.0, "dob": 1.0})
    numeric = np.zeros_like(analytic)
    for k in range(len(analytic)):
        for sign in (1, -1):
            probe = FuzzyActor(actor.template)
            probe.load_parameters(actor.parameters())
            delta = np.zeros_like(analytic)
            delta[k] = sign * 1e-7
            probe.apply(delta)
            numeric[k] += sign * probe(x) / 2e-7
    assert np.allclose(analytic, numeric, atol=1e-5)


def test_exported_actor_evaluates_like_the_engine():
    rb = load_rule_base((ROOT / "rules/frontal_expert.yaml").read_text())
    actor = FuzzyActor(rb)
    rng = np.random.default_rng(0)
    actor.apply(rng.normal(0, 1e-3, len(actor.pack(actor.gradient(actor.forward((0, 0))[1]),
                                                   {"out": 1, "in": 1, "dob": 1}))))
    engine = Engine(actor.to_rule_base())
    x = rng.uniform(-0.02, 0.02, size=(200, 2))
    assert np.allclose([actor(row) for row in x], engine(x), atol=1e-12)


def test_fuzzy_evaluation_signal():
    signal = FeedbackSignal("fuzzy", load_rule_base((ROOT / "rules/evaluation.yaml").read_text()))

    class Obs:
        def __init__(self, error, fell=False):
            self.zmp_error, self.fell = np.array(error), fell

    # |e| = 5 mm: Small 2/3, Medium 1/3 -> (2/3 * 1 + 1/3 * .25) / 1
    assert signal(Obs([0.003, 0.004]), True) == pytest.approx(0.75)
    assert signal(Obs([0.0, 0.0]), True) == pytest.approx(1.0)
    assert signal(Obs([0.03, 0.04]), True) == pytest.approx(-1.0)
    assert signal(Obs([0.0, 0.0], fell=True), True) == -1.0
    numeric = FeedbackSignal("numeric")
    assert numeric(Obs([0.0, 0.0]), True) == 1.0 and numeric(Obs([0.0, 0.0]), False) == 0.0


RULES = [load_rule_base((ROOT / "rules" / n).read_text()) for n in ("sagittal_expert.yaml", "frontal_expert.yaml")]
SHORT = Scenario(duration=2.5, gait={"steps": 3}, payload={"mass": 0.3, "offset": [0.03, 0, 0]})


def test_resume_reaches_the_same_result_as_an_uninterrupted_run(tmp_path):
    straight = Trainer(RULES, SHORT, feedback="numeric", trials=4, seed=3).fit()
    first = Trainer(RULES, SHORT, feedback="numeric", trials=2, seed=3)
    first.fit(checkpoint=tmp_path / "checkpoint.json")  # as if killed after two trials
    resumed = Trainer(RULES, SHORT, feedback="numeric", trials=4, seed=3).fit(
        checkpoint=tmp_path / "checkpoint.json", resume=True)
    assert resumed.curve_ == straight.curve_ and resumed.best_trial_ == straight.best_trial_
    assert [r.to_yaml() for r in resumed.learned_rule_bases_] == \
        [r.to_yaml() for r in straight.learned_rule_bases_]
    other = Trainer(RULES, SHORT, feedback="numeric", trials=4, seed=4)
    with pytest.raises(Exception, match="made by another configuration"):
        other.fit(checkpoint=tmp_path / "checkpoint.json", resume=True)


def test_a_short_training_run_from_random_rules_learns_on_a_fixed_seed():
    # Seed 1 of a 3 s walk. Not every seed learns this fast: of seeds 0-5 the sagittal error
    # fell on 4, the frontal on 5 and the return rose on 4 (see the README's learning section).
    scenario = Scenario(duration=3.0, gait={"steps": 4}, payload={"mass": 0.3, "offset": [0.03, 0, 0]})
    evaluation = load_rule_base((ROOT / "rules/evaluation.yaml").read_text())
    trainer = Trainer(RULES, scenario, feedback="fuzzy", evaluation=evaluation, init="random",
                      trials=20, seed=1).fit()
    curve = trainer.curve_
    first, last = curve[:4], curve[-4:]
    assert not any(r["fell"] for r in curve)
    assert np.mean([r["return"] for r in last]) > np.mean([r["return"] for r in first]) + 2
    assert np.mean([r["zmp_rms_x_m"] for r in last]) < 0.95 * np.mean([r["zmp_rms_x_m"] for r in first])


def test_keep_best_returns_the_best_greedy_walk_and_never_worse_than_the_start():
    from lnhd_cli.learning.train import greedy_score
    from lnhd_cli.robot.simulate import walk
    from lnhd_cli.robot.controllers import FuzzyController

    trainer = Trainer(RULES, SHORT, feedback="numeric", trials=3, seed=0).fit()
    scores = [greedy_score({"fell": r["greedy_fell"], "zmp_rms_x_m": r["greedy_zmp_rms_x_m"],
                            "zmp_rms_y_m": r["greedy_zmp_rms_y_m"]}) for r in trainer.curve_]
    if trainer.best_trial_ > 0:
        assert scores[trainer.best_trial_ - 1] == min(scores)
    as_actors = [FuzzyActor(rb).to_rule_base() for rb in RULES]  # the start as the actor sees it
    start = greedy_score(walk(SHORT, FuzzyController(*as_actors))[0].metrics())
    kept = greedy_score(walk(SHORT, FuzzyController(*trainer.learned_rule_bases_))[0].metrics())
    assert np.isfinite(start) and kept <= start * (1 + 1e-6)


def test_train_command_writes_every_artifact(run, tmp_path):
    scenario = tmp_path / "short.yaml"
    scenario.write_text(f"robot: {ROOT / 'robots/urdf/biped.urdf'}\nduration: 2.0\ngait: {{steps: 2}}\n")
    out = tmp_path / "train"
    result = run("--quiet", "train", "--rules", ROOT / "rules/sagittal_expert.yaml", "--rules",
                 ROOT / "rules/frontal_expert.yaml", "--feedback", "fuzzy", "--trials", "2",
                 "--seed", "1", "--scenario", scenario, "--eval-scenario", scenario, "--out", out)
    assert result.exit_code == 0, result.stderr
    for name in ("learning_curve.csv", "sagittal_learned.yaml", "frontal_learned.yaml", "critic.json",
                 "metrics.json", "learning_curve.png", "manifest.json", "checkpoint.json"):
        assert (out / name).exists(), name
    assert (out / "learning_curve.csv").read_text().splitlines()[0] == \
        "trial,zmp_rms_x_m,zmp_rms_y_m,return,fell,steps,greedy_zmp_rms_x_m,greedy_zmp_rms_y_m,greedy_fell"
    metrics = json.loads((out / "metrics.json").read_text())
    assert set(metrics["evaluation"]) == {"training", "short"}
    assert metrics["kept"] == "best" and 0 <= metrics["kept_trial"] <= 2
    assert {"initial", "trained"} <= set(metrics["evaluation"]["short"])
    learned = out / "sagittal_learned.yaml"
    assert run("check", learned).exit_code == 0
    assert run("fuse", learned, learned, "--op", "max").exit_code == 0
    walked = run("--quiet", "simulate", "--rules", learned, "--rules", out / "frontal_learned.yaml",
                 "--scenario", scenario, "--out", tmp_path / "walk")
    assert walked.exit_code == 0, walked.stderr
    again = run("--quiet", "train", "--rules", ROOT / "rules/sagittal_expert.yaml", "--rules",
                ROOT / "rules/frontal_expert.yaml", "--feedback", "fuzzy", "--trials", "3",
                "--seed", "1", "--scenario", scenario, "--out", out, "--resume")
    assert again.exit_code == 0, again.stderr
    assert len((out / "learning_curve.csv").read_text().splitlines()) == 4


def test_pipeline_quick_writes_the_report(run, tmp_path):
    result = run("--quiet", "pipeline", "--quick", "--out", tmp_path / "p")
    assert result.exit_code == 0, result.stderr
    report = (tmp_path / "p/report.md").read_text()
    for needle in ("## ZMP RMS error on the evaluation scenario", "| UFRB, before RL |",
                   "| after RL, fuzzy feedback |", "## Trials to the criterion", "zmp_fuzzy_rl.png"):
        assert needle in report
    for name in ("zmp_ufrb.png", "zmp_numeric_rl.png", "zmp_fuzzy_rl.png", "learning_curves.png",
                 "metrics.json", "manifest.json", "ufrb_sagittal.yaml", "nfrb_frontal.yaml"):
        assert (tmp_path / "p" / name).exists(), name
