"""The ZMP measured from contact forces, and the support polygon.

On flat ground the ZMP is the centre of pressure of the robot-ground contacts,
sum(fz p) / sum(fz) over pybullet's contact points. Below ``MIN_FORCE`` newtons
of total normal force (the robot in the air, or nearly) it is undefined: the
functions return None and callers record NaN, never a division by a small number.
"""

from __future__ import annotations

import numpy as np

MIN_FORCE = 5.0  # N
SUPPORT_FORCE = 1.0  # N: a foot pressing harder than this is part of the support polygon


def contact_cop(points) -> tuple[np.ndarray | None, float]:
    """(centre of pressure in world x, y or None, total normal force) of pybullet contacts."""
    total = 0.0
    mx = my = 0.0
    for c in points:
        fz = c[9]
        if fz > 0.0:
            position = c[6]  # on the ground body
            total += fz
            mx += fz * position[0]
            my += fz * position[1]
    if total < MIN_FORCE:
        return None, total
    return np.array([mx / total, my / total]), total


def convex_hull(points) -> list[tuple[float, float]]:
    """Andrew's monotone chain: the counter-clockwise hull of (x, y) points (plain floats:
    eight corners per tick do not pay numpy's call cost)."""
    pts = sorted({(float(x), float(y)) for x, y in points})
    if len(pts) <= 2:
        return pts

    def half(seq):
        out = []
        for p in seq:
            while len(out) >= 2 and _cross(out[-2], out[-1], p) <= 0:
                out.pop()
            out.append(p)
        return out

    lower, upper = half(pts), half(pts[::-1])
    return lower[:-1] + upper[:-1]


def _cross(o, a, b):
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def inside(polygon, point) -> bool:
    """Is ``point`` inside (or on) the counter-clockwise convex ``polygon``?"""
    if len(polygon) < 3:
        return False
    n = len(polygon)
    return all(_cross(polygon[i], polygon[(i + 1) % n], point) >= -1e-12 for i in range(n))


def sole_corners(position, rotation, points) -> list[tuple[float, float]]:
    """World (x, y) of a sole's corner ``points`` (in the foot's frame) for a foot whose
    origin is at ``position``; ``rotation`` is the foot's 3x3 rotation as nested sequences."""
    return [tuple(position[i] + sum(rotation[i][j] * local[j] for j in range(3))
                  for i in range(2)) for local in points]
