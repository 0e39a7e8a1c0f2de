"""The walking simulation: one PyBullet world, stepped one balance-control tick at a time.

Physics runs at the scenario's timestep (1/240 s by default); the gait's IK
targets are sent every physics step (position control); the balance controller
runs every ``1 / control_rate`` s (60 Hz by default: 4 physics steps per tick).
Its two outputs, a sagittal and a frontal hip shift in metres, are clipped to
``±MAX_SHIFT``, followed through a first-order lag of ``SHIFT_LAG`` s and
rate-limited to ``RATE_LIMIT`` m/s before they move the trunk target of the
IK, in both legs' chains at once (never a roll offset). The lag matters: with
it a static rule map shift = f(X, DX) acts as a leaky integral of the ZMP error,
which the non-minimum-phase plant tolerates; a direct shift does not.

An observation at each tick holds the ZMP error X = x_zmp - x_zmp_desired
(and Y), measured as the mean contact centre of pressure over the tick, and
DX = X(t) - X(t - T), T the tick. Where the ZMP is undefined (too little
contact force) the error of the last tick is held and the trajectory says NaN.
"""

from __future__ import annotations

import atexit
import math
import os
import shutil
import tempfile
import time as wallclock
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from lnhd_cli.errors import RobotError, ScenarioError, SimulationError
from lnhd_cli.robot import zmp as zmp_tools
from lnhd_cli.robot.bullet import (c_output_captured, c_output_summary, pybullet,
                                   report_c_output)
from lnhd_cli.robot.gait import SETTLE, GaitPlan, plan_gait
from lnhd_cli.robot.ik import solvers
from lnhd_cli.robot.geometry import SIDES, rot_y
from lnhd_cli.robot.scenario import Scenario
from lnhd_cli.robot.simulated_urdf import simulated_text

MAX_SHIFT = 0.02  # m, hard bound of a balance hip shift
RATE_LIMIT = 0.15  # m/s, fastest change of a hip shift
SHIFT_LAG = 0.2  # s, time constant with which the hip shift follows its command
FALL_TILT = 0.6  # rad of trunk roll or pitch
FALL_HEIGHT = 0.5  # of the standing trunk height: the trunk centre below this has fallen
# Every walk starts from a perturbed pose (Walker(perturbation=K), K = 0 by default): rolled
# and pitched by angles drawn with this standard deviation (rad), the soles some 1e-10 m out
# of level, far below any sensor's noise. The exact pose (perturbation=None) is left-right
# symmetric to the last bit, a case no robot is ever in, and its walk can lie millimetres from
# every perturbed one (docs/results/sensitivity.md); a perturbed walk is a typical one.
PERTURBATION_ANGLE = 1e-9
_UPRIGHT = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
FOOT_FRICTION = 1.0

MAX_IDLE_CLIENTS = 2  # pybullet connections kept for the next walkers of this process
_IDLE_CLIENTS: list[int] = []
PAYLOAD = "payload"  # the payload link's name (lnhd_payload if the robot has a payload link)

TRAJECTORY_COLUMNS = [
    "time", "zmp_ref_x", "zmp_ref_y", "zmp_x", "zmp_y", "zmp_error_x", "zmp_error_y",
    "com_x", "com_y", "com_z", "trunk_roll", "trunk_pitch", "left_fz", "right_fz",
    "swing_x", "swing_y", "support", "in_support",
]


@dataclass
class Observation:
    """What the balance controller sees after a tick (see ``lnhd_cli.robot.channels``)."""

    time: float
    zmp_error: np.ndarray  # (X, Y), held where undefined
    zmp_error_change: np.ndarray  # (DX, DY)
    zmp_defined: bool
    support: int  # feet on the ground by the plan: 0 both, 1 left only, 2 right only
    phase: float  # fraction of the current step, STANDING_PHASE while standing
    foot: int  # the current step's support foot: 1 left, -1 right, 0 standing
    in_support: bool  # the measured ZMP lies inside the support polygon
    fell: bool
    done: bool


@dataclass
class RunRecord:
    """A walk's trajectory rows and how it ended."""

    rows: list = field(default_factory=list)
    fell: bool = False
    fall_time: float | None = None
    fall_reason: str | None = None
    wall_time: float = 0.0


def shift_bounds(model) -> tuple[float, float]:
    """The hip shifts' bounds (m, sagittal and frontal) on a :class:`legs.Robot`: ``MAX_SHIFT``
    in proportion to its sole's length and width (the shipped biped's: ``MAX_SHIFT``)."""
    scale = model.scale
    return MAX_SHIFT * scale[0], MAX_SHIFT * scale[1]


def _with_payload(model, mass: float, offset) -> str:
    """URDF text of the robot as PyBullet loads it (:mod:`simulated_urdf`: meshes named by
    absolute paths, as the copy lives elsewhere; no mass where the URDF gives none) with the
    payload as a link fixed to the trunk."""
    text = simulated_text(model.tree)
    if mass <= 0:
        return text
    r = 0.02
    inertia = 0.4 * mass * r * r
    name = PAYLOAD if PAYLOAD not in model.tree.links else f"lnhd_{PAYLOAD}"
    link = (f'  <link name="{name}"><inertial><origin xyz="0 0 0"/><mass value="{mass}"/>'
            f'<inertia ixx="{inertia}" ixy="0" ixz="0" iyy="{inertia}" iyz="0" izz="{inertia}"/>'
            f'</inertial></link>\n  <joint name="{name}_mount" type="fixed"><parent '
            f'link="{model.trunk}"/><child link="{name}"/><origin xyz="{offset[0]} {offset[1]} '
            f'{offset[2]}"/></joint>\n')
    return text.replace("</robot>", link + "</robot>")


_LOADABLE: dict[str, str] = {}  # URDF text -> a file of this process holding it
_LOADABLE_HOME: list = []  # [the process that made the folder, the folder]
MAX_LOADABLE = 16


def _loadable(text: str) -> str:
    """A file holding the URDF ``text`` for loadURDF: written once per process and text (a
    walk writing and removing its own costs more than its world's set-up), removed at exit
    (a forked worker makes its own folder and leaves its parent's alone)."""
    if not _LOADABLE_HOME or _LOADABLE_HOME[0] != os.getpid() or len(_LOADABLE) >= MAX_LOADABLE:
        if _LOADABLE_HOME and _LOADABLE_HOME[0] == os.getpid():
            shutil.rmtree(_LOADABLE_HOME[1], ignore_errors=True)
        _LOADABLE.clear()
        _LOADABLE_HOME[:] = [os.getpid(), tempfile.mkdtemp(prefix="lnhd-robots-")]
        atexit.register(_remove_loadable, *_LOADABLE_HOME)
    if text not in _LOADABLE:
        path = os.path.join(_LOADABLE_HOME[1], f"robot{len(_LOADABLE)}.urdf")
        Path(path).write_text(text, encoding="utf-8")
        _LOADABLE[text] = path
    return _LOADABLE[text]


def _remove_loadable(pid: int, folder: str) -> None:
    if os.getpid() == pid:
        shutil.rmtree(folder, ignore_errors=True)


class Walker:
    """The biped walking a scenario; :meth:`reset`, then :meth:`step` once per control tick."""

    def __init__(self, scenario: Scenario, *, seed: int | None = None, lag: float = SHIFT_LAG,
                 perturbation: int | None = 0):
        self.scenario = scenario
        self.lag = lag
        self.seed = scenario.seed if seed is None else seed
        if perturbation is not None and (isinstance(perturbation, bool) or perturbation < 0):
            raise SimulationError(f"perturbation must be a whole number of 0 or more, not {perturbation!r}")
        self.perturbation = perturbation
        self.model = scenario.biped  # loaded once per scenario, its gait checked
        self.geometry = self.model.geometry
        self._solvers = solvers(self.model)
        self._solve_left, self._solve_right = self._solvers["left"], self._solvers["right"]
        self.max_shift = shift_bounds(self.model)
        scale = self.model.scale
        self._rate_limit = (RATE_LIMIT * scale[0], RATE_LIMIT * scale[1])
        self.dt = scenario.physics.timestep
        self.substeps = max(1, int(round(1.0 / (scenario.control_rate * self.dt))))
        self.tick = self.substeps * self.dt
        self._p = pybullet()
        self._client = None
        self.plan: GaitPlan | None = None

    # ------------------------------------------------------------------ world
    def close(self):
        """Leave the pybullet world (kept for the next walker: a world is built anew at every
        reset, and connecting costs more than a short walk's set-up; safe to call twice)."""
        if self._client is not None:
            if len(_IDLE_CLIENTS) < MAX_IDLE_CLIENTS:
                _IDLE_CLIENTS.append(self._client)
            else:
                self._p.disconnect(physicsClientId=self._client)
            self._client = None

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass

    def _build_world(self):
        p, sc = self._p, self.scenario
        if self._client is None:
            self._client = _IDLE_CLIENTS.pop() if _IDLE_CLIENTS else p.connect(p.DIRECT)
        cid = self._client
        p.resetSimulation(physicsClientId=cid)
        solver = self.model.simulation.solver_iterations  # None: PyBullet's default
        p.setPhysicsEngineParameter(fixedTimeStep=self.dt, deterministicOverlappingPairs=1,
                                    **({} if solver is None else {"numSolverIterations": solver}),
                                    physicsClientId=cid)
        p.setGravity(0, 0, -9.81, physicsClientId=cid)
        slope = math.radians(sc.physics.slope_deg)
        plane = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=cid)
        self.ground = p.createMultiBody(0, plane, baseOrientation=p.getQuaternionFromEuler(
            [0, -slope, 0]), physicsClientId=cid)
        p.changeDynamics(self.ground, -1, lateralFriction=sc.physics.friction, physicsClientId=cid)
        urdf = _loadable(_with_payload(self.model, sc.payload.mass, sc.payload.offset))
        with c_output_captured() as said:  # PyBullet's C warnings: off stdout
            try:
                self.robot = p.loadURDF(urdf, [0, 0, 1.0], flags=p.URDF_USE_INERTIA_FROM_FILE,
                                        physicsClientId=cid)
            except p.error as exc:
                self.robot = exc
        if isinstance(self.robot, p.error):
            why = c_output_summary(said)
            raise RobotError(f"robot {sc.robot}: pybullet cannot load it ({self.robot}"
                             f"{': ' + why if why else ''})")
        report_c_output(said, f"loading robot {sc.robot}")
        # PyBullet places and reports a base by its inertial frame, not by its link frame
        local_position, local_orientation = p.getDynamicsInfo(self.robot, -1,
                                                              physicsClientId=cid)[3:5]
        self._base_inertial = (None if tuple(local_position) == (0.0, 0.0, 0.0)
                               and tuple(local_orientation) == (0.0, 0.0, 0.0, 1.0)
                               else (tuple(local_position), tuple(local_orientation)))
        self.joints, self.links = {}, {"trunk": -1}
        for j in range(p.getNumJoints(self.robot, physicsClientId=cid)):
            info = p.getJointInfo(self.robot, j, physicsClientId=cid)
            self.joints[info[1].decode()] = j
            self.links[info[12].decode()] = j
        self._set_up_joints()
        for name in {push.link for push in sc.pushes}:
            if name not in self.links:
                raise ScenarioError(f"pushes: unknown link '{name}': links are "
                                    f"{', '.join(self.links)}")

    def _set_up_joints(self) -> None:
        """Leg and held joints, motor forces, the feet and their friction."""
        p, cid, m = self._p, self._client, self.model
        legs = [name for s in SIDES for name in m.legs[s].joints]
        self.leg_ids = {s: [self.joints[n] for n in m.legs[s].joints] for s in SIDES}
        self.all_ids = self.leg_ids["left"] + self.leg_ids["right"]
        self.held_ids = [self.joints[n] for n in m.held]
        self._held_q = list(m.held.values())
        self._motor_ids = self.all_ids + self.held_ids
        self._motor_forces = [m.forces[n] for n in legs + list(m.held)]
        gain = m.simulation.position_gain  # None: PyBullet's default, not passed
        self._motor_gains = {} if gain is None else {"positionGains": [gain] * len(self._motor_ids)}
        self.foot_links = {s: self.links[m.legs[s].foot] for s in SIDES}
        self._foot_side = {self.links[name]: s for s in SIDES for name in m.legs[s].foot_links}
        self._sole_points = {s: m.legs[s].sole.points for s in SIDES}
        self._rings = self._support_rings()
        for link in self._foot_side:
            p.changeDynamics(self.robot, link, lateralFriction=FOOT_FRICTION, physicsClientId=cid)

    def _ik(self, trunk, feet, foot_rot) -> list[float]:
        return (self._solve_left(trunk, _UPRIGHT, feet["left"], foot_rot)
                + self._solve_right(trunk, _UPRIGHT, feet["right"], foot_rot))

    def _pose(self, base) -> None:
        """Put the robot at rest: trunk at ``base``, feet flat at their start."""
        p, cid, g = self._p, self._client, self.geometry
        feet = {s: np.array([0.0, g.stance_y(s), g.sole]) for s in SIDES}
        q = self._ik(base, feet, self._foot_rot if self.plan is not None else _UPRIGHT)
        position, orientation = base.tolist(), [0, 0, 0, 1]
        if self._base_inertial is not None:  # the trunk's link frame at ``base``, upright
            position, orientation = p.multiplyTransforms(position, orientation,
                                                         *self._base_inertial)
        p.resetBasePositionAndOrientation(self.robot, position, orientation,
                                          physicsClientId=cid)
        for j, angle in zip(self._motor_ids, q + self._held_q):
            p.resetJointState(self.robot, j, angle, physicsClientId=cid)

    def _perturb(self, key: int) -> None:
        """Tilt the spawn pose by a roll and a pitch drawn from N(0, PERTURBATION_ANGLE) with
        the seed ``key``: a start as close to the exact one as a last bit, but another."""
        p, cid = self._p, self._client
        roll, pitch = np.random.default_rng(key).normal(0.0, PERTURBATION_ANGLE, 2)
        position, orientation = p.getBasePositionAndOrientation(self.robot, physicsClientId=cid)
        tilt = p.getQuaternionFromEuler([float(roll), float(pitch), 0.0])
        if self._base_inertial is not None:  # the trunk's frame tilted about its centre of mass
            tilt = p.multiplyTransforms([0, 0, 0], tilt, [0, 0, 0], orientation)[1]
        p.resetBasePositionAndOrientation(self.robot, position, tilt, physicsClientId=cid)

    def _standing_trunk_com_offset(self) -> float:
        """How far the trunk's centre of mass stands above its link frame, upright (m)."""
        return float(self._p.multiplyTransforms([0, 0, 0], [0, 0, 0, 1],
                                                *self._base_inertial)[0][2])

    def _com(self) -> np.ndarray:
        """The robot's centre of mass (world frame), without the payload it does not know of."""
        p, cid = self._p, self._client
        mass = p.getDynamicsInfo(self.robot, -1, physicsClientId=cid)[0]
        moment = mass * np.array(p.getBasePositionAndOrientation(self.robot, physicsClientId=cid)[0])
        total = mass
        for j in range(p.getNumJoints(self.robot, physicsClientId=cid)):
            if j == self._payload_link:
                continue
            m = p.getDynamicsInfo(self.robot, j, physicsClientId=cid)[0]
            moment += m * np.array(p.getLinkState(self.robot, j, computeForwardKinematics=True,
                                                  physicsClientId=cid)[0])
            total += m
        return moment / total

    def simulated_mass(self) -> float:
        """The robot's mass as PyBullet simulates it (kg): its base and every link, without the
        payload it does not know of."""
        p, cid = self._p, self._client
        links = [j for j in range(-1, p.getNumJoints(self.robot, physicsClientId=cid))
                 if j != self._payload_link]
        return float(sum(p.getDynamicsInfo(self.robot, j, physicsClientId=cid)[0] for j in links))

    def reset(self) -> Observation:
        """Build the world, plan the gait, stand the robot at its start; the first observation."""
        sc = self.scenario
        self._build_world()
        self._payload_link = self.links.get(PAYLOAD if PAYLOAD not in self.model.tree.links
                                            else f"lnhd_{PAYLOAD}")
        for solve in self._solvers.values():
            getattr(solve, "reset", lambda: None)()
        self.rng = np.random.default_rng(self.seed)
        g = self.geometry
        # trunk centre above the ankles with the knees bent: hip-ankle 0.875 of the leg
        self.trunk_height = g.sole + 0.875 * (g.thigh + g.shin) - g.hip_offset["left"][2]
        # the whole robot's COM in the standing pose, relative to the trunk: the planner
        # moves the COM, the IK moves the trunk
        self.com_offset = np.zeros(3)
        self.plan = None
        self._pose(np.array([0.0, 0.0, self.trunk_height]))
        self.com_offset = self._com() - np.array([0.0, 0.0, self.trunk_height])
        self.plan = plan_gait(sc, g, float(self.com_offset[2] + self.trunk_height))
        self._slope_tan = math.tan(self.plan.slope)
        self._foot_rot = rot_y(-self.plan.slope).tolist()
        # plain lists and floats for the per-step hot path
        (self._com_path, self._feet_left, self._feet_right, self._zmp_ref, self._support,
         self._phase, self._foot) = self.plan.as_lists()
        self._last_k = len(self.plan.time) - 1
        self._trunk_z = float(self.trunk_height)
        # the trunk's centre of mass (what _trunk reports) below half its standing height
        self._fall_z = FALL_HEIGHT * (self._trunk_z if self._base_inertial is None else
                                      self._trunk_z + self._standing_trunk_com_offset())
        self._follow = self.dt / self.lag
        self._step_limits = [(i, self._rate_limit[i] * self.dt, -(self._rate_limit[i] * self.dt))
                             for i in (0, 1)]
        self._com_offset_x, self._com_offset_y = float(self.com_offset[0]), float(self.com_offset[1])
        self.shift = [0.0, 0.0]
        self.command = [0.0, 0.0]
        self._pose(np.array([*(self.plan.com[0] - self.com_offset[:2]), self.trunk_height + 0.002]))
        if self.perturbation is not None:
            self._perturb(self.perturbation)
        self.k = 0
        self.commands_not_finite = 0
        self.record = RunRecord()
        self.error = np.zeros(2)
        self.last_error = np.zeros(2)
        self._measured = False
        self._started = wallclock.perf_counter()
        self.done = False
        return Observation(0.0, np.zeros(2), np.zeros(2), False, 0, float(self.plan.phase[0]),
                           int(self.plan.foot[0]), False, False, False)

    # ------------------------------------------------------------------ stepping
    def step(self, swing_x: float = 0.0, swing_y: float = 0.0) -> Observation:
        """Run one control tick with the given hip shifts (m); returns the new observation."""
        if self.plan is None:
            raise SimulationError("step() before reset()")
        if self.done:
            raise SimulationError("the run is over: reset() to start another")
        command = (float(swing_x), float(swing_y))
        if not (math.isfinite(command[0]) and math.isfinite(command[1])):
            # held at 0, and counted in the metrics (a controller's NaN is news)
            self.commands_not_finite += sum(not math.isfinite(v) for v in command)
        self.command = [min(max(v, -b), b) if math.isfinite(v) else 0.0
                        for v, b in zip(command, self.max_shift)]
        forces = {"left": 0.0, "right": 0.0}
        cop_x, cop_y, cop_n = self._physics_steps(forces)
        k_ref = min(self.k, self._last_k)
        t = self.k * self.dt
        zmp, defined = self._measure_zmp(cop_x, cop_y, cop_n, self._zmp_ref[k_ref])
        in_support = bool(defined and self._in_support(forces, zmp))
        pos, roll, pitch = self._trunk()
        self._check_fall(pos, roll, pitch)
        self._log(t, k_ref, zmp, defined, pos, roll, pitch, forces, in_support)
        self.done = self.record.fell or self.k >= self._last_k
        if self.done:
            self.record.wall_time = wallclock.perf_counter() - self._started
        return Observation(t, self.error.copy(), self.error - self.last_error, defined,
                           self._support[k_ref], self._phase[k_ref], self._foot[k_ref],
                           in_support, self.record.fell, self.done)

    # the pieces of a tick, in the order ``step`` runs them
    def _physics_steps(self, forces: dict) -> tuple[float, float, int]:
        """The tick's physics steps, each: the hip shifts follow their command through the lag,
        rate-limited; the IK targets of step ``k`` to the motors; pushes; stepSimulation; the
        contacts: their centre of pressure (none under ``MIN_FORCE``, as :func:`zmp.contact_cop`),
        the feet's forces, a fall if another link touches. Returns the sum of the centres of
        pressure (x, y) and their count. The walk's hot path: names bound, all written out."""
        p, cid, robot, pushes = self._p, self._client, self.robot, self.scenario.pushes
        follow, shift, command, k_now, ground = self._follow, self.shift, self.command, self.k, self.ground
        (_, limit_x, low_x), (_, limit_y, low_y) = self._step_limits
        shift_x, shift_y, command_x, command_y = shift[0], shift[1], command[0], command[1]
        com_path, last_k, ox, oy = self._com_path, self._last_k, self._com_offset_x, self._com_offset_y
        trunk_z, slope_tan, foot_rot = self._trunk_z, self._slope_tan, self._foot_rot
        solve_left, solve_right = self._solve_left, self._solve_right
        feet_left, feet_right, held = self._feet_left, self._feet_right, self._held_q
        motors, mode, motor_forces, gains = self._motor_ids, p.POSITION_CONTROL, self._motor_forces, self._motor_gains
        step, contact_points, set_motors = p.stepSimulation, p.getContactPoints, p.setJointMotorControlArray
        foot_side, substeps, min_force = self._foot_side, self.substeps, zmp_tools.MIN_FORCE
        cop_x = cop_y = 0.0
        cop_n = 0
        for _ in range(substeps):
            # each plane's move clipped to +-its step limit, as max(min())
            move = (command_x - shift_x) * follow
            move = move if move < limit_x else limit_x
            shift_x += move if move > low_x else low_x
            move = (command_y - shift_y) * follow
            move = move if move < limit_y else limit_y
            shift_y += move if move > low_y else low_y
            k = k_now if k_now < last_k else last_k
            com = com_path[k]
            x = com[0] - ox + shift_x
            y = com[1] - oy + shift_y
            trunk = (x, y, trunk_z + x * slope_tan)
            q = (solve_left(trunk, _UPRIGHT, feet_left[k], foot_rot)
                 + solve_right(trunk, _UPRIGHT, feet_right[k], foot_rot))
            set_motors(robot, motors, mode, targetPositions=q + held if held else q,
                       forces=motor_forces, physicsClientId=cid, **gains)
            if pushes:
                self._apply_pushes(k_now * self.dt)
            step(physicsClientId=cid)
            k_now += 1
            total = mx = my = 0.0
            for c in contact_points(robot, ground, physicsClientId=cid):
                fz = c[9]
                if fz > 0.0:
                    position = c[6]  # on the ground body
                    total += fz
                    mx += fz * position[0]
                    my += fz * position[1]
                side = foot_side.get(c[3])
                if side is not None:
                    forces[side] += fz / substeps
                elif not self.record.fell:
                    self.k = k_now
                    self._fall(f"{self._link_name(c[3])} touched the ground")
            if not total < min_force:  # else no centre of pressure (zmp.contact_cop's rule)
                cop_x += mx / total
                cop_y += my / total
                cop_n += 1
        shift[0], shift[1], self.k = shift_x, shift_y, k_now
        return cop_x, cop_y, cop_n

    def _apply_pushes(self, t: float) -> None:
        p, cid = self._p, self._client
        for push in self.scenario.pushes:
            if push.at <= t < push.at + push.duration:
                link = self.links[push.link]
                where = (p.getBasePositionAndOrientation(self.robot, physicsClientId=cid)[0]
                         if link == -1 else p.getLinkState(self.robot, link, physicsClientId=cid)[0])
                p.applyExternalForce(self.robot, link, push.force, where, p.WORLD_FRAME,
                                     physicsClientId=cid)

    def _measure_zmp(self, cop_x: float, cop_y: float, cop_n: int, ref):
        """The tick's mean COP with sensor noise, (x, y), and the error (held where undefined);
        in plain floats, the same values as numpy's element by element."""
        defined = cop_n > 0
        self.last_error = self.error.copy()
        if not defined:
            return (math.nan, math.nan), False
        x, y = cop_x / cop_n, cop_y / cop_n
        if self.scenario.sensor_noise.zmp_std > 0:
            noise_x, noise_y = self.rng.normal(0.0, self.scenario.sensor_noise.zmp_std, 2)
            x, y = float(x + noise_x), float(y + noise_y)
        self.error = np.array([x - ref[0], y - ref[1]])
        if not self._measured:  # no earlier measurement: no change to report
            self.last_error = self.error.copy()
            self._measured = True
        return (x, y), True

    def _trunk(self):
        """The trunk's centre of mass (PyBullet's base position) and its link frame's roll
        and pitch (the base orientation is its inertial frame's)."""
        p, cid = self._p, self._client
        pos, orn = p.getBasePositionAndOrientation(self.robot, physicsClientId=cid)
        if self._base_inertial is not None:
            orn = p.multiplyTransforms([0, 0, 0], orn, [0, 0, 0],
                                       p.invertTransform(*self._base_inertial)[1])[1]
        roll, pitch, _ = p.getEulerFromQuaternion(orn)
        return pos, roll, pitch

    def _check_fall(self, pos, roll: float, pitch: float) -> None:
        if self.record.fell:
            return
        if abs(roll) > FALL_TILT or abs(pitch) > FALL_TILT:
            self._fall(f"trunk tilted {math.degrees(max(abs(roll), abs(pitch))):.0f} degrees")
        elif pos[2] - pos[0] * self._slope_tan < self._fall_z:
            self._fall("trunk fell below its height limit")

    def _log(self, t, k_ref, zmp, defined, pos, roll, pitch, forces, in_support) -> None:
        ref = self._zmp_ref[k_ref]
        self.record.rows.append((t, ref[0], ref[1], zmp[0], zmp[1],
                                 self.error[0] if defined else np.nan,
                                 self.error[1] if defined else np.nan,
                                 pos[0], pos[1], pos[2], roll, pitch, forces["left"],
                                 forces["right"], self.shift[0], self.shift[1],
                                 self._support[k_ref], int(in_support)))

    def _link_name(self, index: int) -> str:
        for name, i in self.links.items():
            if i == index:
                return name
        return f"link {index}"

    def _fall(self, reason: str):
        self.record.fell = True
        self.record.fall_time = self.k * self.dt
        self.record.fall_reason = reason

    def _in_support(self, forces, point: tuple[float, float]) -> bool:
        """Is ``point`` (world x, y) inside the convex hull of the soles of the feet pressing
        on the ground? Where it lies well inside the ring of corners that is that hull while
        the feet stand (:meth:`_support_rings`), it is (``zmp.well_inside``): the hull is made
        only for the other points, and the answer is always the hull's."""
        p = self._p
        sides = tuple(side for side in SIDES if forces[side] > zmp_tools.SUPPORT_FORCE)
        if not sides:
            return False
        states = p.getLinkStates(self.robot, [self.foot_links[side] for side in sides],
                                 physicsClientId=self._client)
        corners = {side: zmp_tools.sole_corners(state[4], p.getMatrixFromQuaternion(state[5]),
                                                self._sole_points[side])
                   for side, state in zip(sides, states)}
        if zmp_tools.well_inside([corners[s][i] for s, i in self._rings[sides]], point):
            return True
        hull = zmp_tools.convex_hull([c for side in sides for c in corners[side]])
        return zmp_tools.inside(hull, point)

    def _support_rings(self) -> dict[tuple[str, ...], list[tuple[str, int]]]:
        """Per set of pressing feet, the (side, sole point) corners of their support polygon
        in order while they stand flat at the start: one foot's sole, or both."""
        corners = {s: [(a, self.geometry.stance_y(s) + b) for a, b, _ in self._sole_points[s]]
                   for s in SIDES}
        rings = {(s,): [(s, i) for i in zmp_tools.hull_order(corners[s])] for s in SIDES}
        both = [(s, i) for s in SIDES for i in range(len(corners[s]))]
        rings[tuple(SIDES)] = [both[i] for i in zmp_tools.hull_order(
            [corners[s][i] for s, i in both])]
        return rings

    # ------------------------------------------------------------------ results
    def trajectory(self) -> np.ndarray:
        """The walk so far: one row per control tick, columns ``TRAJECTORY_COLUMNS``."""
        return np.array(self.record.rows, dtype=float).reshape(-1, len(TRAJECTORY_COLUMNS))

    def metrics(self) -> dict:
        """The walk's figures (units in the keys): ZMP RMS and peak errors after the settle,
        falls, steps, distance, wall time."""
        rows = self.trajectory()
        col = {name: i for i, name in enumerate(TRAJECTORY_COLUMNS)}
        walking = rows[:, col["time"]] >= SETTLE
        ex, ey = rows[walking, col["zmp_error_x"]], rows[walking, col["zmp_error_y"]]
        ok = ~np.isnan(ex)
        end_time = rows[-1, col["time"]] if len(rows) else 0.0
        simulated = end_time
        wall = self.record.wall_time or (wallclock.perf_counter() - self._started)
        # through the F/T sensor's filter: the whole walk filtered (the settle warms it up)
        filtered = [np.array(zmp_tools.low_pass(rows[:, col[f"zmp_error_{axis}"]], 1.0 / self.tick))[walking]
                    for axis in "xy"]
        return {
            "zmp_rms_x_m": float(np.sqrt(np.mean(ex[ok] ** 2))) if ok.any() else None,
            "zmp_rms_y_m": float(np.sqrt(np.mean(ey[ok] ** 2))) if ok.any() else None,
            "zmp_rms_filtered_x_m": float(np.sqrt(np.mean(filtered[0][ok] ** 2))) if ok.any() else None,
            "zmp_rms_filtered_y_m": float(np.sqrt(np.mean(filtered[1][ok] ** 2))) if ok.any() else None,
            "zmp_peak_x_m": float(np.max(np.abs(ex[ok]))) if ok.any() else None,
            "zmp_peak_y_m": float(np.max(np.abs(ey[ok]))) if ok.any() else None,
            "zmp_undefined_share": float(1.0 - ok.mean()) if len(ok) else 1.0,
            "zmp_in_support_share": float(rows[walking, col["in_support"]].mean()) if walking.any() else 0.0,
            "fell": self.record.fell,
            "fall_time_s": self.record.fall_time,
            "fall_reason": self.record.fall_reason,
            "distance_walked_m": float(rows[-1, col["com_x"]] - rows[0, col["com_x"]]) if len(rows) else 0.0,
            "steps_planned": int(len(self.plan.touchdowns)),
            "steps_taken": int(np.sum(self.plan.touchdowns <= end_time)),
            "simulated_time_s": float(simulated),
            "control_rate_hz": float(1.0 / self.tick),
            "commands_not_finite": self.commands_not_finite,
            "wall_time_s": float(wall),
            "real_time_factor": float(simulated / wall) if wall > 0 else None,
        }
