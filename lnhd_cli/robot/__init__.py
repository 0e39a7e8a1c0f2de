"""The PyBullet biped: scenario, URDF model and IK, ZMP gait, ZMP measurement,
observation channels, balance controllers, the walking simulation, and its
gymnasium environment. See docs/learning.md for the channels.

pybullet, scipy and matplotlib are imported inside these modules only; names
here are imported on first use.
"""

from importlib import import_module

_WHERE = {
    "BipedBalanceEnv": "lnhd_cli.robot.env",
    "FeedbackSignal": "lnhd_cli.robot.env",
    "FuzzyController": "lnhd_cli.robot.controllers",
    "DemoController": "lnhd_cli.robot.controllers",
    "NoController": "lnhd_cli.robot.controllers",
    "make_controller": "lnhd_cli.robot.controllers",
    "CHANNELS": "lnhd_cli.robot.channels",
    "check_balance_rule_base": "lnhd_cli.robot.channels",
    "Scenario": "lnhd_cli.robot.scenario",
    "load_scenario": "lnhd_cli.robot.scenario",
    "Walker": "lnhd_cli.robot.sim",
    "walk": "lnhd_cli.robot.simulate",
}
__all__ = list(_WHERE)


def __getattr__(name):
    if name in _WHERE:
        return getattr(import_module(_WHERE[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
