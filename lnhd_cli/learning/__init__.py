"""Fuzzy reinforcement learning on the biped: the actor (ASN), the agent (SAM, critic,
update), the trainer and the pipeline. See docs/learning.md.

Names are imported on first use, so importing the package costs nothing.
"""

from lnhd_cli import _lazy_exports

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

__getattr__ = _lazy_exports(_WHERE, __name__)
