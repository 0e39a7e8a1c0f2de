"""The rule-base model: one representation for every command (docs/formats.md, "Rule bases").

Two layers, both pydantic with ``extra="forbid"``:

- ``RuleBaseFile`` is the YAML document as an expert writes it (shorthand terms,
  rule strings, mappings, a table). It checks structure and gives the JSON Schema.
- :class:`RuleBase` is the normalized model every command works on: variables
  with explicit fuzzy numbers, one flat list of :class:`Rule`.

:func:`load_rule_base` goes from text to ``RuleBase``, naming file, line and
column for every error; :meth:`RuleBase.to_yaml` writes the canonical form
(explicit terms, one rule per line), so load, write, load, write is byte-stable.
"""

from __future__ import annotations

import itertools
import math
import re
from typing import Annotated, Any, Iterator, Literal, Mapping

from pydantic import ConfigDict, Field, PrivateAttr, field_validator, model_validator
from pydantic_core import PydanticCustomError, core_schema

from lnhd_cli import yamlio
from lnhd_cli.errors import FuzzyNumberError, RuleBaseError
from lnhd_cli.fuzzy.numbers import (OVERFLOWS, SHAPES, FuzzyNumber, format_number, parse_fuzzy_number,
                                    read_number, term_kinds, term_notation_pattern)
from lnhd_cli.fuzzy.operators import (AGGREGATIONS, AND_NORMS, DEFUZZIFIERS, IMPLICATIONS,
                                      OperatorRegistry)
from lnhd_cli.yamlio import StrictModel

FORMAT_VERSION = 1
WEIGHTINGS = ("multiply", "ignore")
MAX_CELLS = 1_000_000  # antecedent cells lnhd enumerates (check, fusion, inversion, .fis gaps)
MIRRORS = ("foot",)


def _lower(value):
    return value.lower() if isinstance(value, str) else value


# --------------------------------------------------------------------------- file layer
class VariableFile(StrictModel):
    """One input or output as written: a range, an optional unit and its terms."""

    range: tuple[float, float]
    unit: str | None = None
    terms: list[str] | dict[str, str] = Field(
        description="Either a list of names (evenly spaced triangles over the range, "
                    "shoulders at the ends) or a mapping name -> fuzzy number")
    mirror: Literal[MIRRORS] | None = Field(  # type: ignore[valid-type]
        None, description="Outputs only. 'foot': the rules are written for a step on the left "
                          "foot; on the right foot the frontal inputs (Y, DY) and this output "
                          "change sign")


class _OperatorName:
    """A field that names an operator of ``registry`` (:mod:`lnhd_cli.fuzzy.operators`).

    It behaves as a ``Literal`` of the names, with pydantic's own message for another value
    and ``enum`` in the JSON schema, but reads the registry when it checks a value, so that
    an operator registered later (a test's, an experiment's) is one too.
    """

    def __init__(self, registry: OperatorRegistry):
        self.registry = registry

    def check(self, value):
        if isinstance(value, str) and value in self.registry:
            return value
        raise PydanticCustomError("literal_error", "Input should be {expected}",
                                  {"expected": self.registry.listed(quoted=True)})

    def __get_pydantic_core_schema__(self, source, handler):
        return core_schema.no_info_plain_validator_function(self.check)

    def __get_pydantic_json_schema__(self, schema, handler):
        return {"enum": self.registry.names(), "type": "string"}


class Inference(StrictModel):
    """How rules combine (the ``inference:`` section); the defaults are those of docs/formats.md."""

    model_config = ConfigDict(extra="forbid", populate_by_name=True, frozen=True)

    # each operator is a name in its registry (lnhd_cli.fuzzy.operators); the docstring above is
    # the JSON schema's description
    and_: Annotated[str, _OperatorName(AND_NORMS)] = Field("min", alias="and")
    implication: Annotated[str, _OperatorName(IMPLICATIONS)] = "min"
    aggregation: Annotated[str, _OperatorName(AGGREGATIONS)] = "max"
    defuzzifier: Annotated[str, _OperatorName(DEFUZZIFIERS)] = "centroid"
    resolution: int = Field(201, ge=3, le=100_000)
    weights: Literal[WEIGHTINGS] = "multiply"  # type: ignore[valid-type]

    _keywords = field_validator("and_", "implication", "aggregation", "defuzzifier", "weights",
                                mode="before")(_lower)


class RuleMappingFile(StrictModel):
    """A rule in mapping form: ``{if: {X: PM}, then: PS, dob: 0.8, meta: {...}}``."""

    if_: dict[str, str] = Field(alias="if")
    then: str | dict[str, str]
    dob: float = 1.0
    meta: dict[str, Any] | None = None


class TableFile(StrictModel):
    """The grid shorthand: one rule per cell of a rows x cols table of consequents."""

    rows: str
    cols: str
    cells: list[list[str | None]]
    dob_table: list[list[float]] | None = None


class RuleBaseFile(StrictModel):
    """A rule base as written in YAML (docs/formats.md, "Rule bases")."""

    lnhd: Literal[1]
    name: str
    kind: Literal["DR", "IR"]
    source: Literal["expert", "data", "fused", "learned"] = "expert"
    description: str = ""
    inputs: dict[str, VariableFile] = Field(min_length=1)
    outputs: dict[str, VariableFile] = Field(min_length=1, max_length=1)
    inference: Inference = Inference()
    rules: list[str | RuleMappingFile] = []
    table: TableFile | None = None
    meta: dict[str, Any] | None = Field(None, description="Provenance written by lnhd commands")

    @field_validator("lnhd", mode="before")
    @classmethod
    def _version_is_a_number(cls, value):
        if isinstance(value, bool):  # True == 1 in Python, and pydantic's Literal takes it
            raise ValueError(f"the format version is the number 1, not {str(value).lower()}")
        return value

    _kind = field_validator("kind", "source", mode="before")(
        lambda v: v.upper() if isinstance(v, str) and v.upper() in ("DR", "IR") else _lower(v))


# --------------------------------------------------------------------------- model layer
class Variable(StrictModel):
    """A linguistic variable: a range and named fuzzy-number terms, in order."""

    model_config = ConfigDict(extra="forbid", arbitrary_types_allowed=True, frozen=True)

    name: str
    range: tuple[float, float]
    unit: str | None = None
    terms: dict[str, FuzzyNumber]
    mirror: str | None = None  # outputs only: see VariableFile.mirror

    @property
    def term_names(self) -> list[str]:
        """The term names in their order (the order of the grid and of ``lnhd invert``)."""
        return list(self.terms)

    def centres(self) -> list[float]:
        """Each term's mean of maximum inside the range, in term order."""
        lo, hi = self.range
        return [t.centre(lo, hi) for t in self.terms.values()]

    def with_terms(self, terms: dict[str, FuzzyNumber]) -> "Variable":
        """The same variable with other terms."""
        return Variable(name=self.name, range=self.range, unit=self.unit, terms=terms,
                        mirror=self.mirror)

    def scaled(self, factor: float) -> "Variable":
        """The variable with its range and terms stretched by ``factor`` > 0 about 0."""
        return Variable(name=self.name, range=(self.range[0] * factor, self.range[1] * factor),
                        unit=self.unit, terms={k: t.scaled(factor) for k, t in self.terms.items()},
                        mirror=self.mirror)


class Rule(StrictModel):
    """IF antecedent (variable -> term, AND-ed) THEN output is consequent, with a DOB."""

    antecedent: dict[str, str]
    consequent: str
    dob: float = 1.0
    meta: dict[str, Any] | None = None

    def key(self, inputs: list[str]) -> tuple:
        """The antecedent as a tuple in input order (None where an input is left out)."""
        return tuple(self.antecedent.get(name) for name in inputs)

    def text(self, output: str) -> str:
        """The rule in the string form of a rule file, ``WITH`` always written."""
        clauses = condition_text(self.antecedent)
        head = f"IF {clauses} " if clauses else ""
        return f"{head}THEN {output} is {self.consequent} WITH {format_number(self.dob)}"


def condition_text(antecedent: Mapping[str, str], conjunction: str = "AND") -> str:
    """``X is PM AND DX is NS``: how every message and rule file writes a condition
    (fuzzylite's files spell the conjunction ``and``)."""
    return f" {conjunction} ".join(f"{var} is {term}" for var, term in antecedent.items())


class RuleBase(StrictModel):
    """The normalized rule base every command reads, evaluates and writes."""

    model_config = ConfigDict(extra="forbid", arbitrary_types_allowed=True)

    name: str
    kind: Literal["DR", "IR"]
    source: Literal["expert", "data", "fused", "learned"] = "expert"
    description: str = ""
    inputs: dict[str, Variable]
    output: Variable
    inference: Inference = Inference()
    rules: list[Rule] = []
    meta: dict[str, Any] | None = None
    # where the rule base was read from: (file, marks), so later checks can name a line
    _source: tuple | None = PrivateAttr(default=None)

    @model_validator(mode="after")
    def _check_semantics(self):
        if not self.inputs:
            raise RuleBaseError("a rule base needs at least one input", path=("inputs",))
        if self.output.name in self.inputs:
            raise RuleBaseError(f"'{self.output.name}' is both an input and the output",
                                path=("outputs", self.output.name))
        for var in [*self.inputs.values(), self.output]:
            section = "outputs" if var is self.output else "inputs"
            check_range(var.name, *var.range, path=(section, var.name, "range"))
            if not var.terms:
                raise RuleBaseError(f"{var.name} has no terms", path=(section, var.name, "terms"))
            for term_name, term in var.terms.items():
                try:
                    term.check_place(var is self.output, len(self.inputs), self.inference.defuzzifier)
                except FuzzyNumberError as exc:
                    raise RuleBaseError(f"term {term_name} of {var.name}: {exc.message}",
                                        path=(section, var.name, "terms", term_name)) from None
        for index, rule in enumerate(self.rules):
            _check_rule(rule, self.inputs, self.output, ("rules", index))
        return self

    def error(self, message: str, path: tuple = ()) -> RuleBaseError:
        """A :class:`RuleBaseError` located at ``path`` in the file the rule base came from."""
        exc = RuleBaseError(message, path=path)
        if self._source is not None:
            exc.file, marks = self._source
            exc.line, exc.column = yamlio.locate(marks, path)
        return exc

    # ----- views ------------------------------------------------------------
    @property
    def input_names(self) -> list[str]:
        """The inputs' names in order (the column order of :class:`Engine` inputs)."""
        return list(self.inputs)

    @property
    def variables(self) -> dict[str, Variable]:
        """Inputs and the output by name."""
        return {**self.inputs, self.output.name: self.output}

    def check_grid(self) -> None:
        """A located :class:`RuleBaseError` unless the grid of antecedent cells, and the cells
        the rules cover, are few enough to enumerate (at most :data:`MAX_CELLS` in all)."""
        counts = [len(v.terms) for v in self.inputs.values()]
        cells = math.prod(counts)
        covered = sum(math.prod(len(v.terms) for n, v in self.inputs.items() if n not in r.antecedent)
                      for r in self.rules)
        if cells > MAX_CELLS:
            raise self.error(f"{len(counts)} inputs of {' x '.join(map(str, counts))} terms make "
                             f"{cells:,} antecedent cells: lnhd enumerates at most {MAX_CELLS:,} "
                             "(their grid would not fit in memory)", ("inputs",))
        if cells + covered > MAX_CELLS:
            raise self.error(f"the rules cover {covered:,} antecedent cells (a rule that leaves an "
                             f"input out covers each of its terms): lnhd enumerates at most "
                             f"{MAX_CELLS:,}", ("rules",))

    def cells(self) -> list[tuple[str, ...]]:
        """Every antecedent cell of the grid (one term per input), in term order."""
        self.check_grid()
        return list(itertools.product(*(v.term_names for v in self.inputs.values())))

    def cells_of(self, rule: Rule) -> Iterator[tuple[str, ...]]:
        """The full cells ``rule`` covers: its own terms, every term of an input it leaves out."""
        return itertools.product(*([rule.antecedent[n]] if n in rule.antecedent
                                   else var.term_names for n, var in self.inputs.items()))

    def best_rules(self) -> dict[tuple[str, ...], int]:
        """Every covered full cell -> index of the covering rule of highest DOB (first on ties)."""
        self.check_grid()
        best: dict[tuple[str, ...], int] = {}
        for index, rule in enumerate(self.rules):
            for cell in self.cells_of(rule):
                if cell not in best or rule.dob > self.rules[best[cell]].dob:
                    best[cell] = index
        return best

    def uncovered_cells(self) -> list[dict[str, str]]:
        """Antecedent cells (one term per input) that no rule covers, in grid order."""
        covered = self.best_rules()
        return [dict(zip(self.inputs, cell)) for cell in self.cells() if cell not in covered]

    def replace(self, **changes) -> "RuleBase":
        """A validated copy with some fields changed."""
        data = {name: getattr(self, name) for name in type(self).model_fields}
        data.update(changes)
        return RuleBase(**data)

    def scaled(self, factors: Mapping[str, float], note: str = "") -> "RuleBase":
        """A copy whose variables named in ``factors`` have their ranges and terms stretched
        by that factor (rules, DOBs and the rest unchanged); ``note`` joins the description."""
        inputs = {n: v.scaled(factors[n]) if n in factors else v for n, v in self.inputs.items()}
        output = self.output.scaled(factors[self.output.name]) if self.output.name in factors \
            else self.output
        description = f"{self.description} {note}".strip() if note else self.description
        return self.replace(inputs=inputs, output=output, description=description)

    # ----- writing ----------------------------------------------------------
    def to_file_dict(self) -> dict:
        """The canonical document as plain data (what :meth:`to_yaml` writes)."""
        inference = self.inference.model_dump(by_alias=True)
        doc: dict[str, Any] = {"lnhd": FORMAT_VERSION, "name": self.name, "kind": self.kind,
                               "source": self.source}
        if self.description:
            doc["description"] = self.description
        doc["inputs"] = {n: _variable_doc(v) for n, v in self.inputs.items()}
        doc["outputs"] = {self.output.name: _variable_doc(self.output)}
        doc["inference"] = inference
        doc["rules"] = [_rule_doc(r, self.output.name) for r in self.rules]
        if self.meta:
            doc["meta"] = _plain(self.meta)
        return doc

    def to_yaml(self) -> str:
        """The canonical YAML text: loading and writing it again gives the same bytes. Every
        rule is on one line of its own (docs/formats.md, "Rule bases")."""
        doc = self.to_file_dict()
        rules, meta = doc.pop("rules"), doc.pop("meta", None)
        rules_text = "rules: []\n" if not rules else "rules:\n" + yamlio.dump_lines(rules)
        return yamlio.dump(doc) + rules_text + (yamlio.dump({"meta": meta}) if meta else "")


def _variable_doc(var: Variable) -> dict:
    doc: dict[str, Any] = {"range": [float(var.range[0]), float(var.range[1])]}
    if var.unit is not None:
        doc["unit"] = var.unit
    if var.mirror is not None:
        doc["mirror"] = var.mirror
    doc["terms"] = {name: str(term) for name, term in var.terms.items()}
    return doc


def _rule_doc(rule: Rule, output: str):
    if rule.meta is None:
        return rule.text(output)
    return {"if": yamlio.FlowDict(rule.antecedent), "then": rule.consequent,
            "dob": float(rule.dob), "meta": yamlio.FlowDict(_plain(rule.meta))}


def _plain(value):
    """Meta values as plain YAML-safe Python (numpy scalars become floats and ints)."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if hasattr(value, "item") and not isinstance(value, (str, bytes)):
        return value.item()
    return value


def _check_rule(rule: Rule, inputs: dict[str, Variable], output: Variable, path: tuple) -> None:
    for var, term in rule.antecedent.items():
        if var not in inputs:
            raise RuleBaseError(f"unknown variable '{var}' in a rule: inputs are "
                                f"{', '.join(inputs)}", path=path)
        if term not in inputs[var].terms:
            raise RuleBaseError(f"unknown term '{term}' of {var}: terms are "
                                f"{', '.join(inputs[var].terms)}", path=path)
    if rule.consequent not in output.terms:
        raise RuleBaseError(f"unknown term '{rule.consequent}' of {output.name}: terms are "
                            f"{', '.join(output.terms)}", path=path)
    if not 0.0 <= rule.dob <= 1.0:
        raise RuleBaseError(f"degree of belief {format_number(rule.dob)} is outside [0, 1]",
                            path=path)


# --------------------------------------------------------------------------- file -> model
def shorthand_terms(names: list[str], lo: float, hi: float) -> dict[str, FuzzyNumber]:
    """Evenly spaced triangles over [lo, hi], open shoulders at both ends."""
    if len(names) == 1:
        return {names[0]: FuzzyNumber("trap", (lo, lo, hi, hi))}
    step = (hi - lo) / (len(names) - 1)
    # 12 significant digits keep the written file readable (0.03, not 0.030000000000000002)
    peaks = [float(f"{lo + k * step:.12g}") for k in range(len(names))]
    peaks[0], peaks[-1] = lo, hi
    terms = {}
    for k, name in enumerate(names):
        left = peaks[max(k - 1, 0)]
        right = peaks[min(k + 1, len(names) - 1)]
        terms[name] = FuzzyNumber("tri", (left, peaks[k], right))
    return terms


_RULE = re.compile(r"^\s*(?:IF\s+(?P<if>.*?)\s+)?THEN\s+(?P<then>.*?)(?:\s+WITH\s+(?P<with>\S+))?\s*$",
                   re.I | re.S)
_CLAUSE = re.compile(r"^\s*(\S+)\s+IS\s+(\S+)\s*$", re.I)


def parse_rule_text(text: str, output: str) -> Rule:
    """``IF X is PM AND DX is NS THEN swing is PS WITH 0.8`` -> :class:`Rule`."""
    match = _RULE.match(text)
    if not match:
        raise RuleBaseError(f"cannot read rule '{text}': expected IF ... THEN ... [WITH w]")
    antecedent: dict[str, str] = {}
    if match.group("if"):
        for clause in re.split(r"\s+AND\s+", match.group("if"), flags=re.I):
            part = _CLAUSE.match(clause)
            if not part:
                raise RuleBaseError(f"cannot read condition '{clause.strip()}' in rule '{text}': "
                                    "expected 'VARIABLE is TERM'")
            if part.group(1) in antecedent:
                raise RuleBaseError(f"{part.group(1)} appears twice in rule '{text}'")
            antecedent[part.group(1)] = part.group(2)
    then = _CLAUSE.match(match.group("then"))
    if not then:
        raise RuleBaseError(f"cannot read conclusion '{match.group('then')}' in rule '{text}': "
                            "expected 'OUTPUT is TERM'")
    if then.group(1) != output:
        raise RuleBaseError(f"unknown output '{then.group(1)}' in rule '{text}': "
                            f"the output is {output}")
    dob = 1.0
    if match.group("with") is not None:
        try:
            dob = read_number(match.group("with"))  # the one number rule (no '0.2_5', no '０.５')
        except FuzzyNumberError as exc:
            raise RuleBaseError(f"degree of belief {exc.message}") from None
        if dob is None:
            raise RuleBaseError(f"degree of belief '{match.group('with')}' is not a finite number")
    return Rule(antecedent=antecedent, consequent=then.group(2), dob=dob)


def check_range(name: str, lo: float, hi: float, path: tuple) -> None:
    """A :class:`RuleBaseError` at ``path`` unless lo < hi and hi - lo is a float (the
    grid, the shorthand terms and the display scale are computed from the width)."""
    shown = f"range of {name} is [{format_number(lo)}, {format_number(hi)}]"
    if not lo < hi:
        raise RuleBaseError(f"{shown}: need min < max", path=path)
    if not math.isfinite(hi - lo):
        raise RuleBaseError(f"{shown}: its width max - min {OVERFLOWS}", path=path)


def _variables(section: dict[str, VariableFile], where: str) -> dict[str, Variable]:
    result = {}
    for name, var in section.items():
        lo, hi = var.range
        check_range(name, lo, hi, path=(where, name, "range"))  # shorthand terms need it now
        if isinstance(var.terms, list):
            if len(set(var.terms)) != len(var.terms):
                raise RuleBaseError(f"{name} names a term twice", path=(where, name, "terms"))
            if not var.terms:
                raise RuleBaseError(f"{name} has no terms", path=(where, name, "terms"))
            terms = shorthand_terms(var.terms, lo, hi)
        else:
            terms = {}
            for term_name, text in var.terms.items():
                try:
                    terms[term_name] = parse_fuzzy_number(text)
                except FuzzyNumberError as exc:
                    raise RuleBaseError(f"term {term_name} of {name}: {exc.message}",
                                        path=(where, name, "terms", term_name)) from None
        if var.mirror is not None and where == "inputs":
            raise RuleBaseError(f"mirror applies to an output, not to the input {name}",
                                path=(where, name, "mirror"))
        result[name] = Variable(name=name, range=(lo, hi), unit=var.unit, terms=terms,
                                mirror=var.mirror)
    return result


def from_file_model(doc: RuleBaseFile) -> RuleBase:
    """Normalize a structurally valid document; errors carry their document path."""
    inputs = _variables(doc.inputs, "inputs")
    outputs = _variables(doc.outputs, "outputs")
    (out_name, output), = outputs.items()
    rules: list[Rule] = []
    paths: list[tuple] = []
    for index, item in enumerate(doc.rules):
        path = ("rules", index)
        try:
            if isinstance(item, str):
                rule = parse_rule_text(item, out_name)
            else:
                then = item.then
                if isinstance(then, dict):
                    if list(then) != [out_name]:
                        raise RuleBaseError(f"unknown output '{', '.join(then)}': the output is "
                                            f"{out_name}")
                    then = then[out_name]
                rule = Rule(antecedent=item.if_, consequent=then, dob=item.dob, meta=item.meta)
            _check_rule(rule, inputs, output, path)
        except RuleBaseError as exc:
            exc.path = exc.path or path
            raise
        rules.append(rule)
        paths.append(path)
    if doc.table is not None:
        rules += _table_rules(doc.table, inputs, output)
    base = dict(name=doc.name, kind=doc.kind, source=doc.source, description=doc.description,
                inputs=inputs, output=output,
                inference=doc.inference,
                rules=rules, meta=doc.meta)
    return RuleBase(**base)


def _table_rules(table: TableFile, inputs: dict[str, Variable], output: Variable) -> list[Rule]:
    for axis in ("rows", "cols"):
        name = getattr(table, axis)
        if name not in inputs:
            raise RuleBaseError(f"table {axis}: unknown variable '{name}': inputs are "
                                f"{', '.join(inputs)}", path=("table", axis))
    if table.rows == table.cols:
        raise RuleBaseError("table rows and cols must be different inputs", path=("table", "cols"))
    row_terms = inputs[table.rows].term_names
    col_terms = inputs[table.cols].term_names
    if len(table.cells) != len(row_terms):
        raise RuleBaseError(f"table has {len(table.cells)} rows; {table.rows} has "
                            f"{len(row_terms)} terms", path=("table", "cells"))
    if table.dob_table is not None and (len(table.dob_table) != len(row_terms) or any(
            len(r) != len(col_terms) for r in table.dob_table)):
        raise RuleBaseError(f"dob_table must be {len(row_terms)} x {len(col_terms)} like the cells",
                            path=("table", "dob_table"))
    rules = []
    for i, row in enumerate(table.cells):
        if len(row) != len(col_terms):
            raise RuleBaseError(f"table row {i + 1} has {len(row)} cells; {table.cols} has "
                                f"{len(col_terms)} terms", path=("table", "cells", i))
        for j, cell in enumerate(row):
            if cell is None or cell in ("-", ""):
                continue  # an empty cell: no rule there
            dob = 1.0 if table.dob_table is None else table.dob_table[i][j]
            rule = Rule(antecedent={table.rows: row_terms[i], table.cols: col_terms[j]},
                        consequent=cell, dob=dob)
            _check_rule(rule, inputs, output, ("table", "cells", i, j))
            rules.append(rule)
    return rules


def load_rule_base(text: str, file: str = "<rules>") -> RuleBase:
    """Text of a YAML rule base -> :class:`RuleBase`, or a located :class:`RuleBaseError`."""
    data, marks = yamlio.load_with_marks(text, file=file, error=RuleBaseError)
    if not isinstance(data, dict):
        raise RuleBaseError("a rule base is a mapping (lnhd: 1, name: ..., inputs: ...)",
                            file=file, line=1, column=1)
    doc = yamlio.validate(RuleBaseFile, data, marks, file=file, error=RuleBaseError)
    try:
        base = from_file_model(doc)
    except RuleBaseError as exc:
        exc.file = file
        exc.line, exc.column = yamlio.locate(marks, exc.path)
        raise
    base._source = (file, marks)
    return base


def rule_base_json_schema() -> dict:
    """The JSON Schema (draft 2020-12) of the rule-base YAML (``lnhd schema``)."""
    schema = RuleBaseFile.model_json_schema(by_alias=True)
    terms = schema["$defs"]["VariableFile"]["properties"]["terms"]
    terms["anyOf"][1]["additionalProperties"]["pattern"] = term_notation_pattern()
    terms["description"] += ": " + ", ".join(f"{kind}({SHAPES[kind].signature})"
                                              for kind in term_kinds())
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = "lnhd rule base (format v1)"
    return schema
