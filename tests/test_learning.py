"""The learning agent's pieces against hand-worked numbers and a linear plant, and short
training runs on the biped."""

import json

import numpy as np
import pytest

from lnhd_cli.errors import InputError
from lnhd_cli.fuzzy.engine import Engine
from lnhd_cli.fuzzy.rulebase import load_rule_base
from lnhd_cli.learning.actor import RuleBaseActor
from lnhd_cli.learning.garic import Agent, LearnerSettings, ResponseModel, WalkRecord
from lnhd_cli.learning.train import Trainer, score
from lnhd_cli.robot.channels import Wiring
from lnhd_cli.robot.env import FeedbackSignal
from lnhd_cli.robot.scenario import Scenario

from conftest import ROOT

EVALUATION = load_rule_base((ROOT / "rules/evaluation.yaml").read_text())
START = [load_rule_base((ROOT / "rules/start" / f"{n}.yaml").read_text())
         for n in ("sagittal", "frontal", "sagittal_phase", "frontal_phase")]
SHORT = Scenario(duration=2.0, gait={"steps": 2}, payload={"mass": 0.3, "offset": [0.03, 0, 0]})
# the expert's knowledge before any data: the tuned error maps and the untuned phase drafts
EXPERT = [load_rule_base((ROOT / "rules" / f"{n}_expert.yaml").read_text())
          for n in ("sagittal", "frontal", "sagittal_phase", "frontal_phase")]
# a phase rule base with a term four rules share (NS ZE PS at -4, 0, 4 mm)
SHARED_TERMS = load_rule_base("""
lnhd: 1
name: sagittal-phase
kind: DR
inputs:
  phase:
    range: [-1, 1]
    terms: {Standing: 'tri(-1.5, -1, -0.5)', Double: 'tri(-0.25, 0, 0.25)',
            Early: 'tri(0, 0.25, 0.5)', Mid: 'tri(0.25, 0.5, 0.75)', Late: 'tri(0.5, 0.75, 1)',
            End: 'tri(0.75, 1, 1.25)'}
outputs:
  swing:
    range: [-0.015, 0.015]
    terms: {NS: 'tri(-0.008, -0.004, 0)', ZE: 'tri(-0.004, 0, 0.004)', PS: 'tri(0, 0.004, 0.008)'}
inference: {defuzzifier: wavg}
rules:
  - IF phase is Standing THEN swing is ZE
  - IF phase is Double THEN swing is ZE
  - IF phase is Early THEN swing is PS
  - IF phase is Mid THEN swing is ZE
  - IF phase is Late THEN swing is NS
  - IF phase is End THEN swing is ZE
""")


def test_rule_shares_are_the_derivative_of_wavg_in_each_centre():
    actor = RuleBaseActor(START[0])  # the centroid map, as the learner sees it (wavg)
    rng = np.random.default_rng(0)
    x = rng.uniform(-0.03, 0.03, size=(50, 2))
    shares = actor.engine.rule_shares(x)
    base = actor.engine(x)
    assert np.allclose(shares @ actor.centres_, base)
    for r in (0, 7, 12, 24):
        step = -1e-4 if actor.centres_[r] > 0 else 1e-4  # inwards: centres stay in the range
        moved = actor.centres_.copy()
        moved[r] += step
        after = Engine(actor.rule_base(moved))(x)
        assert np.allclose((after - base) / step, shares[:, r], atol=1e-6)


def test_a_learned_rule_base_names_its_moved_terms_by_place_and_loads_back_unchanged(run, tmp_path):
    actor = RuleBaseActor(SHARED_TERMS)  # NS ZE PS at -4, 0, 4 mm; ZE is shared by four rules
    centres = actor.centres_.copy()
    # Double (ZE) up 1.1 mm, Early (PS) down 0.7 mm, Mid (ZE) and End (ZE) both to +15 mm
    centres[[1, 2, 3, 5]] += [0.0011, -0.0007, 0.015, 0.015]
    base = actor.rule_base(centres, meta={"note": "test"}, source="learned")
    consequents = [r.consequent for r in base.rules]
    assert consequents == ["ZE", "ZE_hi", "PS", "beyond_PB", "NS", "beyond_PB"]
    assert base.output.term_names == ["NS", "ZE", "ZE_hi", "PS", "beyond_PB"]
    assert Engine(base).term_centres.tolist() == pytest.approx([-0.004, 0.0, 0.0011, 0.0033, 0.015])
    path = tmp_path / "learned.yaml"
    path.write_text(base.to_yaml())
    assert load_rule_base(path.read_text()).to_yaml() == base.to_yaml()
    assert run("check", "--controller", path).exit_code == 0
    phase = np.append(-1.0, np.linspace(0, 1, 101))[:, None]  # the values the channel takes
    assert np.allclose(Engine(base)(phase), actor.engine.rule_shares(phase) @ centres, atol=1e-12)


def test_the_evaluation_signal_and_its_slope_by_hand():
    signal = FeedbackSignal("fuzzy", EVALUATION)
    errors = np.array([[0.003, 0.004], [0.0, 0.0], [0.03, 0.04], [0.012, 0.016]])
    rewards, slope = signal.walk(errors, np.ones(4, dtype=bool))
    # |e| = 5 mm: Small 2/3, Medium 1/3 -> (2/3 * 1 + 1/3 * 0.25) / 1 = 0.75; slope -0.75 / 15 mm
    assert rewards == pytest.approx([0.75, 1.0, -1.0, 0.0])
    assert slope == pytest.approx([-50.0, -50.0, 0.0, -50.0])
    numeric = FeedbackSignal("numeric")
    rewards, slope = numeric.walk(errors, np.array([True, True, False, True]))
    assert rewards.tolist() == [1.0, 1.0, 0.0, 1.0] and not slope.any()


def test_the_response_model_identifies_a_smooth_lagged_plant():
    rng = np.random.default_rng(1)
    taps = 30
    true = -0.4 * np.exp(-np.arange(taps) / 3.0) + 0.08 * (1 - np.exp(-np.arange(taps) / 6.0))
    model = ResponseModel(taps, ridge=1e-4, smoothness=1e-3)
    for _ in range(3):
        command = np.repeat(rng.normal(0, 0.002, 40), 10)
        error = np.convolve(command, true)[:len(command)] + rng.normal(0, 1e-5, len(command))
        model.add(command, error, np.ones(len(command), dtype=bool))
    assert np.max(np.abs(model.impulse() - true)) < 0.02


def _linear_walks(feedback: FeedbackSignal, settings: LearnerSettings, walks: int):
    """The agent on a plant whose ZMP error is e0 + h * (phase offsets): its own closed loop."""
    base = SHARED_TERMS  # its Standing rule takes the walk's first ticks
    actor = RuleBaseActor(base)
    wiring = Wiring.of(base)
    ticks = 300
    phase = np.where(np.arange(ticks) < 30, -1.0, ((np.arange(ticks) - 30) % 30) / 30)
    shares = actor.engine.rule_shares(phase[:, None])
    h = -0.3 * np.exp(-np.arange(30) / 2.0) + 0.12 * (1 - np.exp(-np.arange(30) / 5.0))
    e0 = np.where(phase < 0, -0.006, -0.012 * np.sin(np.pi * np.maximum(phase, 0)))
    agent = Agent([actor], [wiring], np.random.default_rng(0), settings, 1 / 60)
    history = []
    for k in range(walks):
        delta = agent.explore() if k % 2 else None
        walked = agent.centres + (0 if delta is None else delta)
        command = shares @ walked
        error = np.column_stack([e0 + np.convolve(command, h)[:ticks], np.zeros(ticks)])
        reward, slope = feedback.walk(error, np.ones(ticks, dtype=bool))
        record = WalkRecord(error, np.arange(ticks) >= 30, reward, slope,
                            np.column_stack([command, np.zeros(ticks)]), [shares], False)
        history.append(float(np.sqrt(np.mean(error[30:, 0] ** 2))))
        agent.update(record, walked, delta)
    return history


def test_on_a_linear_plant_fuzzy_feedback_drives_the_error_down_and_numeric_cannot():
    settings = LearnerSettings()
    fuzzy = _linear_walks(FeedbackSignal("fuzzy", EVALUATION), settings, 13)[::2]  # unexplored
    assert fuzzy[-1] < 0.4 * fuzzy[0]
    assert all(later <= earlier * 1.05 for earlier, later in zip(fuzzy[1:], fuzzy[2:]))
    numeric = _linear_walks(FeedbackSignal("numeric"), settings, 13)[::2]
    assert numeric == [numeric[0]] * len(numeric)  # always inside the polygon: no signal at all


def test_scale_to_robot_scales_exploration_and_steps_by_the_planes_factors():
    actors = [RuleBaseActor(START[2]), RuleBaseActor(START[3])]  # sagittal, frontal phase rules
    wirings = [Wiring.of(a.template) for a in actors]
    settings = LearnerSettings(max_step=0.001)
    plain = Agent(actors, wirings, np.random.default_rng(4), settings, 1 / 60)
    scaled = Agent(actors, wirings, np.random.default_rng(4), settings, 1 / 60, (2.0, 0.5))
    factor = np.repeat([2.0, 0.5], [actors[0].n_rules, actors[1].n_rules])
    assert np.allclose(scaled.explore(), plain.explore() * factor, atol=2e-8)  # on the grid
    assert scaled._clipped(np.full(len(factor), 1.0)).tolist() == (0.001 * factor).tolist()
    assert plain._clipped(np.full(len(factor), -1.0)).tolist() == [-0.001] * len(factor)


def test_resume_reaches_the_same_result_as_an_uninterrupted_run(tmp_path):
    straight = Trainer(START, SHORT, evaluation=EVALUATION, trials=4, seed=3).fit()
    done = []

    def killed_after_two(n):
        done.append(n)
        if len(done) == 2:
            raise KeyboardInterrupt  # as if killed once the second walk's checkpoint is written

    with pytest.raises(KeyboardInterrupt):
        Trainer(START, SHORT, evaluation=EVALUATION, trials=4, seed=3).fit(
            checkpoint=tmp_path / "checkpoint.json", advance=killed_after_two)
    resumed = Trainer(START, SHORT, evaluation=EVALUATION, trials=4, seed=3).fit(
        checkpoint=tmp_path / "checkpoint.json", resume=True)
    assert resumed.curve_ == straight.curve_ and resumed.kept_trial_ == straight.kept_trial_
    assert [r.to_yaml() for r in resumed.learned_rule_bases_] == \
        [r.to_yaml() for r in straight.learned_rule_bases_]
    other = Trainer(START, SHORT, evaluation=EVALUATION, trials=4, seed=4)
    with pytest.raises(InputError, match="made by another configuration"):
        other.fit(checkpoint=tmp_path / "checkpoint.json", resume=True)
    (tmp_path / "checkpoint.json").write_text('{"fingerprint": ')
    with pytest.raises(InputError, match="damaged or foreign"):
        other.fit(checkpoint=tmp_path / "checkpoint.json", resume=True)


@pytest.mark.parametrize("seed", [0, 1])
def test_a_short_training_run_beats_its_start_on_the_biped(seed):
    scenario = Scenario(duration=3.0, gait={"steps": 4}, payload={"mass": 0.3, "offset": [0.03, 0, 0]})
    trainer = Trainer(EXPERT, scenario, evaluation=EVALUATION, trials=5, seed=seed).fit()
    start = score(trainer.curve_[0])
    greedy = [score(r) for r in trainer.curve_ if not r["explored"]]
    assert trainer.curve_[trainer.kept_trial_ - 1]["explored"] == 0
    assert score(trainer.curve_[trainer.kept_trial_ - 1]) == min(greedy)
    assert min(greedy) < 0.95 * start  # learning, not only keeping the start


def test_learn_phase_needs_a_rule_base_that_reads_the_phase(run, tmp_path):
    result = run("train", "--rules", ROOT / "rules/start/sagittal.yaml", "--out", tmp_path / "t")
    assert result.exit_code == 2
    assert result.stderr == ("error: --learn phase: no rule base reads the phase channel; give one "
                             "(for example rules/sagittal_phase_expert.yaml) or set it to all\n")
    assert not (tmp_path / "t").exists()


def test_train_writes_every_rule_base_and_simulate_walks_them_as_the_learner_did(run, tmp_path):
    scenario = tmp_path / "short.yaml"
    scenario.write_text(f"robot: {ROOT / 'robots/urdf/biped.urdf'}\nduration: 2.0\ngait: {{steps: 2}}\n"
                        "payload: {mass: 0.3, offset: [0.03, 0, 0]}\n"
                        "sensor_noise: {zmp_std: 0.002}\nseed: 7\n")  # noisy: the seed matters
    out = tmp_path / "train"
    result = run("--quiet", "train", "--trials", "3", "--seed", "1", "--scenario", scenario,
                 "--eval-scenario", scenario, "--keep", "last", "--out", out,
                 "--record-dd", tmp_path / "experience.csv")
    assert result.exit_code == 0, result.stderr
    names = ["sagittal", "frontal", "sagittal_phase", "frontal_phase", "sagittal_integral",
             "frontal_integral"]
    for name in [f"rules/{n}.yaml" for n in names] + [
            "learning_curve.csv", "critic.json", "metrics.json", "learning_curve.png",
            "manifest.json", "checkpoint.json", "rules_diff.md"]:
        assert (out / name).exists(), name
    # the learning report holds, per learned rule base, the table lnhd diff prints
    report = (out / "rules_diff.md").read_text()
    assert report.startswith("# Learned rule bases against their start\n")
    for name in ("sagittal_phase", "frontal_phase"):
        table = run("--quiet", "diff", ROOT / f"rules/start/{name}.yaml", out / f"rules/{name}.yaml")
        assert table.exit_code == 0, table.stderr
        section = report.split(f"## rules/{name}.yaml\n\n", 1)[1]
        assert section.startswith(f"A: start; B: rules/{name}.yaml. Values of ")
        lines = table.stdout.splitlines()[1:]
        assert section.splitlines()[1:len(lines) + 1] == lines
    assert "## rules/sagittal.yaml" not in report  # kept as given: nothing learned there
    assert (out / "learning_curve.csv").read_text().splitlines()[0] == \
        "trial,explored,zmp_rms_x_m,zmp_rms_y_m,mean_reward,fell,steps,sigma_m"
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["learned_rule_bases"] == ["rules/sagittal_phase.yaml", "rules/frontal_phase.yaml",
                                             "rules/sagittal_integral.yaml",
                                             "rules/frontal_integral.yaml"]
    assert (out / "rules/sagittal.yaml").read_text() == (ROOT / "rules/start/sagittal.yaml").read_text()
    curve = (out / "learning_curve.csv").read_text().splitlines()
    assert curve[-1].split(",")[1] == "0"  # the last walk explores nothing: --keep last walks it
    walked = run("--quiet", "simulate", "--rules", *sorted((out / "rules").glob("*.yaml")),
                 "--scenario", scenario, "--out", tmp_path / "walk", "--record-dd",
                 tmp_path / "walked.csv")
    assert walked.exit_code == 0, walked.stderr
    # --record-dd: the kept walk as a DD log, the one simulate records of the written rules
    experience = (tmp_path / "experience.csv").read_text().splitlines()
    assert experience[:2] == ["# kind: DD", f"# source: lnhd train on {scenario}, the kept walk "
                              "(3 of 3), seed 1, learn phase, init rules"]
    assert experience[3:] == (tmp_path / "walked.csv").read_text().splitlines()[3:]
    assert experience[3] == "X,DX,IX,swing,Y,DY,IY,sway,phase,foot"
    again = json.loads((tmp_path / "walk/metrics.json").read_text())
    last = curve[-1].split(",")
    assert (again["zmp_rms_x_m"], again["zmp_rms_y_m"]) == (float(last[2]), float(last[3]))
    assert metrics["evaluation"]["short"]["trained"]["zmp_rms_x_m"] == again["zmp_rms_x_m"]
    assert metrics["evaluation"]["training"]["trained"]["zmp_rms_y_m"] == again["zmp_rms_y_m"]
    assert metrics["walk_seed"] == 7 == json.loads((out / "manifest.json").read_text())["walk_seed"]
    assert (metrics["learner"], metrics["learner_settings"]) == ("garic", LearnerSettings().state())


def test_a_walk_shorter_than_the_response_is_lagged_without_error():
    model = ResponseModel(taps=30, ridge=1e-2, smoothness=1.0)
    lagged = model.lagged(np.arange(1.0, 19.0))  # an 18-tick walk, a 30-tap response
    assert lagged.shape == (18, 30) and lagged[17, 17] == 1.0 and not lagged[:, 18:].any()


def test_train_replaces_its_own_earlier_rules_and_refuses_to_walk_over_foreign_ones(run, tmp_path):
    from lnhd_cli.learning.train import rule_file_names

    assert rule_file_names(["a/p:q.yaml", "b/p_q.yaml"]) == ["rules/1_p_q.yaml", "rules/2_p_q.yaml"]
    assert rule_file_names(["a/x.yaml", "-", "b/y.yml"]) == ["rules/x.yaml", "rules/stdin.yaml",
                                                            "rules/y.yaml"]
    scenario = tmp_path / "short.yaml"
    scenario.write_text("lnhd: 1\nduration: 1.0\ngait: {steps: 1}\n")
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    first = [tmp_path / "a/p:q.yaml", tmp_path / "b/p_q.yaml"]  # one file name, were it not numbered
    for path, shipped in zip(first, ("sagittal_phase", "frontal_phase")):
        path.write_text((ROOT / f"rules/start/{shipped}.yaml").read_text())
    out = tmp_path / "out"
    common = ["--quiet", "train", "--trials", "1", "--scenario", scenario, "--out", out]
    assert run(*common, "--rules", first[0], "--rules", first[1]).exit_code == 0
    assert sorted(p.name for p in (out / "rules").iterdir()) == ["1_p_q.yaml", "2_p_q.yaml"]
    assert "frontal" in (out / "rules/2_p_q.yaml").read_text()  # neither written over the other
    second = [ROOT / "rules/start/sagittal_phase.yaml", ROOT / "rules/start/frontal_phase.yaml"]
    assert run(*common, "--rules", second[0], "--rules", second[1]).exit_code == 0
    assert sorted(p.name for p in (out / "rules").iterdir()) == ["frontal_phase.yaml",
                                                                 "sagittal_phase.yaml"]
    (out / "rules/mine.yaml").write_text("lnhd: 1\n")
    before = sorted((p.name, p.stat().st_mtime_ns) for p in out.rglob("*"))
    refused = run(*common, "--rules", first[0], "--rules", first[1])
    assert (refused.exit_code, refused.stderr) == (2, f"error: {out}/rules/mine.yaml: no earlier "
                                                      "lnhd train into this folder wrote it, and a "
                                                      "walk of the folder's rules/*.yaml would take "
                                                      "it in: move it away or train into another "
                                                      "folder\n")
    assert sorted((p.name, p.stat().st_mtime_ns) for p in out.rglob("*")) == before


def test_a_map_with_another_defuzzifier_starts_where_its_own_defuzzifier_answers():
    centroid_map = START[0]  # the start's sagittal error map: centroid
    assert centroid_map.inference.defuzzifier == "centroid"
    actor = RuleBaseActor(centroid_map)
    assert actor.template.inference.defuzzifier == "wavg"
    given, learned = Engine(centroid_map), Engine(actor.rule_base())
    # at each rule's cell (its antecedent terms' peaks) that rule alone fires: both answer alike
    names = list(centroid_map.inputs)
    for rule in centroid_map.rules:
        cell = [float(np.mean(centroid_map.inputs[n].terms[rule.antecedent[n]].peak()))
                for n in names]
        assert learned.evaluate_one(*cell) == pytest.approx(given.evaluate_one(*cell), abs=2e-6)
    # a shoulder's peak is the range's end, its centroid inside: the learner starts from the latter
    ends = given.rule_centre == centroid_map.output.range[1]
    assert ends.any() and np.all(learned.rule_centre[ends] < given.rule_centre[ends])


def test_exploring_on_demand_explores_once_to_identify_then_after_steps_that_did_not_pay():
    trials = 7
    trainer = Trainer(START, SHORT, evaluation=EVALUATION, trials=trials, seed=1,
                      settings={"explore": "stalled"}).fit()
    curve, best, expected = trainer.curve_, None, []
    for row in curve[:-1]:
        if row["explored"]:
            expected.append(bool(row["fell"]))
            continue
        walked = score(row | {"steps_planned": 2, "steps_taken": row["steps"]})
        improved = best is None or walked < best
        best = walked if improved else best
        expected.append(row["trial"] == 1 or not improved)  # walk 2 explores to identify
    expected[-1] = False  # the last walk never explores
    assert [bool(r["explored"]) for r in curve[1:]] == expected
    assert curve[0]["explored"] == 0 and sum(r["explored"] for r in curve) < trials // 2 + 1


def test_the_trust_region_halves_after_a_step_that_did_not_pay_and_doubles_after_one_that_did():
    agent = Agent([RuleBaseActor(START[2])], [Wiring.of(START[2])], np.random.default_rng(0),
                  LearnerSettings(trust=True, max_step=0.004), 1 / 60)
    radii = []
    for improved in (False, False, True, False, True, True, True):
        agent.judge(improved)
        radii.append(round(agent.radius * 1000, 6))
    assert radii == [2.0, 1.0, 2.0, 1.0, 2.0, 4.0, 4.0]
    assert agent._clipped(np.full(agent.centres.shape, 1.0)).max() == pytest.approx(0.004)
    agent.judge(False)
    assert agent._clipped(np.full(agent.centres.shape, 1.0)).max() == pytest.approx(0.002)
