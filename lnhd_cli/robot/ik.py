"""Leg inverse kinematics for any six-joint leg: Kajita's closed form where it applies
(:func:`lnhd_cli.robot.model.kajita_leg`), else Newton's method on the URDF's own chain.

A solver is called as ``solve(trunk_pos, trunk_rot, ankle_pos, foot_rot)`` (world frame,
rotations as nested 3x3 sequences, ``foot_rot`` the foot's rotation relative to its rest
pose) and returns the six joint angles in the leg's chain order, trunk first. The
numerical solver starts from its last answer (the gait's targets move little between
physics steps, so two or three Newton steps converge to 1e-9), in plain floats: it runs
twice per physics step, where numpy's per-call cost would dominate.
"""

from __future__ import annotations

import math

import numpy as np

from lnhd_cli.robot.model import MAX_REACH, kajita_leg

TOLERANCE = 1e-9  # m and rad: the Newton steps stop below this error
MAX_ITERATIONS = 30
MAX_STEP = 0.4  # rad: no joint moves further in one Newton step (a far start stays stable)
START_KNEE = 0.6  # rad of knee bend the solver starts from, in the direction a knee bends


def solvers(robot) -> dict:
    """side -> the IK solver of that leg of a :class:`lnhd_cli.robot.legs.Robot`."""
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
            rel_r = parent[0].T @ rotation @ r0
            rel_p = parent[0].T @ (position + rotation @ p0 - parent[1])
            identity = np.allclose(rel_r, np.eye(3), atol=1e-15)
            axis = tuple(float(v) for v in joint.axis)
            k = next((i for i in range(3) if abs(axis[i]) == 1.0), None)
            self.links.append((None if identity else rel_r.tolist(), rel_p.tolist(), axis, k))
            joint_frame_r = rotation @ r0
            parent = (joint_frame_r, position + rotation @ p0)  # the child frame at q = 0
        foot_r, foot_p = frames[leg.foot]
        last_r, last_p = parent
        self.end = ((last_r.T @ foot_r).tolist(), (last_r.T @ (foot_p - last_p)).tolist())
        self.rest = foot_r.tolist()  # the foot's rotation in the trunk frame at the zero pose
        self.limits = [(j.lower if j.lower is not None else -math.inf,
                        j.upper if j.upper is not None else math.inf) for j in joints]
        self.hip = [float(v) for v in robot.geometry.hip_offset[side]]
        self.reach = MAX_REACH * (robot.geometry.thigh + robot.geometry.shin)
        self.start = self._start(leg)
        self.q = list(self.start)

    def _start(self, leg) -> list[float]:
        """Zero but the knee, bent by START_KNEE the way that moves the foot back (a knee's
        way), within the joint's limits."""
        knee = leg.roles.index("knee")
        q = [0.0] * 6
        _, _, frames = self._fk(q, [0.0, 0.0, 0.0], [[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]])
        foot = self._fk(q, [0.0, 0.0, 0.0], [[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]])[0]
        p, z = frames[knee]
        moves_x = z[1] * (foot[2] - p[2]) - z[2] * (foot[1] - p[1])  # (z x r)_x: d foot_x / d q
        bend = -START_KNEE if moves_x > 0 else START_KNEE
        lo, hi = self.limits[knee]
        if not lo <= bend <= hi:
            bend = -bend if lo <= -bend <= hi else min(max(bend, lo), hi)
        q[knee] = bend
        return q

    def reset(self) -> None:
        """Forget the last answer (a new walk starts from the same guess)."""
        self.q = list(self.start)

    def _fk(self, q, trunk_pos, trunk_rot):
        """(foot position, foot rotation, per joint (position, world axis))."""
        r = [list(row) for row in trunk_rot]
        p = [float(v) for v in trunk_pos]
        frames = []
        for (r0, p0, axis, k), angle in zip(self.links, q):
            p = [p[i] + r[i][0] * p0[0] + r[i][1] * p0[1] + r[i][2] * p0[2] for i in range(3)]
            if r0 is not None:
                r = _matmul(r, r0)
            z = [r[i][0] * axis[0] + r[i][1] * axis[1] + r[i][2] * axis[2] for i in range(3)]
            frames.append((p, z))
            c, s = math.cos(angle), math.sin(angle)
            if k is not None:  # about a frame axis: two columns turn
                s *= axis[k]
                a, b = (k + 1) % 3, (k + 2) % 3
                for row in r:
                    ra, rb = row[a], row[b]
                    row[a], row[b] = ra * c + rb * s, rb * c - ra * s
            else:
                x, y, w = axis
                t = 1.0 - c
                turn = [[c + x * x * t, x * y * t - w * s, x * w * t + y * s],
                        [y * x * t + w * s, c + y * y * t, y * w * t - x * s],
                        [w * x * t - y * s, w * y * t + x * s, c + w * w * t]]
                r = _matmul(r, turn)
        end_r, end_p = self.end
        p = [p[i] + r[i][0] * end_p[0] + r[i][1] * end_p[1] + r[i][2] * end_p[2] for i in range(3)]
        return p, _matmul(r, end_r), frames

    def __call__(self, trunk_pos, trunk_rot, ankle_pos, foot_rot) -> list[float]:
        target_r = _matmul(foot_rot, self.rest)
        target = self._within_reach(trunk_pos, trunk_rot, ankle_pos)
        q = self.q
        for _ in range(MAX_ITERATIONS):
            p, r, frames = self._fk(q, trunk_pos, trunk_rot)
            error = [target[0] - p[0], target[1] - p[1], target[2] - p[2]]
            # rotation error: half the skew part of target_r r^T (sin of the angle, times the axis)
            m = [[sum(target_r[i][k] * r[j][k] for k in range(3)) for j in range(3)]
                 for i in range(3)]
            error += [0.5 * (m[2][1] - m[1][2]), 0.5 * (m[0][2] - m[2][0]),
                      0.5 * (m[1][0] - m[0][1])]
            if max(abs(e) for e in error) < TOLERANCE:
                break
            q = self._newton_step(q, p, frames, error)
        self.q = q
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

    def _newton_step(self, q, p, frames, error) -> list[float]:
        jacobian = np.empty((6, 6))
        for j, (pj, z) in enumerate(frames):
            r = (p[0] - pj[0], p[1] - pj[1], p[2] - pj[2])
            jacobian[:, j] = (z[1] * r[2] - z[2] * r[1], z[2] * r[0] - z[0] * r[2],
                              z[0] * r[1] - z[1] * r[0], z[0], z[1], z[2])
        try:
            step = np.linalg.solve(jacobian, error)
        except np.linalg.LinAlgError:  # singular: the least-squares step
            step = np.linalg.lstsq(jacobian, np.asarray(error), rcond=None)[0]
        largest = float(np.abs(step).max())
        if largest > MAX_STEP:
            step = step * (MAX_STEP / largest)
        return [min(max(v + float(s), lo), hi)
                for v, s, (lo, hi) in zip(q, step.tolist(), self.limits)]
