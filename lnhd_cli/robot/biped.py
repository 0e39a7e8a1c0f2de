"""A biped found in its URDF: trunk, two six-joint legs with their joint roles, the feet and
their soles, the other joints held still (docs/biped.md, "Your own robot").

The trunk is the URDF's root link (PyBullet's floating base). The feet are the links
lowest at the zero pose (every joint at 0, the trunk upright): what touches the ground
when the robot stands. Each leg is the chain of movable joints from the trunk to a foot;
joints both chains share hang above the legs and are held with the trunk. A leg has six
revolute joints whose roles follow from their axes in the trunk frame: the first three
are the hip's yaw (z), roll (x) and pitch (y) in any order, the fourth the knee (y), the
last two the ankle's pitch (y) and roll (x) in either order. Left is the foot on the
trunk's +y side. Where any of that is ambiguous a robot file names the feet, the joints'
roles and the held positions (docs/formats.md, "Robot files").
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from lnhd_cli import numerics, yamlio
from lnhd_cli.errors import RobotError, shown_name
from lnhd_cli.robot.geometry import LEG_JOINTS, SIDES, BipedGeometry
from lnhd_cli.robot.simulated_urdf import MIN_MASS, light_links
from lnhd_cli.robot.urdf import Urdf, read_urdf_tree
from lnhd_cli.robot.xacro_file import expand_xacro, is_xacro

GROUND_TOLERANCE = 0.002  # m: links this close to the lowest point touch the ground
SOLE_TOLERANCE = 0.001  # m: a foot's points this close to its lowest one are its sole
SIDE_TOLERANCE = 0.005  # m: feet closer than this in y cannot be told apart
AXIS_ALIGNMENT = math.cos(math.radians(20))  # an axis within 20 degrees of x, y or z is along it
ROLE_AXIS = {"hip_yaw": 2, "hip_roll": 0, "hip_pitch": 1, "knee": 1, "ankle_pitch": 1,
             "ankle_roll": 0}
AXIS_NAMES = "xyz"
REFERENCE_FOOT = (0.12, 0.07)  # m: the shipped biped's sole, the size the shipped rules are for
TORQUE_PER_KG_M = 20.0  # N m per kg of robot and m of leg, for a joint whose URDF gives no effort
ROLE_TEXT = {r: r.replace("_", " ") for r in LEG_JOINTS}


@dataclass(frozen=True)
class Sole:
    """A foot's ground-touching points and what follows from them."""

    points: tuple[tuple[float, float, float], ...]  # in the foot link's frame (support polygon)
    size: tuple[float, float]  # length (x), width (y), m
    centre: tuple[float, float]  # sole centre from the foot link's origin (x ahead, y left), m
    height: float  # the foot link's origin above the sole, m
    shapes: str  # what it was made from, for people


@dataclass(frozen=True)
class Leg:
    """One leg: its joints from the trunk down, their roles and axes, the foot and its sole."""

    side: str
    joints: tuple[str, ...]
    roles: tuple[str, ...]
    axes: tuple[tuple[float, float, float], ...]  # in the trunk frame at the zero pose
    foot: str  # the link the last joint moves (the IK's target frame)
    foot_links: tuple[str, ...]  # the foot and every link under it: their contacts are the foot's
    sole: Sole


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Simulation(_Strict):
    """How PyBullet simulates the robot, where its defaults do not hold it (docs/formats.md,
    "Robot files"): None keeps PyBullet's. A URDF states neither: a servo's stiffness is not
    in it, and the solver's iterations a robot needs grow with the ratio of the masses its
    joints connect (a 33 kg humanoid standing on a 0.07 kg ankle link)."""

    # every joint's position-control gain: the share of its position error closed per physics
    # step (PyBullet's default 0.1, a lag of 10 steps, 42 ms at 240 Hz)
    position_gain: float | None = Field(None, gt=0.0, le=1.0)
    # the constraint solver's iterations per physics step (PyBullet's default 50)
    solver_iterations: int | None = Field(None, ge=1, le=10000)


@dataclass(frozen=True)
class Robot:
    """What :func:`load_robot` found; ``notes`` are what it could not decide and assumed."""

    path: str  # the file given: a URDF or a robot file
    urdf: str  # the URDF's path
    name: str
    tree: Urdf = field(repr=False)
    trunk: str
    legs: dict[str, Leg]
    held: dict[str, float]  # other movable joints -> held position (rad or m)
    forces: dict[str, float]  # movable joint -> position-control force (N m or N)
    geometry: BipedGeometry
    closed_form: dict[str, str | None]  # side -> None (closed form) or why not
    notes: tuple[str, ...]
    simulation: Simulation = field(default_factory=Simulation)  # the robot file's, else PyBullet's

    @property
    def mass(self) -> float:
        return self.tree.mass

    @property
    def scale(self) -> tuple[float, float]:
        """Sole length and width over the shipped biped's: how the shipped start is scaled."""
        length, width = self.geometry.foot_size
        return length / REFERENCE_FOOT[0], width / REFERENCE_FOOT[1]

    @property
    def pushable_links(self) -> list[str]:
        """Names a push may act on: 'trunk' for the root link (whatever its name), then every
        link a joint holds, in the URDF's order."""
        return ["trunk"] + [name for name in self.tree.links if name in self.tree.parent_joint]

    def slowest_leg_joint(self) -> float | None:
        """The lowest velocity limit (rad/s) the URDF sets on a leg joint, None if it sets none."""
        limits = [self.tree.joints[n].velocity for leg in self.legs.values() for n in leg.joints]
        given = [v for v in limits if v is not None and v > 0]
        return min(given) if given else None


# --------------------------------------------------------------------------- robot files
Side = Literal["left", "right"]
Role = Literal["hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll"]


class RobotFile(_Strict):
    """A robot file (docs/formats.md, "Robot files"): what the URDF leaves ambiguous."""

    lnhd: Literal[1] = 1
    urdf: str = Field(min_length=1)
    legs: dict[Side, dict[Role, str]] | None = None
    feet: dict[Side, str] | None = None
    hold: dict[str, float] = {}
    simulation: Simulation = Simulation()


def is_urdf_text(text: str) -> bool:
    """A URDF is XML; a robot file is YAML."""
    return text.lstrip().startswith("<")


def is_urdf(path: str, text: str) -> bool:
    """Is the robot at ``path`` a URDF (else a robot file)? By its suffix, else its text."""
    suffix = Path(path).suffix.lower()
    return suffix in (".urdf", ".xml") or (suffix not in (".yaml", ".yml") and is_urdf_text(text))


_CACHE: dict[tuple, Robot] = {}


def _read(path: str, file: str | None = None, at: tuple = ()) -> str:
    try:
        return Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        reason = str(exc)
        if file is None:
            raise RobotError(f"robot: cannot read {shown_name(str(path))}: {reason}") from None
        raise RobotError(f"{'.'.join(at)}: cannot read {shown_name(str(path))}: {reason}",
                            file=file) from None


def _sources(path: str) -> tuple[str, RobotFile | None, dict, str, str]:
    """(the file's text, its robot file or None, marks, the URDF's path and text: a xacro
    file's expanded)."""
    text = _read(path)
    if is_urdf(path, text):
        return text, None, {}, path, expand_xacro(path) if is_xacro(path, text) else text
    spec, marks = _robot_file(text, path)
    urdf = Path(spec.urdf)
    urdf_path = str(urdf if urdf.is_absolute() else Path(path).resolve().parent / urdf)
    try:
        urdf_text = _read(urdf_path, path, ("urdf",))
    except RobotError as exc:
        exc.line, exc.column = yamlio.locate(marks, ("urdf",))
        raise
    if not is_urdf_text(urdf_text):
        line, column = yamlio.locate(marks, ("urdf",))
        raise RobotError(f"urdf: {urdf_path} is not a URDF (XML)", file=path, line=line,
                            column=column)
    if is_xacro(urdf_path, urdf_text):
        urdf_text = expand_xacro(urdf_path)
    return text, spec, marks, urdf_path, urdf_text


def urdf_of(robot: str | Path) -> str:
    """The URDF's path of a robot given as a URDF or a robot file."""
    return _sources(str(robot))[3]


def robot_texts(robot: str | Path) -> dict[str, str]:
    """The files a robot is made of, path -> text (the robot file, if any, and its URDF)."""
    text, spec, _, urdf_path, urdf_text = _sources(str(robot))
    return {str(robot): text} if spec is None else {str(robot): text, urdf_path: urdf_text}


def load_robot(path: str | Path) -> Robot:
    """The biped of a URDF or a robot file; a :class:`RobotError` saying what is missing
    or ambiguous when it is not one. Cached on the files' contents."""
    path = str(path)
    text, spec, marks, urdf_path, urdf_text = _sources(path)
    key = (path, text, urdf_path, urdf_text)
    if key not in _CACHE:
        tree = read_urdf_tree(urdf_path, urdf_text)
        robot = find_robot(tree, spec, marks, path)
        if len(_CACHE) > 16:  # a sweep meets a few robots; keep memory flat
            _CACHE.clear()
        _CACHE[key] = robot
    return _CACHE[key]


def _robot_file(text: str, path: str) -> tuple[RobotFile, dict]:
    data, marks = yamlio.load_with_marks(text, file=path, error=RobotError)
    if not isinstance(data, dict):
        raise RobotError("a robot file is a mapping (lnhd: 1, urdf: ...)", file=path, line=1,
                            column=1)
    spec = yamlio.validate(RobotFile, data, marks, file=path, error=RobotError)
    for side, roles in (spec.legs or {}).items():
        missing = [r for r in LEG_JOINTS if r not in roles]
        if missing:
            line, column = yamlio.locate(marks, ("legs", side))
            raise RobotError(f"legs.{side}: no joint given for {', '.join(missing)}",
                                file=path, line=line, column=column)
    for key in ("legs", "feet"):
        given = getattr(spec, key)
        if given is not None and set(given) != set(SIDES):
            line, column = yamlio.locate(marks, (key,))
            raise RobotError(f"{key}: name both sides, left and right", file=path, line=line,
                                column=column)
    return spec, marks


# --------------------------------------------------------------------------- finding the legs
class _Where:
    """Errors about a robot: located in the robot file where it says something, else
    naming the URDF."""

    def __init__(self, path: str, urdf: str, spec: RobotFile | None, marks: dict):
        self.path, self.urdf, self.spec, self.marks = path, urdf, spec, marks

    def error(self, message: str, at: tuple | None = None) -> RobotError:
        if self.spec is not None and at is not None:
            line, column = yamlio.locate(self.marks, at)
            return RobotError(f"{'.'.join(map(str, at))}: {message}", file=self.path,
                                 line=line, column=column)
        hint = "" if self.spec is None else f" (robot file {self.path})"
        return RobotError(f"robot {self.urdf}{hint}: {message}")


def find_robot(tree: Urdf, spec: RobotFile | None, marks: dict, path: str) -> Robot:
    """The biped in ``tree``, with what the robot file ``spec`` (or None) states."""
    where = _Where(path, tree.path, spec, marks)
    notes: list[str] = []
    frames = tree.frames()
    feet = _feet(tree, spec, where, frames)
    chains = {side: [j for j in tree.chain(foot) if j.movable] for side, foot in feet.items()}
    shared = [j for j in chains["left"] if j in chains["right"]]
    for side in SIDES:
        chains[side] = [j for j in chains[side] if j not in shared]
        _check_chain(chains[side], feet[side], where)
    if shared:
        notes.append(f"joints above both legs, held with the trunk: "
                     f"{', '.join(j.name for j in shared)}")
    legs = {}
    for side in SIDES:
        axes = _axes(chains[side], frames, tree)
        roles = _roles(chains[side], axes, side, spec, where, notes)
        sole = _sole(tree, feet[side], frames, where, notes)
        legs[side] = Leg(side, tuple(j.name for j in chains[side]), roles, axes, feet[side],
                         tuple(tree.below(feet[side])), sole)
    leg_joints = {name for leg in legs.values() for name in leg.joints}
    held = _held(tree, leg_joints, spec, where, notes)
    closed = _closed_forms(tree, legs, chains, shared)
    geometry = _geometry(legs, chains, frames, closed)
    forces = _forces(tree, geometry, notes)
    _compare_feet(legs, notes)
    _light_links(tree, notes)
    return Robot(path, tree.path, tree.name, tree, tree.root, legs, held, forces, geometry,
                 closed, tuple(notes), spec.simulation if spec is not None else Simulation())


def _feet(tree: Urdf, spec, where: _Where, frames) -> dict[str, str]:
    """side -> foot link, from the robot file or from what touches the ground."""
    if spec is not None and spec.feet is not None:
        feet = {}
        for side, link in spec.feet.items():
            if link not in tree.links:
                raise where.error(f"no link '{link}' in the URDF", ("feet", side))
            if tree.rigid_body(link) == tree.root:
                raise where.error(f"link {link} is fixed to the trunk: no joint moves it",
                                  ("feet", side))
            feet[side] = tree.rigid_body(link)
        if feet["left"] == feet["right"]:
            raise where.error("the left and right feet are the same body", ("feet",))
        return feet
    if spec is not None and spec.legs is not None:
        feet = {}
        for side, roles in spec.legs.items():
            for role, name in roles.items():
                if name not in tree.joints:
                    raise where.error(f"no joint '{name}' in the URDF", ("legs", side, role))
            deepest = max((tree.joints[n] for n in roles.values()),
                          key=lambda j: len(tree.chain(j.child)))
            feet[side] = deepest.child
        return feet
    bodies = _ground_bodies(tree, frames, where)
    return _sides(tree, bodies, frames, where)


def _ground_bodies(tree: Urdf, frames, where: _Where) -> list[str]:
    lowest = {name: float(tree.shape_points(name, frames)[:, 2].min())
              for name, link in tree.links.items() if link.shapes}
    if not lowest:
        raise where.error("no link has a collision shape: nothing would touch the ground")
    ground = min(lowest.values())
    touching = [name for name, z in lowest.items() if z <= ground + GROUND_TOLERANCE]
    bodies = list(dict.fromkeys(tree.rigid_body(name) for name in touching))
    if tree.root in bodies:
        raise where.error(f"the lowest link at the zero pose, {touching[0]}, is fixed to the "
                          "trunk: no leg reaches the ground")
    if len(bodies) == 1:
        chain = [j.name for j in tree.chain(bodies[0]) if j.movable]
        raise where.error(f"one leg: only {touching[0]} touches the ground at the zero pose "
                          f"(joints {', '.join(chain)}); a biped stands on two feet")
    if len(bodies) > 2:
        raise where.error(f"{len(touching)} links touch the ground at the zero pose "
                          f"({', '.join(touching)}): a robot file's feet: says which two are "
                          "the feet")
    return bodies


def _sides(tree: Urdf, bodies: list[str], frames, where: _Where) -> dict[str, str]:
    y = {b: float(frames[b][1][1]) for b in bodies}
    a, b = sorted(bodies, key=lambda n: -y[n])
    if y[a] - y[b] < SIDE_TOLERANCE:
        raise where.error(f"cannot tell left from right: the feet {a} and {b} are at y = "
                          f"{y[a]:.3f} and {y[b]:.3f} m in the trunk frame; a robot file's feet: "
                          "says which is which")
    return {"left": a, "right": b}


def _check_chain(chain, foot: str, where: _Where) -> None:
    names = ", ".join(j.name for j in chain) or "none"
    if len(chain) != 6:
        raise where.error(f"the leg to {foot} has {len(chain)} movable joint"
                          f"{'s' * (len(chain) != 1)} below the trunk ({names}); a leg has six: "
                          "hip yaw, roll and pitch, knee, ankle pitch and roll")
    for joint in chain:
        if joint.type == "prismatic":
            raise where.error(f"joint {joint.name} on the leg to {foot} is prismatic: leg "
                              "joints turn (revolute or continuous)")


def _axes(chain, frames, tree: Urdf) -> tuple:
    out = []
    for joint in chain:
        rotation = numerics.matmul(frames[joint.parent][0], joint.origin()[0])
        out.append(tuple(float(v) for v in numerics.matmul(rotation, np.array(joint.axis))))
    return tuple(out)


def _roles(chain, axes, side: str, spec, where: _Where, notes: list) -> tuple[str, ...]:
    names = [j.name for j in chain]
    if spec is not None and spec.legs is not None:
        given = spec.legs[side]
        by_joint = {joint: role for role, joint in given.items()}
        for role, joint in given.items():
            if joint not in names:
                raise where.error(f"joint {joint} is not on the {side} leg (from the trunk: "
                                  f"{', '.join(names)})", ("legs", side, role))
        if len(by_joint) != 6:
            raise where.error("one joint is given two roles", ("legs", side))
        return tuple(by_joint[n] for n in names)
    along = []
    for joint, axis in zip(chain, axes):
        k = int(np.argmax(np.abs(axis)))
        if abs(axis[k]) < AXIS_ALIGNMENT:
            shown = ", ".join(f"{v:.2f}" for v in axis)
            raise where.error(f"joint {joint.name}'s axis ({shown}) is along none of the trunk's "
                              "x, y, z: a robot file's legs: gives the joints' roles")
        if abs(axis[k]) < 1 - 1e-9:
            notes.append(f"{joint.name}: axis {math.degrees(math.acos(min(1.0, abs(axis[k])))):.1f} "
                         f"degrees off the trunk's {AXIS_NAMES[k]}, taken as {AXIS_NAMES[k]}")
        along.append(k)
    hip = {2: "hip_yaw", 0: "hip_roll", 1: "hip_pitch"}
    ankle = {1: "ankle_pitch", 0: "ankle_roll"}
    if sorted(along[:3]) == [0, 1, 2] and along[3] == 1 and sorted(along[4:]) == [0, 1]:
        return tuple([hip[k] for k in along[:3]] + ["knee"] + [ankle[k] for k in along[4:]])
    raise where.error(f"the {side} leg's joint axes from the trunk are "
                      f"{', '.join(AXIS_NAMES[k] for k in along)} ({', '.join(names)}): not hip "
                      "yaw z, roll x, pitch y in any order, knee y, ankle pitch y and roll x; a "
                      "robot file's legs: gives the roles")


def _held(tree: Urdf, leg_joints: set, spec, where: _Where, notes: list) -> dict[str, float]:
    given = dict(spec.hold) if spec is not None else {}
    for name in given:
        if name not in tree.joints or not tree.joints[name].movable:
            raise where.error(f"no movable joint '{name}' in the URDF", ("hold", name))
        if name in leg_joints:
            raise where.error(f"{name} is a leg joint: the gait moves it", ("hold", name))
    held = {}
    for joint in tree.joints.values():
        if not joint.movable or joint.name in leg_joints:
            continue
        position = given.get(joint.name, 0.0)
        if joint.lower is not None and not joint.lower <= position <= joint.upper:
            clipped = min(max(position, joint.lower), joint.upper)
            notes.append(f"{joint.name}: {position:g} is outside its limits, held at {clipped:g}")
            position = clipped
        held[joint.name] = position
    return held


def _forces(tree: Urdf, geometry: BipedGeometry, notes: list) -> dict[str, float]:
    fallback = TORQUE_PER_KG_M * tree.mass * (geometry.thigh + geometry.shin)
    forces, missing = {}, []
    for joint in tree.joints.values():
        if joint.movable:
            if joint.effort is not None and joint.effort > 0:
                forces[joint.name] = joint.effort
            else:
                forces[joint.name] = fallback
                missing.append(joint.name)
    if missing:
        notes.append(f"no effort limit for {', '.join(missing)}: {fallback:.1f} N m assumed "
                     f"({TORQUE_PER_KG_M:g} N m per kg of robot and m of leg)")
    return forces


def _light_links(tree: Urdf, notes: list) -> None:
    """Say which links PyBullet is given a mass the URDF does not state (simulated_urdf)."""
    light = light_links(tree)
    if tree.root in light:
        notes.append(f"{tree.root}: the root link has no mass in the URDF, {MIN_MASS:g} kg in "
                     "the simulation (PyBullet holds a base of mass 0 still in space)")
    turned = [name for name in light if name != tree.root]
    if turned:
        notes.append(f"{', '.join(turned)}: no <inertial> in the URDF, {MIN_MASS:g} kg each in "
                     "the simulation (a joint turns them)")


def _compare_feet(legs: dict, notes: list) -> None:
    left, right = legs["left"].sole, legs["right"].sole
    if (abs(left.size[0] - right.size[0]) > SOLE_TOLERANCE or abs(left.size[1] - right.size[1])
            > SOLE_TOLERANCE or abs(left.height - right.height) > SOLE_TOLERANCE):
        notes.append("the feet differ: the gait plans with the left foot's sole, each foot's "
                     "support polygon is its own")


# --------------------------------------------------------------------------- soles
def _sole(tree: Urdf, foot: str, frames, where: _Where, notes: list) -> Sole:
    links = tree.below(foot)
    exact = _single_box(tree, foot, frames)
    if exact is not None:
        return exact
    rest, origin = frames[foot]
    points = np.vstack([tree.shape_points(name, frames) for name in links])
    kinds = [s.kind for name in links for s in tree.links[name].shapes]
    if not len(points):
        raise where.error(f"the foot {foot} has no collision shape: its sole is unknown")
    local_rest = points - origin  # trunk-aligned, from the foot's origin
    bottom = local_rest[:, 2].min()
    ground = local_rest[local_rest[:, 2] <= bottom + SOLE_TOLERANCE]
    hull = _hull_indices(ground[:, :2])
    ground = ground[hull]
    low, high = ground[:, :2].min(axis=0), ground[:, :2].max(axis=0)
    if (high - low).min() < SOLE_TOLERANCE:
        notes.append(f"{foot}: the sole is a line or a point, not an area: the ZMP is never "
                     "inside its support polygon")
    in_link = numerics.matmul(ground, rest)  # rest^T p for each row
    described = ", ".join(f"{kinds.count(k)} {k}{'es' * (k == 'box') or 's'}"
                          if kinds.count(k) > 1 else f"a {k}" for k in dict.fromkeys(kinds))
    if "mesh" in kinds:
        notes.append(f"{foot}: the sole from a mesh's bounding box")
    return Sole(tuple(tuple(float(v) for v in p) for p in in_link),
                (float(high[0] - low[0]), float(high[1] - low[1])),
                (float((low[0] + high[0]) / 2), float((low[1] + high[1]) / 2)),
                float(-bottom), described)


def _single_box(tree: Urdf, foot: str, frames) -> Sole | None:
    """A foot of one upright box, no links below, in a frame aligned with the trunk: the sole
    read off the box (exactly the numbers the shipped biped has always used)."""
    link = tree.links[foot]
    if (len(tree.below(foot)) != 1 or len(link.shapes) != 1 or link.shapes[0].kind != "box"
            or link.shapes[0].rpy != (0.0, 0.0, 0.0) or link.shapes[0].xyz[1] != 0.0
            or not np.array_equal(frames[foot][0], np.eye(3))):
        return None
    box = link.shapes[0]
    size, centre = box.size, np.array(box.xyz)
    sole = -(centre[2] - size[2] / 2)
    length, width = size[0], size[1]
    points = tuple((float(centre[0] + sx * length / 2), float(sy * width / 2), float(-sole))
                   for sx in (-1, 1) for sy in (-1, 1))
    return Sole(points, (size[0], size[1]), (float(centre[0]), 0.0), float(sole), "a box")


def _hull_indices(xy: np.ndarray) -> list[int]:
    from lnhd_cli.robot.zmp import convex_hull

    hull = convex_hull(xy.tolist())
    index = {(float(x), float(y)): i for i, (x, y) in enumerate(xy.tolist())}
    return [index[p] for p in hull] if len(hull) else list(range(len(xy)))


# --------------------------------------------------------------------------- geometry
def _closed_forms(tree: Urdf, legs: dict, chains: dict, shared) -> dict[str, str | None]:
    """side -> None where Kajita's closed form solves the leg, else why not."""
    closed = {side: _closed_form_refusal(tree, legs[side], chains[side], shared) for side in SIDES}
    for side, other in zip(SIDES, SIDES[::-1]):
        if closed[side] is None and closed[other] is not None:
            closed[side] = f"the {other} leg is solved numerically ({closed[other]})"
    if closed["left"] is None and (
            [-j.xyz[2] for j in chains["left"][3:5]] != [-j.xyz[2] for j in chains["right"][3:5]]):
        closed = {side: "the two legs differ in length" for side in SIDES}
    return closed


def _geometry(legs: dict, chains: dict, frames, closed: dict) -> BipedGeometry:
    """The lengths the gait needs; the URDF's own numbers where the closed-form IK applies."""
    hip, thigh, shin, stance = {}, {}, {}, {}
    for side in SIDES:
        chain = chains[side]
        if closed[side] is None:
            hip[side] = np.array(chain[0].xyz)
            thigh[side], shin[side] = -chain[3].xyz[2], -chain[4].xyz[2]
            stance[side] = float(hip[side][1])
        else:  # measured at the zero pose: hip pitch axis to knee axis to the foot's origin
            roles = dict(zip(legs[side].roles, chain))
            pitch = frames[roles["hip_pitch"].child][1]
            knee = frames[roles["knee"].child][1]
            foot = frames[legs[side].foot][1]
            hip[side] = pitch
            thigh[side] = math.dist(knee, pitch)
            shin[side] = math.dist(foot, knee)
            stance[side] = float(foot[1])
    sole = legs["left"].sole
    return BipedGeometry(hip_offset=hip, thigh=thigh["left"], shin=shin["left"], sole=sole.height,
                         foot_size=sole.size, foot_centre_x=sole.centre[0], stance=stance,
                         sole_centre_y={s: legs[s].sole.centre[1] for s in SIDES})


def _closed_form_refusal(tree: Urdf, leg: Leg, chain, shared) -> str | None:
    """None if Kajita's closed form solves this leg, else why not."""
    if leg.roles != LEG_JOINTS:
        return "the joint order is not hip yaw, roll, pitch, knee, ankle pitch, roll"
    if shared or chain[0].parent != tree.root:
        return "joints or links stand between the trunk and the hip"
    for k, joint in enumerate(chain):
        if k and joint.parent != chain[k - 1].child:
            return f"a fixed link stands before {joint.name}"
        if joint.rpy != (0.0, 0.0, 0.0):
            return f"{joint.name}'s origin is rotated"
        axis = [abs(v) for v in joint.axis]
        if sorted(axis) != [0.0, 0.0, 1.0] or axis.index(1.0) != ROLE_AXIS[leg.roles[k]]:
            return f"{joint.name}'s axis is not exactly along {AXIS_NAMES[ROLE_AXIS[leg.roles[k]]]}"
    if chain[1].xyz != (0.0, 0.0, 0.0) or chain[2].xyz != (0.0, 0.0, 0.0):
        return "the hip axes do not meet in one point"
    if chain[3].xyz[:2] != (0.0, 0.0) or chain[3].xyz[2] >= 0:
        return "the knee is not straight below the hip"
    if chain[4].xyz[:2] != (0.0, 0.0) or chain[4].xyz[2] >= 0:
        return "the ankle is not straight below the knee"
    if chain[5].xyz != (0.0, 0.0, 0.0):
        return "the ankle axes do not meet in one point"
    if leg.foot != chain[5].child:
        return "the foot is not the link the ankle roll moves"
    return None
