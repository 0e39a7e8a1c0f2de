"""The observation channels come from one registry: the environment, the logs, the wiring,
the checks and the learner read it, and a channel registered once (here a stateful one, in
the test) reaches all of them."""

import csv
import json

import numpy as np
import pytest

from lnhd_cli.fuzzy.rulebase import load_rule_base
from lnhd_cli.learning.train import Trainer
from lnhd_cli.robot.channels import CHANNELS, Channel, log_columns
from lnhd_cli.robot.controllers import FuzzyController
from lnhd_cli.robot.scenario import Scenario
from lnhd_cli.robot.simulate import walk

from conftest import ROOT, rule_base_text

SHORT = Scenario(duration=2.0, gait={"steps": 2}, payload={"mass": 0.3, "offset": [0.03, 0, 0]})


def _documented_channel() -> Channel:
    """The worked example of docs/extending.md ("A new observation channel"), as written there:
    a channel that keeps state over a walk (the leaky integral of X)."""
    text = (ROOT / "docs/extending.md").read_text()
    section = text.split("## A new observation channel", 1)[1].split("\n## ", 1)[0]
    blocks = [b.split("```", 1)[0] for b in section.split("```python\n")[1:]]
    namespace = {"Channel": Channel}
    exec(blocks[0], namespace)
    return eval(blocks[1].strip().rstrip(","), namespace)


IX4 = _documented_channel()
TAU = 4.0  # s, its leak, as the docs say
IX_RULES = rule_base_text({"IX4": (-0.02, 0.02, ["N", "Z", "P"])},
                          ("swing", (-0.005, 0.005, ["N", "Z", "P"])),
                          ["IF IX4 is N THEN swing is N", "IF IX4 is Z THEN swing is Z",
                           "IF IX4 is P THEN swing is P"])


def test_the_shipped_registry_gives_the_documented_order_bounds_and_log_columns():
    assert list(CHANNELS) == ["X", "DX", "Y", "DY", "phase", "foot", "IX", "IY"]
    low, high = CHANNELS.bounds()
    assert low.tolist() == pytest.approx([-0.2, -0.2, -0.2, -0.2, -1.0, -1.0, -0.2, -0.2])
    assert high.tolist() == pytest.approx([0.2, 0.2, 0.2, 0.2, 1.0, 1.0, 0.2, 0.2])
    assert CHANNELS.mirrored == ("Y", "DY")
    assert log_columns("DD") == ["X", "DX", "IX", "swing", "Y", "DY", "IY", "sway", "phase",
                                 "foot"]
    assert log_columns("ID") == ["X", "swing", "X_next", "Y", "sway", "Y_next", "phase", "foot"]
    with pytest.raises(ValueError, match="registered already"):
        CHANNELS.register(Channel("X", "m", -1, 1, "again", read=lambda obs: 0.0))
    with pytest.raises(ValueError, match="give read or start"):
        Channel("Z", "m", -1, 1, "neither")


def test_an_unregistered_channel_is_refused_with_its_line(run, tmp_path):
    path = tmp_path / "ix.yaml"
    path.write_text(IX_RULES)
    result = run("check", "--controller", path)
    assert result.exit_code == 2
    assert result.stderr == (f"error: {path}:5:3: input IX4 is not an observation channel: "
                             "channels are X, DX, Y, DY, phase, foot, IX, IY\n")


def test_a_registered_stateful_channel_reaches_checks_logs_env_and_learner(run, tmp_path):
    from lnhd_cli.robot.env import BipedBalanceEnv

    path = tmp_path / "ix.yaml"
    path.write_text(IX_RULES)
    base = load_rule_base(IX_RULES)
    with CHANNELS.extended(IX4):
        assert run("check", "--controller", path).exit_code == 0
        schema = json.loads(run("schema", "--controller").stdout)
        assert "IX4" in schema["properties"]["inputs"]["propertyNames"]["enum"]
        assert "IX4: leaky integral of X over 4 s, m s" in schema["properties"]["inputs"]["description"]
        # two walks of one controller: the channel starts afresh at each walk's start
        controller = FuzzyController([base])
        walks = [CHANNELS.of_walk([obs for obs, _ in walk(SHORT, controller)[1]]) for _ in "ab"]
        assert walks[0][0, CHANNELS.index("IX4")] == 0.0
        assert np.array_equal(walks[0], walks[1])
        x, ix = walks[0][:, CHANNELS.index("X")], walks[0][:, CHANNELS.index("IX4")]
        tick = 1.0 / SHORT.control_rate
        assert ix[1:] == pytest.approx(ix[:-1] + tick * (x[1:] - ix[:-1] / TAU))
        # the DD log records it among the sagittal columns, the ID log does not
        log = tmp_path / "dd.csv"
        scenario = tmp_path / "short.yaml"
        scenario.write_text("lnhd: 1\nduration: 1.5\ngait: {steps: 1}\n")
        result = run("simulate", "--rules", path, "--scenario", scenario, "--out", tmp_path / "walk",
                     "--record-dd", log)
        assert result.exit_code == 0, result.stderr
        rows = list(csv.reader(line for line in log.read_text().splitlines()
                               if not line.startswith("#")))
        assert rows[0] == ["X", "DX", "IX", "IX4", "swing", "Y", "DY", "IY", "sway", "phase",
                           "foot"]
        assert log_columns("ID") == ["X", "swing", "X_next", "Y", "sway", "Y_next", "phase", "foot"]
        # the environment's observation has it, bounded, reset with the walk
        env = BipedBalanceEnv(SHORT)
        try:
            assert env.observation_space.shape == (9,) and env.observation_index["IX4"] == 8
            first, _ = env.reset(seed=1)
            for _ in range(30):
                observed, *_ = env.step(np.zeros(2))
            again, _ = env.reset(seed=1)
            assert first[8] == again[8] == 0.0 and observed[8] != 0.0
        finally:
            env.close()
        # the learner reads it through the same wiring
        trainer = Trainer([base], SHORT, feedback="numeric", learn="all", trials=2, seed=0).fit()
        assert len(trainer.curve_) == 2
    assert "IX4" not in CHANNELS
    assert run("check", "--controller", path).exit_code == 2
