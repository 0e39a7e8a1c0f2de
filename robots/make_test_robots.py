"""Write the robots the tests walk and refuse: tests/robots/*.urdf, *.yaml, foot.obj.

    python robots/make_test_robots.py

Bipeds lnhd has not seen, each unlike the shipped one (robots/make_biped.py) in its
names and in one more way: ``kid`` (child-sized: longer legs, bigger feet, over twice
the mass, arms and a head, the right leg's yaw and roll axes pointing the other way),
``offset`` (hip axes apart and a knee ahead of the hip: the numerical IK; feet of two
boxes), ``order`` (hip roll before yaw, ankle roll before pitch, joints named by number;
cylinder feet), ``meshfoot`` (a mesh sole on a link fixed under the ankle; a trunk link
fixed on the root), ``pry`` (hip pitch, then roll, then yaw, as many humanoids order them,
Unitree's G1 among them, with joints named as G1's; a knee 10 mm ahead of the hip; cylinder
shins), ``reach`` (arms down to the ground: a robot file names the feet and holds the arms
up), ``mini`` (the shipped biped at 0.6 of its size, made to check the learner's settings
against another scale). Robots that are no biped, each refused with one line: ``one_leg``,
``five_joints``, ``no_ground`` (no collision shapes), ``ambiguous_sides`` (one leg
behind the other). The scenarios walk them: ``<robot>_default.yaml`` (the default walk)
and ``<robot>_payload.yaml`` (a payload of 7 % of the robot's mass ahead of the trunk).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path

OUT = Path(__file__).resolve().parent.parent / "tests" / "robots"
AXES = {"x": "1 0 0", "y": "0 1 0", "z": "0 0 1"}
ROLE_AXIS = {"hip_yaw": "z", "hip_roll": "x", "hip_pitch": "y", "knee": "y", "ankle_pitch": "y",
             "ankle_roll": "x"}
LIMITS = {"hip_yaw": (-0.6, 0.6), "hip_roll": (-0.6, 0.6), "hip_pitch": (-1.6, 1.0),
          "knee": (0.0, 2.3), "ankle_pitch": (-1.2, 1.2), "ankle_roll": (-0.6, 0.6)}


@dataclass
class Biped:
    """How one test robot differs from the shipped biped (defaults: the shipped one)."""

    name: str
    joint: object = lambda side, role: f"{side}_{role}"  # joint names
    link: object = lambda side, part: f"{side}_{part}"  # link names
    trunk_name: str = "trunk"
    trunk_size: tuple = (0.08, 0.14, 0.16)
    trunk_mass: float = 2.2
    hip_xy: dict = field(default_factory=lambda: {"left": (0.0, 0.04), "right": (0.0, -0.04)})
    hip_z: float = -0.08
    hip_order: tuple = ("hip_yaw", "hip_roll", "hip_pitch")
    hip_gaps: tuple = (0.0, 0.0)  # m down from the first hip joint to the second, second to third
    thigh: float = 0.12
    shin: float = 0.12
    knee_x: float = 0.0  # the knee this far ahead of the hip, the ankle back under it
    ankle_order: tuple = ("ankle_pitch", "ankle_roll")
    sole: float = 0.03  # ankle above the sole
    foot: tuple = (0.12, 0.07, 0.02)
    foot_x: float = 0.01
    feet: str = "box"  # box, boxes, cylinder, mesh
    shins: str = "box"  # box, cylinder
    foot_mass: float = 0.2
    limb_mass: float = 0.3
    small_mass: float = 0.05
    effort: float = 12.0
    mirrored: tuple = ()  # roles whose axis points the other way on the right leg
    arms: float = 0.0  # arm length (0: none)
    head: bool = False
    sides: tuple = ("left", "right")
    leg_roles: tuple = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
    collide: bool = True
    root_link: str | None = None  # a root link above the trunk, the trunk fixed on it
    root_mass: float | None = 0.2  # the root link's mass; None: no <inertial> (ROS's base_link)


def _inertial(mass: float, xyz: str, size) -> str:
    sx, sy, sz = size
    ixx, iyy, izz = (mass / 12 * (sy ** 2 + sz ** 2), mass / 12 * (sx ** 2 + sz ** 2),
                     mass / 12 * (sx ** 2 + sy ** 2))
    return (f'    <inertial><origin xyz="{xyz}"/><mass value="{mass:g}"/><inertia ixx="{ixx:.6g}" '
            f'ixy="0" ixz="0" iyy="{iyy:.6g}" iyz="0" izz="{izz:.6g}"/></inertial>\n')


def _collision(xyz: str, geometry: str) -> str:
    return f'    <collision><origin xyz="{xyz}"/><geometry>{geometry}</geometry></collision>\n'


def _box(size) -> str:
    return f'<box size="{" ".join(f"{v:g}" for v in size)}"/>'


def _link(name: str, mass: float, xyz: str, size, shapes: list[str] | None = None) -> str:
    body = _inertial(mass, xyz, size)
    for shape in shapes or []:
        body += shape
    return f'  <link name="{name}">\n{body}  </link>\n'


def _joint(name, parent, child, xyz, axis="1 0 0", kind="revolute", limits=(-1.0, 1.0),
           effort=12.0) -> str:
    limit = (f'<limit lower="{limits[0]:g}" upper="{limits[1]:g}" effort="{effort:g}" '
             f'velocity="12"/>' if kind == "revolute" else "")
    axis_text = f'<axis xyz="{axis}"/>' if kind == "revolute" else ""
    return (f'  <joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="{xyz}"/>{axis_text}{limit}<dynamics damping="0.05"/></joint>\n')


def _foot_shapes(b: Biped) -> list[str]:
    fx, fy, fz = b.foot
    z = -b.sole + fz / 2
    if not b.collide:
        return []
    if b.feet == "box":
        return [_collision(f"{b.foot_x:g} 0 {z:g}", _box(b.foot))]
    if b.feet == "boxes":  # heel and toe, a gap between
        part = (0.4 * fx, fy, fz)
        return [_collision(f"{b.foot_x - 0.3 * fx:g} 0 {z:g}", _box(part)),
                _collision(f"{b.foot_x + 0.3 * fx:g} 0 {z:g}", _box(part))]
    if b.feet == "cylinder":
        return [_collision(f"{b.foot_x:g} 0 {z:g}", f'<cylinder radius="{fy / 2:g}" length="{fz:g}"/>')]
    return [_collision(f"{b.foot_x:g} 0 {z:g}", '<mesh filename="foot.obj"/>')]


def _leg(b: Biped, side: str) -> str:
    j, l, m = b.joint, b.link, b.small_mass
    hx, hy = b.hip_xy[side]
    small = (0.02, 0.02, 0.02)
    roles = list(b.hip_order) + ["knee"] + list(b.ankle_order)
    roles = [r for r in roles if r in b.leg_roles]
    parts = [l(side, f"link{k + 1}") for k in range(len(roles) - 1)] + [l(side, "foot")]
    offsets = [f"{hx:g} {hy:g} {b.hip_z:g}", f"0 0 {-b.hip_gaps[0]:g}", f"0 0 {-b.hip_gaps[1]:g}",
               f"{b.knee_x:g} 0 {-b.thigh:g}", f"{-b.knee_x:g} 0 {-b.shin:g}", "0 0 0"]
    knee_index = roles.index("knee")
    out, parent = "", b.trunk_name
    for k, (role, part) in enumerate(zip(roles, parts)):
        if part == parts[-1]:
            out += _link(part, b.foot_mass, f"{b.foot_x:g} 0 {-b.sole + b.foot[2] / 2:g}", b.foot,
                         None if b.feet == "mesh" and b.root_link else _foot_shapes(b))
        elif k == knee_index - 1:  # the thigh
            out += _link(part, b.limb_mass, f"0 0 {-b.thigh / 2:g}", (0.04, 0.04, b.thigh - 0.02),
                         [_collision(f"0 0 {-b.thigh / 2:g}", _box((0.04, 0.04, b.thigh - 0.03)))]
                         if b.collide else None)
        elif k == knee_index:  # the shin
            shape = (f'<cylinder radius="0.02" length="{b.shin - 0.03:g}"/>' if b.shins == "cylinder"
                     else _box((0.04, 0.04, b.shin - 0.03)))
            out += _link(part, b.limb_mass, f"0 0 {-b.shin / 2:g}", (0.04, 0.04, b.shin - 0.02),
                         [_collision(f"0 0 {-b.shin / 2:g}", shape)] if b.collide else None)
        else:
            out += _link(part, m, "0 0 0", small)
        axis = AXES[ROLE_AXIS[role]]
        if side == "right" and role in b.mirrored:
            axis = " ".join("-1" if v == "1" else v for v in axis.split())
        lo, hi = LIMITS[role]
        out += _joint(j(side, role), parent, part, offsets[k] if k < 3 else offsets[
            3 + ["knee", *b.ankle_order].index(role)], axis, limits=(lo, hi), effort=b.effort)
        parent = part
    if b.feet == "mesh" and b.root_link:  # the sole on a link fixed under the ankle's
        sole = l(side, "sole")
        out += _link(sole, 0.01, "0 0 0", small, _foot_shapes(b))
        out += _joint(f"{side}_sole_mount", parent, sole, "0 0 0", kind="fixed")
    return out


def _arms(b: Biped) -> str:
    out = ""
    top = b.trunk_size[2] / 2 - 0.02
    for side, sign in (("left", 1), ("right", -1)):
        name = b.link(side, "arm")
        y = sign * (b.trunk_size[1] / 2 + 0.02)
        out += _link(name, 0.3, f"0 0 {-b.arms / 2:g}", (0.03, 0.03, b.arms),
                     [_collision(f"0 0 {-b.arms / 2:g}", _box((0.03, 0.03, b.arms)))])
        out += _joint(b.joint(side, "shoulder"), b.trunk_name, name, f"0 {y:g} {top:g}", AXES["y"],
                      limits=(-3.0, 1.0), effort=b.effort)
    return out


def _head(b: Biped) -> str:
    return (_link("head", 0.4, "0 0 0.05", (0.08, 0.08, 0.08),
                  [_collision("0 0 0.05", _box((0.08, 0.08, 0.08)))])
            + _joint("neck", b.trunk_name, "head", f"0 0 {b.trunk_size[2] / 2:g}", AXES["z"],
                     limits=(-1.0, 1.0), effort=b.effort))


def urdf(b: Biped) -> str:
    text = f'<?xml version="1.0"?>\n<!-- generated by robots/make_test_robots.py -->\n<robot name="{b.name}">\n'
    shapes = [_collision("0 0 0", _box(b.trunk_size))] if b.collide else None
    if b.root_link:
        text += (_link(b.root_link, b.root_mass, "0 0 0", (0.04, 0.04, 0.04)) if b.root_mass
                 else f'  <link name="{b.root_link}"/>\n')
        text += _joint("trunk_mount", b.root_link, b.trunk_name, "0 0 0", kind="fixed")
    text += _link(b.trunk_name, b.trunk_mass, "0 0 0", b.trunk_size, shapes)
    for side in b.sides:
        text += _leg(b if not b.root_link else replace(b, trunk_name=b.root_link), side)
    if b.arms:
        text += _arms(b)
    if b.head:
        text += _head(b)
    return text + "</robot>\n"


def foot_obj(b: Biped) -> str:
    """The mesh foot: a box of the foot's size around its origin, as OBJ."""
    fx, fy, fz = (v / 2 for v in b.foot)
    corners = [(sx * fx, sy * fy, sz * fz) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    faces = [(1, 3, 7, 5), (2, 6, 8, 4), (1, 5, 6, 2), (3, 4, 8, 7), (1, 2, 4, 3), (5, 7, 8, 6)]
    lines = ["# the meshfoot robot's sole (robots/make_test_robots.py)"]
    lines += [f"v {x:g} {y:g} {z:g}" for x, y, z in corners]
    lines += [f"f {a} {b_} {c}\nf {a} {c} {d}" for a, b_, c, d in faces]
    return "\n".join(lines) + "\n"


def _masses(factor: float) -> dict:
    """The masses of the shipped biped's links times ``factor``."""
    return {"trunk_mass": 2.2 * factor, "limb_mass": 0.3 * factor, "foot_mass": 0.2 * factor,
            "small_mass": 0.05 * factor}


ROBOTS = [
    Biped("kid", joint=lambda s, r: f"{s[0]}_{KID_JOINTS.get(r, r)}",
          link=lambda s, p: f"{s[0]}_{p}", trunk_name="base_link", trunk_size=(0.12, 0.2, 0.24),
          hip_xy={"left": (0.0, 0.06), "right": (0.0, -0.06)}, hip_z=-0.12, thigh=0.16,
          shin=0.16, sole=0.04, foot=(0.16, 0.09, 0.025), foot_x=0.015, effort=40.0,
          mirrored=("hip_yaw", "hip_roll", "ankle_roll"), arms=0.16, head=True,
          **_masses(2.0)),
    Biped("offset", joint=lambda s, r: f"{s.title()}{r.title().replace('_', '')}",
          link=lambda s, p: f"{s.title()}{p.title()}", hip_z=-0.06, hip_gaps=(0.02, 0.01),
          thigh=0.13, shin=0.12, knee_x=0.01, feet="boxes", foot=(0.13, 0.07, 0.02)),
    Biped("order", joint=lambda s, r: f"leg_{s[0].upper()}_{LEG_NUMBER[r]}",
          link=lambda s, p: f"{s[0].upper()}_{p}", hip_order=("hip_roll", "hip_yaw", "hip_pitch"),
          ankle_order=("ankle_roll", "ankle_pitch"), feet="cylinder", foot=(0.08, 0.08, 0.02),
          foot_x=0.0),
    Biped("pry", joint=lambda s, r: f"{s}_{r}_joint",
          hip_order=("hip_pitch", "hip_roll", "hip_yaw"), knee_x=0.01, shins="cylinder"),
    Biped("meshfoot", feet="mesh", root_link="pelvis", trunk_name="torso", head=True),
    Biped("reach", arms=0.41),  # down to the soles' level: 0.06 above the trunk centre to -0.35
    Biped("mini", trunk_size=(0.048, 0.084, 0.096), hip_xy={"left": (0.0, 0.024),
          "right": (0.0, -0.024)}, hip_z=-0.048, thigh=0.072, shin=0.072, sole=0.018,
          foot=(0.072, 0.042, 0.012), foot_x=0.006, effort=1.6, **_masses(0.216)),
    Biped("one_leg", sides=("left",)),
    Biped("five_joints", leg_roles=("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch")),
    Biped("no_ground", collide=False),
    Biped("ambiguous_sides", hip_xy={"left": (0.05, 0.0), "right": (-0.05, 0.0)}),
]
KID_JOINTS = {"hip_yaw": "hip_z", "hip_roll": "hip_x", "hip_pitch": "hip_y", "ankle_pitch": "ankle_y",
              "ankle_roll": "ankle_x"}
LEG_NUMBER = {"hip_roll": 1, "hip_yaw": 2, "hip_pitch": 3, "knee": 4, "ankle_roll": 5,
              "ankle_pitch": 6}
ROBOT_FILE = """# the arms reach the ground at the zero pose: name the feet, hold the arms up
lnhd: 1
urdf: reach.urdf
feet: {left: left_foot, right: right_foot}
hold: {left_shoulder: -1.4, right_shoulder: -1.4}
"""
WALKED = {"kid": "kid.urdf", "offset": "offset.urdf", "order": "order.urdf", "pry": "pry.urdf",
          "meshfoot": "meshfoot.urdf", "reach": "reach.yaml", "mini": "mini.urdf"}
SCENARIO = """# {what} on the {robot} test robot (robots/make_test_robots.py)
lnhd: 1
robot: {file}
gait: {{steps: 8, step_length: 0.05, step_time: 0.5, double_support: 0.1}}
duration: 7.0
{payload}seed: 0
"""


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    for b in ROBOTS:
        (OUT / f"{b.name}.urdf").write_text(urdf(b))
    (OUT / "foot.obj").write_text(foot_obj(next(b for b in ROBOTS if b.feet == "mesh")))
    (OUT / "reach.yaml").write_text(ROBOT_FILE)
    masses = {"kid": 9.2, "offset": 4.1, "order": 4.1, "pry": 4.1, "meshfoot": 4.8, "reach": 4.7, "mini": 0.89}
    for name, file in WALKED.items():
        (OUT / f"{name}_default.yaml").write_text(SCENARIO.format(
            what="The default walk", robot=name, file=file, payload=""))
        mass = round(0.07 * masses[name], 2)
        (OUT / f"{name}_payload.yaml").write_text(SCENARIO.format(
            what=f"The default walk with {mass} kg 3 cm ahead of the trunk centre", robot=name,
            file=file, payload=f"payload: {{mass: {mass}, offset: [0.03, 0.0, 0.0]}}\n"))


if __name__ == "__main__":
    main()
