"""The biped's geometry and its closed-form leg inverse kinematics.

Where a leg is hip yaw (z), hip roll (x), hip pitch (y), knee (y), ankle pitch (y),
ankle roll (x), with intersecting hip axes and intersecting ankle axes (the shipped
biped), the six angles follow in closed form from the trunk and foot poses (Kajita et
al., Introduction to Humanoid Robotics, section 2.5); other legs are solved numerically
(:mod:`lnhd_cli.robot.ik`). The legs themselves are found by :mod:`lnhd_cli.robot.legs`.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lnhd_cli.errors import ScenarioError

LEG_JOINTS = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
SIDES = ("left", "right")
MAX_REACH = 0.999  # of the leg's length: the knee never locks straight (the IK is singular there)


@dataclass(frozen=True)
class BipedGeometry:
    """The lengths the gait and the IK need, in metres, read from the URDF."""

    hip_offset: dict[str, np.ndarray]  # hip centre (the hip pitch axis) in the trunk frame
    thigh: float  # hip pitch axis to knee axis
    shin: float  # knee axis to the foot's origin (the ankle)
    sole: float  # ankle above the sole
    foot_size: tuple[float, float]  # length (x), width (y)
    foot_centre_x: float  # sole centre ahead of the ankle
    stance: dict[str, float] | None = None  # side -> the foot's y in the trunk frame, standing
    sole_centre_y: dict[str, float] | None = None  # side -> sole centre left of the ankle

    def stance_y(self, side: str) -> float:
        """Where the foot of ``side`` stands across (y, trunk frame)."""
        return float(self.hip_offset[side][1]) if self.stance is None else self.stance[side]

    def sole_y(self, side: str) -> float:
        """The sole centre's y offset from the ankle of ``side``."""
        return 0.0 if self.sole_centre_y is None else self.sole_centre_y[side]


def read_urdf(urdf: str | Path) -> ET.Element:
    """The root element of a URDF file, or a :class:`ScenarioError` saying why it can't be read."""
    try:
        return ET.parse(urdf).getroot()
    except (ET.ParseError, OSError) as exc:
        raise ScenarioError(f"robot: cannot read {urdf}: {exc}") from None


def pushable_links(robot: str | Path) -> list[str]:
    """Names a push may act on: 'trunk' for the root link (whatever its name), then every
    link a joint moves (``robot``: a URDF or a robot file)."""
    from lnhd_cli.robot.legs import urdf_of

    root = read_urdf(urdf_of(robot))
    children = {j.find("child").get("link") for j in root.findall("joint")
                if j.find("child") is not None}
    return ["trunk"] + [l.get("name") for l in root.findall("link") if l.get("name") in children]


def read_geometry(robot: str | Path) -> BipedGeometry:
    """Leg lengths, hip offsets and foot size of the biped in a URDF or a robot file."""
    from lnhd_cli.robot.legs import load_robot

    return load_robot(robot).geometry


def rot_x(a):
    """Rotation matrix about x by ``a`` rad."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a):
    """Rotation matrix about y by ``a`` rad."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def leg_ik(geometry: BipedGeometry, side: str, trunk_pos, trunk_rot, ankle_pos, foot_rot) -> list[float]:
    """Six joint angles putting the ankle of ``side`` at ``ankle_pos`` with ``foot_rot``.

    Positions in the world frame; rotations as 3x3 matrices. Targets out of reach
    are brought to 99.9 percent of the leg's length (the knee never locks straight).
    Plain floats, not numpy: it runs twice per physics step, where numpy's per-call
    cost would dominate.
    """
    a, b = geometry.thigh, geometry.shin
    tr, fr = trunk_rot, foot_rot
    ho = geometry.hip_offset[side]
    hip = [float(trunk_pos[i]) + tr[i][0] * ho[0] + tr[i][1] * ho[1] + tr[i][2] * ho[2]
           for i in range(3)]
    d = [hip[i] - float(ankle_pos[i]) for i in range(3)]
    r = [fr[0][i] * d[0] + fr[1][i] * d[1] + fr[2][i] * d[2] for i in range(3)]  # foot frame
    c = math.sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2])
    reach = MAX_REACH * (a + b)
    if c > reach:
        r = [v * (reach / c) for v in r]
        c = reach
    knee = math.acos(max(-1.0, min(1.0, (c * c - a * a - b * b) / (2 * a * b))))
    alpha = math.asin(max(-1.0, min(1.0, a * math.sin(math.pi - knee) / c)))
    ankle_roll = math.atan2(r[1], r[2])
    if ankle_roll > math.pi / 2:
        ankle_roll -= math.pi
    elif ankle_roll < -math.pi / 2:
        ankle_roll += math.pi
    ankle_pitch = -math.atan2(r[0], math.copysign(math.hypot(r[1], r[2]), r[2])) - alpha
    # hip rotation = trunk^T foot Rx(-ankle_roll) Ry(-ankle_pitch - knee), only the entries used
    m = [[tr[0][i] * fr[0][j] + tr[1][i] * fr[1][j] + tr[2][i] * fr[2][j] for j in range(3)]
         for i in range(3)]
    cr, sr = math.cos(-ankle_roll), math.sin(-ankle_roll)
    n1 = [m[i][1] * cr + m[i][2] * sr for i in range(3)]  # column 1 after the roll
    n2 = [-m[i][1] * sr + m[i][2] * cr for i in range(3)]  # column 2 after the roll
    cp, sp = math.cos(-ankle_pitch - knee), math.sin(-ankle_pitch - knee)
    rot20 = m[2][0] * cp - n2[2] * sp
    rot22 = m[2][0] * sp + n2[2] * cp
    hip_yaw = math.atan2(-n1[0], n1[1])
    hip_roll = math.atan2(n1[2], -n1[0] * math.sin(hip_yaw) + n1[1] * math.cos(hip_yaw))
    hip_pitch = math.atan2(-rot20, rot22)
    return [hip_yaw, hip_roll, hip_pitch, knee, ankle_pitch, ankle_roll]
