"""Fuzzy reinforcement learning on the biped: the actor (ASN), the agent (SAM, critic,
update) and the trainer. See docs/learning.md.

Names are imported on first use, so importing the package costs nothing.
"""

from lnhd_cli import _lazy_exports

_WHERE = {
    "RuleBaseActor": "lnhd_cli.learning.actor",
    "Agent": "lnhd_cli.learning.garic",
    "LearnerSettings": "lnhd_cli.learning.garic",
    "ResponseModel": "lnhd_cli.learning.garic",
    "GaricLearner": "lnhd_cli.learning.garic",
    "Learner": "lnhd_cli.learning.learner",
    "LEARNERS": "lnhd_cli.learning.learner",
    "FixedRules": "lnhd_cli.learning.learner",
    "Task": "lnhd_cli.learning.learner",
    "Proposal": "lnhd_cli.learning.learner",
    "TrainingWalk": "lnhd_cli.learning.learner",
    "Trainer": "lnhd_cli.learning.train",
    "TrainingOptions": "lnhd_cli.learning.train",
    "build_trainer": "lnhd_cli.learning.train",
    "Callback": "lnhd_cli.learning.train",
    "evaluate": "lnhd_cli.learning.train",
}
__all__ = list(_WHERE)

__getattr__ = _lazy_exports(_WHERE, __name__)
