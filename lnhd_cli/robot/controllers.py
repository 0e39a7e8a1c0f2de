"""Balance controllers: the hip shifts (sagittal, frontal) from an observation.

- ``none``: no correction;
- ``fuzzy``: any number of balance rule bases (see :mod:`lnhd_cli.robot.channels`),
  each evaluated by the project's engine (single-sample path) on the channels it
  names, every control tick; each drives the plane its output names, and the
  outputs of rule bases driving one plane add; where no rule fires a rule base
  gives 0;
- ``demo``: the analytic controller standing for the human demonstrator (see
  :class:`DemoController`).
"""

from __future__ import annotations

import numpy as np

from lnhd_cli.errors import InputError
from lnhd_cli.fuzzy.engine import Engine
from lnhd_cli.fuzzy.rulebase import RuleBase
from lnhd_cli.robot.channels import CHANNELS, Wiring

CONTROLLERS = ("fuzzy", "none", "demo")


class NoController:
    """No correction: both hip shifts 0 (the baseline walk)."""

    name = "none"

    def reset(self):
        pass

    def __call__(self, obs) -> tuple[float, float]:
        return 0.0, 0.0


MAX_PARTS = 16  # rule bases whose engine and wiring are kept for the next controller
_PARTS: dict[str, tuple[Engine, Wiring]] = {}


def _engine_and_wiring(base: RuleBase) -> tuple[Engine, Wiring]:
    """The engine and wiring of ``base``, remembered by its content (its JSON costs a
    fiftieth of an engine): training walks its fixed rule bases again and again, and
    every walk of a benchmark loads the same files. The engine's memory of answers is
    a cache of its own outputs, so sharing it changes nothing."""
    try:
        key = base.model_dump_json()
    except ValueError:  # a meta value JSON cannot hold: not remembered
        return Engine(base), Wiring.of(base)
    known = _PARTS.get(key)
    if known is None:
        known = Engine(base), Wiring.of(base)
        if len(_PARTS) >= MAX_PARTS:
            del _PARTS[next(iter(_PARTS))]  # the oldest
        _PARTS[key] = known
    return known


class FuzzyController:
    """Balance rule bases wired to the observation channels; outputs per plane add."""

    name = "fuzzy"

    def __init__(self, rule_bases: list[RuleBase]):
        if not rule_bases:
            raise InputError("the fuzzy controller needs at least one balance rule base")
        self.rule_bases = list(rule_bases)
        self.parts = [_engine_and_wiring(base) for base in self.rule_bases]
        self._channels = CHANNELS.reader()

    def reset(self):
        self._channels = CHANNELS.reader()  # channels that keep state start the walk afresh

    def __call__(self, obs) -> tuple[float, float]:
        return self.command(self._channels.values(obs))

    def command(self, channels) -> tuple[float, float]:
        """The hip shifts (sagittal, frontal) for one vector of channel values (``CHANNELS``'
        order), each plane the sum of its rule bases' outputs."""
        shift = [0.0, 0.0]
        for engine, wiring in self.parts:
            inputs, sign = wiring.inputs(channels)
            value = engine.evaluate_one(*inputs)
            if value == value:  # NaN: no rule fired, no correction from this rule base
                shift[wiring.plane] += sign * value
        return shift[0], shift[1]


class DemoController:
    """The demonstrator: a hand-tuned analytic balance law.

    shift = gain_e * error + gain_d * change of error, per plane, bounded: a PD law
    on the ZMP error with the non-minimum-phase sign: moving the hip towards the
    side the ZMP ran to pulls the ZMP back at once (docs/biped.md).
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


def make_controller(kind: str, rules: list[RuleBase] | None = None,
                    scale: tuple[float, float] = (1.0, 1.0)):
    """The controller ``kind`` (fuzzy, none, demo); only ``fuzzy`` takes rule bases; the
    demonstrator's bounds (m) scale with the robot's sole (``Robot.scale``)."""
    if kind not in CONTROLLERS:
        raise InputError(f"unknown controller '{kind}': use fuzzy, none or demo")
    if kind != "fuzzy" and rules:
        raise InputError(f"are for the fuzzy controller; the {kind} controller takes none",
                         field="rules")
    if kind == "none":
        return NoController()
    if kind == "demo":
        if tuple(scale) == (1.0, 1.0):
            return DemoController()
        return DemoController(limit=(0.01 * scale[0], 0.008 * scale[1]))
    return FuzzyController(rules or [])
