"""What a balance rule base may read and what it drives: the observation channels.

A balance rule base is a DR rule base whose inputs are named observation
channels and whose output's name says which plane it drives. The channels live
in one registry, :data:`CHANNELS`; the gymnasium environment's observation
(order and bounds), the DD and ID logs of a walk (their columns), the balance
controller's wiring, the learner, and the balance checks and schema of ``lnhd check``
and ``lnhd schema`` all read it. The shipped channels:

| channel | what it reads |
| --- | --- |
| ``X``, ``Y`` | the ZMP error x_zmp - x_zmp_desired (sagittal), y_zmp - y_zmp_desired (frontal), m |
| ``DX``, ``DY`` | their change over one control tick, m |
| ``phase`` | the fraction of the current step: 0 when its double support begins, towards 1 at the next step's; ``STANDING_PHASE`` (-1) while the robot stands |
| ``foot`` | the current step's support foot: 1 left, -1 right, 0 standing |
| ``IX``, ``IY`` | leaky integrals of X and Y, time constant ``INTEGRAL_TIME`` (1 s), m s |

A channel is computed at every control tick from the walker's
:class:`~lnhd_cli.robot.walker.Observation`. A channel that keeps state over a
walk (a leaky integral, a filter) gives a ``start`` that makes a fresh reader at
the start of every walk; the reader then sees every tick of that walk in order.
Adding a channel is one :class:`Channel` in ``_SHIPPED`` below; docs/extending.md
("A new observation channel") works one through.

Outputs: ``swing`` is the sagittal hip shift, ``sway`` the frontal one (m).
Several rule bases may drive one plane: their outputs add. An output declared
``mirror: foot`` is written for steps on the left foot; on steps on the right
foot the controller reflects the frontal plane: the channels marked
``mirrored`` (``Y`` and ``DY``) enter with their sign changed and the output
leaves with its sign changed.
"""

from __future__ import annotations

from collections.abc import Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Callable, Iterable, Iterator

import numpy as np

from lnhd_cli.fuzzy.rulebase import RuleBase

STANDING_PHASE = -1.0  # what the phase channel reads while the robot stands
OBS_LIMIT = 0.2  # m, bound of the observed ZMP errors and their changes
PLANE_OUTPUTS = {"swing": "sagittal", "sway": "frontal"}
PLANES = ("sagittal", "frontal")

Reader = Callable[[object], float]  # an Observation -> the channel's value at that tick
INTEGRAL_TIME = 1.0  # s, the time constant of the leaky integrals IX and IY


@dataclass(frozen=True)
class Channel:
    """One observation channel: a name a balance rule base may give as an input.

    Give ``read`` (the value at a tick, from the tick's observation alone) or, for
    a channel that keeps state over a walk, ``start`` (called at the start of every
    walk; returns that walk's ``read``, which is then called on every tick in order).
    """

    name: str
    unit: str  # "" for a pure number
    low: float  # bounds of the gymnasium observation (values beyond are clipped there)
    high: float
    description: str
    read: Reader | None = None
    start: Callable[[], Reader] | None = None
    plane: str | None = None  # the plane whose columns it joins in DD and ID logs; None: after both
    mirrored: bool = False  # a `mirror: foot` rule base reads it with its sign changed on right-foot steps
    logged_next: bool = False  # an ID log records it, the command, then its next tick's value (NAME_next)

    def __post_init__(self):
        if (self.read is None) == (self.start is None):
            raise ValueError(f"channel {self.name}: give read or start, one of them")
        if self.plane is not None and self.plane not in PLANES:
            raise ValueError(f"channel {self.name}: plane must be sagittal, frontal or None")
        if not self.low < self.high:
            raise ValueError(f"channel {self.name}: low must be below high")

    @property
    def a_length(self) -> bool:
        """Is it a length (its unit metres, times or over something: m, m s, m/s)? A start
        for another robot scales it with the plane's sole (knowledge/start.py)."""
        return self.unit.split(" ")[0].split("/")[0] == "m"

    def reader(self) -> Reader:
        """A reader for one walk: ``read`` itself, or a fresh one from ``start``."""
        return self.read if self.start is None else self.start()

    @property
    def summary(self) -> str:
        """The description with its unit, as the balance schema states it."""
        return f"{self.description}, {self.unit}" if self.unit else self.description


class ChannelReader:
    """The channels of one walk, tick by tick: ``reader(obs)`` is the vector of every
    registered channel, in the registry's order."""

    def __init__(self, channels: Iterable[Channel]):
        self._reads = [channel.reader() for channel in channels]

    def __call__(self, obs) -> np.ndarray:
        return np.array(self.values(obs), dtype=float)

    def values(self, obs) -> list:
        """The same values as a list (the controller's per-tick read, without an array)."""
        return [read(obs) for read in self._reads]


class ChannelRegistry(Mapping):
    """The observation channels by name, in the order of the observation vector."""

    def __init__(self, channels: Iterable[Channel] = ()):
        self._channels: dict[str, Channel] = {}
        for channel in channels:
            self.register(channel)

    def __getitem__(self, name: str) -> Channel:
        return self._channels[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._channels)

    def __len__(self) -> int:
        return len(self._channels)

    def register(self, channel: Channel) -> Channel:
        """Add a channel at the end of the vector (a name may be registered once)."""
        if channel.name in self._channels:
            raise ValueError(f"channel {channel.name} is registered already")
        self._channels[channel.name] = channel
        return channel

    def unregister(self, name: str) -> None:
        del self._channels[name]

    @contextmanager
    def extended(self, *channels: Channel):
        """The registry with ``channels`` added for the ``with`` block (tests, experiments)."""
        for channel in channels:
            self.register(channel)
        try:
            yield self
        finally:
            for channel in channels:
                self._channels.pop(channel.name, None)

    @property
    def names(self) -> list[str]:
        return list(self._channels)

    def index(self, name: str) -> int:
        """The place of channel ``name`` in the observation vector."""
        return self.names.index(name)

    def lengths(self, plane: str) -> tuple[str, ...]:
        """The names in metres of ``plane``: its channels that are lengths
        (:attr:`Channel.a_length`) and its output (a hip shift in m)."""
        outputs = tuple(out for out, p in PLANE_OUTPUTS.items() if p == plane)
        return tuple(name for name, c in self._channels.items()
                     if c.plane == plane and c.a_length) + outputs

    @property
    def mirrored(self) -> tuple[str, ...]:
        """The channels a ``mirror: foot`` output reflects."""
        return tuple(name for name, c in self._channels.items() if c.mirrored)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(low, high) of the observation vector, float32 as gymnasium's Box takes them."""
        return (np.array([c.low for c in self._channels.values()], dtype=np.float32),
                np.array([c.high for c in self._channels.values()], dtype=np.float32))

    def reader(self) -> ChannelReader:
        """A reader for one walk (stateful channels start afresh)."""
        return ChannelReader(self._channels.values())

    def of_walk(self, observations) -> np.ndarray:
        """(T, n): the channels of a whole walk's observations, read in order by a fresh reader."""
        read = self.reader()
        return np.array([read(obs) for obs in observations], dtype=float).reshape(
            len(observations), len(self))


class LeakyIntegral:
    """The leaky integral of one plane's ZMP error over the walk so far, m s: a new one per
    walk. dI/dt = e - I / tau, stepped once per control tick: a constant error e gives
    I -> tau e, so with tau = 1 s the value reads as the error of the last second or so
    (m). Where the ZMP is not measured the walker holds the last error, and so does I."""

    def __init__(self, plane: int, tau: float = INTEGRAL_TIME):
        self.plane, self.tau, self.value, self.time = plane, tau, 0.0, 0.0

    def __call__(self, obs) -> float:
        dt, self.time = obs.time - self.time, obs.time
        self.value += dt * (obs.zmp_error[self.plane] - self.value / self.tau)
        return self.value


_SHIPPED = [
    Channel("X", "m", -OBS_LIMIT, OBS_LIMIT, "sagittal ZMP error",
            read=lambda obs: obs.zmp_error[0], plane="sagittal", logged_next=True),
    Channel("DX", "m", -OBS_LIMIT, OBS_LIMIT, "change of X over one control tick",
            read=lambda obs: obs.zmp_error_change[0], plane="sagittal"),
    Channel("Y", "m", -OBS_LIMIT, OBS_LIMIT, "frontal ZMP error",
            read=lambda obs: obs.zmp_error[1], plane="frontal", mirrored=True, logged_next=True),
    Channel("DY", "m", -OBS_LIMIT, OBS_LIMIT, "change of Y over one control tick",
            read=lambda obs: obs.zmp_error_change[1], plane="frontal", mirrored=True),
    Channel("phase", "", STANDING_PHASE, 1.0,
            f"fraction of the current step (0 to 1); {STANDING_PHASE:g} while standing",
            read=lambda obs: obs.phase),
    Channel("foot", "", -1.0, 1.0, "the current step's support foot: 1 left, -1 right, 0 standing",
            read=lambda obs: obs.foot),
    # last, so that every earlier channel keeps its place in the observation vector
    Channel("IX", "m s", -OBS_LIMIT, OBS_LIMIT, f"leaky integral of X, time constant "
            f"{INTEGRAL_TIME:g} s", start=lambda: LeakyIntegral(0), plane="sagittal"),
    Channel("IY", "m s", -OBS_LIMIT, OBS_LIMIT, f"leaky integral of Y, time constant "
            f"{INTEGRAL_TIME:g} s", start=lambda: LeakyIntegral(1), plane="frontal"),
]
CHANNELS = ChannelRegistry(_SHIPPED)


def log_layout(kind: str) -> list[tuple[str, str, int]]:
    """The columns of a walk's DD or ID log as (column, what, index): ``what`` is
    ``channel`` (channel ``index`` at the tick), ``command`` (the hip shift of plane
    ``index``) or ``next`` (channel ``index`` at the next tick).

    Per plane, its channels (DD: all of them; ID: those ``logged_next``), the plane's
    command and (ID) the next values; then the channels of no plane.
    """
    channels = list(CHANNELS.values())
    outputs = {plane: out for out, plane in PLANE_OUTPUTS.items()}
    layout = []
    for p, plane in enumerate(PLANES):
        mine = [(c.name, i) for i, c in enumerate(channels) if c.plane == plane
                and (kind == "DD" or c.logged_next)]
        layout += [(name, "channel", i) for name, i in mine] + [(outputs[plane], "command", p)]
        if kind == "ID":
            layout += [(f"{name}_next", "next", i) for name, i in mine]
    layout += [(c.name, "channel", i) for i, c in enumerate(channels) if c.plane is None]
    return layout


def log_columns(kind: str) -> list[str]:
    """The column names of a walk's DD or ID log (see :func:`log_layout`)."""
    return [name for name, _, _ in log_layout(kind)]


def check_balance_rule_base(base: RuleBase) -> None:
    """Raise a located error unless ``base`` can drive the biped."""
    if base.kind != "DR":
        raise base.error(f"{base.name} is an {base.kind} rule base: a balance controller "
                         "needs DR rules", ("kind",))
    for name in base.input_names:
        if name not in CHANNELS:
            raise base.error(f"input {name} is not an observation channel: channels are "
                             f"{', '.join(CHANNELS)}", ("inputs", name))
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
    side: int  # index of the channel whose sign says the step is on the right foot (mirror)

    @classmethod
    def of(cls, base: RuleBase) -> "Wiring":
        """The wiring of a balance rule base (checked: a located error if it cannot drive)."""
        check_balance_rule_base(base)
        mirrored = base.output.mirror == "foot"
        return cls(tuple(CHANNELS.index(n) for n in base.input_names),
                   PLANES.index(PLANE_OUTPUTS[base.output.name]), mirrored,
                   tuple(-1.0 if mirrored and CHANNELS[n].mirrored else 1.0
                         for n in base.input_names),
                   CHANNELS.index(base.output.mirror) if mirrored else -1)

    def inputs(self, channels) -> tuple[tuple[float, ...], float]:
        """The rule base's inputs from a channel vector, and the sign its output takes."""
        if self.mirrored and channels[self.side] < 0:  # a step on the right foot
            return tuple(channels[c] * r for c, r in zip(self.channels, self.reflect)), -1.0
        return tuple(channels[c] for c in self.channels), 1.0


def balance_json_schema() -> dict:
    """The rule-base JSON Schema narrowed to balance rule bases: channel inputs, plane outputs."""
    from lnhd_cli.fuzzy.rulebase import rule_base_json_schema

    schema = rule_base_json_schema()
    schema["title"] = "lnhd balance rule base (format v1)"
    props = schema["properties"]
    props["kind"] = {"const": "DR"}
    props["inputs"]["propertyNames"] = {"enum": CHANNELS.names}
    props["inputs"]["description"] = "Observation channels: " + "; ".join(
        f"{name}: {channel.summary}" for name, channel in CHANNELS.items())
    props["outputs"]["propertyNames"] = {"enum": list(PLANE_OUTPUTS)}
    props["outputs"]["description"] = "swing drives the sagittal hip shift, sway the frontal one (m)"
    return schema
