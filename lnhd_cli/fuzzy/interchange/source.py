"""The :class:`Source` a converter reads into and writes from, and what the FLL and .fis
converters (:mod:`.fll`, :mod:`.fis`) share to make one: the ``lnhd:`` comment that carries
what their formats have no field for, the one number rule for their numbers, located errors,
and the operators' names in each format.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, PrivateAttr

from lnhd_cli import yamlio
from lnhd_cli.errors import FuzzyNumberError, RuleBaseError
from lnhd_cli.fuzzy.numbers import read_number
from lnhd_cli.fuzzy.operators import INFERENCE_OPERATORS
from lnhd_cli.fuzzy.rulebase import MIRRORS, Inference, RuleBase, Variable


@dataclass
class Source:
    """A rule base read from a file (the rule base knows the lines of its parts)."""

    rule_base: RuleBase
    file: str
    format: str
    warnings: list[str] = field(default_factory=list)

    def error(self, message: str, path: tuple = ()) -> RuleBaseError:
        """A RuleBaseError located at ``path`` of the model in the source file."""
        exc = self.rule_base.error(message, path)
        exc.file = self.file
        return exc


HEADER_KEY = "lnhd:"


def header_comment(rule_base: RuleBase) -> str:
    """What FLL and FIS cannot say, as one JSON comment body that both readers take back."""
    info = {"name": rule_base.name, "kind": rule_base.kind, "source": rule_base.source}
    if rule_base.description:
        info["description"] = rule_base.description
    units = {name: var.unit for name, var in rule_base.variables.items() if var.unit is not None}
    if units:
        info["units"] = units
    info["resolution"] = rule_base.inference.resolution
    if rule_base.output.mirror is not None:
        info["mirror"] = rule_base.output.mirror
    return f"{HEADER_KEY} {json.dumps(info, ensure_ascii=False)}"


class Header(BaseModel):
    """The lnhd comment of an FLL or .fis file (what :func:`header_comment` writes), checked:
    JSON types exactly (a resolution is a whole number, not text), no other field."""

    model_config = ConfigDict(extra="forbid", strict=True)

    name: str | None = None
    kind: Literal["DR", "IR"] = "DR"
    source: Literal["expert", "data", "fused", "learned"] = "expert"
    description: str | None = None
    units: dict[str, str] = {}
    resolution: int | None = Field(None, ge=3, le=100_000)
    mirror: Literal[MIRRORS] | None = None  # type: ignore[valid-type]
    _line: int | None = PrivateAttr(None)

    @property
    def line(self) -> int | None:
        """The comment's line: errors about what it says name it."""
        return self._line


def parse_header_comment(body: str, file: str, line: int) -> Header | None:
    """The :class:`Header` of a ``lnhd: {...}`` comment body at ``line``, None for any other
    comment; a body that is not such a JSON object is a RuleBaseError at that line."""
    body = body.strip()
    if not body.startswith(HEADER_KEY):
        return None
    try:
        info = json.loads(body[len(HEADER_KEY):])
    except json.JSONDecodeError as exc:
        raise RuleBaseError(f"the lnhd comment is not JSON: {exc.msg}", file=file, line=line) from None
    if not isinstance(info, dict):
        raise RuleBaseError("the lnhd comment must be a JSON object", file=file, line=line)
    try:
        header = yamlio.validate(Header, info, {}, file=file, error=RuleBaseError)
    except RuleBaseError as exc:
        raise RuleBaseError(f"the lnhd comment: {exc.message}", file=file, line=line) from None
    header._line = line
    return header


def assemble(fmt: str, file: str, header: Header | None, marks: dict, warnings: list[str], *,
             name: str, description: str, inputs: dict, output, rules: list,
             inference: dict) -> Source:
    """The Source of a file read in ``fmt``: the lnhd comment (``header``) gives what the
    format has no field for, and ``meta`` records where the rule base came from."""
    header = header or Header()
    for variable in header.units:
        if variable not in inputs and variable != output.name:
            raise RuleBaseError(f"the lnhd comment: units: no variable called {variable}", file=file,
                                line=header.line)
    # the file's own values checked as a YAML file's inference section is (the resolution's
    # bounds), at the lines the reader marked, also where the lnhd comment overrides them
    at = {key[1:]: where for key, where in marks.items() if key[:1] == ("inference",)}
    settings = yamlio.validate(Inference, inference, at, file=file, error=RuleBaseError)
    if header.resolution is not None:
        settings = settings.model_copy(update={"resolution": header.resolution})  # checked: Header
    try:
        if header.mirror is not None:
            output = Variable(**{**dict(output), "mirror": header.mirror})
        rule_base = RuleBase(name=header.name or name, kind=header.kind, source=header.source,
                             description=description if header.description is None
                             else header.description, inputs=inputs,
                             output=output, inference=settings, rules=rules,
                             meta={"converted_from": {"format": fmt, "file": file}})
    except RuleBaseError as exc:
        exc.file = file
        exc.line, exc.column = yamlio.locate(marks, exc.path)
        raise
    rule_base._source = (file, marks)
    return Source(rule_base, file, fmt, warnings)


def uncovered_warning(rule_base: RuleBase, tool: str, fallback: str) -> list[str]:
    """Where no rule fires lnhd gives no value; say so if some antecedent cell has no rule."""
    try:
        gaps = rule_base.uncovered_cells()
    except RuleBaseError:  # too many cells to look at: say what may happen
        return [f"the antecedent cells are too many to look for one without a rule: where no rule "
                f"fires lnhd gives no value, {tool} {fallback}"]
    if not gaps:
        return []
    return [f"{len(gaps)} antecedent cells have no rule: where no rule fires lnhd gives no value, "
            f"{tool} {fallback}"]


def number(text: str, *, infinite: bool = False) -> float:
    """A number of an FLL or .fis file, by lnhd's one number rule (ASCII decimal digits, no
    separators: :func:`~lnhd_cli.fuzzy.numbers.read_number`); ``infinite`` also takes
    ``inf``, ``-inf`` (fuzzylite's open feet). Anything else raises ValueError."""
    lowered = text.strip().lower()
    if infinite and lowered in ("inf", "+inf", "-inf"):
        return -math.inf if lowered.startswith("-") else math.inf
    try:
        value = read_number(text)
    except FuzzyNumberError:
        raise ValueError(text) from None
    if value is None:  # empty or nan: no number here
        raise ValueError(text)
    return value


def locate(exc: FuzzyNumberError, file: str, line: int, column: int | None = None) -> RuleBaseError:
    """A fuzzy-number error of a foreign file as a rule-base error at its line and column."""
    return RuleBaseError(exc.message, file=file, line=line, column=column)


def operator_names(source: Source, fmt: str, settings: dict[str, str]) -> dict[str, str]:
    """The names in ``fmt`` (``fll``, ``fis``) of the source's inference operators, for each
    inference key of ``settings`` (``and``, ``defuzzifier``...), which maps it to what the
    tool calls that setting; an operator the tool has no name for is refused at its line."""
    inference = source.rule_base.inference.model_dump(by_alias=True)
    names = {}
    for key, setting in settings.items():
        registry = INFERENCE_OPERATORS[key]
        op = registry[inference[key]]
        names[key] = op.name_in(fmt)
        if names[key] is None:
            stated = registry.listed(lambda other: other.name_in(fmt) is not None)
            raise source.error(f"{key}: {op.name} has no {setting}: use {stated}", ("inference", key))
    return names
