"""The environment's residual mode (what benchmarks/ppo.py --residual learns on), without SB3."""

import json

import numpy as np
import pytest

from lnhd_cli.errors import InputError
from lnhd_cli.fuzzy.rulebase import load_rule_base
from lnhd_cli.knowledge.start import start_paths
from lnhd_cli.robot.controllers import FuzzyController
from lnhd_cli.robot.env import BipedBalanceEnv
from lnhd_cli.robot.scenario import load_scenario
from lnhd_cli.robot.walker import MAX_SHIFT, TRAJECTORY_COLUMNS
from lnhd_cli.robot.simulate import csv_text

from conftest import ROOT

WALL_CLOCK = ("wall_time_s", "real_time_factor")  # the only figures that depend on the machine
# a short walk with sensor noise and a payload, so the noise seed and the start's shifts matter
SHORT = (f"robot: {ROOT / 'robots/urdf/biped.urdf'}\nduration: 2.0\ngait: {{steps: 2}}\n"
         "payload: {mass: 0.3, offset: [0.02, 0.01, 0]}\nsensor_noise: {zmp_std: 0.001}\nseed: 7\n")


def start_controller() -> FuzzyController:
    return FuzzyController([load_rule_base(open(p).read(), p) for p in start_paths()])


def env_walk(env, residual, seed=3):
    """Walk the env to its end with a constant residual; the walker and the commands it got."""
    env.reset(seed=seed)
    commands, done = [], False
    while not done:
        _, _, terminated, truncated, info = env.step(np.asarray(residual, dtype=float))
        commands.append((info["base_command"], tuple(env.walker.command)))
        done = terminated or truncated
    return env.walker, commands


def without_wall_clock(metrics: dict) -> str:
    return json.dumps({k: v for k, v in metrics.items() if k not in WALL_CLOCK},
                      indent=2, sort_keys=True)


def test_a_zero_residual_walks_the_start_as_lnhd_simulate_does(run, tmp_path):
    path = tmp_path / "short.yaml"
    path.write_text(SHORT)
    result = run("--quiet", "simulate", "--scenario", path, "--out", tmp_path / "walk")
    assert result.exit_code == 0, result.stderr
    scenario = load_scenario(SHORT, str(path), tmp_path)
    env = BipedBalanceEnv(scenario, base_controller=start_controller(), residual_bound=0.004,
                          walk_seed=scenario.seed)
    try:
        walker, commands = env_walk(env, [0.0, 0.0])
        simulated = json.loads((tmp_path / "walk/metrics.json").read_text())
        assert without_wall_clock(walker.metrics()) == without_wall_clock(simulated)
        assert csv_text(TRAJECTORY_COLUMNS, walker.trajectory()) == \
            (tmp_path / "walk/trajectory.csv").read_text()
        assert any(base != (0.0, 0.0) for base, _ in commands)  # the start did act
        # a zero residual: the start's own shifts, clipped to the walker's bounds as it clips them
        assert all(commanded == tuple(np.clip(base, -MAX_SHIFT, MAX_SHIFT).tolist())
                   for base, commanded in commands)
    finally:
        env.close()


def test_the_residual_is_bounded_and_added_to_the_start_then_clipped_as_the_walker_clips():
    scenario = load_scenario(SHORT, "short.yaml", ROOT)
    env = BipedBalanceEnv(scenario, base_controller=start_controller(), residual_bound=0.004)
    try:
        assert env.action_space.high.tolist() == pytest.approx([0.004, 0.004])
        _, commands = env_walk(env, [1.0, -0.003])  # sagittal far beyond the bound
        for base, commanded in commands:
            expected = np.clip(np.add(base, [0.004, -0.003]), -MAX_SHIFT, MAX_SHIFT)
            assert commanded == pytest.approx(tuple(expected), abs=1e-12)
    finally:
        env.close()


def test_without_a_base_controller_the_action_is_the_command_and_walk_seed_fixes_the_noise():
    scenario = load_scenario(SHORT, "short.yaml", ROOT)
    env = BipedBalanceEnv(scenario)
    fixed = BipedBalanceEnv(scenario, walk_seed=scenario.seed)
    try:
        assert env.action_space.high.tolist() == pytest.approx([MAX_SHIFT, MAX_SHIFT])
        env.reset(seed=1)
        env.step(np.array([0.5, -0.001]))
        assert env.walker.command == [MAX_SHIFT, -0.001] and env.walker.seed != scenario.seed
        fixed.reset(seed=1)
        first = fixed.walker.seed
        fixed.reset()
        assert first == fixed.walker.seed == scenario.seed
    finally:
        env.close()
        fixed.close()


@pytest.mark.parametrize("kwargs, message", [
    ({"residual_bound": 0.0}, "residual_bound must be a positive number of metres; it is 0"),
    ({"residual_bound": float("nan")}, "residual_bound must be a positive number of metres; it is nan"),
    ({"walk_seed": -1}, "walk_seed must be 0 or more"),
])
def test_bad_residual_settings_are_refused_by_name(kwargs, message):
    with pytest.raises(InputError) as caught:
        BipedBalanceEnv(**kwargs)
    assert str(caught.value) == message
