"""Scenarios (docs/formats.md, "Scenarios"): what the biped is asked to do and what goes wrong."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

from pydantic import Field, PrivateAttr, field_validator, model_validator

from lnhd_cli import yamlio
from lnhd_cli.errors import RobotError, ScenarioError, shown_name
from lnhd_cli.fuzzy.numbers import format_number
from lnhd_cli.robot.biped import Robot, load_robot
from lnhd_cli.robot.gait import check_gait
from lnhd_cli.shipped import shipped_root
from lnhd_cli.yamlio import StrictModel

DEFAULT_ROBOT = shipped_root() / "robots" / "urdf" / "biped.urdf"


class Gait(StrictModel):
    """Footsteps: how many, how long (m), how fast (s) and how high the swing foot rises (m)."""

    steps: int = Field(8, ge=0, le=200)
    step_length: float = Field(0.05, ge=-0.1, le=0.1)
    step_time: float = Field(0.5, gt=0.2, le=3.0)
    double_support: float = Field(0.1, ge=0.02, le=1.0)
    step_height: float = Field(0.025, ge=0.0, le=0.08)

    @model_validator(mode="after")
    def _phases(self):
        if self.double_support >= self.step_time:
            raise ValueError("double_support must be shorter than step_time")
        return self


class Physics(StrictModel):
    """The simulated world: timestep (s), ground friction, ground slope (degrees, uphill positive)."""

    timestep: float = Field(1.0 / 240.0, gt=0.0005, le=0.01)
    friction: float = Field(1.0, gt=0.0, le=5.0)
    slope_deg: float = Field(0.0, ge=-10.0, le=10.0)


# physical bounds (docs/formats.md, "Scenarios"): beyond them the biped is not the subject,
# and the simulation's numbers overflow (an offset of 1e300 m gives NaN in every figure)
MAX_OFFSET = 1.0  # m, a payload's distance from the trunk's origin along each axis
MAX_FORCE = 1000.0  # N, each component of a push (the biped weighs 40 N)
Offset = Annotated[float, Field(ge=-MAX_OFFSET, le=MAX_OFFSET)]
Force = Annotated[float, Field(ge=-MAX_FORCE, le=MAX_FORCE)]


class Payload(StrictModel):
    """A mass (kg) fixed to the trunk at ``offset`` (m, trunk frame), unknown to the gait planner."""

    mass: float = Field(0.0, ge=0.0, le=3.0)
    offset: tuple[Offset, Offset, Offset] = (0.0, 0.0, 0.0)


class Push(StrictModel):
    """An external force (N, world frame) on a link from ``at`` for ``duration`` s."""

    at: float = Field(ge=0.0, le=600.0)
    duration: float = Field(gt=0.0, le=5.0)
    force: tuple[Force, Force, Force]
    link: str = "trunk"


class SensorNoise(StrictModel):
    """Gaussian noise (standard deviation, m) added to the measured ZMP."""

    zmp_std: float = Field(0.0, ge=0.0, le=0.05)


class Scenario(StrictModel):
    """Every field optional; the defaults are a short straight walk on flat ground."""

    lnhd: int = 1
    robot: str = str(DEFAULT_ROBOT)
    gait: Gait = Gait()
    duration: float = Field(7.0, gt=0.0, le=600.0)
    physics: Physics = Physics()
    payload: Payload = Payload()
    pushes: list[Push] = []
    sensor_noise: SensorNoise = SensorNoise()
    seed: int = Field(0, ge=0)
    control_rate: int = Field(60, ge=10, le=1000, validate_default=True,
                              description="balance controller ticks per second")
    # the robot loaded and the gait checked against it, with what they were made from: a
    # copy with another robot or gait checks again
    _biped: tuple | None = PrivateAttr(default=None)

    def __eq__(self, other) -> bool:  # the same fields: the loaded robot is a cache
        return isinstance(other, Scenario) and self.model_dump() == other.model_dump()

    @property
    def biped(self) -> Robot:
        """The robot this scenario walks (:func:`lnhd_cli.robot.biped.load_robot` of
        ``robot``), its legs checked able to walk the gait (:func:`lnhd_cli.robot.gait.check_gait`):
        loaded and checked once per scenario."""
        key = (self.robot, self.gait)
        if self._biped is None or self._biped[0] != key:
            robot = load_robot(self.robot)
            check_gait(self, robot)
            self._biped = (key, robot)
        return self._biped[1]

    @field_validator("lnhd")
    @classmethod
    def _version(cls, value):
        if value != 1:
            raise ValueError("only format version 1 is known")
        return value

    @field_validator("control_rate")
    @classmethod
    def _whole_physics_steps(cls, value, info):
        """A control tick is a whole number of physics steps: any other rate would be run
        at the nearest one that is (100 Hz at 120 Hz on 240 Hz physics), without a word."""
        physics = info.data.get("physics")
        if physics is not None and not ticks_whole_steps(value, physics.timestep):
            rates = [r for r in range(10, 1001) if ticks_whole_steps(r, physics.timestep)]
            physics_rate = format_number(round(1.0 / physics.timestep, 6))
            fits = (f"use one of {', '.join(map(str, rates))}" if rates else
                    "no rate from 10 to 1000 Hz does: make physics.timestep 1/N s")
            raise ValueError(f"{value} Hz is not a whole number of physics steps "
                             f"({physics_rate} Hz): {fits}")
        return value

    def with_changes(self, **changes) -> "Scenario":
        """A validated copy with some top-level fields replaced."""
        return Scenario.model_validate({**self.model_dump(), **changes})


def ticks_whole_steps(rate: int, timestep: float) -> bool:
    """Whether a control tick of 1/``rate`` s is a whole number of physics steps."""
    steps = round(1.0 / (rate * timestep))
    return steps >= 1 and abs(steps * rate * timestep - 1.0) <= 1e-6


def load_scenario(text: str | None, file: str = "<scenario>", base_dir: Path | None = None) -> Scenario:
    """A scenario from YAML text (None, or nothing but comments: the defaults); relative
    robot paths resolve against the scenario file's folder. The robot must be a biped
    (:func:`lnhd_cli.robot.biped.load_robot`) able to walk the gait."""
    if text is None or not text.strip():
        return Scenario()
    data, marks = yamlio.load_with_marks(text, file=file, error=ScenarioError, allow_empty=True)
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ScenarioError("a scenario is a mapping (lnhd: 1, gait: ...)", file=file, line=1, column=1)
    scenario = yamlio.validate(Scenario, data, marks, file=file, error=ScenarioError)
    robot = Path(scenario.robot)
    if not robot.is_absolute() and "robot" in data:
        robot = (base_dir or Path.cwd()) / robot
    line, column = yamlio.locate(marks, ("robot",)) if "robot" in data else (None, None)
    if not robot.exists():
        raise ScenarioError(f"robot: no such file: {shown_name(str(robot))}", file=file, line=line,
                            column=column)
    try:  # the whole robot is checked here, before any work: errors point at `robot:`
        links = load_robot(robot).pushable_links
    except RobotError as exc:
        if exc.file is not None:  # located in the robot's own file
            raise
        raise RobotError(exc.message, file=file, line=line, column=column) from None
    for index, push in enumerate(scenario.pushes):
        if push.link not in links:
            line, column = yamlio.locate(marks, ("pushes", index, "link"))
            raise ScenarioError(f"pushes: unknown link '{push.link}': links are {', '.join(links)}",
                                file=file, line=line, column=column)
    scenario = scenario.model_copy(update={"robot": str(robot.resolve())})
    try:
        scenario.biped  # noqa: B018 (loads the robot and checks the gait: errors located here)
    except ScenarioError as exc:  # a gait field the robot's legs cannot do: point at it
        exc.file = file
        exc.line, exc.column = yamlio.locate(marks, exc.path)
        raise
    return scenario

