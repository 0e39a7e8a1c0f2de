"""Short runs of the biped (a few simulated seconds each)."""

import json
import subprocess
import sys

import numpy as np
import pytest

from lnhd_cli.fuzzy.rulebase import load_rule_base
from lnhd_cli.robot.controllers import FuzzyController, NoController
from lnhd_cli.robot.scenario import Scenario
from lnhd_cli.robot.simulate import walk
from lnhd_cli.robot.walker import Walker

from conftest import ROOT

PAYLOAD = ROOT / "robots/scenarios/payload.yaml"


def test_zmp_from_contacts_matches_the_com_projection_standing_still():
    walker = Walker(Scenario(gait={"steps": 0}, duration=1.5))
    obs = walker.reset()
    while not walker.done:
        obs = walker.step(0.0, 0.0)
    rows = walker.trajectory()
    com = walker._com()
    cop = rows[-15:, 3:5].mean(axis=0)  # the last quarter second
    assert obs.zmp_defined
    assert np.abs(cop - com[:2]).max() < 0.003
    walker.close()


def test_a_fall_is_detected_and_reported_not_raised(run, tmp_path):
    scenario = tmp_path / "shove.yaml"
    scenario.write_text(f"robot: {ROOT / 'robots/urdf/biped.urdf'}\nduration: 3.0\n"
                        "pushes:\n  - {at: 0.8, duration: 0.3, force: [0, 60, 0]}\n")
    result = run("--quiet", "simulate", "--controller", "none", "--scenario", scenario,
                 "--out", tmp_path / "out")
    assert result.exit_code == 0, result.stderr
    metrics = json.loads((tmp_path / "out/metrics.json").read_text())
    assert metrics["fell"] is True and 0.8 < metrics["fall_time_s"] < 3.0
    assert metrics["fall_reason"]
    result = run("--quiet", "simulate", "--controller", "none", "--scenario", scenario,
                 "--out", tmp_path / "again", "--fail-on-fall")
    assert result.exit_code == 1 and result.stderr.startswith("error: the robot fell at ")


def test_same_scenario_and_seed_give_the_same_trajectory_bytes(run, tmp_path):
    scenario = tmp_path / "noisy.yaml"
    scenario.write_text(f"robot: {ROOT / 'robots/urdf/biped.urdf'}\nduration: 2.0\n"
                        "sensor_noise: {zmp_std: 0.002}\npayload: {mass: 0.3, offset: [0.03, 0, 0]}\n")
    outputs = []
    for name in ("a", "b"):
        result = run("--quiet", "simulate", "--scenario", scenario, "--seed", "4", "--out", tmp_path / name)
        assert result.exit_code == 0, result.stderr
        outputs.append((tmp_path / name / "trajectory.csv").read_bytes())
    assert outputs[0] == outputs[1]
    other = run("--quiet", "simulate", "--scenario", scenario, "--seed", "5", "--out", tmp_path / "c")
    assert other.exit_code == 0 and (tmp_path / "c/trajectory.csv").read_bytes() != outputs[0]


def test_a_perturbed_start_is_another_walk_the_same_every_time(run, tmp_path):
    """--perturb K tilts the start by about 1e-9 rad: K's walk is the same bytes every time,
    another K's differs, and the manifest says which start; the exact start is the library's."""
    import json

    from lnhd_cli.robot.scenario import load_scenario
    from lnhd_cli.robot.walker import Walker

    scenario = tmp_path / "step.yaml"
    scenario.write_text(f"robot: {ROOT / 'robots/urdf/biped.urdf'}\nduration: 1.4\ngait: {{steps: 1}}\n")
    walked = {}
    for name, perturb in (("a", "3"), ("b", "3"), ("c", "4")):
        result = run("--quiet", "simulate", "--controller", "none", "--scenario", scenario,
                     "--perturb", perturb, "--out", tmp_path / name)
        assert result.exit_code == 0, result.stderr
        walked[name] = (tmp_path / name / "trajectory.csv").read_bytes()
    assert walked["a"] == walked["b"] != walked["c"]
    assert json.loads((tmp_path / "a/manifest.json").read_text())["perturbation"] == 3
    bad = run("simulate", "--perturb", "-1", "--out", tmp_path / "d")
    assert (bad.exit_code, bad.stderr) == (2, "error: --perturb -1: must be at least 0\n")
    scene = load_scenario(scenario.read_text(), str(scenario), tmp_path)
    for refused in (-1, True):
        with pytest.raises(Exception, match="perturbation must be a whole number of 0 or more"):
            Walker(scene, perturbation=refused)
    exact = Walker(scene, perturbation=None)
    try:
        exact.reset()
        p, robot = exact._p, exact.robot
        assert p.getBasePositionAndOrientation(robot, physicsClientId=exact._client)[1] == (0, 0, 0, 1)
    finally:
        exact.close()


def test_recorded_logs_load_through_extract(run, tmp_path):
    scenario = tmp_path / "short.yaml"
    scenario.write_text(f"robot: {ROOT / 'robots/urdf/biped.urdf'}\nduration: 3.0\n")
    result = run("--quiet", "simulate", "--controller", "demo", "--scenario", scenario,
                 "--out", tmp_path / "out", "--record-dd", tmp_path / "dd.csv",
                 "--record-id", tmp_path / "id.csv")
    assert result.exit_code == 0, result.stderr
    assert (tmp_path / "dd.csv").read_text().startswith("# kind: DD\n# source: lnhd simulate")
    dd = run("extract", tmp_path / "dd.csv", "--schema", ROOT / "rules/sagittal_expert.yaml")
    assert dd.exit_code == 0, dd.stderr
    assert load_rule_base(dd.stdout).source == "data"
    assert "columns not in the schema are ignored: IX, Y, DY, IY, sway" in dd.stderr
    id_ = run("extract", tmp_path / "id.csv", "--schema", ROOT / "rules/sagittal_model_ir.yaml")
    assert id_.exit_code == 0, id_.stderr
    assert load_rule_base(id_.stdout).kind == "IR"


def test_shipped_expert_rules_beat_no_controller_with_a_payload():
    from lnhd_cli.robot.scenario import load_scenario

    scenario = load_scenario(PAYLOAD.read_text(), str(PAYLOAD), PAYLOAD.parent)
    rules = [load_rule_base((ROOT / "rules" / n).read_text())
             for n in ("sagittal_expert.yaml", "frontal_expert.yaml")]
    fuzzy = walk(scenario, FuzzyController(rules))[0].metrics()
    bare = walk(scenario, NoController())[0].metrics()
    assert not fuzzy["fell"] and fuzzy["steps_taken"] == 8
    assert fuzzy["zmp_rms_x_m"] < 0.9 * bare["zmp_rms_x_m"]
    assert fuzzy["zmp_rms_y_m"] < 0.9 * bare["zmp_rms_y_m"]


def test_the_environment_passes_gymnasiums_checker():
    from gymnasium.utils.env_checker import check_env

    from lnhd_cli.robot.env import BipedBalanceEnv

    env = BipedBalanceEnv(Scenario(duration=1.0), feedback="fuzzy",
                          evaluation=load_rule_base((ROOT / "rules/evaluation.yaml").read_text()))
    check_env(env, skip_render_check=True)
    obs, _ = env.reset(seed=1)
    total, done = 0.0, False
    while not done:
        obs, reward, terminated, truncated, _ = env.step(env.action_space.sample() * 0)
        assert -1.0 <= reward <= 1.0 and env.observation_space.contains(obs)
        total += reward
        done = terminated or truncated
    assert truncated and total > 0
    env.close()


@pytest.mark.parametrize("text, message", [
    ("gait: {steps: -1}\n", ":1:8: gait.steps: Input should be greater than or equal to 0"),
    ("gait: {step_time: 0.5, double_support: 0.6}\n", ":1:1: gait: double_support must be shorter than step_time"),
    ("payload: {mass: 0.3, offset: [0, 0]}\n", ":1:22: payload.offset: too few items: needs at least 3"),
    ("wind: 3\n", ":1:1: wind: unknown field"),
    ("robot: nowhere.urdf\n", ":1:1: robot: no such file: "),
    ("pushes:\n  - {at: 1, duration: 0.1, force: [1, 0, 0], link: tail}\n", ":2:46: pushes: unknown link 'tail': links are trunk, left_hip_yaw_link, "),
])
def test_bad_scenarios_exit_2_with_a_located_message(run, tmp_path, text, message):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    result = run("simulate", "--controller", "none", "--scenario", path, "--out", tmp_path / "out")
    assert result.exit_code == 2
    assert result.stderr.startswith(f"error: {path}{message}")
    assert "Traceback" not in result.stderr


def test_simulate_keeps_stdout_clean_of_pybullets_banner(tmp_path):
    done = subprocess.run([sys.executable, "-m", "lnhd_cli", "simulate", "--controller", "none",
                           "--scenario", "-", "--out", str(tmp_path / "o")],
                          input=f"robot: {ROOT / 'robots/urdf/biped.urdf'}\nduration: 0.3\n",
                          capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stdout == "" and "pybullet build time" not in done.stderr


def test_leg_ik_matches_pybullets_forward_kinematics():
    from lnhd_cli.robot.bullet import pybullet
    from lnhd_cli.robot.biped import load_robot
    from lnhd_cli.robot.geometry import LEG_JOINTS, SIDES, rot_x, rot_y
    from lnhd_cli.robot.ik import leg_ik

    p = pybullet()
    urdf = str(ROOT / "robots/urdf/biped.urdf")
    geometry = load_robot(urdf).geometry
    client = p.connect(p.DIRECT)
    try:
        robot = p.loadURDF(urdf, [0, 0, 1], useFixedBase=True, physicsClientId=client)
        info = [p.getJointInfo(robot, j, physicsClientId=client) for j in range(p.getNumJoints(robot, physicsClientId=client))]
        joints = {i[1].decode(): i[0] for i in info}
        links = {i[12].decode(): i[0] for i in info}
        trunk = np.array(p.getBasePositionAndOrientation(robot, physicsClientId=client)[0])
        rng = np.random.default_rng(0)
        for _ in range(20):
            for side in SIDES:
                foot_rot = rot_y(rng.uniform(-0.2, 0.2)) @ rot_x(rng.uniform(-0.1, 0.1))
                ankle = trunk + geometry.hip_offset[side] + [rng.uniform(-0.05, 0.05),
                                                             rng.uniform(-0.03, 0.03), -0.2]
                q = leg_ik(geometry, side, trunk, np.eye(3).tolist(), ankle, foot_rot.tolist())
                for name, angle in zip(LEG_JOINTS, q):
                    p.resetJointState(robot, joints[f"{side}_{name}"], angle, physicsClientId=client)
                state = p.getLinkState(robot, links[f"{side}_foot"], computeForwardKinematics=True,
                                       physicsClientId=client)
                rotation = np.array(p.getMatrixFromQuaternion(state[5])).reshape(3, 3)
                assert np.allclose(state[4], ankle, atol=1e-6)
                assert np.allclose(rotation, foot_rot, atol=1e-6)
    finally:
        p.disconnect(physicsClientId=client)


def test_the_plan_gives_the_phase_and_the_support_foot():
    from lnhd_cli.robot.channels import STANDING_PHASE

    walker = Walker(Scenario(duration=2.0, gait={"steps": 2}))
    try:
        walker.reset()
        plan = walker.plan
    finally:
        walker.close()
    t = plan.time
    first = (t >= 0.6) & (t < 1.1)  # the first step: the right foot swings, the left supports
    assert np.all(plan.phase[t < 0.6] == STANDING_PHASE) and np.all(plan.foot[t < 0.6] == 0)
    assert np.all(plan.foot[first] == 1) and np.all(plan.foot[(t >= 1.1) & (t < 1.6)] == -1)
    assert plan.phase[first].min() == 0.0 and plan.phase[first].max() < 1.0
    assert np.all(np.diff(plan.phase[first]) > 0)


class _Obs:
    def __init__(self, y=0.0, phase=0.5, foot=1):
        self.zmp_error, self.zmp_error_change = np.array([0.0, y]), np.zeros(2)
        self.phase, self.foot, self.time = phase, foot, 0.0


def test_rule_bases_on_one_plane_add_and_a_mirror_reflects_right_foot_steps(tmp_path):
    phase = load_rule_base((ROOT / "rules/frontal_phase_expert.yaml").read_text())
    error_map = load_rule_base((ROOT / "rules/frontal_expert.yaml").read_text())
    alone = FuzzyController([phase])
    assert alone(_Obs(phase=0.5, foot=1)) == pytest.approx((0.0, 0.010))  # Mid: PM, left foot
    assert alone(_Obs(phase=0.5, foot=-1)) == pytest.approx((0.0, -0.010))  # reflected
    both = FuzzyController([error_map, phase])
    map_only = FuzzyController([error_map])(_Obs(y=0.004, phase=0.5, foot=1))[1]
    assert both(_Obs(y=0.004, phase=0.5, foot=1))[1] == pytest.approx(map_only + 0.010)
    assert [wiring.plane for _, wiring in both.parts] == [1, 1]  # both frontal


@pytest.mark.parametrize("old, new, key, message", [
    ("phase", "stride", "  stride:", "input stride is not an observation channel: channels are "
                                     "X, DX, Y, DY, phase, foot, IX, IY"),
    ("sway", "lean", "  lean:", "output lean drives no plane: balance outputs are swing "
                               "(sagittal) and sway (frontal)"),
    ("kind: DR", "kind: IR", "kind: IR", "frontal-phase is an IR rule base: a balance controller "
                                         "needs DR rules"),
])
def test_a_rule_base_that_cannot_drive_the_biped_is_exit_2_with_its_line(run, tmp_path, old, new,
                                                                          key, message):
    text = (ROOT / "rules/frontal_phase_expert.yaml").read_text().replace(old, new)
    if old == "sway":
        text = text.replace("    mirror: foot\n", "")  # a mirror on a non-plane output is moot
    lines = text.splitlines()
    line = next(i for i, l in enumerate(lines) if l.startswith(key)) + 1
    column = len(key) - len(key.lstrip()) + 1
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    for command in (["check", "--controller", path],
                    ["simulate", "--rules", path, "--out", tmp_path / "out"]):
        result = run(*command)
        assert result.exit_code == 2
        assert result.stderr == f"error: {path}:{line}:{column}: {message}\n"
    assert not (tmp_path / "out").exists()
    assert run("check", path).exit_code == 0  # a valid rule base all the same


def test_extraction_reads_a_mirrored_rule_base_in_the_left_foot_frame(run, tmp_path):
    log = tmp_path / "log.csv"
    log.write_text("# kind: DD\nphase,foot,sway\n0.5,1,0.008\n0.5,-1,-0.008\n0.25,-1,-0.004\n")
    result = run("extract", log, "--schema", ROOT / "rules/frontal_phase_expert.yaml")
    assert result.exit_code == 0, result.stderr
    rules = {r.antecedent["phase"]: r.consequent for r in load_rule_base(result.stdout).rules}
    assert rules == {"Mid": "PM", "Early": "PS"}  # the right-foot rows reflected onto the left
