"""The ZMP measured from contact forces, and the support polygon.

On flat ground the ZMP is the centre of pressure of the robot-ground contacts,
sum(fz p) / sum(fz) over pybullet's contact points. Below ``MIN_FORCE`` newtons
of total normal force (the robot in the air, or nearly) it is undefined: the
functions return None and callers record NaN, never a division by a small number.
"""

from __future__ import annotations

import math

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
    return _half_hull(pts)[:-1] + _half_hull(pts[::-1])[:-1]


def _half_hull(seq) -> list[tuple[float, float]]:
    out = []
    for p in seq:
        px, py = p
        while len(out) >= 2:
            (ox, oy), (ax, ay) = out[-2], out[-1]
            if not (ax - ox) * (py - oy) - (ay - oy) * (px - ox) <= 0:  # o, a, p turn left
                break
            out.pop()
        out.append(p)
    return out


def inside(polygon, point) -> bool:
    """Is ``point`` inside (or on) the counter-clockwise convex ``polygon``?"""
    if len(polygon) < 3:
        return False
    bx, by = point
    ox, oy = polygon[-1]
    for ax, ay in polygon:  # every edge (o, a), the last one first: point left of it
        if not (ax - ox) * (by - oy) - (ay - oy) * (bx - ox) >= -1e-12:
            return False
        ox, oy = ax, ay
    return True


# a point left of every edge of a ring of corners by this much (m^2, cross product) is inside
# their convex hull however that hull is rounded (its errors are ~1e-17 m^2 at robot sizes)
WELL_INSIDE = 1e-10


def hull_order(points) -> list[int]:
    """The indices of the (x, y) ``points`` on their convex hull, counter-clockwise."""
    where = {}
    for i, (x, y) in enumerate(points):
        where.setdefault((float(x), float(y)), i)
    return [where[corner] for corner in convex_hull(points)]


def well_inside(ring, point) -> bool:
    """Is ``point`` left of every edge of the closed ``ring`` of points by ``WELL_INSIDE``?
    Then it lies in their convex hull (each edge turns counter-clockwise about it, so the
    ring winds around it) and :func:`inside` of that hull is True: a test without the hull."""
    bx, by = point
    ox, oy = ring[-1]
    for ax, ay in ring:
        if not (ax - ox) * (by - oy) - (ay - oy) * (bx - ox) > WELL_INSIDE:
            return False
        ox, oy = ax, ay
    return True


def sole_corners(position, matrix, points) -> list[tuple[float, float]]:
    """World (x, y) of a sole's corner ``points`` (in the foot's frame) for a foot whose
    origin is at ``position``; ``matrix`` is the foot's rotation, row-major, 9 numbers (as
    pybullet's getMatrixFromQuaternion gives it)."""
    r00, r01, r02, r10, r11, r12 = matrix[:6]
    x, y = position[0], position[1]
    # 0.0 + ...: the sums exactly as sum() makes them
    return [(x + (0.0 + r00 * a + r01 * b + r02 * c), y + (0.0 + r10 * a + r11 * b + r12 * c))
            for a, b, c in points]


# A real robot measures the ZMP with force-torque sensors at the ankles and low-passes it
# before anyone reads it; the simulated contact forces have single-tick spikes where a sole
# lands or rocks. The walk's metrics report the raw error and the error through this filter.
FILTER_CUTOFF = 10.0  # Hz: a second-order Butterworth low-pass, as ankle F/T pipelines use


def low_pass(values, rate: float, cutoff: float = FILTER_CUTOFF) -> list[float]:
    """``values`` sampled at ``rate`` Hz through a causal second-order Butterworth low-pass of
    ``cutoff`` Hz (bilinear transform), in plain floats (the same bits on every machine). An
    undefined sample (NaN) holds the last defined one; the filter starts at rest on the first
    defined sample; all NaN gives all NaN."""
    values = [float(v) for v in values]
    first = next((v for v in values if v == v), None)
    if first is None:
        return [math.nan] * len(values)
    if not 0 < cutoff < rate / 2:
        raise ValueError(f"the cut-off ({cutoff:g} Hz) must lie between 0 and half the rate "
                         f"({rate / 2:g} Hz)")
    k = math.tan(math.pi * cutoff / rate)
    norm = 1.0 / (1.0 + math.sqrt(2.0) * k + k * k)
    b0 = k * k * norm
    b1 = 2.0 * b0
    a1 = 2.0 * (k * k - 1.0) * norm
    a2 = (1.0 - math.sqrt(2.0) * k + k * k) * norm
    x1 = x2 = y1 = y2 = held = first
    out = []
    for v in values:
        held = v if v == v else held
        y = b0 * held + b1 * x1 + b0 * x2 - a1 * y1 - a2 * y2
        x2, x1, y2, y1 = x1, held, y1, y
        out.append(y)
    return out
