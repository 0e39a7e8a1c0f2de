"""The PyBullet biped: scenario, URDF model and IK, ZMP gait, ZMP measurement,
observation channels, balance controllers, the walking simulation, and its
gymnasium environment. See docs/biped.md, and docs/learning.md for the channels.

pybullet, scipy and matplotlib are imported inside these modules only; names
here are imported on first use, so reading a scenario does not load gymnasium.
"""

from lnhd_cli import _lazy_exports

_WHERE = {
    "BipedBalanceEnv": "lnhd_cli.robot.env",
    "FeedbackSignal": "lnhd_cli.robot.env",
    "FuzzyController": "lnhd_cli.robot.controllers",
    "DemoController": "lnhd_cli.robot.controllers",
    "NoController": "lnhd_cli.robot.controllers",
    "make_controller": "lnhd_cli.robot.controllers",
    "CHANNELS": "lnhd_cli.robot.channels",
    "Channel": "lnhd_cli.robot.channels",
    "ChannelRegistry": "lnhd_cli.robot.channels",
    "check_balance_rule_base": "lnhd_cli.robot.channels",
    "Scenario": "lnhd_cli.robot.scenario",
    "load_scenario": "lnhd_cli.robot.scenario",
    "BipedGeometry": "lnhd_cli.robot.geometry",
    "leg_ik": "lnhd_cli.robot.ik",
    "load_robot": "lnhd_cli.robot.biped",
    "Robot": "lnhd_cli.robot.biped",
    "NumericalLeg": "lnhd_cli.robot.ik",
    "GaitPlan": "lnhd_cli.robot.gait",
    "plan_gait": "lnhd_cli.robot.gait",
    "contact_cop": "lnhd_cli.robot.zmp",
    "Walker": "lnhd_cli.robot.walker",
    "walk": "lnhd_cli.robot.simulate",
}
__all__ = list(_WHERE)

__getattr__ = _lazy_exports(_WHERE, __name__)
