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

from lnhd_cli.errors import ScenarioError, shown_name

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
        raise ScenarioError(f"robot: cannot read {shown_name(str(urdf))}: {exc}") from None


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
    """
    return kajita_leg(geometry, side)(trunk_pos, trunk_rot, ankle_pos, foot_rot)


def _entries(trunk_rot, foot_rot) -> tuple:
    """The rotations' entries, then those of trunk^T foot the hip rotation needs (trunk^T foot
    Rx(-ankle_roll) Ry(-ankle_pitch - knee))."""
    (t00, t01, t02), (t10, t11, t12), (t20, t21, t22) = trunk_rot
    (f00, f01, f02), (f10, f11, f12), (f20, f21, f22) = foot_rot
    m = (t00 * f01 + t10 * f11 + t20 * f21, t00 * f02 + t10 * f12 + t20 * f22,
         t01 * f01 + t11 * f11 + t21 * f21, t01 * f02 + t11 * f12 + t21 * f22,
         t02 * f00 + t12 * f10 + t22 * f20, t02 * f01 + t12 * f11 + t22 * f21,
         t02 * f02 + t12 * f12 + t22 * f22)
    return (t00, t01, t02, t10, t11, t12, t20, t21, t22, f00, f01, f02, f10, f11, f12, f20, f21,
            f22) + m


def kajita_leg(geometry: BipedGeometry, side: str):
    """:func:`leg_ik` for one leg, its lengths bound: ``solve(trunk_pos, trunk_rot, ankle_pos,
    foot_rot)``. Plain floats in straight-line code, not numpy: it runs twice per physics
    step, where numpy's per-call cost would dominate. The rotations' entries are read once
    per pair of rotation objects (the walker passes the same two all walk long): give new
    objects for new rotations, do not change them in place."""
    a, b = float(geometry.thigh), float(geometry.shin)
    h0, h1, h2 = (float(v) for v in geometry.hip_offset[side])
    reach = MAX_REACH * (a + b)
    ab2 = 2 * a * b
    sqrt, acos, asin, atan2, sin, cos = math.sqrt, math.acos, math.asin, math.atan2, math.sin, math.cos
    copysign, hypot = math.copysign, math.hypot
    pi, half_pi = math.pi, math.pi / 2

    rotations = {}  # the last (trunk_rot, foot_rot) objects and their entries

    def solve(trunk_pos, trunk_rot, ankle_pos, foot_rot) -> list[float]:
        known = rotations.get("last")
        if known is None or known[0] is not trunk_rot or known[1] is not foot_rot:
            known = rotations["last"] = (trunk_rot, foot_rot, _entries(trunk_rot, foot_rot))
        (t00, t01, t02, t10, t11, t12, t20, t21, t22, f00, f01, f02, f10, f11, f12, f20, f21, f22,
         m01, m02, m11, m12, m20, m21, m22) = known[2]
        d0 = trunk_pos[0] + t00 * h0 + t01 * h1 + t02 * h2 - ankle_pos[0]
        d1 = trunk_pos[1] + t10 * h0 + t11 * h1 + t12 * h2 - ankle_pos[1]
        d2 = trunk_pos[2] + t20 * h0 + t21 * h1 + t22 * h2 - ankle_pos[2]
        r0 = f00 * d0 + f10 * d1 + f20 * d2  # hip from the ankle, in the foot frame
        r1 = f01 * d0 + f11 * d1 + f21 * d2
        r2 = f02 * d0 + f12 * d1 + f22 * d2
        c = sqrt(r0 * r0 + r1 * r1 + r2 * r2)
        if c > reach:
            r0, r1, r2 = r0 * (reach / c), r1 * (reach / c), r2 * (reach / c)
            c = reach
        # clip(v) as max(-1, min(1, v)) gives it, NaN included, without two builtin calls
        v = (c * c - a * a - b * b) / ab2
        v = v if v < 1.0 else 1.0
        knee = acos(v if v > -1.0 else -1.0)
        v = a * sin(pi - knee) / c
        v = v if v < 1.0 else 1.0
        alpha = asin(v if v > -1.0 else -1.0)
        ankle_roll = atan2(r1, r2)
        if ankle_roll > half_pi:
            ankle_roll -= pi
        elif ankle_roll < -half_pi:
            ankle_roll += pi
        ankle_pitch = -atan2(r0, copysign(hypot(r1, r2), r2)) - alpha
        cr, sr = cos(-ankle_roll), sin(-ankle_roll)
        n10, n11, n12 = m01 * cr + m02 * sr, m11 * cr + m12 * sr, m21 * cr + m22 * sr
        n22 = -m21 * sr + m22 * cr
        cp, sp = cos(-ankle_pitch - knee), sin(-ankle_pitch - knee)
        rot20 = m20 * cp - n22 * sp
        rot22 = m20 * sp + n22 * cp
        hip_yaw = atan2(-n10, n11)
        hip_roll = atan2(n12, -n10 * sin(hip_yaw) + n11 * cos(hip_yaw))
        return [hip_yaw, hip_roll, atan2(-rot20, rot22), knee, ankle_pitch, ankle_roll]

    return solve
