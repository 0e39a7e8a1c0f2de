"""The walking pattern: footsteps, the desired ZMP over them, the COM by Kajita's
preview control (2003), and swing-foot paths, all sampled at the physics rate.

Timeline: the robot stands for ``SETTLE`` seconds, then takes ``steps`` steps
(right foot first), each a double-support phase (ZMP moving to the new support
foot) and a single-support phase (ZMP on the support foot's sole centre); the
last step brings the feet side by side, then the ZMP returns to the middle and
the robot stands until the end of the scenario.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from lnhd_cli import numerics
from lnhd_cli.errors import ScenarioError
from lnhd_cli.robot.channels import STANDING_PHASE
from lnhd_cli.robot.geometry import MAX_REACH, BipedGeometry

if TYPE_CHECKING:  # the scenario module checks its gait with check_gait below
    from lnhd_cli.robot.scenario import Scenario

SETTLE = 0.6  # s standing before the first step
STANDING_BEND = 0.875  # hip to ankle, standing, as a share of the leg's length (knees bent)
SHORTEST_LEG = 0.15  # of the leg's length: a lifted foot leaves the hip at least this much more
SWING_RATE = 2.0  # joint speed (rad/s) per (swing foot speed / leg length) at the knee
GRAVITY = 9.81
PREVIEW_TIME = 1.6  # s of the future ZMP the preview controller looks at


@dataclass
class GaitPlan:
    """The walk sampled at the physics rate: desired ZMP, planned COM, ankle paths, phases."""

    dt: float
    time: np.ndarray  # (K,)
    zmp_ref: np.ndarray  # (K, 2)
    com: np.ndarray  # (K, 2) planned COM (trunk) position
    feet: dict[str, np.ndarray]  # side -> (K, 3) ankle position
    support: np.ndarray  # (K,) 0 both feet, 1 left only, 2 right only
    phase: np.ndarray  # (K,) fraction of the current step in [0, 1); STANDING_PHASE between walks
    foot: np.ndarray  # (K,) the current step's support foot: 1 left, -1 right, 0 standing
    touchdowns: np.ndarray  # times at which a swing foot lands
    slope: float  # rad

    def ground_z(self, x):
        """Height of the (possibly sloped) ground at ``x``."""
        return np.asarray(x) * math.tan(self.slope)

    def as_lists(self) -> tuple[list, ...]:
        """The COM path, the left and right ankle paths, the desired ZMP, support, phase and
        foot as (nested) lists of Python numbers (the walker's per-step and per-tick reads,
        the same values), made once per plan: a remembered plan serves many walks."""
        if self.__dict__.get("_lists") is None:
            self.__dict__["_lists"] = tuple(a.tolist() for a in (
                self.com, self.feet["left"], self.feet["right"], self.zmp_ref, self.support,
                self.phase, self.foot))
        return self.__dict__["_lists"]


@functools.lru_cache(maxsize=8)
def preview_gains(dt: float, zc: float, steps: int, q: float = 1.0, r: float = 1e-6):
    """Gains of the ZMP preview controller (Katayama's augmented form, as in Kajita 2003):
    (A, B, C, ke, kx, preview), computed by :mod:`lnhd_cli.numerics` (the same bits on every
    machine); remembered: every walk of a scenario needs the same (treat them as read-only)."""
    A = np.array([[1, dt, dt * dt / 2], [0, 1, dt], [0, 0, 1]])
    B = np.array([[dt ** 3 / 6], [dt * dt / 2], [dt]])
    C = np.array([[1, 0, -zc / GRAVITY]])
    At = np.block([[np.eye(1), numerics.matmul(C, A)], [np.zeros((3, 1)), A]])
    Bt = np.vstack([numerics.matmul(C, B), B])
    Qt = np.zeros((4, 4))
    Qt[0, 0] = q
    P = numerics.solve_discrete_are(At, Bt, Qt, [[r]])
    Bt_P = numerics.matmul(Bt.T, P)
    gain = 1.0 / (r + float(numerics.matmul(Bt_P, Bt)[0, 0]))
    K = gain * numerics.matmul(Bt_P, At)
    Ac = At - numerics.matmul(Bt, K)
    X = -numerics.matmul(numerics.matmul(Ac.T, P), np.array([[1.0], [0], [0], [0]]))
    preview = np.empty(steps)
    for j in range(steps):
        preview[j] = gain * float(numerics.matmul(Bt.T, X)[0, 0])
        X = numerics.matmul(Ac.T, X)
    return A, B, C, K[0, 0], K[0, 1:], preview


def com_from_zmp(zmp_ref: np.ndarray, dt: float, zc: float) -> np.ndarray:
    """COM path whose cart-table ZMP follows ``zmp_ref`` (columns x and y)."""
    steps = int(round(PREVIEW_TIME / dt))
    A, B, C, ke, kx, preview = preview_gains(dt, zc, steps)
    padded = np.vstack([zmp_ref, np.repeat(zmp_ref[-1:], steps, axis=0)])
    out = np.empty_like(zmp_ref)
    # the cart-table model in plain floats: (x, dx, ddx) -> A (x, dx, ddx) + B u, ZMP = C x
    (a01, a02), a12 = (float(A[0, 1]), float(A[0, 2])), float(A[1, 2])
    b0, b1, b2 = (float(v) for v in B[:, 0])
    c2 = float(C[0, 2])
    k0, k1, k2 = (float(v) for v in kx)
    ke = float(ke)
    for axis in range(zmp_ref.shape[1]):
        ref = padded[:, axis]
        # sum_j preview[j] * ref[k + 1 + j] for every k at once, j in order
        future = np.zeros(len(zmp_ref))
        for j, gain in enumerate(preview.tolist()):
            future += gain * ref[1 + j:1 + j + len(zmp_ref)]
        x, dx, ddx = float(zmp_ref[0, axis]), 0.0, 0.0
        error_sum = 0.0
        for k, (r_k, f_k) in enumerate(zip(ref[:len(zmp_ref)].tolist(), future.tolist())):
            error_sum += (x + c2 * ddx) - r_k
            u = -ke * error_sum - (k0 * x + k1 * dx + k2 * ddx) - f_k
            x, dx, ddx = (x + a01 * dx + a02 * ddx + b0 * u, dx + a12 * ddx + b1 * u, ddx + b2 * u)
            out[k, axis] = x
    return out


def check_gait(scenario: Scenario, robot) -> None:
    """A :class:`ScenarioError` naming the gait field that the robot's legs cannot do: a step
    out of reach, a lift the knee cannot fold for, a step faster than the joints turn."""
    gait, g = scenario.gait, robot.geometry
    leg = g.thigh + g.shin
    standing = STANDING_BEND * leg
    # the leading ankle a full step ahead of the hip at the standing height, within reach
    longest = leg * math.sqrt(max(0.0, MAX_REACH ** 2 - STANDING_BEND ** 2))
    if abs(gait.step_length) > longest:
        raise ScenarioError(f"gait.step_length: {gait.step_length:g} m is out of reach of legs "
                            f"of {leg:.3f} m (at most {longest:.3f} m)", path=("gait", "step_length"))
    knee = _knee_fold(robot)
    shortest = math.sqrt(max(0.0, g.thigh ** 2 + g.shin ** 2 + 2 * g.thigh * g.shin * math.cos(knee)))
    highest = standing - shortest - SHORTEST_LEG * leg
    if gait.step_height > max(highest, 0.0):
        raise ScenarioError(f"gait.step_height: {gait.step_height:g} m is more than the knees fold "
                            f"for on legs of {leg:.3f} m (at most {max(highest, 0.0):.3f} m)",
                            path=("gait", "step_height"))
    swing = gait.step_time - gait.double_support
    speed = math.hypot(math.pi / 2 * 2 * abs(gait.step_length) / swing,
                       math.pi * gait.step_height / swing)
    fastest = robot.slowest_leg_joint()
    if fastest is not None and SWING_RATE * speed / leg > fastest:
        quickest = gait.double_support + SWING_RATE * math.hypot(
            math.pi * abs(gait.step_length), math.pi * gait.step_height) / (leg * fastest)
        raise ScenarioError(f"gait.step_time: {gait.step_time:g} s swings the foot faster than the "
                            f"leg joints turn ({fastest:g} rad/s): at least {quickest:.2f} s",
                            path=("gait", "step_time"))


def _knee_fold(robot) -> float:
    """How far the knee bends at most (rad; 2.5 where the URDF sets no limit)."""
    fold = 2.5
    for leg in robot.legs.values():
        joint = robot.tree.joints[leg.joints[leg.roles.index("knee")]]
        if joint.lower is not None:
            fold = min(fold, max(abs(joint.lower), abs(joint.upper)))
    return fold


def _smooth(s):
    return 0.5 - 0.5 * numerics.cos(np.pi * np.clip(s, 0.0, 1.0))


_PLANS: dict[tuple, tuple[BipedGeometry, GaitPlan]] = {}
MAX_PLANS = 8


def plan_gait(scenario: Scenario, geometry: BipedGeometry, com_height: float) -> GaitPlan:
    """The gait of ``scenario`` for a robot whose COM stands ``com_height`` m above the ground;
    remembered (read-only arrays): training and sweeps walk one scenario many times."""
    key = (scenario.gait.model_dump_json(), scenario.duration, scenario.physics.timestep,
           scenario.physics.slope_deg, float(com_height), id(geometry))
    known = _PLANS.get(key)
    if known is not None and known[0] is geometry:
        return known[1]
    plan = _plan_gait(scenario, geometry, com_height)
    for array in (plan.time, plan.zmp_ref, plan.com, *plan.feet.values(), plan.support,
                  plan.phase, plan.foot, plan.touchdowns):
        array.flags.writeable = False
    if len(_PLANS) >= MAX_PLANS:
        _PLANS.clear()
    _PLANS[key] = (geometry, plan)
    return plan


def _plan_gait(scenario: Scenario, geometry: BipedGeometry, com_height: float) -> GaitPlan:
    gait, dt = scenario.gait, scenario.physics.timestep
    slope = math.radians(scenario.physics.slope_deg)
    k_total = int(round(scenario.duration / dt)) + 1
    t = np.arange(k_total) * dt
    half = {s: geometry.stance_y(s) for s in ("left", "right")}
    sole_dx = geometry.foot_centre_x
    foot_x = {"left": 0.0, "right": 0.0}  # footholds (ankle x) per side
    events = []  # (start of DS, start of SS, end of SS, swing side, x from, x to)
    start = SETTLE
    for k in range(gait.steps):
        swing = "right" if k % 2 == 0 else "left"
        support = "left" if swing == "right" else "right"
        target = foot_x[support] + (gait.step_length if k < gait.steps - 1 else 0.0)
        events.append((start, start + gait.double_support, start + gait.step_time, swing,
                       foot_x[swing], target))
        foot_x[swing] = target
        start += gait.step_time
    # desired ZMP: piecewise linear through the support centres
    knots_t, knots = [0.0, SETTLE], [(sole_dx, 0.0), (sole_dx, 0.0)]
    position = {"left": 0.0, "right": 0.0}
    for ds, ss, end, swing, x_from, x_to in events:
        support = "left" if swing == "right" else "right"
        centre = (position[support] + sole_dx, half[support] + geometry.sole_y(support))
        knots_t += [ss, end]  # the ZMP moves over during double support, then stays
        knots += [centre, centre]
        position[swing] = x_to
    final_t = start + gait.double_support
    middle = (0.5 * (position["left"] + position["right"]) + sole_dx, 0.0)
    knots_t += [final_t, max(final_t, t[-1]) + 1.0]
    knots += [middle, middle]
    knots = np.array(knots)
    zmp_ref = np.column_stack([np.interp(t, knots_t, knots[:, 0]), np.interp(t, knots_t, knots[:, 1])])
    com = com_from_zmp(zmp_ref, dt, com_height)
    # feet: ankle paths, swing by a smooth step forward and a sine lift
    feet = {s: np.zeros((k_total, 3)) for s in ("left", "right")}
    for side in feet:
        feet[side][:, 1] = half[side]
    support = np.zeros(k_total, dtype=np.int8)
    phase = np.full(k_total, STANDING_PHASE)
    foot = np.zeros(k_total, dtype=np.int8)
    for ds, ss, end, swing, x_from, x_to in events:
        in_step = (t >= ds) & (t < end)
        phase[in_step] = (t[in_step] - ds) / (end - ds)
        foot[in_step] = 1 if swing == "right" else -1
        in_swing = (t >= ss) & (t < end)
        after = t >= end
        s = (t[in_swing] - ss) / (end - ss)
        feet[swing][in_swing, 0] = x_from + (x_to - x_from) * _smooth(s)
        feet[swing][in_swing, 2] = gait.step_height * numerics.sin(np.pi * s)
        feet[swing][after, 0] = x_to
        support[in_swing] = 1 if swing == "right" else 2
    for side in feet:
        feet[side][:, 2] += geometry.sole + feet[side][:, 0] * math.tan(slope)
    return GaitPlan(dt=dt, time=t, zmp_ref=zmp_ref, com=com, feet=feet, support=support,
                    phase=phase, foot=foot, touchdowns=np.array([e[2] for e in events]),
                    slope=slope)
