"""The biped's geometry: the lengths the gait and the IK need, the legs' joint roles, and
the rotations the walker and the URDF's reader use. The legs themselves are found in a URDF by
:mod:`lnhd_cli.robot.biped`; their inverse kinematics is :mod:`lnhd_cli.robot.ik`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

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


def rot_x(a):
    """Rotation matrix about x by ``a`` rad."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a):
    """Rotation matrix about y by ``a`` rad."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def axis_rotation(axis, angle: float) -> np.ndarray:
    """Rotation by ``angle`` about the unit ``axis`` (Rodrigues)."""
    x, y, z = axis
    c, s = math.cos(angle), math.sin(angle)
    t = 1.0 - c
    return np.array([[c + x * x * t, x * y * t - z * s, x * z * t + y * s],
                     [y * x * t + z * s, c + y * y * t, y * z * t - x * s],
                     [z * x * t - y * s, z * y * t + x * s, c + z * z * t]])
