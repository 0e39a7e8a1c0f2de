"""Fuzzy reinforcement learning on the biped: the actor (ASN), the agent (SAM, critic,
update), the trainer and the pipeline. See docs/learning.md.

Names are imported on first use, so importing the package costs nothing.
"""

from importlib import import_module

_WHERE = {
    "RuleBaseActor": "lnhd_cli.learning.actor",
    "Agent": "lnhd_cli.learning.agent",
    "LearnerSettings": "lnhd_cli.learning.agent",
    "ResponseModel": "lnhd_cli.learning.agent",
    "Trainer": "lnhd_cli.learning.train",
    "evaluate": "lnhd_cli.learning.train",
    "run_pipeline": "lnhd_cli.learning.pipeline",
}
__all__ = list(_WHERE)


def __getattr__(name):
    if name in _WHERE:
        return getattr(import_module(_WHERE[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
