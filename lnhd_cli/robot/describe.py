"""``lnhd robot``: what the biped found in a URDF or a robot file is, for people and as JSON,
with the standing COM height measured as the walker measures it and the mass PyBullet
simulates (the robot stood in PyBullet): :mod:`lnhd_cli.robot.biped` finds it, this module
walks it and says it."""

from __future__ import annotations

from pathlib import Path

from lnhd_cli.robot.biped import ROLE_TEXT, load_robot
from lnhd_cli.robot.geometry import SIDES
from lnhd_cli.robot.scenario import Scenario
from lnhd_cli.robot.walker import Walker


def describe(path: str | Path) -> dict:
    """What ``lnhd robot`` prints: the model found, plus the standing COM height measured as
    the walker measures it and the mass PyBullet simulates (the robot stood in PyBullet)."""
    robot = load_robot(path)
    walker = Walker(Scenario(robot=str(path), duration=0.05, gait={"steps": 0}))
    try:
        walker.reset()
        com_height = float(walker.com_offset[2] + walker.trunk_height)
        simulated_mass = walker.simulated_mass()
    finally:
        walker.close()
    g = robot.geometry
    return {
        "robot": str(path), "urdf": robot.urdf, "name": robot.name, "trunk": robot.trunk,
        "mass_kg": robot.mass, "simulated_mass_kg": simulated_mass,
        "legs": {side: {"joints": [{"name": n, "role": r, "axis": list(a)}
                                   for n, r, a in zip(leg.joints, leg.roles, leg.axes)],
                        "foot": leg.foot, "foot_links": list(leg.foot_links),
                        "ik": "closed form" if robot.closed_form[side] is None else "numerical",
                        "ik_why": robot.closed_form[side],
                        "sole": {"size_m": list(leg.sole.size), "centre_m": list(leg.sole.centre),
                                 "height_m": leg.sole.height, "from": leg.sole.shapes}}
                 for side, leg in robot.legs.items()},
        "thigh_m": g.thigh, "shin_m": g.shin,
        "hip_m": {s: [float(v) for v in g.hip_offset[s]] for s in SIDES},
        "foot_size_m": list(g.foot_size), "sole_height_m": g.sole,
        "standing_com_height_m": com_height,
        "held": robot.held, "forces_n_m": robot.forces,
        "simulation": robot.simulation.model_dump(),  # null: PyBullet's default
        "start_scale": {"sagittal": robot.scale[0], "frontal": robot.scale[1]},
        "undecided": list(robot.notes),
    }


def describe_text(info: dict) -> str:
    """:func:`describe`'s answer as lines for people."""
    lines = [f"robot: {info['robot']} ({info['name']}), {info['mass_kg']:.2f} kg",
             f"trunk: {info['trunk']}"]
    for side, leg in info["legs"].items():
        joints = ", ".join(f"{j['name']} ({ROLE_TEXT[j['role']]})" for j in leg["joints"])
        ik = "closed form" if leg["ik_why"] is None else f"numerical IK: {leg['ik_why']}"
        lines.append(f"{side} leg: {joints}; foot {leg['foot']}; {ik}")
    left = info["legs"]["left"]["sole"]
    length, width = info["foot_size_m"]
    lines.append(f"foot: {length:.3f} x {width:.3f} m ({left['from']}), sole centre "
                 f"{left['centre_m'][0]:.3f} m ahead of the ankle, sole height "
                 f"{info['sole_height_m']:.3f} m")
    lines.append(f"legs: thigh {info['thigh_m']:.3f} m, shin {info['shin_m']:.3f} m")
    lines.append(f"mass: {info['mass_kg']:.3f} kg in the URDF, {info['simulated_mass_kg']:.3f} kg "
                 "simulated")
    lines.append(f"standing COM height: {info['standing_com_height_m']:.3f} m")
    sim = info["simulation"]
    lines.append("simulation: position gain " + (f"{sim['position_gain']:g}" if sim["position_gain"]
                 is not None else "0.1 (PyBullet's)") + ", solver iterations "
                 + (f"{sim['solver_iterations']}" if sim["solver_iterations"] is not None
                    else "50 (PyBullet's)"))
    held = ", ".join(f"{n} at {q:g}" for n, q in info["held"].items()) or "none"
    lines.append(f"held joints: {held}")
    scale = info["start_scale"]
    lines.append(f"start: {info.get('start_rules', 'the shipped rules')} with ranges "
                 f"x{scale['sagittal']:.3g} sagittal, x{scale['frontal']:.3g} frontal")
    lines.append("could not decide: " + ("nothing" if not info["undecided"] else
                                          "; ".join(info["undecided"])))
    return "\n".join(lines) + "\n"
