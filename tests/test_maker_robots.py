"""A robot description as its maker ships it (issue 22, items 1 to 3): meshes as CAD tools
write them (a binary STL whose header begins with 'solid', text STL, OBJ, Collada), ROS
package layouts (package://, file://), a .xacro file, the mass the URDF states simulated as
such, and what PyBullet's C code prints kept off stdout. The fixtures are made here; the
robots from robots/make_test_robots.py. Unitree's G1 is walked only where LNHD_G1 names its
URDF (g1_29dof_lock_waist_rev_1_0.urdf of github unitreerobotics/unitree_ros,
robots/g1_description): nothing is downloaded."""

from __future__ import annotations

import json
import os
import struct
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

from conftest import ROOT

sys.path.insert(0, str(ROOT / "robots"))
from make_test_robots import Biped, urdf  # noqa: E402  (the generator of tests/robots/)

ROBOTS = ROOT / "tests/robots"
G1 = os.environ.get("LNHD_G1")
NO_G1 = ("LNHD_G1 is not set: give it the path of Unitree's g1_29dof_lock_waist_rev_1_0.urdf "
         "(github unitreerobotics/unitree_ros, robots/g1_description) to check G1")
FOOT = (0.12, 0.07, 0.02)  # the meshfoot robot's sole: a box around the mesh's origin
CORNERS = np.array([(sx, sy, sz) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * np.array(FOOT) / 2
FACES = np.array([(0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3), (0, 4, 5), (0, 5, 1), (2, 3, 7),
                  (2, 7, 6), (0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5)])


@pytest.fixture
def run(run_fast):
    return run_fast


# ----------------------------------------------------------------------------- mesh files
def binary_stl(header: bytes = b"solid P1 exported by a CAD tool") -> bytes:
    triangles = CORNERS[FACES]
    body = b"".join(struct.pack("<3f", 0, 0, 0) + struct.pack("<9f", *t.ravel()) + b"\0\0"
                    for t in triangles)
    return header.ljust(80, b" ") + struct.pack("<I", len(triangles)) + body


def text_stl() -> bytes:
    facets = "".join("facet normal 0 0 0\n outer loop\n" + "".join(
        f"  vertex {x!r} {y!r} {z!r}\n" for x, y, z in CORNERS[f].tolist()) + " endloop\nendfacet\n"
        for f in FACES)
    return f"solid foot\n{facets}endsolid foot\n".encode()


def obj() -> bytes:
    return ("".join(f"v {x!r} {y!r} {z!r}\n" for x, y, z in CORNERS.tolist())
            + "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in FACES.tolist())).encode()


def collada() -> bytes:
    """The foot in millimetres, shifted 50 mm up and turned 90 degrees about z by its node
    (undone by the node's parent), its faces as a <polylist> of quads and triangles."""
    turned = CORNERS[:, [1, 0, 2]] * [1, -1, 1] * 1000 + [0, 0, -50]  # the inverse of the nodes
    positions = " ".join(repr(float(v)) for v in turned.ravel())
    quads = [(0, 2, 6, 4), (1, 5, 7, 3), (0, 4, 5, 1), (2, 3, 7, 6)]
    polygons = quads + [tuple(f) for f in FACES[8:]]
    return f"""<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="millimeter" meter="0.001"/><up_axis>Y_UP</up_axis></asset>
  <library_geometries><geometry id="foot-mesh"><mesh>
    <source id="foot-positions"><float_array id="foot-array" count="24">{positions}</float_array>
      <technique_common><accessor source="#foot-array" count="8" stride="3"/></technique_common></source>
    <vertices id="foot-vertices"><input semantic="POSITION" source="#foot-positions"/></vertices>
    <polylist count="{len(polygons)}"><input semantic="VERTEX" source="#foot-vertices" offset="0"/>
      <vcount>{" ".join(str(len(p)) for p in polygons)}</vcount>
      <p>{" ".join(str(i) for p in polygons for i in p)}</p></polylist>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="scene">
    <node id="up"><translate>0 0 50</translate>
      <node id="turned"><rotate>0 0 1 90</rotate><instance_geometry url="#foot-mesh"/></node>
    </node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
""".encode()


MESHES = {"foot.stl": binary_stl, "foot_text.stl": text_stl, "foot.obj": obj, "foot.dae": collada}


@pytest.mark.parametrize("name", list(MESHES))
def test_every_mesh_format_gives_the_same_box(tmp_path, name):
    from lnhd_cli.robot.meshes import mesh_vertices

    path = tmp_path / name
    path.write_bytes(MESHES[name]())
    vertices = mesh_vertices(path, "link foot")
    assert vertices.min(axis=0) == pytest.approx(-np.array(FOOT) / 2, abs=1e-7)
    assert vertices.max(axis=0) == pytest.approx(np.array(FOOT) / 2, abs=1e-7)


def test_a_binary_stl_is_told_by_its_size_not_its_first_word():
    from lnhd_cli.robot.meshes import is_binary_stl

    assert is_binary_stl(binary_stl(b"solid"))  # SolidWorks' header
    assert is_binary_stl(binary_stl(b"binary"))
    assert is_binary_stl(binary_stl(b"binary") + b"\0\0")  # bytes after the triangles
    assert not is_binary_stl(text_stl())
    assert not is_binary_stl(binary_stl(b"solid")[:-10])  # cut short: not binary, and no text


# ----------------------------------------------------------------------------- ROS layouts
def meshfoot(folder: Path, left: str, right: str) -> Path:
    """The meshfoot test robot with its two sole meshes named ``left`` and ``right``."""
    text = urdf(Biped("maker", feet="mesh", root_link="pelvis", trunk_name="torso", head=True))
    first = text.index('filename="foot.obj"')
    text = (text[:first] + f'filename="{left}"' + text[first + 19:]).replace(
        'filename="foot.obj"', f'filename="{right}"')
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "maker.urdf").write_text(text)
    return folder / "maker.urdf"


def package(folder: Path, name: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "package.xml").write_text(f"<package format=\"3\"><name>{name}</name></package>\n")
    return folder


def soles_in_pybullet(path: Path) -> list:
    """The corners of each sole link's collision shape as PyBullet holds it (link frame)."""
    from lnhd_cli.robot.scenario import Scenario
    from lnhd_cli.robot.walker import Walker

    walker = Walker(Scenario(robot=str(path), duration=0.05, gait={"steps": 0}))
    try:
        walker.reset()
        p, cid = walker._p, walker._client
        shapes = [np.array(p.getMeshData(walker.robot, walker.links[f"{s}_sole"],
                                         physicsClientId=cid)[1]) for s in ("left", "right")]
        return [(shape.min(axis=0), shape.max(axis=0)) for shape in shapes]
    finally:
        walker.close()


def test_package_and_file_urls_resolve_in_a_ros_workspace_and_in_pybullet(run, tmp_path):
    workspace = tmp_path / "ws/src"
    shared = package(workspace / "shared_meshes", "common_meshes")  # named by package.xml only
    (shared / "meshes").mkdir()
    (shared / "meshes/foot.stl").write_bytes(binary_stl())
    spaced = tmp_path / "my meshes"
    spaced.mkdir()
    (spaced / "foot.dae").write_bytes(collada())
    robot = meshfoot(package(workspace / "maker_description", "maker_description") / "urdf",
                     "package://common_meshes/meshes/foot.stl",
                     "file://" + str(spaced / "foot.dae").replace(" ", "%20"))
    info = json.loads(run("robot", robot, "--json").stdout)
    for side in ("left", "right"):
        assert info["legs"][side]["sole"]["size_m"] == pytest.approx(FOOT[:2], abs=1e-7)
    shipped = json.loads(run("robot", ROBOTS / "meshfoot.urdf", "--json").stdout)
    assert info["legs"]["left"]["sole"]["centre_m"] == pytest.approx(
        shipped["legs"]["left"]["sole"]["centre_m"], abs=1e-7)
    # the STL and the Collada file collide as the shipped meshfoot's OBJ does
    for box, obj_box in zip(soles_in_pybullet(robot), soles_in_pybullet(ROBOTS / "meshfoot.urdf")):
        assert np.array(box) == pytest.approx(np.array(obj_box), abs=1e-6)


@pytest.mark.parametrize("left, why", [
    ("package://nowhere/meshes/foot.stl",
     "no package nowhere (a folder of that name or with a package.xml naming it) in {folder} "
     "or a folder above it, and no meshes/foot.stl in any of them"),
    ("package://maker/meshes/foot.stl", "no file {folder}/meshes/foot.stl (package maker is {folder})"),
    ("meshes/foot.stl", "no file {folder}/meshes/foot.stl"),
])
def test_a_missing_mesh_names_the_link_and_the_file_tried(run, tmp_path, left, why):
    folder = package(tmp_path / "maker", "maker")
    robot = meshfoot(folder, left, "foot.obj")
    result = run("robot", robot)
    assert (result.exit_code, result.stderr) == (
        2, f"error: robot {robot}: link left_sole: mesh {left} not found: "
           f"{why.format(folder=folder.resolve())}\n")


def xacro_package(folder: Path) -> Path:
    """The shipped biped as a xacro package: a macro in a file the robot includes with
    $(find biped_description), the trunk's mass a property."""
    body = (ROOT / "robots/urdf/biped.urdf").read_text()
    body = body[body.index(">", body.index("<robot")) + 1:body.rindex("</robot>")]
    body = body.replace('<mass value="2.2"/>', '<mass value="${trunk_mass}"/>', 1)
    home = package(folder / "biped_description", "biped_description")
    (home / "urdf").mkdir()
    (home / "urdf/body.xacro").write_text(
        '<robot xmlns:xacro="http://www.ros.org/wiki/xacro"><xacro:macro name="biped" '
        f'params="trunk_mass">{body}</xacro:macro></robot>\n')
    (home / "urdf/biped.urdf.xacro").write_text(
        '<?xml version="1.0"?>\n<robot name="lnhd_biped" xmlns:xacro="http://www.ros.org/wiki/xacro">\n'
        '  <xacro:include filename="$(find biped_description)/urdf/body.xacro"/>\n'
        '  <xacro:biped trunk_mass="2.2"/>\n</robot>\n')
    return home / "urdf/biped.urdf.xacro"


def test_a_xacro_robot_is_expanded_with_find_resolved_as_package_urls(run, tmp_path):
    pytest.importorskip("xacro")
    info = json.loads(run("robot", xacro_package(tmp_path), "--json").stdout)
    shipped = json.loads(run("robot", ROOT / "robots/urdf/biped.urdf", "--json").stdout)
    assert info["legs"] == shipped["legs"] and info["name"] == "lnhd_biped"
    assert info["mass_kg"] == pytest.approx(4.1) and info["simulated_mass_kg"] == pytest.approx(4.1)


def test_without_the_xacro_package_a_xacro_file_is_refused_with_the_command(run, tmp_path,
                                                                             monkeypatch):
    robot = xacro_package(tmp_path)
    monkeypatch.setitem(sys.modules, "xacro", None)  # import xacro: ImportError
    result = run("robot", robot)
    assert (result.exit_code, result.stderr) == (2, (
        f"error: robot {robot}: a xacro file: expand it to a URDF first (xacro {robot} > "
        f"{robot.parent / 'biped.urdf'}, the xacro command of pip install xacro) and give lnhd "
        "the URDF, or pip install 'lnhd[xacro]' to read it as it is\n"))


# ----------------------------------------------------------------------------- mass
def ros_base(folder: Path, **changes) -> Path:
    """A biped in ROS's way: an empty base_link root, the torso and the legs on it."""
    path = folder / "ros_base.urdf"
    path.write_text(urdf(Biped("ros_base", root_link="base_link", root_mass=None,
                               trunk_name="torso", **changes)))
    return path


def massless_hips(folder: Path) -> Path:
    """The shipped biped with no <inertial> on the links between hip yaw and hip roll."""
    text = urdf(Biped("massless_hips"))
    for side in ("left", "right"):
        start = text.index(f'<link name="{side}_link1">')
        inertial = text.index("<inertial>", start)
        text = text[:inertial] + text[text.index("</inertial>", inertial) + 11:]
    path = folder / "massless_hips.urdf"
    path.write_text(text)
    return path


WALKED = ["kid.urdf", "offset.urdf", "order.urdf", "meshfoot.urdf", "reach.yaml", "mini.urdf"]


@pytest.mark.parametrize("name", WALKED + ["ros_base", "massless_hips", "G1"])
def test_pybullet_simulates_the_mass_the_urdf_states(tmp_path, name):
    from lnhd_cli.robot.describe import describe

    if name == "G1" and not G1:
        pytest.skip(NO_G1)
    path = {"ros_base": lambda: ros_base(tmp_path), "massless_hips": lambda: massless_hips(tmp_path),
            "G1": lambda: Path(G1)}.get(name, lambda: ROBOTS / name)()
    info = describe(path)
    assert info["simulated_mass_kg"] == pytest.approx(info["mass_kg"], rel=1e-3)
    light = {"ros_base": ["base_link: the root link has no mass in the URDF, 1e-06 kg in the "
                          "simulation (PyBullet holds a base of mass 0 still in space)"],
             "massless_hips": ["left_link1, right_link1: no <inertial> in the URDF, 1e-06 kg each "
                               "in the simulation (a joint turns them)"]}
    assert [n for n in info["undecided"] if "1e-06 kg" in n] == light.get(name, [])


# ----------------------------------------------------------------------------- the base's frames
def offset_trunk_com(folder: Path) -> Path:
    """The shipped biped with its trunk's centre of mass 6 cm below and 1 cm ahead of the
    trunk's frame, its inertial frame rolled (as a maker's pelvis often has it: G1's is 7.6 cm
    below)."""
    text = urdf(Biped("offset_trunk_com")).replace(
        '<link name="trunk">\n    <inertial><origin xyz="0 0 0"/>',
        '<link name="trunk">\n    <inertial><origin xyz="0.01 0 -0.06" rpy="0.3 0 0"/>', 1)
    assert 'rpy="0.3 0 0"' in text
    path = folder / "offset_trunk_com.urdf"
    path.write_text(text)
    return path


@pytest.mark.parametrize("name", ["offset_trunk_com", "G1"])
def test_a_trunk_whose_centre_of_mass_is_off_its_frame_stands_on_the_ground_at_once(tmp_path,
                                                                                    name):
    """PyBullet places a base by its centre of mass (its inertial frame); the walker poses the
    trunk's link frame: the soles touch at t = 0 (no drop), the trunk upright, the planned COM
    height the standing COM's."""
    from lnhd_cli.robot.scenario import Scenario
    from lnhd_cli.robot.walker import Walker

    if name == "G1" and not G1:
        pytest.skip(NO_G1)
    path = Path(G1) if name == "G1" else offset_trunk_com(tmp_path)
    walker = Walker(Scenario(robot=str(path), duration=0.2, gait={"steps": 0}))
    try:
        walker.reset()
        p, cid = walker._p, walker._client
        lowest = []
        for side, link in walker.foot_links.items():
            state = p.getLinkState(walker.robot, link, physicsClientId=cid)
            rotation = np.array(p.getMatrixFromQuaternion(state[5])).reshape(3, 3)
            lowest.append(min((np.array(state[4]) + rotation @ point)[2]
                              for point in walker._sole_points[side]))
        _, roll, pitch = walker._trunk()
        assert lowest == pytest.approx([0.0, 0.0], abs=1e-3)
        assert (roll, pitch) == pytest.approx((0.0, 0.0), abs=1e-6)
        assert walker.plan is not None
        while not walker.done:
            walker.step()
        heights = walker.trajectory()[:, 9]  # com_z: the trunk's centre of mass
        # it settles by the start's 2 mm (the legs stretched by them): no drop onto the ground
        assert np.ptp(heights) < 3e-3
        # the gait planned with the height the robot's COM stands at
        assert walker.com_offset[2] + walker.trunk_height == pytest.approx(walker._com()[2],
                                                                            abs=3e-3)
    finally:
        walker.close()


# ----------------------------------------------------------------------------- stdout
def test_an_empty_base_link_leaves_robot_json_parseable(tmp_path):
    """Through a subprocess: PyBullet's C code writes to file descriptor 1 itself."""
    done = subprocess.run([sys.executable, "-m", "lnhd_cli", "robot", str(ros_base(tmp_path)),
                           "--json"], capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["trunk"] == "base_link" and done.stderr == ""


def test_what_pybullet_prints_while_loading_is_one_warning_never_stdout(tmp_path, capfd):
    """A joint of type floating, which PyBullet makes fixed and says so on fd 1."""
    from lnhd_cli.errors import LibraryWarning
    from lnhd_cli.robot.scenario import Scenario
    from lnhd_cli.robot.walker import Walker

    text = urdf(Biped("sensor")).replace("</robot>", (
        '  <link name="imu"/>\n  <joint name="imu_mount" type="floating"><parent link="trunk"/>'
        '<child link="imu"/></joint>\n</robot>'))
    path = tmp_path / "sensor.urdf"
    path.write_text(text)
    walker = Walker(Scenario(robot=str(path), duration=0.05, gait={"steps": 0}))
    with warnings.catch_warnings(record=True) as said:
        warnings.simplefilter("always")
        try:
            walker.reset()
        finally:
            walker.close()
    assert capfd.readouterr().out == ""
    assert [(w.category, str(w.message)) for w in said] == [(LibraryWarning, (
        f"pybullet, loading robot {path}: Warning: joint unsupported, creating a fixed joint "
        "instead."))]


def test_g1_as_shipped_loads_at_its_mass_and_its_json_parses(tmp_path):
    if not G1:
        pytest.skip(NO_G1)
    done = subprocess.run([sys.executable, "-m", "lnhd_cli", "robot", G1, "--json"],
                          capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    info = json.loads(done.stdout)
    assert info["simulated_mass_kg"] == pytest.approx(info["mass_kg"], rel=1e-3)
    assert info["foot_size_m"] == pytest.approx([0.17, 0.06], abs=0.005)


def test_g1_simulated_as_its_robot_file_states_walks_the_whole_plan(tmp_path):
    """Under PyBullet's defaults G1's joints yield (a 33 kg robot on 0.07 kg ankle links, a
    42 ms servo lag) and it covers 62 % of the default walk; with the position gain and
    solver iterations of a robot file's simulation: it walks the whole plan without control
    and within issue 22's sagittal goal (docs/biped.md, "A full-size humanoid from its maker")."""
    if not G1:
        pytest.skip(NO_G1)
    from lnhd_cli.robot.controllers import NoController
    from lnhd_cli.robot.scenario import load_scenario
    from lnhd_cli.robot.simulate import walk

    robot = tmp_path / "g1.yaml"
    robot.write_text(f"lnhd: 1\nurdf: {G1}\nsimulation: {{position_gain: 0.6, solver_iterations: 300}}\n")
    text = (ROOT / "robots/scenarios/default.yaml").read_text()
    scene = load_scenario(text.replace("robot: ../urdf/biped.urdf", f"robot: {robot}"))
    metrics = walk(scene, NoController())[0].metrics()
    assert not metrics["fell"] and metrics["distance_walked_m"] >= 0.95 * 0.35, metrics
    assert metrics["zmp_rms_x_m"] <= 0.2 * 0.17, metrics
