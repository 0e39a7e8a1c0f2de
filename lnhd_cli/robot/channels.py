"""What a balance rule base may read and what it drives.

A balance rule base is a DR rule base whose inputs are named observation
channels and whose output's name says which plane it drives:

| channel | what it reads |
| --- | --- |
| ``X``, ``Y`` | the ZMP error x_zmp - x_zmp_desired (sagittal), y_zmp - y_zmp_desired (frontal), m |
| ``DX``, ``DY`` | their change over one control tick, m |
| ``phase`` | the fraction of the current step: 0 when its double support begins, towards 1 at the next step's; ``STANDING_PHASE`` (-1) while the robot stands |
| ``foot`` | the current step's support foot: 1 left, -1 right, 0 standing |

Outputs: ``swing`` is the sagittal hip shift, ``sway`` the frontal one (m).
Several rule bases may drive one plane: their outputs add. An output declared
``mirror: foot`` is written for steps on the left foot; on steps on the right
foot the controller reflects the frontal plane: ``Y`` and ``DY`` enter with
their sign changed and the output leaves with its sign changed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lnhd_cli.fuzzy.rulebase import MIRRORED_INPUTS, RuleBase

STANDING_PHASE = -1.0  # what the phase channel reads while the robot stands

CHANNELS = {
    "X": "sagittal ZMP error, m",
    "DX": "change of X over one control tick, m",
    "Y": "frontal ZMP error, m",
    "DY": "change of Y over one control tick, m",
    "phase": f"fraction of the current step (0 to 1); {STANDING_PHASE:g} while standing",
    "foot": "the current step's support foot: 1 left, -1 right, 0 standing",
}
CHANNEL_NAMES = list(CHANNELS)
PLANE_OUTPUTS = {"swing": "sagittal", "sway": "frontal"}
PLANES = ("sagittal", "frontal")


def channel_vector(obs) -> np.ndarray:
    """The channels of an observation, in ``CHANNEL_NAMES`` order."""
    return np.array([obs.zmp_error[0], obs.zmp_error_change[0], obs.zmp_error[1],
                     obs.zmp_error_change[1], obs.phase, obs.foot], dtype=float)


def check_balance_rule_base(base: RuleBase) -> None:
    """Raise a located error unless ``base`` can drive the biped."""
    if base.kind != "DR":
        raise base.error(f"{base.name} is an {base.kind} rule base: a balance controller "
                         "needs DR rules", ("kind",))
    for name in base.input_names:
        if name not in CHANNELS:
            raise base.error(f"input {name} is not an observation channel: channels are "
                             f"{', '.join(CHANNEL_NAMES)}", ("inputs", name))
    out = base.output.name
    if out not in PLANE_OUTPUTS:
        raise base.error(f"output {out} drives no plane: balance outputs are swing (sagittal) "
                         "and sway (frontal)", ("outputs", out))
    if base.output.mirror == "foot" and PLANE_OUTPUTS[out] != "frontal":
        raise base.error(f"mirror: foot reflects the frontal plane; {out} is sagittal",
                         ("outputs", out, "mirror"))


@dataclass(frozen=True)
class Wiring:
    """How one balance rule base is connected: which channels, which plane, mirrored or not."""

    channels: tuple[int, ...]  # index into the channel vector, per input
    plane: int  # 0 sagittal, 1 frontal
    mirrored: bool
    reflect: tuple[float, ...]  # per input: -1 where a mirror reflects it, else 1

    @classmethod
    def of(cls, base: RuleBase) -> "Wiring":
        """The wiring of a balance rule base (checked: a located error if it cannot drive)."""
        check_balance_rule_base(base)
        mirrored = base.output.mirror == "foot"
        return cls(tuple(CHANNEL_NAMES.index(n) for n in base.input_names),
                   PLANES.index(PLANE_OUTPUTS[base.output.name]), mirrored,
                   tuple(-1.0 if mirrored and n in MIRRORED_INPUTS else 1.0
                         for n in base.input_names))

    def inputs(self, channels) -> tuple[tuple[float, ...], float]:
        """The rule base's inputs from a channel vector, and the sign its output takes."""
        if self.mirrored and channels[5] < 0:  # a step on the right foot
            return tuple(channels[c] * r for c, r in zip(self.channels, self.reflect)), -1.0
        return tuple(channels[c] for c in self.channels), 1.0


def balance_json_schema() -> dict:
    """The rule-base JSON Schema narrowed to balance rule bases: channel inputs, plane outputs."""
    from lnhd_cli.fuzzy.rulebase import rule_base_json_schema

    schema = rule_base_json_schema()
    schema["title"] = "lnhd balance rule base (format v1)"
    props = schema["properties"]
    props["kind"] = {"const": "DR"}
    props["inputs"]["propertyNames"] = {"enum": CHANNEL_NAMES}
    props["inputs"]["description"] = "Observation channels: " + "; ".join(
        f"{name}: {what}" for name, what in CHANNELS.items())
    props["outputs"]["propertyNames"] = {"enum": list(PLANE_OUTPUTS)}
    props["outputs"]["description"] = "swing drives the sagittal hip shift, sway the frontal one (m)"
    return schema
