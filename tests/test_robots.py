"""Robots lnhd has not seen (tests/robots/, made by robots/make_test_robots.py): found,
solved, walked, learned on, or refused with one line."""

import json
import sys

import numpy as np
import pytest

from conftest import ROOT

ROBOTS = ROOT / "tests/robots"
SHIPPED = ROOT / "robots/urdf/biped.urdf"
sys.path.insert(0, str(ROOT / "robots"))
from make_test_robots import Biped, urdf  # noqa: E402  (the generator of tests/robots/)

ROLES = ["hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll"]
PITCH_FIRST = ["hip_pitch", "hip_roll", "hip_yaw", "knee", "ankle_pitch", "ankle_roll"]  # as G1


def test_the_shipped_biped_is_found_as_docs_describe_it(run):
    result = run("robot", SHIPPED)
    assert result.exit_code == 0, result.stderr
    lines = result.stdout.splitlines()
    assert lines[0] == f"robot: {SHIPPED} (lnhd_biped), 4.10 kg"
    assert lines[1] == "trunk: trunk"
    assert lines[2] == ("left leg: left_hip_yaw (hip yaw), left_hip_roll (hip roll), left_hip_pitch "
                        "(hip pitch), left_knee (knee), left_ankle_pitch (ankle pitch), "
                        "left_ankle_roll (ankle roll); foot left_foot; closed form")
    assert lines[4] == ("foot: 0.120 x 0.070 m (a box), sole centre 0.010 m ahead of the ankle, "
                        "sole height 0.030 m")
    assert lines[-2] == "start: rules/start/ with ranges x1 sagittal, x1 frontal"
    assert lines[-1] == "could not decide: nothing"
    kid = run("robot", ROBOTS / "kid.urdf").stdout.splitlines()
    assert kid[-2] == ("start: rules/start_without_experience/ (no experience of this robot) "
                       "with ranges x1.33 sagittal, x1.29 frontal")
    info = json.loads(run("robot", SHIPPED, "--json").stdout)
    assert info["mass_kg"] == pytest.approx(4.1) and info["held"] == {}
    assert 0.2 < info["standing_com_height_m"] < 0.3
    assert info["start_scale"] == {"sagittal": 1.0, "frontal": 1.0}


@pytest.mark.parametrize("name, joints, roles, ik, foot, held", [
    ("kid.urdf", ["l_hip_z", "l_hip_x", "l_hip_y", "l_knee", "l_ankle_y", "l_ankle_x"], ROLES,
     "closed form", ([0.16, 0.09], "a box"), {"l_shoulder": 0.0, "r_shoulder": 0.0, "neck": 0.0}),
    ("offset.urdf", ["LeftHipYaw", "LeftHipRoll", "LeftHipPitch", "LeftKnee", "LeftAnklePitch",
                     "LeftAnkleRoll"], ROLES, "numerical", ([0.13, 0.07], "2 boxes"), {}),
    ("order.urdf", [f"leg_L_{k}" for k in range(1, 7)],
     ["hip_roll", "hip_yaw", "hip_pitch", "knee", "ankle_roll", "ankle_pitch"], "numerical",
     ([0.08, 0.08], "a cylinder"), {}),
    ("pry.urdf", [f"left_{r}_joint" for r in PITCH_FIRST], PITCH_FIRST, "numerical",
     ([0.12, 0.07], "a box"), {}),
    ("meshfoot.urdf", [f"left_{r}" for r in ROLES], ROLES, "closed form", ([0.12, 0.07], "a mesh"),
     {"neck": 0.0}),
    ("reach.yaml", [f"left_{r}" for r in ROLES], ROLES, "closed form", ([0.12, 0.07], "a box"),
     {"left_shoulder": -1.4, "right_shoulder": -1.4}),
])
def test_legs_roles_and_soles_are_found_in_robots_of_other_shapes(run, name, joints, roles, ik,
                                                                   foot, held):
    result = run("robot", ROBOTS / name, "--json")
    assert result.exit_code == 0, result.stderr
    info = json.loads(result.stdout)
    left = info["legs"]["left"]
    assert [j["name"] for j in left["joints"]] == joints
    assert [j["role"] for j in left["joints"]] == roles
    assert left["ik"] == ik and info["legs"]["right"]["ik"] == ik
    assert info["foot_size_m"] == pytest.approx(foot[0]) and left["sole"]["from"] == foot[1]
    assert info["held"] == held


def test_the_mesh_foot_contacts_come_from_the_link_fixed_under_the_ankle(run):
    info = json.loads(run("robot", ROBOTS / "meshfoot.urdf", "--json").stdout)
    assert info["trunk"] == "pelvis"
    assert info["legs"]["left"]["foot_links"] == ["left_foot", "left_sole"]
    assert info["undecided"] == ["left_foot: the sole from a mesh's bounding box",
                                 "right_foot: the sole from a mesh's bounding box"]


BAD = {
    "one_leg.urdf": "one leg: only left_foot touches the ground at the zero pose (joints "
                    "left_hip_yaw, left_hip_roll, left_hip_pitch, left_knee, left_ankle_pitch, "
                    "left_ankle_roll); a biped stands on two feet",
    "five_joints.urdf": "the leg to left_foot has 5 movable joints below the trunk (left_hip_yaw, "
                        "left_hip_roll, left_hip_pitch, left_knee, left_ankle_pitch); a leg has "
                        "six: hip yaw, roll and pitch, knee, ankle pitch and roll",
    "no_ground.urdf": "no link has a collision shape: nothing would touch the ground",
    "ambiguous_sides.urdf": "cannot tell left from right: the feet left_foot and right_foot are at "
                            "y = 0.000 and 0.000 m in the trunk frame; a robot file's feet: says "
                            "which is which",
    "reach.urdf": "4 links touch the ground at the zero pose (left_foot, right_foot, left_arm, "
                  "right_arm): a robot file's feet: says which two are the feet",
}


@pytest.mark.parametrize("name", list(BAD))
def test_a_urdf_that_is_no_biped_is_exit_2_with_one_line(run, tmp_path, name):
    path = ROBOTS / name
    assert (run("robot", path).exit_code, run("robot", path).stderr) == (
        2, f"error: robot {path}: {BAD[name]}\n")
    scenario = tmp_path / "walk.yaml"
    scenario.write_text(f"robot: {path}\nduration: 1.0\n")
    result = run("simulate", "--scenario", scenario, "--out", tmp_path / "out")
    assert (result.exit_code, result.stderr) == (2, f"error: {scenario}:1:1: robot {path}: "
                                                    f"{BAD[name]}\n")
    assert not (tmp_path / "out").exists()


def test_right_joint_names_with_other_link_names_walk(run, tmp_path):
    text = SHIPPED.read_text()
    for old, new in (("trunk", "body"), ("left_foot", "l_sole"), ("right_foot", "r_sole"),
                     ("_thigh", "_femur"), ("_shin", "_tibia")):
        text = text.replace(f'"{old}"', f'"{new}"').replace(f'{old}"', f'{new}"')
    robot = tmp_path / "renamed.urdf"
    robot.write_text(text)
    info = json.loads(run("robot", robot, "--json").stdout)
    assert info["trunk"] == "body" and info["legs"]["right"]["foot"] == "r_sole"
    scenario = tmp_path / "walk.yaml"
    scenario.write_text(f"robot: {robot}\nduration: 1.5\ngait: {{steps: 1}}\n"
                        "payload: {mass: 0.3, offset: [0.03, 0, 0]}\n")
    result = run("--quiet", "simulate", "--scenario", scenario, "--out", tmp_path / "out")
    assert result.exit_code == 0, result.stderr
    metrics = json.loads((tmp_path / "out/metrics.json").read_text())
    assert not metrics["fell"] and metrics["steps_taken"] == 1


MALFORMED = [
    ("not xml", "robot: cannot read {path}: syntax error: line 1, column 0"),
    ("<model/>", "robot {path}: not a URDF (its root element is <model>, not <robot>)"),
    ("<robot/>", "robot {path}: no links"),
    ('<robot><link name="a"/><link name="b"/></robot>',
     "robot {path}: a, b are without a parent joint: a URDF has one root link"),
    ('<robot><link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/>'
     '<child link="c"/></joint></robot>',
     "robot {path}: joint j: its child link 'c' is not a link of the URDF"),
    ('<robot><link name="a"/><link name="b"/><joint name="j" type="hinge"><parent link="a"/>'
     '<child link="b"/></joint></robot>', "robot {path}: joint j: unknown type 'hinge'"),
    ('<robot><link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/>'
     '<child link="b"/><origin xyz="0 x 0"/></joint></robot>',
     "robot {path}: joint j: origin xyz '0 x 0' is not 3 numbers"),
    ('<robot><link name="a"><collision><geometry><box size="1 1"/></geometry></collision></link>'
     '</robot>', "robot {path}: link a: box size '1 1' is not 3 numbers"),
    ('<robot><link name="a"><collision><geometry><mesh filename="none.stl"/></geometry>'
     '</collision></link></robot>', "robot {path}: link a: mesh none.stl not found: no file "
                                    "{folder}/none.stl"),
    ('<robot><link name="a"><collision><geometry><box size="1 1 1"/></geometry></collision>'
     '</link></robot>', "robot {path}: the lowest link at the zero pose, a, is fixed to the "
                        "trunk: no leg reaches the ground"),
]


@pytest.mark.parametrize("text, message", MALFORMED)
def test_no_urdf_of_any_shape_is_an_internal_error(run, tmp_path, text, message):
    path = tmp_path / "robot.urdf"
    path.write_text(text)
    result = run("robot", path)
    assert (result.exit_code, result.stderr) == (
        2, f"error: {message.format(path=path, folder=tmp_path.resolve())}\n")


def _small_robot(folder, **changes):
    path = folder / "small.urdf"
    path.write_text(urdf(Biped("small", thigh=0.06, shin=0.06, **changes)))
    return path


@pytest.mark.parametrize("gait, line, message", [
    ("{step_length: 0.08}", "2:8", "gait.step_length: 0.08 m is out of reach of legs of 0.120 m "
                                    "(at most 0.058 m)"),
    ("{step_height: 0.05}", "2:8", "gait.step_height: 0.05 m is more than the knees fold for on "
                                    "legs of 0.120 m (at most 0.038 m)"),
    ("{step_time: 0.25}", "2:8", "gait.step_time: 0.25 s swings the foot faster than the leg "
                                  "joints turn (12 rad/s): at least 0.34 s"),
])
def test_a_step_the_legs_cannot_make_is_exit_2_naming_the_field(run, tmp_path, gait, line,
                                                                 message):
    robot = _small_robot(tmp_path)
    scenario = tmp_path / "walk.yaml"
    scenario.write_text(f"robot: {robot}\ngait: {gait}\n")
    for command in (["simulate", "--out", tmp_path / "out"], ["train", "--out", tmp_path / "t"]):
        result = run(*command, "--scenario", scenario)
        assert (result.exit_code, result.stderr) == (2, f"error: {scenario}:{line}: {message}\n")


@pytest.mark.parametrize("text, message", [
    ("lnhd: 1\n", "1:1: urdf: required field is missing"),
    ("lnhd: 1\nurdf: kid.urdf\nlegs: {left: {knee: l_knee}}\n",
     "3:8: legs.left: no joint given for hip_yaw, hip_roll, hip_pitch, ankle_pitch, ankle_roll"),
    ("lnhd: 1\nurdf: kid.urdf\nfeet: {left: l_foot}\n", "3:1: feet: name both sides, left and "
                                                          "right"),
    ("lnhd: 1\nurdf: nowhere.urdf\n", "2:1: urdf: cannot read "),
    ("lnhd: 1\nurdf: kid.urdf\nhold: {elbow: 1.0}\n", "3:8: hold.elbow: no movable joint 'elbow' "
                                                       "in the URDF"),
    ("lnhd: 1\nurdf: kid.urdf\nfeet: {left: l_foot, right: paw}\n",
     "3:22: feet.right: no link 'paw' in the URDF"),
    ("lnhd: 1\nurdf: kid.urdf\nhold: {l_knee: 0.3}\n", "3:8: hold.l_knee: l_knee is a leg joint: "
                                                        "the gait moves it"),
    ("lnhd: 1\nurdf: kid.urdf\ntail: 1\n", "3:1: tail: unknown field"),
    ("lnhd: 1\nurdf: kid.urdf\nsimulation: {position_gain: 0}\n",
     "3:14: simulation.position_gain: Input should be greater than 0"),
    ("lnhd: 1\nurdf: kid.urdf\nsimulation: {solver_iterations: 0.5}\n",
     "3:14: simulation.solver_iterations: expected a whole number, got 0.5"),
    ("lnhd: 1\nurdf: kid.urdf\nsimulation: {gain: 1}\n", "3:14: simulation.gain: unknown field"),
])
def test_a_bad_robot_file_is_exit_2_located(run, tmp_path, text, message):
    path = ROBOTS / "bad_robot_file.yaml"
    path.write_text(text)
    try:
        result = run("robot", path)
    finally:
        path.unlink()
    assert result.exit_code == 2
    assert result.stderr.startswith(f"error: {path}:{message}"), result.stderr


def test_a_robot_file_may_name_every_role(run, tmp_path):
    roles = {"hip_roll": 1, "hip_yaw": 2, "hip_pitch": 3, "knee": 4, "ankle_roll": 5,
             "ankle_pitch": 6}
    legs = "\n".join(f"  {side}: {{{', '.join(f'{r}: leg_{side[0].upper()}_{k}' for r, k in roles.items())}}}"
                     for side in ("left", "right"))
    path = tmp_path / "order.yaml"
    path.write_text(f"lnhd: 1\nurdf: {ROBOTS / 'order.urdf'}\nlegs:\n{legs}\n")
    named = json.loads(run("robot", path, "--json").stdout)
    found = json.loads(run("robot", ROBOTS / "order.urdf", "--json").stdout)
    assert named["legs"] == found["legs"]


def test_a_robot_files_simulation_is_the_walks_and_unset_changes_nothing(run, tmp_path):
    """simulation: sets PyBullet's position gain and solver iterations for the robot (lnhd
    robot reports them); a robot file without it walks the URDF's walk bit for bit."""
    from lnhd_cli.robot.controllers import NoController
    from lnhd_cli.robot.scenario import load_scenario
    from lnhd_cli.robot.simulate import walk

    def walked(robot: str) -> dict:
        scene = load_scenario(f"lnhd: 1\nrobot: {robot}\ngait: {{steps: 1}}\nduration: 1.5\n")
        metrics = walk(scene, NoController())[0].metrics()
        return {k: v for k, v in metrics.items() if k not in ("wall_time_s", "real_time_factor")}

    plain, stiff = tmp_path / "plain.yaml", tmp_path / "stiff.yaml"
    plain.write_text(f"lnhd: 1\nurdf: {ROBOTS / 'kid.urdf'}\n")
    stiff.write_text(f"lnhd: 1\nurdf: {ROBOTS / 'kid.urdf'}\n"
                     "simulation: {position_gain: 0.5, solver_iterations: 120}\n")
    said = json.loads(run("robot", stiff, "--json").stdout)["simulation"]
    assert said == {"position_gain": 0.5, "solver_iterations": 120}
    assert json.loads(run("robot", plain, "--json").stdout)["simulation"] == {
        "position_gain": None, "solver_iterations": None}
    assert ("simulation: position gain 0.1 (PyBullet's), solver iterations 50 (PyBullet's)"
            in run("robot", plain).stdout.splitlines())
    urdf = walked(str(ROBOTS / "kid.urdf"))
    assert walked(str(plain)) == urdf
    moved = walked(str(stiff))
    assert moved["zmp_rms_x_m"] != urdf["zmp_rms_x_m"] and not moved["fell"]


@pytest.mark.parametrize("name", ["kid.urdf", "offset.urdf", "order.urdf", "pry.urdf",
                                  "meshfoot.urdf"])
def test_each_legs_ik_matches_pybullets_forward_kinematics(name):
    from lnhd_cli.robot.bullet import pybullet
    from lnhd_cli.robot.ik import solvers
    from lnhd_cli.robot.biped import load_robot
    from lnhd_cli.robot.geometry import rot_x, rot_y

    robot = load_robot(ROBOTS / name)
    solve = solvers(robot)
    g = robot.geometry
    p = pybullet()
    client = p.connect(p.DIRECT)
    try:
        body = p.loadURDF(str(ROBOTS / name), [0, 0, 1], useFixedBase=True, physicsClientId=client)
        info = [p.getJointInfo(body, j, physicsClientId=client)
                for j in range(p.getNumJoints(body, physicsClientId=client))]
        joints = {i[1].decode(): i[0] for i in info}
        links = {i[12].decode(): i[0] for i in info}
        trunk = np.array(p.getBasePositionAndOrientation(body, physicsClientId=client)[0])
        rng = np.random.default_rng(0)
        leg = g.thigh + g.shin
        for _ in range(6):
            for side, model in robot.legs.items():
                foot_rot = rot_y(rng.uniform(-0.2, 0.2)) @ rot_x(rng.uniform(-0.1, 0.1))
                ankle = trunk + [rng.uniform(-0.05, 0.05), g.stance_y(side) + rng.uniform(-0.02, 0.02),
                                 g.hip_offset[side][2] - 0.85 * leg]
                q = solve[side](trunk, np.eye(3).tolist(), ankle, foot_rot.tolist())
                for joint, angle in zip(model.joints, q):
                    p.resetJointState(body, joints[joint], angle, physicsClientId=client)
                state = p.getLinkState(body, links[model.foot], computeForwardKinematics=True,
                                       physicsClientId=client)
                rotation = np.array(p.getMatrixFromQuaternion(state[5])).reshape(3, 3)
                rest = robot.tree.frames()[model.foot][0]
                assert np.allclose(state[4], ankle, atol=1e-6)
                assert np.allclose(rotation, foot_rot @ rest, atol=1e-6)
    finally:
        p.disconnect(physicsClientId=client)


@pytest.mark.parametrize("name", ["offset.urdf", "order.urdf", "pry.urdf", "meshfoot.urdf",
                                  "reach.yaml"])
def test_robots_of_other_shapes_walk_with_the_start_made_for_them(run, tmp_path, name):
    scenario = tmp_path / "walk.yaml"
    scenario.write_text(f"robot: {ROBOTS / name}\nduration: 1.5\ngait: {{steps: 1}}\n")
    result = run("--quiet", "simulate", "--scenario", scenario, "--out", tmp_path / "out")
    assert result.exit_code == 0, result.stderr
    metrics = json.loads((tmp_path / "out/metrics.json").read_text())
    assert not metrics["fell"] and metrics["steps_taken"] == 1
    assert metrics["zmp_in_support_share"] > 0.5


def test_train_on_another_robot_starts_from_rules_scaled_to_its_sole(run, tmp_path):
    scenario = tmp_path / "walk.yaml"
    scenario.write_text(f"robot: {ROBOTS / 'kid.urdf'}\nduration: 1.0\ngait: {{steps: 1}}\n")
    result = run("--quiet", "train", "--scenario", scenario, "--trials", "1", "--out",
                 tmp_path / "out")
    assert result.exit_code == 0, result.stderr
    from lnhd_cli.fuzzy.rulebase import load_rule_base

    sagittal = load_rule_base((tmp_path / "out/rules/sagittal.yaml").read_text())
    frontal = load_rule_base((tmp_path / "out/rules/frontal.yaml").read_text())
    assert sagittal.inputs["X"].range == pytest.approx((-0.025 * 0.16 / 0.12, 0.025 * 0.16 / 0.12))
    assert frontal.output.range == pytest.approx((-0.01 * 0.09 / 0.07, 0.01 * 0.09 / 0.07))
    assert "scaled for kid" in sagittal.description
    # kid has no experience of its own: its start is rules/start_without_experience/, scaled
    manifest = json.loads((tmp_path / "out/manifest.json").read_text())
    assert manifest["inputs"]["rules_1"]["path"].endswith("rules/start_without_experience/sagittal.yaml")
    phase = load_rule_base((tmp_path / "out/rules/sagittal_phase.yaml").read_text())
    unscaled = load_rule_base((ROOT / "rules/start_without_experience/sagittal_phase.yaml")
                              .read_text())
    assert [r.dob for r in phase.rules] == [r.dob for r in unscaled.rules]
    assert [r.dob for r in phase.rules] != \
        [r.dob for r in load_rule_base((ROOT / "rules/start/sagittal_phase.yaml").read_text()).rules]


def test_a_channel_registered_in_metres_is_scaled_on_another_robot():
    """What a start for another robot scales comes from the channel registry: a new channel
    in metres (or m s) joins its plane's factor, a pure number does not."""
    from lnhd_cli.fuzzy.rulebase import load_rule_base
    from lnhd_cli.knowledge.start import scaled_for_robot
    from lnhd_cli.robot.biped import load_robot
    from lnhd_cli.robot.channels import CHANNELS, Channel

    text = ("lnhd: 1\nname: lateral\nkind: DR\ninputs:\n  Z: {range: [-0.02, 0.02], terms: [N, P]}\n"
            "  W: {range: [-1, 1], terms: [N, P]}\noutputs:\n  sway: {range: [-0.01, 0.01], "
            "terms: [N, P]}\nrules:\n  - {if: {Z: N, W: N}, then: P}\n")
    kid = load_robot(ROBOTS / "kid.urdf")
    extra = [Channel("Z", "m", -1.0, 1.0, "a lateral length", read=lambda obs: 0.0, plane="frontal"),
             Channel("W", "", -1.0, 1.0, "a pure number", read=lambda obs: 0.0, plane="frontal")]
    with CHANNELS.extended(*extra):
        assert "Z" in CHANNELS.lengths("frontal") and "W" not in CHANNELS.lengths("frontal")
        (scaled,) = scaled_for_robot([load_rule_base(text)], kid)
    factor = kid.scale[1]
    assert scaled.inputs["Z"].range == pytest.approx((-0.02 * factor, 0.02 * factor))
    assert scaled.inputs["W"].range == (-1.0, 1.0)
    assert scaled.output.range == pytest.approx((-0.01 * factor, 0.01 * factor))


def test_the_start_with_experience_is_the_shipped_bipeds_and_its_copies(tmp_path):
    from lnhd_cli.knowledge.start import has_experience, start_paths
    from lnhd_cli.robot.biped import load_robot

    copy = tmp_path / "my_biped.urdf"  # as lnhd examples copies it
    copy.write_bytes(SHIPPED.read_bytes())
    for path in (SHIPPED, copy):
        assert has_experience(load_robot(str(path)).urdf)
        assert start_paths(load_robot(str(path))) == start_paths()
    for name in ("kid.urdf", "mini.urdf", "reach.yaml"):
        robot = load_robot(str(ROBOTS / name))
        assert not has_experience(robot.urdf)
        assert [p.rsplit("/", 2)[-2] for p in start_paths(robot)] == \
            ["start_without_experience"] * 6


def test_a_robot_file_travels_to_a_sweep_point_with_its_urdf(tmp_path):
    from lnhd_cli.experiments.sweep.point import _robots_here
    from lnhd_cli.robot.biped import load_robot, robot_texts

    texts = robot_texts(str(ROBOTS / "reach.yaml"))
    assert sorted(texts) == [str(ROBOTS / "reach.urdf"), str(ROBOTS / "reach.yaml")]
    elsewhere = {f"/elsewhere/{name.rsplit('/', 1)[1]}": text for name, text in texts.items()}
    here = _robots_here(elsewhere, tmp_path)
    robot = load_robot(here["/elsewhere/reach.yaml"])
    assert robot.urdf == here["/elsewhere/reach.urdf"] and robot.held["left_shoulder"] == -1.4


def test_the_environment_walks_another_robot():
    from lnhd_cli.robot.env import BipedBalanceEnv
    from lnhd_cli.robot.scenario import Scenario

    env = BipedBalanceEnv(Scenario(robot=str(ROBOTS / "offset.urdf"), duration=1.0))
    obs, _ = env.reset(seed=0)
    done, steps = False, 0
    while not done:
        obs, reward, terminated, truncated, _ = env.step(np.zeros(2))
        done, steps = terminated or truncated, steps + 1
    assert truncated and steps == 60
    env.close()
