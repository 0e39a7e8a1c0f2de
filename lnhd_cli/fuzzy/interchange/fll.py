"""fuzzylite's FuzzyLite Language (``.fll``), as fuzzylite 6-8 and pyfuzzylite read it.

One InputVariable block per input (``lock-range: true``: fuzzylite then clips
inputs as lnhd does), one OutputVariable, one RuleBlock. Shoulders are written
with an infinite foot (``Triangle -inf a c``); lnhd's ``wavg`` is fuzzylite's
``WeightedAverage`` on ``Constant`` terms (each term's centre). DOBs are the
rules' ``with`` weights. What FLL has no key for (kind, units) travels in one
``# lnhd: {...}`` comment line, which fuzzylite skips.
"""

from __future__ import annotations

import math
import re

from lnhd_cli.errors import FuzzyNumberError, RuleBaseError, mention, shown_name
from lnhd_cli.fuzzy.interchange.source import (Source, assemble, header_comment, locate,
                                               operator_names)
from lnhd_cli.fuzzy.interchange.source import number as _number
from lnhd_cli.fuzzy.interchange.source import parse_header_comment
from lnhd_cli.fuzzy.numbers import SHAPES, FuzzyNumber, format_number
from lnhd_cli.fuzzy.operators import AGGREGATIONS, AND_NORMS, DEFUZZIFIERS, IMPLICATIONS
from lnhd_cli.fuzzy.rulebase import Rule, Variable, check_range, condition_text

# fuzzylite's names -> lnhd's operators (live views of the registries)
_CONJUNCTION = AND_NORMS.named_in("fll")
_IMPLICATION = IMPLICATIONS.named_in("fll")
_AGGREGATION = AGGREGATIONS.named_in("fll")
_DEFUZZIFIER = DEFUZZIFIERS.named_in("fll", lambda d: not d.reads_centres)  # Mamdani, on a grid
_WEIGHTED = DEFUZZIFIERS.named_in("fll", lambda d: d.reads_centres)  # Takagi-Sugeno
# what fuzzylite calls each inference setting, for what it has no name for
_SETTINGS = {"and": "fuzzylite conjunction", "implication": "fuzzylite implication",
             "aggregation": "fuzzylite aggregation", "defuzzifier": "fuzzylite defuzzifier"}
_IDENTIFIER = re.compile(r"^[A-Za-z_][A-Za-z0-9_.]*$")  # fuzzylite renames anything else
# the words of fuzzylite's rules (its hedges among them); "none" is no rule word: fuzzylite
# reads a term called none, and so does lnhd
_KEYWORDS = {"if", "is", "and", "or", "then", "with", "not", "any", "very", "somewhat",
             "seldom", "extremely"}
DEFAULT_RESOLUTION = 1000  # fuzzylite 7-8's (and pyfuzzylite 8's, which then writes none)


# ----------------------------------------------------------------------------- reading
class _Block:
    def __init__(self, kind: str, name: str, line: int):
        self.kind, self.name, self.line = kind, name, line
        self.entries: list[tuple[str, str, int, int]] = []  # key, value, line, value column

    def one(self, key: str):
        found = [e for e in self.entries if e[0] == key]
        return found[-1] if found else None


def _blocks(text: str, file: str) -> tuple[list[_Block], dict | None]:
    blocks: list[_Block] = []
    header = None
    for number, raw in enumerate(text.splitlines(), start=1):
        body, _, comment = raw.partition("#")
        if comment:
            info = parse_header_comment(comment, file, number)
            header = info if info is not None else header
        if not body.strip():
            continue
        match = re.match(r"\s*([A-Za-z][A-Za-z-]*)\s*:\s*(.*?)\s*$", body)
        if not match:
            raise RuleBaseError("expected 'key: value'", file=file, line=number, column=1)
        key, value = match.group(1), match.group(2)
        if key in ("Engine", "InputVariable", "OutputVariable", "RuleBlock"):
            blocks.append(_Block(key, value, number))
        elif not blocks:
            raise RuleBaseError(f"'{key}' before any Engine, variable or RuleBlock", file=file,
                                line=number, column=match.start(1) + 1)
        else:
            blocks[-1].entries.append((key, value, number, match.start(2) + 1))
    return blocks, header


_KEYS = {"Engine": {"description"},
         "InputVariable": {"description", "enabled", "range", "lock-range", "term"},
         "OutputVariable": {"description", "enabled", "range", "lock-range", "term", "aggregation",
                            "defuzzifier", "default", "lock-previous", "lock-valid"},
         "RuleBlock": {"description", "enabled", "conjunction", "disjunction", "implication",
                       "activation", "rule"}}


def read_fll(text: str, file: str, output: str | None = None) -> Source:
    """An FLL engine as a rule base; of one with several outputs, the one named ``output``."""
    blocks, header = _blocks(text, file)
    warnings: list[str] = []
    marks: dict = {}
    _check_blocks(blocks, file)
    out_block, rule_block, out_names = _chosen_blocks(blocks, file, output)
    # the output first: its defuzzifier says how to read its terms
    defuzz, resolution = _defuzzifier(out_block, file, marks)
    units = header.units if header else {}
    inputs = _inputs(blocks, file, units, marks, warnings)
    output_var = _variable(out_block, file, DEFUZZIFIERS[defuzz].reads_centres, units, marks,
                           "outputs")
    _output_options(out_block, file, warnings)
    rule_lines = [e for e in rule_block.entries if e[0] == "rule"]
    aggregation = _aggregation(out_block, file, defuzz, rule_lines, marks)
    and_norm, implication = _norms(rule_block, file, defuzz, aggregation, rule_lines, marks)
    rules: list[Rule] = []
    for _, value, number, column in rule_lines:
        for rule in _rule(value, number, column, file, inputs, output_var, out_names):
            marks[("rules", len(rules))] = (number, column)
            rules.append(rule)
    engine = next((b for b in blocks if b.kind == "Engine"), None)
    description = ""
    if engine is not None and engine.one("description"):
        description = engine.one("description")[1]
    return assemble("fll", file, header, marks, warnings,
                    name=engine.name if engine and engine.name else "fll", description=description,
                    inputs=inputs, output=output_var, rules=rules,
                    inference={"and": and_norm, "implication": implication,
                               "aggregation": aggregation, "defuzzifier": defuzz,
                               "resolution": resolution})


def _error(file: str, message: str, line: int | None = None, column: int | None = None):
    return RuleBaseError(message, file=file, line=line, column=column)


def _check_blocks(blocks: list[_Block], file: str) -> None:
    for block in blocks:
        for key, _, number, column in block.entries:
            if key not in _KEYS[block.kind]:
                raise _error(file, f"'{key}' is not a key of {block.kind}", number, column)
        enabled = block.one("enabled")
        if enabled and enabled[1].lower() != "true":
            raise _error(file, f"a disabled {block.kind} does not convert", enabled[2], enabled[3])


def _concluded(rule_text: str) -> list[tuple[str, str]]:
    """(output, term) of each conclusion of an FLL rule line."""
    _, then, conclusions = rule_text.partition(" then ")
    conclusions = re.sub(r"\s+with\s+\S+\s*$", "", conclusions) if then else ""
    return re.findall(r"(\S+)\s+is\s+(?:\S+\s+)*?(\S+)(?:\s+and\s+|\s*$)", conclusions)


def _chosen_blocks(blocks: list[_Block], file: str, output: str | None):
    """The OutputVariable to convert, the one RuleBlock with its rules, and every output's name."""
    outputs = [b for b in blocks if b.kind == "OutputVariable"]
    rule_blocks = [b for b in blocks if b.kind == "RuleBlock"]
    out_names = [b.name for b in outputs]
    if not outputs:
        raise _error(file, "no OutputVariable", 1, 1)
    if output is None and len(outputs) > 1:
        raise _error(file, f"{len(outputs)} OutputVariables ({', '.join(out_names)}): an lnhd rule "
                     f"base has one; choose it with {mention('output_variable')}", outputs[1].line, 1)
    if output is not None and output not in out_names:
        raise _error(file, f"no OutputVariable called {output}: outputs are {', '.join(out_names)}",
                     1, 1)
    out_block = outputs[out_names.index(output) if output is not None else 0]
    if not rule_blocks:
        raise _error(file, "0 RuleBlocks: lnhd converts exactly one", 1, 1)
    # several blocks convert when one of them holds every rule about this output
    about = [b for b in rule_blocks if any(name == out_block.name for e in b.entries if e[0] == "rule"
                                           for name, _ in _concluded(e[1]))]
    if len(about) > 1 or (len(rule_blocks) > 1 and not about):
        where = about[1] if len(about) > 1 else rule_blocks[1]
        raise _error(file, f"{len(about) or len(rule_blocks)} RuleBlocks conclude about "
                     f"{out_block.name}: lnhd converts the rules of one", where.line, 1)
    return out_block, (about or rule_blocks)[0], out_names


def _defuzzifier(out_block: _Block, file: str, marks: dict) -> tuple[str, int]:
    defuzz, resolution = "centroid", DEFAULT_RESOLUTION
    entry = out_block.one("defuzzifier")
    if entry is None:
        raise _error(file, "the OutputVariable has no defuzzifier", out_block.line, 1)
    parts = entry[1].split()
    if parts and parts[0] in _WEIGHTED:
        defuzz = _WEIGHTED[parts[0]]
        if len(parts) > 1 and parts[1] not in ("TakagiSugeno", "Automatic"):
            raise _error(file, f"WeightedAverage {parts[1]} does not convert: use TakagiSugeno",
                         entry[2], entry[3])
    elif parts and parts[0] in _DEFUZZIFIER:
        defuzz = _DEFUZZIFIER[parts[0]]
        if len(parts) > 1:
            try:
                resolution = _number(parts[1])
                if resolution != int(resolution):
                    raise ValueError(parts[1])
                resolution = int(resolution)
            except ValueError:
                raise _error(file, f"resolution '{parts[1]}' is not a whole number",
                             entry[2], entry[3]) from None
    else:
        raise _error(file, f"defuzzifier '{entry[1]}' does not convert: use "
                     f"{', '.join([*_DEFUZZIFIER, *_WEIGHTED])}", entry[2], entry[3])
    # the resolution's bounds are checked with the rest of the inference (assemble), here
    marks[("inference", "defuzzifier")] = marks[("inference", "resolution")] = entry[2:]
    return defuzz, resolution


def _inputs(blocks: list[_Block], file: str, units: dict, marks: dict,
            warnings: list[str]) -> dict[str, Variable]:
    inputs: dict[str, Variable] = {}
    for block in blocks:
        if block.kind == "InputVariable":
            var = _variable(block, file, False, units, marks, "inputs")
            if var.name in inputs:
                raise _error(file, f"two inputs are called {var.name}", block.line, 1)
            inputs[var.name] = var
            lock = block.one("lock-range")
            if lock is None or lock[1].lower() != "true":
                warnings.append(f"{shown_name(file)}:{block.line}: {var.name} has lock-range false: fuzzylite "
                                "reads inputs outside the range as they are, lnhd clips them")
    if not inputs:
        raise _error(file, "no InputVariable", 1, 1)
    return inputs


def _output_options(out_block: _Block, file: str, warnings: list[str]) -> None:
    default = out_block.one("default")
    if default is not None and default[1].lower() != "nan":
        warnings.append(f"{shown_name(file)}:{default[2]}: default {default[1]}: where no rule fires lnhd gives "
                        "no value (nan)")
    previous = out_block.one("lock-previous")
    if previous is not None and previous[1].lower() == "true":
        raise _error(file, "lock-previous: true keeps the last output where no rule fires; lnhd "
                     "has no memory", previous[2], previous[3])


def _aggregation(out_block: _Block, file: str, defuzz: str, rule_lines: list, marks: dict) -> str:
    entry = out_block.one("aggregation")
    agg_name = entry[1] if entry else "none"
    if DEFUZZIFIERS[defuzz].reads_centres:
        additive = agg_name in _AGGREGATION and AGGREGATIONS[_AGGREGATION[agg_name]].additive
        if agg_name == "none" or additive:
            return "max"  # not used by wavg
        # fuzzylite 8 first combines the rules of one term by the aggregation; lnhd adds them
        terms = [term for e in rule_lines for name, term in _concluded(e[1]) if name == out_block.name]
        shared = sorted({t for t in terms if terms.count(t) > 1})
        if shared:
            raise _error(file, f"aggregation {agg_name} with WeightedAverage: fuzzylite combines the "
                         f"rules concluding {out_block.name} is {shared[0]} by {agg_name}, lnhd's wavg "
                         "adds their weights (aggregation: none)", entry[2], entry[3])
        return "max"
    if agg_name in _AGGREGATION:
        marks[("inference", "aggregation")] = entry[2:]
        return _AGGREGATION[agg_name]
    where = entry[2:] if entry else (out_block.line, 1)
    raise _error(file, f"aggregation '{agg_name}' does not convert: use {', '.join(_AGGREGATION)}",
                 *where)


def _norms(rule_block: _Block, file: str, defuzz: str, aggregation: str, rule_lines: list,
           marks: dict) -> tuple[str, str]:
    """(and, implication) of the rule block; 'or' and the activation checked."""
    def norm(key, table, default, needed):
        entry = rule_block.one(key)
        name = entry[1] if entry else "none"
        if name in table:
            marks[("inference", {"conjunction": "and"}.get(key, key))] = entry[2:]
            return table[name]
        if name == "none" and not needed:
            return default
        where = entry[2:] if entry else (rule_block.line, 1)
        raise _error(file, f"{key} '{name}' does not convert: use {', '.join(table)}", *where)

    uses_and = any(re.search(r"\band\b", e[1].split(" then ")[0]) for e in rule_lines)
    uses_or = any(re.search(r"\bor\b", e[1].split(" then ")[0]) for e in rule_lines)
    and_norm = norm("conjunction", _CONJUNCTION, "min", uses_and)
    by_centres = DEFUZZIFIERS[defuzz].reads_centres
    implication = "min" if by_centres else norm("implication", _IMPLICATION, "min", True)
    if uses_or:
        disjunction = rule_block.one("disjunction")
        if (not disjunction or disjunction[1] != "Maximum" or not AGGREGATIONS[aggregation].union
                or by_centres):
            line = next(e for e in rule_lines if re.search(r"\bor\b", e[1]))
            raise _error(file, "an 'or' rule converts only with disjunction Maximum, aggregation "
                         "Maximum and a Mamdani defuzzifier (it is then one rule per condition)",
                         line[2], line[3])
    activation = rule_block.one("activation")
    if activation is not None and activation[1] not in ("General", "none"):
        raise _error(file, f"activation {activation[1]} does not convert: lnhd fires every rule "
                     "(General)", activation[2], activation[3])
    return and_norm, implication


def _variable(block: _Block, file: str, constants: bool, units: dict, marks: dict,
              where: str) -> Variable:
    name = block.name
    if not _IDENTIFIER.match(name):
        raise RuleBaseError(f"'{name}' is not a variable name", file=file, line=block.line, column=1)
    entry = block.one("range")
    if entry is None:
        raise RuleBaseError(f"{name} has no range", file=file, line=block.line, column=1)
    try:
        lo, hi = (_number(v, infinite=True) for v in entry[1].split())
    except ValueError:
        raise RuleBaseError(f"range '{entry[1]}': expected two numbers", file=file, line=entry[2],
                            column=entry[3]) from None
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise RuleBaseError("range needs finite min < max", file=file, line=entry[2], column=entry[3])
    try:
        check_range(name, lo, hi, path=())  # and a width that is a float
    except RuleBaseError as exc:
        raise RuleBaseError(exc.message, file=file, line=entry[2], column=entry[3]) from None
    marks[(where, name)] = (block.line, 1)
    terms = {}
    for key, value, number, column in block.entries:
        if key != "term":
            continue
        parts = value.split()
        if len(parts) < 2:
            raise RuleBaseError("expected 'term: name Type parameters'", file=file, line=number,
                                column=column)
        term_name, kind, raw = parts[0], parts[1], parts[2:]
        if term_name in terms:
            raise RuleBaseError(f"{name} has two terms called {term_name}", file=file, line=number,
                                column=column)
        if kind not in _TYPES:
            raise RuleBaseError(f"term type {kind} does not convert: use {', '.join(_TYPES)}",
                                file=file, line=number, column=column)
        try:
            params = [_number(v, infinite=True) for v in raw]
        except ValueError:
            raise RuleBaseError(f"term {term_name}: parameters must be numbers", file=file,
                                line=number, column=column) from None
        try:
            terms[term_name] = _term(kind, params, lo, hi, constants, f"{kind} {' '.join(raw)}")
        except FuzzyNumberError as exc:
            raise locate(exc, file, number, column) from None
        marks[(where, name, "terms", term_name)] = (number, column)
    if not terms:
        raise RuleBaseError(f"{name} has no terms", file=file, line=block.line, column=1)
    return Variable(name=name, range=(lo, hi), unit=units.get(name), terms=terms)


_TYPES = {cls.fll: cls for cls in SHAPES.values() if cls.fll}  # FLL term type -> shape class


def _term(kind: str, params: list[float], lo: float, hi: float, constants: bool,
          what: str) -> FuzzyNumber:
    shape = _TYPES.get(kind)
    if shape is None or shape.takagi_sugeno != constants:
        known = ", ".join(name for name, cls in _TYPES.items() if cls.takagi_sugeno == constants)
        raise FuzzyNumberError(f"term type {kind} does not convert here: use {known}")
    arity = shape.fll_count(len(params))
    if len(params) == arity + 1 and params[-1] != 1.0:
        raise FuzzyNumberError(f"{what}: a height other than 1 has no lnhd equivalent")
    if len(params) not in (arity, arity + 1):
        raise FuzzyNumberError(f"{kind} takes {arity} numbers, got {len(params)}")
    return shape.from_fll(params[:arity], lo, hi, what)


def _rule(text: str, number: int, column: int, file: str, inputs: dict[str, Variable],
          output: Variable, out_names: list[str]) -> list[Rule]:
    """The rules one FLL rule line means for ``output`` (none if it concludes nothing about it)."""
    def error(message):
        return RuleBaseError(f"rule: {message}", file=file, line=number, column=column)

    match = re.fullmatch(r"if\s+(.+?)\s+then\s+(.+?)(?:\s+with\s+(\S+))?", text.strip())
    if not match:
        raise error("expected 'if ... then OUTPUT is TERM [with w]'")
    if "(" in match.group(1) or ")" in match.group(1):
        raise error("parentheses do not convert")
    weight = 1.0
    if match.group(3) is not None:
        try:
            weight = _number(match.group(3))
        except ValueError:
            raise error(f"weight '{match.group(3)}' is not a number") from None
        if not 0.0 <= weight <= 1.0:
            raise error(f"weight {match.group(3)} is outside [0, 1]")
    connectives = re.findall(r"\s(and|or)\s", f" {match.group(1)} ")
    if len(set(connectives)) > 1:
        raise error("a rule with both 'and' and 'or' does not convert")
    clauses: dict[str, str] = {}
    for clause in re.split(r"\s+(?:and|or)\s+", match.group(1)):
        words = clause.split()
        if len(words) < 3 or words[1] != "is":
            raise error(f"cannot read '{clause}': expected 'VARIABLE is TERM'")
        name, hedges, term = words[0], words[2:-1], words[-1]
        if name not in inputs:
            raise error(f"unknown input '{name}'")
        if term == "any" and not hedges:
            if "or" in connectives:  # the whole condition would hold everywhere
                raise error("'is any' in an 'or' rule does not convert")
            continue  # 'is any' holds for every value: the rule does not depend on it
        if hedges:
            raise error(f"the hedge '{' '.join(hedges)}' does not convert")
        if term not in inputs[name].terms:
            raise error(f"unknown term '{term}' of {name}")
        if name in clauses:
            raise error(f"{name} appears twice")
        clauses[name] = term
    then = None
    for conclusion in re.split(r"\s+and\s+", match.group(2)):
        words = conclusion.split()
        if len(words) != 3 or words[1] != "is":
            raise error(f"'{conclusion}': lnhd converts 'OUTPUT is TERM' (no hedges)")
        if words[0] not in out_names:
            raise error(f"unknown output '{words[0]}'")
        if words[0] == output.name:
            then = words
    if then is None:
        return []  # concludes nothing about this output: no part in its inference
    if then[2] not in output.terms:
        raise error(f"unknown term '{then[2]}' of {output.name}")
    if not clauses:
        raise error("the rule has no conditions")
    if connectives and connectives[0] == "or" and len(clauses) > 1:
        # read only with Maximum as disjunction and aggregation (checked by the caller)
        return [Rule(antecedent={k: v}, consequent=then[2], dob=weight) for k, v in clauses.items()]
    return [Rule(antecedent=clauses, consequent=then[2], dob=weight)]


# ----------------------------------------------------------------------------- writing
def write_fll(source: Source) -> tuple[str, list[str]]:
    """The rule base as fuzzylite FLL text, and the warnings on what it states only approximately."""
    rb = source.rule_base
    inf = rb.inference
    by_centres = DEFUZZIFIERS[inf.defuzzifier].reads_centres  # Takagi-Sugeno: on Constant terms
    # fuzzylite's WeightedAverage has neither implication nor aggregation
    names = operator_names(source, "fll", {k: v for k, v in _SETTINGS.items()
                                           if not by_centres or k in ("and", "defuzzifier")})
    warnings = []
    for where, var in [*(("inputs", v) for v in rb.inputs.values()), ("outputs", rb.output)]:
        for name, path in [(var.name, (where, var.name)),
                           *((t, (where, var.name, "terms", t)) for t in var.terms)]:
            if not _IDENTIFIER.match(name) or name in _KEYWORDS:
                raise source.error(f"'{name}': fuzzylite names are identifiers (letters, digits, _) "
                                   "and not one of its keywords", path)
    for index, rule in enumerate(rb.rules):
        if not rule.antecedent:
            raise source.error("a rule without conditions cannot be written to FLL", ("rules", index))
    out = [f"# {header_comment(rb)}", f"Engine: {_engine_name(rb.name)}"]
    if rb.description:
        out.append(f"  description: {_one_line(rb.description)}")
    for var in rb.inputs.values():
        out += [f"InputVariable: {var.name}", "  enabled: true", f"  range: {_range(var)}",
                "  lock-range: true"]
        out += [f"  term: {name} {_term_text(source, term, False, var, name)}"
                for name, term in var.terms.items()]
    var = rb.output
    out += [f"OutputVariable: {var.name}", "  enabled: true", f"  range: {_range(var)}",
            "  lock-range: false"]
    if by_centres:
        out += ["  aggregation: none", f"  defuzzifier: {names['defuzzifier']} TakagiSugeno"]
    else:
        out += [f"  aggregation: {names['aggregation']}",
                f"  defuzzifier: {names['defuzzifier']} {inf.resolution}"]
        warnings.append(f"{inf.defuzzifier} on {inf.resolution} points: fuzzylite takes the "
                        f"{inf.resolution} midpoints of equal steps where lnhd takes {inf.resolution} "
                        "points from end to end; results differ by a fraction of a step")
    out += ["  default: nan", "  lock-previous: false"]
    out += [f"  term: {name} {_term_text(source, term, by_centres, var, name)}"
            for name, term in var.terms.items()]
    out += ["RuleBlock: rules", "  enabled: true",
            f"  conjunction: {names['and']}", "  disjunction: Maximum",
            f"  implication: {'none' if by_centres else names['implication']}",
            "  activation: General"]
    for rule in rb.rules:
        clauses = condition_text(rule.antecedent, "and")
        weight = rule.dob if inf.weights == "multiply" else 1.0
        out.append(f"  rule: if {clauses} then {rb.output.name} is {rule.consequent} "
                   f"with {format_number(weight)}")
    if inf.weights == "ignore" and any(r.dob != 1.0 for r in rb.rules):
        warnings.append("weights: ignore: the DOBs do not enter inference and are written as weight 1")
    return "\n".join(out) + "\n", warnings


def _engine_name(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_]", "_", name) or "rules"


def _one_line(text: str) -> str:
    return " ".join(text.replace("#", "").split())


def _range(var: Variable) -> str:
    return f"{format_number(var.range[0])} {format_number(var.range[1])}"


def _term_text(source: Source, term: FuzzyNumber, constant: bool, var: Variable, name: str) -> str:
    lo, hi = var.range
    if constant and not term.depends_on_inputs:  # WeightedAverage reads each term's centre
        return f"Constant {format_number(term.centre(lo, hi))}"
    try:
        kind, values = term.to_fll(lo, hi)
    except FuzzyNumberError as exc:
        where = "outputs" if var is source.rule_base.output else "inputs"
        raise source.error(exc.message, (where, var.name, "terms", name)) from None
    return f"{kind} {' '.join(_fll_number(v) for v in values)}"


def _fll_number(value: float) -> str:
    if math.isinf(value):
        return "-inf" if value < 0 else "inf"
    return format_number(value)
