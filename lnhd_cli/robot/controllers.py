"""Balance controllers: the hip shifts (sagittal, frontal) from an observation.

- ``none``: no correction;
- ``fuzzy``: the sagittal and frontal rule bases, evaluated by the project's
  engine (single-sample path) on (X, DX) and (Y, DY) every control tick; where
  no rule fires the shift is 0;
- ``demo``: the analytic controller standing for the human demonstrator (see
  :class:`DemoController`).
"""

from __future__ import annotations

import numpy as np

from lnhd_cli.errors import InputError
from lnhd_cli.fuzzy.engine import Engine
from lnhd_cli.fuzzy.rulebase import RuleBase


class NoController:
    name = "none"

    def reset(self):
        pass

    def __call__(self, obs) -> tuple[float, float]:
        return 0.0, 0.0


class FuzzyController:
    """Two rule bases, one per plane: inputs (X, DX) and (Y, DY), output a hip shift in m."""

    name = "fuzzy"

    def __init__(self, sagittal: RuleBase, frontal: RuleBase):
        for base, plane in ((sagittal, "sagittal"), (frontal, "frontal")):
            if base.kind != "DR" or len(base.inputs) != 2:
                raise InputError(f"the {plane} rule base {base.name} must be a DR rule base with "
                                 f"two inputs (error, change of error); it has "
                                 f"{', '.join(base.inputs)}")
        self.sagittal, self.frontal = Engine(sagittal), Engine(frontal)

    def reset(self):
        pass

    def __call__(self, obs) -> tuple[float, float]:
        x = self.sagittal.evaluate_one(obs.zmp_error[0], obs.zmp_error_change[0])
        y = self.frontal.evaluate_one(obs.zmp_error[1], obs.zmp_error_change[1])
        return (0.0 if x != x else x), (0.0 if y != y else y)


class DemoController:
    """The demonstrator: a hand-tuned analytic balance law.

    shift = gain_e * error + gain_d * change of error, per plane, bounded: a PD law
    on the ZMP error with the non-minimum-phase sign (DESIGN.md section 2): moving
    the hip towards the side the ZMP ran to pulls the ZMP back at once.
    """

    name = "demo"

    def __init__(self, gain_error=(0.4, 0.6), gain_change=(0.0, 0.0), limit=(0.01, 0.008)):
        self.gain_error = np.asarray(gain_error)
        self.gain_change = np.asarray(gain_change)
        self.limit = np.asarray(limit)

    def reset(self):
        pass

    def __call__(self, obs) -> tuple[float, float]:
        shift = self.gain_error * obs.zmp_error + self.gain_change * obs.zmp_error_change
        shift = np.clip(shift, -self.limit, self.limit)
        return float(shift[0]), float(shift[1])


def make_controller(kind: str, rules: list[RuleBase] | None = None):
    if kind == "none":
        return NoController()
    if kind == "demo":
        return DemoController()
    if kind == "fuzzy":
        if not rules or len(rules) != 2:
            raise InputError("--controller fuzzy needs two --rules: sagittal first, then frontal")
        return FuzzyController(*rules)
    raise InputError(f"unknown controller '{kind}': use fuzzy, none or demo")
