"""The experience learner: walks as ID logs, an IR extracted from them, inverted at zero error
and fused with the best walk's rules (lnhd_cli/learning/experience.py), and at_target."""

import json

import numpy as np
import pytest

from lnhd_cli.errors import InputError
from lnhd_cli.fuzzy.rulebase import load_rule_base
from lnhd_cli.knowledge.invert import at_target, invert
from lnhd_cli.learning.experience import ExperienceLearner, changed_rules
from lnhd_cli.learning.learner import Task, TrainingWalk
from lnhd_cli.robot.channels import CHANNELS

from conftest import ROOT

START = [load_rule_base((ROOT / "rules/start" / f"{n}.yaml").read_text())
         for n in ("sagittal", "frontal", "sagittal_phase", "frontal_phase")]
SHORT_YAML = "lnhd: 1\nduration: 2.0\ngait: {steps: 2}\npayload: {mass: 0.3, offset: [0.03, 0, 0]}\n"

# a controller that does nothing, over X alone: the learner must find the plant's inverse
DO_NOTHING = load_rule_base("""
lnhd: 1
name: idle
kind: DR
inputs:
  X: {range: [-0.025, 0.025], unit: m, terms: [NM, NS, ZE, PS, PM]}
outputs:
  swing: {range: [-0.01, 0.01], unit: m, terms: [NM, NS, ZE, PS, PM]}
rules:
  - IF X is NM THEN swing is ZE
  - IF X is NS THEN swing is ZE
  - IF X is ZE THEN swing is ZE
  - IF X is PS THEN swing is ZE
  - IF X is PM THEN swing is ZE
""")


def _learner(bases=(DO_NOTHING,), learned=(0,), init="rules", seed=3, **settings):
    task = Task(tuple(bases), tuple(learned), init, 0.25)  # one tick is the horizon
    return ExperienceLearner(task, ExperienceLearner.Settings(**settings),
                             np.random.default_rng(seed))


def _walk(trial, proposal, reward, channels=None):
    channels = np.zeros((4, len(CHANNELS))) if channels is None else channels
    ticks = len(channels)
    return TrainingWalk(trial, proposal, {"fell": False}, channels, np.zeros((ticks, 2)),
                        np.ones(ticks, bool), np.full(ticks, reward), np.zeros(ticks))


def _consequents(base):
    return {rule.antecedent["X"]: rule.consequent for rule in base.rules}


def test_at_target_takes_the_inverted_model_at_one_next_state():
    """The shipped sagittal model inverted for swing, at X_next ZE: per X the swing its table
    says brings the error to zero, with that rule's DOB."""
    model = load_rule_base((ROOT / "rules/sagittal_model_ir.yaml").read_text())
    dr, _ = invert(model, "swing")
    aimed = at_target(dr, "X_next", "ZE")
    assert aimed.input_names == ["X"] and aimed.output.name == "swing"
    assert {r.antecedent["X"]: (r.consequent, r.dob) for r in aimed.rules} == {
        "NM": ("NM", 0.8), "NS": ("NS", 0.9), "ZE": ("ZE", 1.0), "PS": ("PS", 0.9),
        "PM": ("PM", 0.8)}
    assert aimed.meta["target"] == {"X_next": "ZE"}
    for target, term, field, message in (("DX", "ZE", "target", "DX: not an input"),
                                         ("X_next", "BIG", "term", "BIG: not a term of X_next")):
        with pytest.raises(InputError, match=message) as raised:
            at_target(dr, target, term)
        assert raised.value.field == field


def test_experience_of_a_known_plant_is_fused_into_its_inverse():
    """X(k+n) = X(k) + 2.5 u(k): zero error needs u = -X / 2.5. From rows that try every
    control in every state, the experience (weighted 1 - alpha = 0.9) turns a do-nothing
    controller into that inverse, term by term."""
    learner = _learner(alpha=0.1)
    part = learner.parts[0]
    for x in np.linspace(-0.025, 0.025, 21):
        for u in np.linspace(-0.01, 0.01, 21):
            part.rows.append([float(x), float(u), float(x + 2.5 * u)])
    fused, said = learner._integrate(part, DO_NOTHING, {})
    assert _consequents(fused) == {"NM": "PM", "NS": "PS", "ZE": "ZE", "PS": "NS", "PM": "NM"}
    assert said["dr_rules"] == 5 and said["non_monotone"] == 0
    assert changed_rules(DO_NOTHING, fused)[0] == 4
    assert fused.name == "idle" and fused.output == DO_NOTHING.output  # still the same rule base
    # trusted alone (alpha 1) the rules stay as they are
    kept, _ = _learner(alpha=1.0)._integrate(part, DO_NOTHING, {})
    assert _consequents(kept) == _consequents(DO_NOTHING)


def test_a_walk_is_recorded_in_the_rule_bases_frame():
    """The recorded control is the rule base's own output; a mirrored rule base records a
    step on the right foot reflected (its inputs and the error it is judged by)."""
    learner = _learner(START, (2, 3))
    channels = np.zeros((6, len(CHANNELS)))
    y, phase, foot = (CHANNELS.index(n) for n in ("Y", "phase", "foot"))
    channels[:, phase] = [0.1, 0.3, 0.5, 0.7, 0.9, 0.95]
    channels[:, foot] = [1, 1, -1, -1, -1, -1]
    channels[:, y] = [0.001, 0.002, 0.003, 0.004, 0.005, 0.006]
    walk = _walk(1, learner.propose(1, 4), 0.5, channels)
    frontal = learner.parts[1]
    frontal.record(walk, START[3], 1)
    assert [row[-1] for row in frontal.rows] == [0.002, 0.003, -0.004, -0.005, -0.006]
    from lnhd_cli.fuzzy.engine import Engine

    engine = Engine(START[3])
    assert [row[1] for row in frontal.rows] == [engine.evaluate_one(p) for p in channels[:5, phase]]
    assert frontal.columns == ["phase", "sway", "Y_next"]
    # the plane's error terms are those of the task's rule base that reads it (frontal.yaml)
    assert frontal.result_var.terms == START[1].inputs["Y"].terms and frontal.target == "ZE"


def test_walks_alternate_and_the_best_reward_is_what_experience_joins():
    learner = _learner(explore=0.5)
    start = learner.propose(1, 6)
    channels = np.zeros((4, len(CHANNELS)))
    channels[:, CHANNELS.index("X")] = [0.02, 0.01, -0.01, 0.0]
    learner.learn(_walk(1, start, 0.5, channels))
    explored = learner.propose(2, 6)
    assert explored.exploration == 0.005 and start.exploration == 0.0
    assert not any(p.explored for p in (start, explored))  # each may be kept
    learner.learn(_walk(2, explored, 0.7, channels))  # better: the anchor
    assert learner.anchor[0].to_yaml() == explored.rule_bases[0].to_yaml()
    assert [u["anchor"] for u in learner.critic()["updates"]] == [True, True]
    twin = _learner(explore=0.5)
    twin.load(json.loads(json.dumps(learner.state())))
    twin.rng.bit_generator.state = learner.rng.bit_generator.state
    for trial, reward in ((3, 0.6), (4, 0.2), (5, 0.9)):
        a, b = learner.propose(trial, 6), twin.propose(trial, 6)
        assert [x.to_yaml() for x in a.rule_bases] == [x.to_yaml() for x in b.rule_bases]
        learner.learn(_walk(trial, a, reward, channels))
        twin.learn(_walk(trial, b, reward, channels))
    assert twin.state() == learner.state()
    assert learner.propose(6, 6).exploration == 0.0  # the last walk never explores
    assert learner.anchor_reward == 0.9
    with pytest.raises(ValueError, match="does not fit"):
        twin.load({**learner.state(), "anchor": []})
    with pytest.raises(ValueError, match="does not read"):
        twin.load({**learner.state(), "anchor": ["name: [unclosed"]})


def test_a_random_start_concludes_a_drawn_term_per_rule():
    learner = _learner(START, (0,), init="random", seed=1)
    drawn = learner.initial_rule_bases[0]
    assert {r.consequent for r in drawn.rules} <= set(START[0].output.term_names)
    assert [r.antecedent for r in drawn.rules] == [r.antecedent for r in START[0].rules]
    assert [r.consequent for r in drawn.rules] != [r.consequent for r in START[0].rules]


def test_the_experience_learner_trains_from_the_command_line(run, tmp_path):
    scenario = tmp_path / "short.yaml"
    scenario.write_text(SHORT_YAML)
    out = tmp_path / "exp"
    result = run("--quiet", "train", "--learner", "experience", "--learn", "all", "--trials", "3",
                 "--scenario", scenario, "--out", out)
    assert result.exit_code == 0, result.stderr
    rows = [row.split(",") for row in (out / "learning_curve.csv").read_text().splitlines()[1:]]
    assert [row[1] for row in rows] == ["0"] * 3
    updates = json.loads((out / "critic.json").read_text())["updates"]
    assert len(updates) == 3 and all(r["rows"] > 0 for r in updates[0]["rule_bases"][:2])
    refused = run("--quiet", "train", "--learner", "experience", "--set", "alpha=2",
                  "--scenario", scenario, "--out", tmp_path / "no")
    assert (refused.exit_code, refused.stderr) == (
        2, "error: --set alpha: Input should be less than or equal to 1\n")
    assert not (tmp_path / "no").exists()
