"""Leg inverse kinematics for any six-joint leg: Kajita's closed form where it applies
(:func:`kajita_leg`), else Newton's method on the URDF's own chain.

Where a leg is hip yaw (z), hip roll (x), hip pitch (y), knee (y), ankle pitch (y), ankle
roll (x), with intersecting hip axes and intersecting ankle axes (the shipped biped), the
six angles follow in closed form from the trunk and foot poses (Kajita et al., Introduction
to Humanoid Robotics, section 2.5); a :class:`lnhd_cli.robot.biped.Robot`'s ``closed_form``
says for each leg whether it applies, and why not.

A solver is called as ``solve(trunk_pos, trunk_rot, ankle_pos, foot_rot)`` (world frame,
rotations as nested 3x3 sequences, ``foot_rot`` the foot's rotation relative to its rest
pose) and returns the six joint angles in the leg's chain order, trunk first. The
numerical solver starts from the parabola through its last three answers (the gait's
targets move smoothly between physics steps) and takes chord steps, Newton steps with
the last Jacobian while it still cuts the error twentyfold, to 1e-8 m and rad; about
2.5 forward kinematics a call. Plain floats: it runs twice per physics step, where
numpy's per-call cost would dominate.
"""

from __future__ import annotations

import math

import numpy as np

from lnhd_cli import numerics
from lnhd_cli.robot.geometry import MAX_REACH, BipedGeometry

TOLERANCE = 1e-8  # m and rad: the Newton steps stop below this error
MAX_ITERATIONS = 30
MAX_STEP = 0.4  # rad: no joint moves further in one Newton step (a far start stays stable)
CHORD_GAIN = 0.05  # a step with the last Jacobian must cut the error this much, else a new one
START_KNEE = 0.6  # rad of knee bend the solver starts from, in the direction a knee bends


def solvers(robot) -> dict:
    """side -> the IK solver of that leg of a :class:`lnhd_cli.robot.biped.Robot`."""
    out = {}
    for side, leg in robot.legs.items():
        if robot.closed_form[side] is None:
            signs = [1.0 if max(j.axis) > 0 else -1.0 for j in
                     (robot.tree.joints[n] for n in leg.joints)]
            solve = kajita_leg(robot.geometry, side)
            out[side] = solve if min(signs) > 0 else _signed(solve, signs)
        else:
            out[side] = NumericalLeg(robot, side)
    return out


def _signed(solve, signs):
    """A closed-form solver for a leg whose axes point the other way along some of x, y, z:
    turning about -a by q is turning about a by -q."""
    def signed(*args):
        return [s * q for s, q in zip(signs, solve(*args))]
    return signed


def _dot(a, b) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _matmul(a, b):
    return [[a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j] for j in range(3)]
            for i in range(3)]


class NumericalLeg:
    """Newton's method on the leg's forward kinematics (see the module doc)."""

    def __init__(self, robot, side: str):
        tree, leg = robot.tree, robot.legs[side]
        pose = dict(robot.held)
        frames = tree.frames(pose)
        joints = [tree.joints[n] for n in leg.joints]
        self.links = []  # per joint: (origin rotation or None, origin offset, axis, axis index)
        parent = (np.eye(3), np.zeros(3))
        for joint in joints:
            rotation, position = frames[joint.parent]
            r0, p0 = joint.origin()
            # parent link of this joint relative to the last joint's child: fixed links only
            rel_r = numerics.matmul(numerics.matmul(parent[0].T, rotation), r0)
            rel_p = numerics.matmul(parent[0].T, position + numerics.matmul(rotation, p0) - parent[1])
            identity = np.allclose(rel_r, np.eye(3), atol=1e-15)
            axis = tuple(float(v) for v in joint.axis)
            k = next((i for i in range(3) if abs(axis[i]) == 1.0), None)
            self.links.append((None if identity else rel_r.tolist(), rel_p.tolist(), axis, k))
            joint_frame_r = numerics.matmul(rotation, r0)
            parent = (joint_frame_r, position + numerics.matmul(rotation, p0))  # the child frame at q = 0
        foot_r, foot_p = frames[leg.foot]
        last_r, last_p = parent
        end_r = numerics.matmul(last_r.T, foot_r)  # the foot link in the last joint's child (identity: None)
        self.end = (None if np.allclose(end_r, np.eye(3), atol=1e-15) else end_r.tolist(),
                    numerics.matmul(last_r.T, foot_p - last_p).tolist())
        self.rest = foot_r.tolist()  # the foot's rotation in the trunk frame at the zero pose
        self.limits = [(j.lower if j.lower is not None else -math.inf,
                        j.upper if j.upper is not None else math.inf) for j in joints]
        self.hip = [float(v) for v in robot.geometry.hip_offset[side]]
        self.reach = MAX_REACH * (robot.geometry.thigh + robot.geometry.shin)
        self.start = self._start(leg)
        self.reset()

    def _start(self, leg) -> list[float]:
        """Zero but the knee, bent by START_KNEE the way that moves the foot back (a knee's
        way), within the joint's limits."""
        knee = leg.roles.index("knee")
        q = [0.0] * 6
        foot, _, frames = self._fk(q, [0.0, 0.0, 0.0], [[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]])
        _, py, pz, _, z1, z2 = frames[knee]
        moves_x = z1 * (foot[2] - pz) - z2 * (foot[1] - py)  # (z x r)_x: d foot_x / d q
        bend = -START_KNEE if moves_x > 0 else START_KNEE
        lo, hi = self.limits[knee]
        if not lo <= bend <= hi:
            bend = -bend if lo <= -bend <= hi else min(max(bend, lo), hi)
        q[knee] = bend
        return q

    def reset(self) -> None:
        """Forget the last answers (a new walk starts from the same guess)."""
        self.q, self.history, self.solved = list(self.start), [], False  # answers before q
        self.inverse = None  # the last Jacobian's inverse, kept while it converges
        self._target = None  # (foot rotation given, the foot link's target rotation)

    def _fk(self, q, trunk_pos, trunk_rot):
        """(foot position, foot rotation, per joint (position, world axis)), in scalars: six
        joints of 3x3 products are what the solver spends its time on."""
        (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = trunk_rot
        px, py, pz = float(trunk_pos[0]), float(trunk_pos[1]), float(trunk_pos[2])
        frames = []
        cos, sin = math.cos, math.sin
        for (r0, p0, axis, k), angle in zip(self.links, q):
            a, b, c = p0
            px, py, pz = (px + r00 * a + r01 * b + r02 * c, py + r10 * a + r11 * b + r12 * c,
                          pz + r20 * a + r21 * b + r22 * c)
            if r0 is not None:
                (s00, s01, s02), (s10, s11, s12), (s20, s21, s22) = r0
                r00, r01, r02 = (r00 * s00 + r01 * s10 + r02 * s20, r00 * s01 + r01 * s11 + r02 * s21,
                                 r00 * s02 + r01 * s12 + r02 * s22)
                r10, r11, r12 = (r10 * s00 + r11 * s10 + r12 * s20, r10 * s01 + r11 * s11 + r12 * s21,
                                 r10 * s02 + r11 * s12 + r12 * s22)
                r20, r21, r22 = (r20 * s00 + r21 * s10 + r22 * s20, r20 * s01 + r21 * s11 + r22 * s21,
                                 r20 * s02 + r21 * s12 + r22 * s22)
            ct, st = cos(angle), sin(angle)
            if k == 0:  # about the frame's x (either way): columns y and z turn
                sign = axis[0]
                frames.append((px, py, pz, r00 * sign, r10 * sign, r20 * sign))
                st *= sign
                r01, r02 = r01 * ct + r02 * st, r02 * ct - r01 * st
                r11, r12 = r11 * ct + r12 * st, r12 * ct - r11 * st
                r21, r22 = r21 * ct + r22 * st, r22 * ct - r21 * st
            elif k == 1:  # about y: columns z and x
                sign = axis[1]
                frames.append((px, py, pz, r01 * sign, r11 * sign, r21 * sign))
                st *= sign
                r02, r00 = r02 * ct + r00 * st, r00 * ct - r02 * st
                r12, r10 = r12 * ct + r10 * st, r10 * ct - r12 * st
                r22, r20 = r22 * ct + r20 * st, r20 * ct - r22 * st
            elif k == 2:  # about z: columns x and y
                sign = axis[2]
                frames.append((px, py, pz, r02 * sign, r12 * sign, r22 * sign))
                st *= sign
                r00, r01 = r00 * ct + r01 * st, r01 * ct - r00 * st
                r10, r11 = r10 * ct + r11 * st, r11 * ct - r10 * st
                r20, r21 = r20 * ct + r21 * st, r21 * ct - r20 * st
            else:  # any other axis (Rodrigues)
                x, y, w = axis
                frames.append((px, py, pz, r00 * x + r01 * y + r02 * w,
                               r10 * x + r11 * y + r12 * w, r20 * x + r21 * y + r22 * w))
                t = 1.0 - ct
                (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = _matmul(
                    ((r00, r01, r02), (r10, r11, r12), (r20, r21, r22)),
                    ((ct + x * x * t, x * y * t - w * st, x * w * t + y * st),
                     (y * x * t + w * st, ct + y * y * t, y * w * t - x * st),
                     (w * x * t - y * st, w * y * t + x * st, ct + w * w * t)))
        end_r, (a, b, c) = self.end
        foot = (px + r00 * a + r01 * b + r02 * c, py + r10 * a + r11 * b + r12 * c,
                pz + r20 * a + r21 * b + r22 * c)
        rotation = ((r00, r01, r02), (r10, r11, r12), (r20, r21, r22))
        return foot, rotation if end_r is None else _matmul(rotation, end_r), frames

    def __call__(self, trunk_pos, trunk_rot, ankle_pos, foot_rot) -> list[float]:
        if self._target is None or self._target[0] is not foot_rot:  # the walker's is constant
            self._target = (foot_rot, _matmul(foot_rot, self.rest))
        target_r = self._target[1]
        target = self._within_reach(trunk_pos, trunk_rot, ankle_pos)
        q = self.q
        if len(self.history) == 2:  # the targets move smoothly: the parabola through the last 3
            q = [min(max(3 * (a - b) + c, lo), hi)
                 for a, b, c, (lo, hi) in zip(q, *self.history, self.limits)]
        last = math.inf
        for _ in range(MAX_ITERATIONS):
            p, (r0, r1, r2), frames = self._fk(q, trunk_pos, trunk_rot)
            # rotation error: half the skew part of m = target_r r^T (sin of the angle, times
            # the axis); m[i][j] = target row i . r row j
            t0, t1, t2 = target_r
            error = [target[0] - p[0], target[1] - p[1], target[2] - p[2],
                     0.5 * (_dot(t2, r1) - _dot(t1, r2)), 0.5 * (_dot(t0, r2) - _dot(t2, r0)),
                     0.5 * (_dot(t1, r0) - _dot(t0, r1))]
            size = max(abs(error[0]), abs(error[1]), abs(error[2]), abs(error[3]),
                       abs(error[4]), abs(error[5]))
            if size < TOLERANCE:
                break
            if self.inverse is None or size > CHORD_GAIN * last:  # the old Jacobian no longer does
                self.inverse = self._inverse_jacobian(p, frames)
            last = size
            q = self._step(q, error)
        if self.solved:
            self.history = [self.q, *self.history][:2]
        self.q, self.solved = q, True
        return list(q)

    def _within_reach(self, trunk_pos, trunk_rot, ankle_pos) -> list[float]:
        ho, tr = self.hip, trunk_rot
        hip = [float(trunk_pos[i]) + tr[i][0] * ho[0] + tr[i][1] * ho[1] + tr[i][2] * ho[2]
               for i in range(3)]
        d = [float(ankle_pos[i]) - hip[i] for i in range(3)]
        length = math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
        if length <= self.reach:
            return [float(v) for v in ankle_pos]
        return [hip[i] + d[i] * (self.reach / length) for i in range(3)]

    @staticmethod
    def _inverse_jacobian(p, frames) -> list[list[float]]:
        """The inverse of the geometric Jacobian at the joints' ``frames`` (least squares where
        it is singular), as nested lists."""
        fx, fy, fz = p
        jacobian = np.array([(z1 * (fz - jz) - z2 * (fy - jy), z2 * (fx - jx) - z0 * (fz - jz),
                              z0 * (fy - jy) - z1 * (fx - jx), z0, z1, z2)
                             for jx, jy, jz, z0, z1, z2 in frames]).T
        try:
            return numerics.inverse(jacobian).tolist()
        except numerics.SingularMatrix:
            return numerics.least_squares_inverse(jacobian).tolist()

    def _step(self, q, error) -> list[float]:
        """q + J^-1 error (the last inverse: Newton's chord method), at most MAX_STEP per joint,
        within the limits."""
        e0, e1, e2, e3, e4, e5 = error
        step = [a * e0 + b * e1 + c * e2 + d * e3 + f * e4 + g * e5
                for a, b, c, d, f, g in self.inverse]
        largest = max(abs(v) for v in step)
        scale = MAX_STEP / largest if largest > MAX_STEP else 1.0
        return [min(max(v + s * scale, lo), hi) for v, s, (lo, hi) in zip(q, step, self.limits)]


# ----------------------------------------------------------------------------- closed form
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
