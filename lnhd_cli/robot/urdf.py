"""A URDF as a kinematic tree: links with their masses and collision shapes, joints with
origins, axes and limits, and forward kinematics at a given pose (numpy, for set-up).

Only what the biped model needs is read (docs/biped.md, "Your own robot"); anything
malformed is a :class:`RobotError` naming the robot file and the element, never an
exception from the XML or a number parser.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from lnhd_cli import numerics
from lnhd_cli.errors import RobotError, shown_name
from lnhd_cli.robot.geometry import axis_rotation
from lnhd_cli.robot.meshes import mesh_path, mesh_vertices

MOVABLE = ("revolute", "continuous", "prismatic")
JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")
RIM_POINTS = 16  # points on a cylinder's rim standing for the circle


def rpy_matrix(rpy) -> np.ndarray:
    """URDF's fixed-axis roll, pitch, yaw: Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


@dataclass(frozen=True)
class Shape:
    """One collision geometry of a link, in the link's frame."""

    kind: str  # box, cylinder, sphere, mesh
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]
    size: tuple[float, ...]  # box: x y z; cylinder: radius, length; sphere: radius; mesh: its bounds
    low: tuple[float, float, float] = (0.0, 0.0, 0.0)  # mesh only: the vertices' lower corner

    def points(self) -> np.ndarray:
        """(n, 3) points in the link frame whose hull is the shape (a mesh: its bounding box)."""
        if self.kind == "box" or self.kind == "mesh":
            half = np.array(self.size) / 2
            centre = np.array(self.low) + half if self.kind == "mesh" else np.zeros(3)
            local = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
            local = centre + local * half
        elif self.kind == "cylinder":
            radius, length = self.size
            angles = np.arange(RIM_POINTS) * (2 * math.pi / RIM_POINTS)
            rim = np.column_stack([radius * numerics.cos(angles), radius * numerics.sin(angles)])
            local = np.vstack([np.column_stack([rim, np.full(RIM_POINTS, z)])
                               for z in (-length / 2, length / 2)])
        else:  # sphere: its six extreme points
            radius = self.size[0]
            local = np.vstack([np.eye(3) * radius, -np.eye(3) * radius])
        return numerics.matmul(local, rpy_matrix(self.rpy).T) + np.array(self.xyz)


@dataclass(frozen=True)
class Link:
    """A link: its mass and collision shapes; ``collision`` keeps the raw elements;
    ``inertial``: whether the URDF gives it an ``<inertial>`` (without one it has no mass)."""

    name: str
    mass: float
    shapes: tuple[Shape, ...]
    collision: tuple = field(default=(), compare=False, repr=False)
    inertial: bool = True


@dataclass(frozen=True)
class Joint:
    """A joint as the URDF states it (angles in rad, efforts in N m)."""

    name: str
    type: str
    parent: str
    child: str
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]
    axis: tuple[float, float, float]
    lower: float | None
    upper: float | None
    effort: float | None
    velocity: float | None
    element: object = field(default=None, compare=False, repr=False)

    @property
    def movable(self) -> bool:
        return self.type in MOVABLE

    def origin(self) -> tuple[np.ndarray, np.ndarray]:
        """The joint frame in its parent link's frame: (rotation, translation)."""
        return rpy_matrix(self.rpy), np.array(self.xyz)


@dataclass
class Urdf:
    """The tree of a URDF file: ``root`` is the link no joint moves (the floating base)."""

    path: str
    name: str
    links: dict[str, Link]
    joints: dict[str, Joint]  # in the file's order
    root: str
    child_joints: dict[str, list[Joint]]
    parent_joint: dict[str, Joint]
    has_meshes: bool = False
    text: str = field(default="", repr=False)  # the XML as read (a xacro file's: expanded)

    @property
    def mass(self) -> float:
        return float(sum(link.mass for link in self.links.values()))

    @property
    def without_inertial(self) -> list[str]:
        """The links the URDF gives no ``<inertial>``, in its order: they weigh nothing."""
        return [name for name, link in self.links.items() if not link.inertial]

    def chain(self, link: str) -> list[Joint]:
        """The joints from the root down to ``link``, root first."""
        out = []
        while link in self.parent_joint:
            joint = self.parent_joint[link]
            out.append(joint)
            link = joint.parent
        return out[::-1]

    def below(self, link: str) -> list[str]:
        """``link`` and every link under it."""
        out, todo = [], [link]
        while todo:
            name = todo.pop()
            out.append(name)
            todo += [j.child for j in self.child_joints.get(name, [])]
        return out

    def rigid_body(self, link: str) -> str:
        """The link at the top of the fixed joints above ``link`` (what a joint moves with it)."""
        while link in self.parent_joint and not self.parent_joint[link].movable:
            link = self.parent_joint[link].parent
        return link

    def frames(self, pose: dict[str, float] | None = None) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """Every link's frame in the root's frame, joints at ``pose`` (rad; missing ones 0)."""
        pose = pose or {}
        out = {self.root: (np.eye(3), np.zeros(3))}
        todo = [self.root]
        while todo:
            name = todo.pop()
            rotation, position = out[name]
            for joint in self.child_joints.get(name, []):
                r, p = joint.origin()
                rotation_j, position_j = numerics.matmul(rotation, r), position + numerics.matmul(rotation, p)
                q = pose.get(joint.name, 0.0)
                if joint.type in ("revolute", "continuous"):
                    rotation_j = numerics.matmul(rotation_j, axis_rotation(joint.axis, q))
                elif joint.type == "prismatic":
                    position_j = position_j + numerics.matmul(rotation_j, np.array(joint.axis) * q)
                out[joint.child] = (rotation_j, position_j)
                todo.append(joint.child)
        return out

    def shape_points(self, link: str, frames) -> np.ndarray:
        """(n, 3) points of ``link``'s collision shapes in the root frame."""
        rotation, position = frames[link]
        parts = [numerics.matmul(s.points(), rotation.T) + position for s in self.links[link].shapes]
        return np.vstack(parts) if parts else np.zeros((0, 3))


# --------------------------------------------------------------------------- reading
def _numbers(text: str | None, count: int, what: str, where: str, default=None) -> tuple:
    if text is None:
        if default is None:
            raise RobotError(f"{where}: {what} is missing")
        return default
    try:
        values = tuple(float(v) for v in text.split())
    except ValueError:
        values = ()
    if len(values) != count or not all(math.isfinite(v) for v in values):
        raise RobotError(f"{where}: {what} '{text}' is not {count} number{'s' * (count > 1)}")
    return values


def _origin(element, where: str) -> tuple[tuple, tuple]:
    origin = element.find("origin")
    if origin is None:
        return (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    return (_numbers(origin.get("xyz"), 3, "origin xyz", where, (0.0, 0.0, 0.0)),
            _numbers(origin.get("rpy"), 3, "origin rpy", where, (0.0, 0.0, 0.0)))


def _optional(element, name: str, where: str) -> float | None:
    if element is None or element.get(name) is None:
        return None
    return _numbers(element.get(name), 1, name, where)[0]


def _shape(collision, where: str, folder: Path) -> Shape | None:
    xyz, rpy = _origin(collision, where)
    geometry = collision.find("geometry")
    if geometry is None or len(geometry) == 0:
        raise RobotError(f"{where}: a collision without a geometry")
    body = geometry[0]
    if body.tag == "box":
        return Shape("box", xyz, rpy, _numbers(body.get("size"), 3, "box size", where))
    if body.tag == "cylinder":
        return Shape("cylinder", xyz, rpy, (_numbers(body.get("radius"), 1, "cylinder radius", where)[0],
                                            _numbers(body.get("length"), 1, "cylinder length", where)[0]))
    if body.tag == "sphere":
        return Shape("sphere", xyz, rpy, _numbers(body.get("radius"), 1, "sphere radius", where))
    if body.tag == "mesh":
        scale = np.array(_numbers(body.get("scale"), 3, "mesh scale", where, (1.0, 1.0, 1.0)))
        vertices = mesh_vertices(mesh_path(body.get("filename") or "", folder, where), where) * scale
        low, high = vertices.min(axis=0), vertices.max(axis=0)
        return Shape("mesh", xyz, rpy, tuple((high - low).tolist()), tuple(low.tolist()))
    raise RobotError(f"{where}: unknown collision geometry <{body.tag}>")


def read_urdf_tree(path: str | Path, text: str | None = None) -> Urdf:
    """The tree of the URDF at ``path`` (or of ``text``, meshes relative to ``path``)."""
    where = f"robot {shown_name(str(path))}"
    try:
        text = Path(path).read_text(encoding="utf-8") if text is None else text
        root = ET.fromstring(text)
    except (ET.ParseError, OSError, UnicodeDecodeError) as exc:
        raise RobotError(f"robot: cannot read {shown_name(str(path))}: {exc}") from None
    if root.tag != "robot":
        raise RobotError(f"{where}: not a URDF (its root element is <{root.tag}>, not <robot>)")
    folder = Path(path).resolve().parent
    links, has_meshes = {}, False
    for element in root.findall("link"):
        name = element.get("name")
        if not name:
            raise RobotError(f"{where}: a link without a name")
        if name in links:
            raise RobotError(f"{where}: two links named '{name}'")
        mass = _optional(element.find("inertial/mass"), "value", f"{where}: link {name}") or 0.0
        collisions = element.findall("collision")
        shapes = tuple(s for s in (_shape(c, f"{where}: link {name}", folder) for c in collisions))
        has_meshes |= any(s.kind == "mesh" for s in shapes)
        links[name] = Link(name, mass, shapes, tuple(collisions), element.find("inertial") is not None)
    if not links:
        raise RobotError(f"{where}: no links")
    joints, child_joints, parent_joint = {}, {}, {}
    for element in root.findall("joint"):
        joint = _joint(element, where, links)
        if joint.name in joints:
            raise RobotError(f"{where}: two joints named '{joint.name}'")
        if joint.child in parent_joint:
            raise RobotError(f"{where}: link {joint.child} is the child of two joints "
                                f"({parent_joint[joint.child].name}, {joint.name})")
        joints[joint.name] = joint
        parent_joint[joint.child] = joint
        child_joints.setdefault(joint.parent, []).append(joint)
    roots = [name for name in links if name not in parent_joint]
    if len(roots) != 1:
        raise RobotError(f"{where}: {'no link is' if not roots else ', '.join(roots) + ' are'} "
                            "without a parent joint: a URDF has one root link")
    tree = Urdf(str(path), root.get("name") or Path(path).stem, links, joints, roots[0],
                child_joints, parent_joint, has_meshes, text)
    if len(tree.below(tree.root)) != len(links):  # a loop of joints no root reaches
        raise RobotError(f"{where}: its joints form a loop")
    return tree


def _joint(element, where: str, links: dict) -> Joint:
    name = element.get("name")
    if not name:
        raise RobotError(f"{where}: a joint without a name")
    here = f"{where}: joint {name}"
    kind = element.get("type")
    if kind not in JOINT_TYPES:
        raise RobotError(f"{here}: unknown type '{kind}'")
    ends = []
    for tag in ("parent", "child"):
        end = element.find(tag)
        link = end.get("link") if end is not None else None
        if link not in links:
            raise RobotError(f"{here}: its {tag} link '{link}' is not a link of the URDF"
                                if link else f"{here}: no {tag} link")
        ends.append(link)
    xyz, rpy = _origin(element, here)
    axis_element = element.find("axis")
    axis = _numbers(axis_element.get("xyz") if axis_element is not None else None, 3, "axis xyz",
                    here, (1.0, 0.0, 0.0))
    norm = math.sqrt(sum(a * a for a in axis))
    if kind in MOVABLE and norm < 1e-9:
        raise RobotError(f"{here}: its axis is zero")
    axis = tuple(a / norm for a in axis) if norm > 0 else axis
    limit = element.find("limit")
    lower, upper = _optional(limit, "lower", here), _optional(limit, "upper", here)
    if kind == "continuous" or (lower is not None and upper is not None and lower > upper):
        lower = upper = None  # pybullet sets no limit either when lower > upper
    return Joint(name, kind, ends[0], ends[1], xyz, rpy, axis, lower, upper,
                 _optional(limit, "effort", here), _optional(limit, "velocity", here), element)
