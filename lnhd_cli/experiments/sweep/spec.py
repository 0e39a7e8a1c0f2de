"""The sweep file: its schema, and :func:`load_sweep`, which reads it with every file it names.

The grid's dimensions are the sources, the fusion operators, one per number that an
operator declares (:mod:`lnhd_cli.knowledge.fusion_operators`: ``alpha`` for wavg), the seeds,
the feedback and the training scenarios (``train``, when it is a list).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Literal

from pydantic import AfterValidator, Field, create_model, model_validator

from lnhd_cli import yamlio
from lnhd_cli.artifacts import read_text
from lnhd_cli.errors import InputError, SweepError
from lnhd_cli.knowledge.fusion_operators import declared_parameters, get_operator
from lnhd_cli.knowledge.start import DEMONSTRATION, EXPERT_SOURCES, SOURCES
from lnhd_cli.learning.learner import DEFAULT_LEARNER
from lnhd_cli.experiments.sweep.grid import size, swept_parameters
from lnhd_cli.robot.scenario import Scenario
from lnhd_cli.shipped import shipped_path
from lnhd_cli.yamlio import StrictModel

FEEDBACKS = ("fuzzy", "numeric")
MAX_POINTS = 10000  # a larger grid is refused unless the file says max_points


def _checked_operator(name: str) -> str:
    """The operator's own name (aliases resolved); a ValueError is what pydantic locates."""
    try:
        operator = get_operator(name)
    except InputError as exc:
        raise ValueError(exc.message) from None
    swept = swept_parameters()
    for p in operator.parameters:
        if p.required and p.name not in swept:
            raise ValueError(f"{operator.name} needs {p.name}, which a sweep does not give: "
                             "use wavg or a mean")
    return operator.name


class _GridDimensions(StrictModel):
    def duplicate(self) -> tuple[str, int] | None:
        """(dimension, index) of the first value given twice in one dimension, if any."""
        for name in type(self).model_fields:
            seen = set()
            for index, value in enumerate(getattr(self, name)):
                if value in seen:
                    return name, index
                seen.add(value)
        return None


def _grid_model() -> type[_GridDimensions]:
    """The ``sweep:`` mapping: a list of values per dimension, one dimension per swept
    parameter of the operators (its bounds and default from the declaration)."""
    users = declared_parameters()
    dimensions = {"op": (list[Annotated[str, AfterValidator(_checked_operator)]],
                         Field(["wavg"], min_length=1))}
    for name in swept_parameters():
        p = users[name][0][1]
        dimensions[name] = (list[Annotated[float, Field(ge=p.low, le=p.high)]],
                            Field([p.default], min_length=1))
    dimensions.update(
        sources=(list[Literal[SOURCES]], Field(["both"], min_length=1)),
        seed=(list[Annotated[int, Field(ge=0)]], Field([0], min_length=1)),
        feedback=(list[Literal[FEEDBACKS]], Field(["fuzzy"], min_length=1)))
    return create_model("Grid", __base__=_GridDimensions, **dimensions)


Grid = _grid_model()


class Quick(StrictModel):
    """What ``quick`` changes besides shortening every scenario."""

    sweep: Grid | None = None
    trials: int | None = Field(None, ge=0, le=10000)


class SweepFile(StrictModel):
    lnhd: int = 1
    sweep: Grid = Grid()
    trials: int = Field(25, ge=0, le=10000)
    train: str | Annotated[list[str], Field(min_length=1)] | None = None
    evaluate: list[str] = Field(min_length=1)
    learn: Literal["phase", "all"] = "phase"
    # the learner by its registered name (lnhd train --learner), and its settings that differ
    # from its defaults (--set); a mapping as learner: is the default learner's settings
    learner: str | dict | None = None
    settings: dict | None = None
    experts: dict[str, str] | None = Field(None, min_length=1)
    demonstration: str | None = None
    evaluation: str | None = None
    quick: Quick | None = None
    max_points: int = Field(MAX_POINTS, ge=1)  # the largest grid the file may ask for

    @model_validator(mode="after")
    def _version(self):
        if self.lnhd != 1:
            raise ValueError("only format version 1 is known")
        return self


@dataclass
class Sweep:
    """A loaded sweep file: the grid, its scenarios and knowledge, ready to make points
    (:mod:`lnhd_cli.experiments.sweep.grid`)."""

    file: str
    spec: SweepFile
    learner: str  # the registered learner every point trains with
    learner_changes: dict | None  # its settings that differ from its defaults (None: none)
    train: dict[str, Scenario]
    evaluate: dict[str, Scenario]
    parts: list  # the start's parts (lnhd_cli.knowledge.start.StartPart), fused per point
    evaluation_text: str
    robots: dict[str, str]  # robot path -> URDF text, for points that run elsewhere
    inputs: dict[str, str] = field(default_factory=dict)  # role -> path, for the manifest
    _starts: dict[tuple, list[str]] = field(default_factory=dict, repr=False)

    @property
    def trials(self) -> int:
        return self.spec.trials

    def start(self, sources: str, op: str | None, params: dict) -> list[str]:
        """The start of a point as YAML texts: built once per (sources, op, parameters)."""
        from lnhd_cli.knowledge.start import start_rule_bases

        key = (sources, op, tuple(sorted(params.items())))
        if key not in self._starts:
            fusion = {"op": op, **params} if sources == "both" else {}
            self._starts[key] = [b.to_yaml() for b in start_rule_bases(self.parts, sources,
                                                                       **fusion)]
        return self._starts[key]


class _Reader:
    """The files a sweep file names, read relative to it; errors located in the sweep file."""

    def __init__(self, file: str, base_dir: Path, data: dict, marks):
        self.file, self.base_dir, self.data, self.marks = file, base_dir, data, marks
        self.inputs: dict[str, str] = {"sweep": file}
        self.robots: dict[str, str] = {}  # robot path -> URDF or robot file text

    def error(self, message: str, where: tuple) -> SweepError:
        line, column = yamlio.locate(self.marks, where)
        return SweepError(message, file=self.file, line=line, column=column)

    def path(self, value: str, where: tuple) -> Path:
        found = Path(value) if Path(value).is_absolute() else self.base_dir / value
        if not found.is_file():
            raise self.error(f"{'.'.join(str(p) for p in where)}: no such file: {value}", where)
        return found

    def scenarios(self, values: list[str], key: str, quick: bool) -> dict[str, Scenario]:
        from lnhd_cli.experiments.pipeline import shortened
        from lnhd_cli.robot.biped import robot_texts
        from lnhd_cli.robot.scenario import load_scenario

        out = {}
        for index, value in enumerate(values):
            where = (key, index) if isinstance(self.data[key], list) else (key,)
            found = self.path(value, where)
            if found.stem in out:
                raise self.error(f"{key}: two scenarios named '{found.stem}'", where)
            scene = load_scenario(read_text(str(found))[0], str(found), found.parent)
            out[found.stem] = shortened(scene) if quick else scene
            self.inputs[f"{key}_{found.stem}"] = str(found)
            if scene.robot not in self.robots:  # a robot file travels with its URDF
                self.robots.update({path: read_text(path)[0] for path in robot_texts(scene.robot)})
        return out


def _checked_file(text: str, file: str, quick: bool) -> tuple[SweepFile, dict, dict]:
    """The sweep file validated (``quick:`` applied when asked); its data and marks."""
    data, marks = yamlio.load_with_marks(text, file=file, error=SweepError)
    if not isinstance(data, dict):
        raise SweepError("a sweep file is a mapping (lnhd: 1, sweep: ...)", file=file, line=1,
                         column=1)
    spec = yamlio.validate(SweepFile, data, marks, file=file, error=SweepError)
    for where, grid in ((("sweep",), spec.sweep),
                        (("quick", "sweep"), spec.quick and spec.quick.sweep)):
        twice = grid.duplicate() if grid is not None else None
        if twice:
            line, column = yamlio.locate(marks, where + twice)
            raise SweepError(f"{'.'.join(map(str, where + twice))}: "
                             f"{getattr(grid, twice[0])[twice[1]]} is given twice",
                             file=file, line=line, column=column)
    if quick and spec.quick is not None:
        if spec.quick.sweep is not None:
            given = {k: getattr(spec.quick.sweep, k) for k in spec.quick.sweep.model_fields_set}
            spec = spec.model_copy(update={"sweep": spec.sweep.model_copy(update=given)})
        if spec.quick.trials is not None:
            spec = spec.model_copy(update={"trials": spec.quick.trials})
    if spec.train is None and spec.trials:
        raise SweepError(f"train: required when trials is {spec.trials} (learning needs a "
                         "training scenario)", file=file, line=1, column=1)
    points = size(spec)
    if points > spec.max_points:
        line, column = yamlio.locate(marks, ("sweep",))
        raise SweepError(f"sweep: the grid has {points} points, more than max_points "
                         f"({spec.max_points}): set max_points: {points} to run them all",
                         file=file, line=line or 1, column=column or 1)
    return spec, data, marks


def _learner(spec: SweepFile, file: str, marks) -> tuple[str, dict | None]:
    """The learner a sweep file names and the settings it changes, checked against that
    learner's settings model as the file's own fields are (errors located in the file)."""
    from lnhd_cli.learning.learner import LEARNERS, learner_class, learner_names

    name = spec.learner if isinstance(spec.learner, str) else DEFAULT_LEARNER
    if name not in LEARNERS:
        line, column = yamlio.locate(marks, ("learner",))
        raise SweepError(f"learner: must be {learner_names()}, not '{name}'", file=file,
                         line=line, column=column)
    under = "learner" if isinstance(spec.learner, dict) else "settings"
    changes = spec.learner if isinstance(spec.learner, dict) else spec.settings
    if isinstance(spec.learner, dict) and spec.settings is not None:
        line, column = yamlio.locate(marks, ("settings",))
        raise SweepError("settings: give the learner's settings here or as a mapping under "
                         "learner:, not both", file=file, line=line, column=column)
    if not changes:
        return name, None
    part = create_model("LearnerPart", **{under: (learner_class(name).Settings, ...)})
    yamlio.validate(part, {under: changes}, marks, file=file, error=SweepError)
    return name, dict(changes)


def load_sweep(text: str, file: str, base_dir: Path, *, quick: bool = False) -> Sweep:
    """A sweep file -> :class:`Sweep`: every file it names loaded and checked, errors located.

    A grid larger than the file's ``max_points`` is refused before any other file is read
    (its size is known without making its points).
    """
    from lnhd_cli.fuzzy.rulebase import load_rule_base
    from lnhd_cli.knowledge.start import build_start

    spec, data, marks = _checked_file(text, file, quick)
    learner, learner_changes = _learner(spec, file, marks)
    read = _Reader(file, base_dir, data, marks)
    train = read.scenarios([] if spec.train is None else [spec.train]
                           if isinstance(spec.train, str) else spec.train, "train", quick)
    evaluate = read.scenarios(spec.evaluate, "evaluate", quick)
    if spec.experts is None:
        experts = {k: str(shipped_path(v)) for k, v in EXPERT_SOURCES.items()}
    else:
        experts = {k: str(read.path(v, ("experts", k))) for k, v in spec.experts.items()}
    demonstration = (str(shipped_path(DEMONSTRATION)) if spec.demonstration is None
                     else str(read.path(spec.demonstration, ("demonstration",))))
    evaluation = (shipped_path("rules/evaluation.yaml") if spec.evaluation is None
                  else read.path(spec.evaluation, ("evaluation",)))
    evaluation_text = read_text(str(evaluation))[0]
    load_rule_base(evaluation_text, str(evaluation))  # a bad file fails here, not in every point
    inputs = read.inputs
    inputs.update({f"expert_{k}": v for k, v in experts.items()})
    inputs["demonstration"] = demonstration
    inputs["evaluation"] = str(evaluation)
    inputs.update({f"robot_{k + 1}": path for k, path in enumerate(read.robots)})
    return Sweep(file, spec, learner, learner_changes, train, evaluate,
                 build_start(experts, demonstration), evaluation_text, read.robots, inputs)
