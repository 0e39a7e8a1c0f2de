"""MATLAB Fuzzy Logic Toolbox ``.fis`` files (as Octave's fuzzy-logic-toolkit reads them).

Mamdani systems map onto lnhd's inference one to one; a Sugeno system whose
outputs are constants, defuzzified by ``wtaver``, is lnhd's ``wavg`` on
singleton terms (and lnhd's ``wavg`` is written that way). Rule weights are the
DOBs. What the file format has no field for (lnhd's resolution, kind, units)
travels in one ``% lnhd: {...}`` comment line, which MATLAB and Octave skip.
"""

from __future__ import annotations

import math
import re

from lnhd_cli.errors import FuzzyNumberError, RuleBaseError, mention, shown_name
from lnhd_cli.fuzzy.interchange.source import (Header, Source, assemble, header_comment, locate,
                                               operator_names, parse_header_comment,
                                               uncovered_warning)
from lnhd_cli.fuzzy.interchange.source import number as _foreign_number
from lnhd_cli.fuzzy.numbers import SHAPES, FuzzyNumber, format_number
from lnhd_cli.fuzzy.operators import AGGREGATIONS, AND_NORMS, DEFUZZIFIERS, IMPLICATIONS
from lnhd_cli.fuzzy.rulebase import Rule, Variable, check_range

MATLAB_DEFAULT_POINTS = 101  # evalfis' number of output samples when none is given

# MATLAB's method names -> lnhd's operators (live views of the registries)
_AND = AND_NORMS.named_in("fis")
_IMPLICATION = IMPLICATIONS.named_in("fis")
_AGGREGATION = AGGREGATIONS.named_in("fis")
_DEFUZZ = DEFUZZIFIERS.named_in("fis", lambda d: not d.reads_centres)  # Mamdani
_SUGENO_DEFUZZ = DEFUZZIFIERS.named_in("fis", lambda d: d.reads_centres)
# what MATLAB calls each inference setting, for what it has no name for
_METHODS = {"and": "MATLAB AndMethod", "implication": "MATLAB ImpMethod",
            "aggregation": "MATLAB AggMethod", "defuzzifier": "MATLAB DefuzzMethod"}
_NAME = re.compile(r"^[^\s=':,\[\]%#]+$")  # what Octave's reader can split back out of an MF line


# ----------------------------------------------------------------------------- reading
class _Lines:
    """The file's significant lines, numbered, grouped into [sections]."""

    def __init__(self, text: str, file: str):
        self.file = file
        self.sections: list[tuple[str, int, list[tuple[int, str]]]] = []
        self.header: Header | None = None
        for number, raw in enumerate(text.splitlines(), start=1):
            line = raw.strip()
            if not line:
                continue
            if line[0] in "%#":
                info = parse_header_comment(line[1:], file, number)
                if info is not None:
                    self.header = info
                continue
            match = re.fullmatch(r"\[\s*([A-Za-z]+)\s*([0-9]*)\s*\]", line)
            if match:
                self.sections.append((match.group(1).lower() + match.group(2), number, []))
            elif not self.sections:
                raise RuleBaseError("expected [System] before this line", file=file, line=number,
                                    column=1)
            else:
                self.sections[-1][2].append((number, raw))

    def error(self, message: str, line: int | None = None, column: int | None = None):
        return RuleBaseError(message, file=self.file, line=line, column=column)


def _keys(lines: _Lines, section: str, body: list[tuple[int, str]]) -> dict[str, tuple]:
    """key -> (value text, line, column of the value) for the key = value lines of a section."""
    values = {}
    for number, raw in body:
        match = re.match(r"\s*([A-Za-z][A-Za-z0-9]*)\s*=\s*(.*?)\s*$", raw)
        if not match:
            raise lines.error(f"[{section}]: expected Key=Value", number, 1)
        key = match.group(1)
        if key in values:
            raise lines.error(f"[{section}]: {key} given twice", number, match.start(1) + 1)
        values[key] = (match.group(2), number, match.start(2) + 1)
    return values


def _string(lines: _Lines, item: tuple) -> str:
    text, number, column = item
    match = re.fullmatch(r"'([^']*)'", text)
    if not match:
        raise lines.error(f"expected a quoted string, got {text}", number, column)
    return match.group(1)


def _read(text: str) -> float:
    """A number by lnhd's one rule; inf read as such, for the messages that refuse it."""
    return _foreign_number(text, infinite=True)


def _number(lines: _Lines, item: tuple, integer: bool = False) -> float:
    text, number, column = item
    try:
        value = _read(text)
    except ValueError:
        raise lines.error(f"expected a number, got {text}", number, column) from None
    if not math.isfinite(value):  # the one number rule: nan and inf are no numbers here
        raise lines.error(f"expected a finite number, got {text}", number, column)
    if integer and value != int(value):
        raise lines.error(f"expected a whole number, got {text}", number, column)
    return int(value) if integer else value


def _vector(lines: _Lines, text: str, number: int, column: int) -> list[float]:
    match = re.fullmatch(r"\[(.*)\]", text.strip())
    if not match:
        raise lines.error(f"expected [numbers], got {text}", number, column)
    try:
        values = [_read(v) for v in re.split(r"[\s,]+", match.group(1).strip()) if v]
    except ValueError:
        raise lines.error(f"expected [numbers], got {text}", number, column) from None
    if not all(math.isfinite(v) for v in values):
        raise lines.error(f"expected finite numbers, got {text}", number, column)
    return values


def _required(lines: _Lines, keys: dict, key: str, section: str, number: int) -> tuple:
    if key not in keys:
        raise lines.error(f"[{section}]: {key} is missing", number, 1)
    return keys[key]


_MF_LINE = re.compile(r"\s*MF[0-9]+\s*=")
_MF = re.compile(r"\s*MF([0-9]+)\s*=\s*'([^']*)'\s*:\s*'([^']*)'\s*,\s*(\[.*\])\s*$")


_TYPES = {cls.fis: cls for cls in SHAPES.values() if cls.fis}  # .fis MF type -> shape class


def _term(lines: _Lines, mf_type: str, params: list[float], lo: float, hi: float,
          sugeno_output: bool, number: int, column: int) -> FuzzyNumber:
    shape = _TYPES.get(mf_type)
    if shape is None or shape.takagi_sugeno != sugeno_output:
        known = ", ".join(name for name, cls in _TYPES.items() if cls.takagi_sugeno == sugeno_output)
        raise lines.error(f"membership function '{mf_type}' does not convert here: use {known}",
                          number, column)
    if shape.arity is not None and len(params) != shape.arity:
        raise lines.error(f"{mf_type} takes {shape.arity} numbers, got {len(params)}", number, column)
    what = f"{mf_type} [{' '.join(format_number(p) for p in params)}]"
    try:
        return shape.from_fis(params, lo, hi, what)
    except FuzzyNumberError as exc:
        raise locate(exc, lines.file, number, column) from None


def _variable(lines: _Lines, section: str, number: int, body, sugeno_output: bool, marks: dict,
              where: str, units: dict) -> Variable:
    key_lines, mf_lines = [], []
    for line_number, raw in body:
        (mf_lines if _MF_LINE.match(raw) else key_lines).append((line_number, raw))
    keys = _keys(lines, section, key_lines)
    name = _string(lines, _required(lines, keys, "Name", section, number))
    name_line, name_column = keys["Name"][1], keys["Name"][2]
    if not _NAME.match(name):
        raise lines.error(f"variable name '{name}' needs to be one word", name_line, name_column)
    bounds = _vector(lines, *_required(lines, keys, "Range", section, number))
    if len(bounds) != 2 or not bounds[0] < bounds[1]:
        raise lines.error("Range must be [min max] with min < max", *keys["Range"][1:])
    lo, hi = bounds
    try:
        check_range(name, lo, hi, path=())  # and a width that is a float
    except RuleBaseError as exc:
        raise lines.error(exc.message, *keys["Range"][1:]) from None
    count = _number(lines, _required(lines, keys, "NumMFs", section, number), integer=True)
    if count != len(mf_lines):
        raise lines.error(f"NumMFs={count}, but {len(mf_lines)} MF lines follow", *keys["NumMFs"][1:])
    terms = {}
    marks[(where, name)] = (name_line, name_column)
    for k, (line_number, raw) in enumerate(mf_lines, start=1):
        match = _MF.match(raw)
        if not match:
            raise lines.error("expected MFk='name':'type',[params]", line_number, 1)
        if int(match.group(1)) != k:
            raise lines.error(f"expected MF{k}", line_number, match.start(1))
        term_name = match.group(2)
        if not _NAME.match(term_name):
            raise lines.error(f"term name '{term_name}' needs to be one word", line_number,
                              match.start(2) + 1)
        if term_name in terms:
            raise lines.error(f"{name} has two terms called {term_name}", line_number, match.start(2) + 1)
        params = _vector(lines, match.group(4), line_number, match.start(4) + 1)
        terms[term_name] = _term(lines, match.group(3), params, lo, hi, sugeno_output, line_number,
                                 match.start(3) + 1)
        marks[(where, name, "terms", term_name)] = (line_number, match.start(2) + 1)
    if not terms:
        raise lines.error(f"{name} has no membership functions", *keys["NumMFs"][1:])
    return Variable(name=name, range=(lo, hi), unit=units.get(name), terms=terms)


_RULE = re.compile(r"^\s*([^,]*),([^(]*)\(\s*([^)]*)\)\s*:\s*(\S+)\s*$")


def read_fis(text: str, file: str, output: str | None = None) -> Source:
    """A .fis file as a rule base; of a file with several outputs, the one named ``output``."""
    lines = _Lines(text, file)
    sections = {}
    for name, number, body in lines.sections:
        if name in sections:
            raise lines.error(f"a second [{name.capitalize()}] section", number, 1)
        sections[name] = (number, body)
    if "system" not in sections:
        raise lines.error("no [System] section", 1, 1)
    sys_line, sys_body = sections["system"]
    system = _keys(lines, "System", sys_body)
    marks: dict = {}
    warnings: list[str] = []
    fis_type = _string(lines, _required(lines, system, "Type", "System", sys_line)).lower()
    if fis_type not in ("mamdani", "sugeno"):
        raise lines.error(f"Type '{fis_type}' does not convert: use mamdani or sugeno", *system["Type"][1:])
    sugeno = fis_type == "sugeno"
    counts = {key: _number(lines, _required(lines, system, key, "System", sys_line), integer=True)
              for key in ("NumInputs", "NumOutputs", "NumRules")}
    if counts["NumOutputs"] < 1:
        raise lines.error("NumOutputs must be at least 1", *system["NumOutputs"][1:])
    methods = _methods(lines, system, sys_line, sugeno, marks)
    units = lines.header.units if lines.header else {}
    inputs = _inputs(lines, sections, system, counts["NumInputs"], marks, units)
    output_var, chosen = _output(lines, sections, system, counts, output, sugeno, marks, units, inputs)
    rules = []
    rule_body = sections.get("rules", (None, []))[1]
    if len(rule_body) != counts["NumRules"]:
        raise lines.error(f"NumRules={counts['NumRules']}, but {len(rule_body)} rule lines follow",
                          *system["NumRules"][1:])
    for number, raw in rule_body:
        for rule in _rules(lines, raw, number, list(inputs), inputs, output_var,
                           counts["NumOutputs"], chosen, methods["or"], methods["aggregation"],
                           methods["defuzzifier"], warnings):
            marks[("rules", len(rules))] = (number, 1)
            rules.append(rule)
    if sugeno and "AggMethod" in system:
        warnings += _sugeno_aggregation(lines, system["AggMethod"], rules, output_var)
    name = _string(lines, _required(lines, system, "Name", "System", sys_line))
    return assemble("fis", file, lines.header, marks, warnings, name=name, description="",
                    inputs=inputs, output=output_var, rules=rules,
                    inference={"and": methods["and"], "implication": methods["implication"],
                               "aggregation": methods["aggregation"],
                               "defuzzifier": methods["defuzzifier"],
                               "resolution": MATLAB_DEFAULT_POINTS})


def _methods(lines: _Lines, system: dict, sys_line: int, sugeno: bool, marks: dict) -> dict:
    """The [System] methods as lnhd's: and, or (MATLAB's), implication, aggregation, defuzzifier."""
    def method(key: str, table: dict):
        value = _string(lines, _required(lines, system, key, "System", sys_line))
        if value.lower() not in table:
            raise lines.error(f"{key} '{value}' does not convert: use {', '.join(table)}",
                              *system[key][1:])
        marks[("inference", _MARK_KEY[key])] = system[key][1:]
        return table[value.lower()]

    found = {"and": method("AndMethod", _AND),
             "or": _string(lines, system["OrMethod"]).lower() if "OrMethod" in system else "max"}
    if sugeno:
        # wavg uses neither implication nor aggregation (AggMethod: _sugeno_aggregation)
        return {**found, "defuzzifier": method("DefuzzMethod", _SUGENO_DEFUZZ),
                "implication": "min", "aggregation": "max"}
    return {**found, "implication": method("ImpMethod", _IMPLICATION),
            "aggregation": method("AggMethod", _AGGREGATION),
            "defuzzifier": method("DefuzzMethod", _DEFUZZ)}


def _sugeno_aggregation(lines: _Lines, item: tuple, rules: list[Rule], output: Variable) -> list[str]:
    """A warning where Octave's toolkit and lnhd (as MATLAB documents wtaver) part: Octave
    first combines the rules that give the same output value by AggMethod, lnhd averages
    over all rules. Only rules that share a value are affected."""
    method = _string(lines, item)
    named = _AGGREGATION.get(method.lower())
    if named is not None and AGGREGATIONS[named].additive:  # lnhd's average over every rule
        return []
    def value(rule):  # a constant (a point) is its value; a function of the inputs its term
        term = output.terms[rule.consequent]
        return term.params[0] if term.is_point else rule.consequent
    values = [value(rule) for rule in rules]
    sharing = sum(1 for v in values if values.count(v) > 1)
    if not sharing:
        return []
    return [f"{shown_name(lines.file)}:{item[1]}: AggMethod '{method}': lnhd averages over all rules, as "
            f"MATLAB documents wtaver; Octave's fuzzy-logic-toolkit first combines the rules that "
            f"give the same output by {method} ({sharing} of the {len(rules)} rules share an output "
            "with another), so its evalfis differs from lnhd's"]


def _inputs(lines: _Lines, sections: dict, system: dict, n_in: int, marks: dict,
            units: dict) -> dict[str, Variable]:
    inputs = {}
    for k in range(1, n_in + 1):
        if f"input{k}" not in sections:
            raise lines.error(f"NumInputs={n_in}, but there is no [Input{k}]", *system["NumInputs"][1:])
        number, body = sections[f"input{k}"]
        var = _variable(lines, f"Input{k}", number, body, False, marks, "inputs", units)
        if var.name in inputs:
            raise lines.error(f"two inputs are called {var.name}", *marks[("inputs", var.name)])
        inputs[var.name] = var
    return inputs


def _output(lines: _Lines, sections: dict, system: dict, counts: dict, output: str | None,
            sugeno: bool, marks: dict, units: dict, inputs: dict) -> tuple[Variable, int]:
    """The output to convert (``output``, or the only one) and its index among the outputs."""
    n_out, n_in = counts["NumOutputs"], counts["NumInputs"]
    out_names = []
    for k in range(1, n_out + 1):
        if f"output{k}" not in sections:
            raise lines.error(f"NumOutputs={n_out}, but there is no [Output{k}]",
                              *system["NumOutputs"][1:])
        number, body = sections[f"output{k}"]
        keys = _keys(lines, f"Output{k}", [(n, r) for n, r in body if not _MF_LINE.match(r)])
        out_names.append(_string(lines, _required(lines, keys, "Name", f"Output{k}", number)))
    if output is None and n_out > 1:
        raise lines.error(f"{n_out} outputs ({', '.join(out_names)}): an lnhd rule base has one; "
                          f"choose it with {mention('output_variable')}", *system["NumOutputs"][1:])
    if output is not None and output not in out_names:
        raise lines.error(f"no output called {output}: outputs are {', '.join(out_names)}",
                          *system["NumOutputs"][1:])
    chosen = out_names.index(output) if output is not None else 0
    number, body = sections[f"output{chosen + 1}"]
    output_var = _variable(lines, f"Output{chosen + 1}", number, body, sugeno, marks, "outputs", units)
    if output_var.name in inputs:
        raise lines.error(f"{output_var.name} is both an input and the output",
                          *marks[("outputs", output_var.name)])
    known = {f"input{k}" for k in range(1, n_in + 1)} | {f"output{k}" for k in range(1, n_out + 1)}
    extra = [s for s, _, _ in lines.sections if re.fullmatch(r"(input|output)[0-9]+", s)
             and s not in known]
    if extra:
        raise lines.error(f"[{extra[0]}] is more than NumInputs/NumOutputs say", sections[extra[0]][0], 1)
    return output_var, chosen


_MARK_KEY = {"AndMethod": "and", "ImpMethod": "implication", "AggMethod": "aggregation",
             "DefuzzMethod": "defuzzifier"}


def _indices(lines, text: str, number: int, column: int, what: str) -> list[int]:
    values = []
    for part in text.split():
        try:
            value = _read(part)
        except ValueError:
            raise lines.error(f"{what}: '{part}' is not a number", number, column) from None
        if not math.isfinite(value):
            raise lines.error(f"{what}: '{part}' is not a finite number", number, column)
        if value != int(value):
            raise lines.error(f"{what}: {part} has a hedge (a fraction), which lnhd does not have",
                              number, column)
        values.append(int(value))
    return values


def _rules(lines, raw, number, names, inputs, output, n_out, chosen, or_method, aggregation,
           defuzz, warnings):
    match = _RULE.match(raw)
    if not match:
        raise lines.error("expected a rule 'i j, k (weight) : connection'", number, 1)
    antecedent = _indices(lines, match.group(1), number, match.start(1) + 1, "antecedent")
    consequent = _indices(lines, match.group(2), number, match.start(2) + 1, "consequent")
    if len(antecedent) != len(names):
        raise lines.error(f"the rule names {len(antecedent)} antecedents for {len(names)} inputs",
                          number, match.start(1) + 1)
    if len(consequent) != n_out:
        raise lines.error(f"the rule names {len(consequent)} consequents for {n_out} outputs", number,
                          match.start(2) + 1)
    consequent = consequent[chosen:chosen + 1]
    try:
        weight = _read(match.group(3))
        connection = _read(match.group(4))
    except ValueError:
        raise lines.error("weight and connection must be numbers", number, match.start(3) + 1) from None
    if not 0.0 <= weight <= 1.0:
        raise lines.error(f"weight {match.group(3)} is outside [0, 1]", number, match.start(3) + 1)
    if connection not in (1, 2):
        raise lines.error(f"connection {match.group(4)}: 1 is AND, 2 is OR", number, match.start(4) + 1)
    if any(i < 0 for i in antecedent) or consequent[0] < 0:
        raise lines.error("a negative index is NOT, which lnhd rules do not have", number,
                          match.start(1) + 1)
    out_terms = output.term_names
    if consequent[0] == 0:  # concludes nothing about this output: no part in its inference
        if n_out == 1:
            warnings.append(f"{shown_name(lines.file)}:{number}: the rule concludes nothing (consequent 0): left out")
        return []
    if consequent[0] > len(out_terms):
        raise lines.error(f"consequent {consequent[0]}: {output.name} has {len(out_terms)} terms",
                          number, match.start(2) + 1)
    clauses = {}
    for name, index in zip(names, antecedent):
        if index > len(inputs[name].terms):
            raise lines.error(f"antecedent {index}: {name} has {len(inputs[name].terms)} terms",
                              number, match.start(1) + 1)
        if index:
            clauses[name] = inputs[name].term_names[index - 1]
    if not clauses:
        raise lines.error("the rule has no antecedent (all 0)", number, match.start(1) + 1)
    then = out_terms[consequent[0] - 1]
    if connection == 1 or len(clauses) == 1:
        return [Rule(antecedent=clauses, consequent=then, dob=weight)]
    # OR: with max as OR and max aggregation, "A or B then C" infers as "A then C" and "B then C"
    if (or_method == "max" and AGGREGATIONS[aggregation].union
            and not DEFUZZIFIERS[defuzz].reads_centres):
        return [Rule(antecedent={name: term}, consequent=then, dob=weight)
                for name, term in clauses.items()]
    raise lines.error("an OR rule converts only with OrMethod 'max', AggMethod 'max' and a "
                      "Mamdani defuzzifier (it is then one rule per condition)", number,
                      match.start(4) + 1)


# ----------------------------------------------------------------------------- writing
def write_fis(source: Source) -> tuple[str, list[str]]:
    """The rule base as MATLAB ``.fis`` text, and the warnings on what it states only approximately."""
    rb = source.rule_base
    inf = rb.inference
    warnings = []
    sugeno = DEFUZZIFIERS[inf.defuzzifier].reads_centres  # a Sugeno system of constant outputs
    # a Sugeno system has neither implication nor aggregation (what it writes is not read)
    names = operator_names(source, "fis", {k: v for k, v in _METHODS.items()
                                           if not sugeno or k in ("and", "defuzzifier")})
    for where, var in [*(("inputs", v) for v in rb.inputs.values()), ("outputs", rb.output)]:
        if not _NAME.match(var.name):
            raise source.error(f"{var.name}: a .fis variable name is one word without = ' : , [ ]",
                               (where, var.name))
        for term_name in var.terms:
            if not _NAME.match(term_name):
                raise source.error(f"{term_name}: a .fis term name is one word without = ' : , [ ]",
                                   (where, var.name, "terms", term_name))
    for index, rule in enumerate(rb.rules):
        if not rule.antecedent:
            raise source.error("a rule without conditions cannot be written to .fis", ("rules", index))
    for caveat in dict.fromkeys(t.fis_caveat() for v in rb.variables.values()
                                for t in v.terms.values()):
        if caveat is not None:
            warnings.append(caveat)
    out = [f"% {header_comment(rb)}", "[System]",
           f"Name='{re.sub(r'[^A-Za-z0-9_.-]', '_', rb.name)}'",
           f"Type='{'sugeno' if sugeno else 'mamdani'}'", "Version=2.0",
           f"NumInputs={len(rb.inputs)}", "NumOutputs=1", f"NumRules={len(rb.rules)}",
           f"AndMethod='{names['and']}'", "OrMethod='max'"]
    if sugeno:
        out += ["ImpMethod='prod'", "AggMethod='sum'", f"DefuzzMethod='{names['defuzzifier']}'"]
    else:
        out += [f"ImpMethod='{names['implication']}'", f"AggMethod='{names['aggregation']}'",
                f"DefuzzMethod='{names['defuzzifier']}'"]
        if inf.resolution != MATLAB_DEFAULT_POINTS:
            warnings.append(f"resolution {inf.resolution}: MATLAB and Octave sample the output at "
                            f"{MATLAB_DEFAULT_POINTS} points unless evalfis is given {inf.resolution}")
    for k, var in enumerate(rb.inputs.values(), start=1):
        out += ["", f"[Input{k}]", *_variable_lines(source, "inputs", var, False)]
    out += ["", "[Output1]", *_variable_lines(source, "outputs", rb.output, sugeno), "", "[Rules]"]
    names = rb.input_names
    for rule in rb.rules:
        antecedent = " ".join(str(rb.inputs[n].term_names.index(rule.antecedent[n]) + 1)
                              if n in rule.antecedent else "0" for n in names)
        weight = rule.dob if inf.weights == "multiply" else 1.0
        consequent = rb.output.term_names.index(rule.consequent) + 1
        out.append(f"{antecedent}, {consequent} ({format_number(weight)}) : 1")
    if inf.weights == "ignore" and any(r.dob != 1.0 for r in rb.rules):
        warnings.append("weights: ignore: the DOBs do not enter inference and are written as weight 1")
    warnings += uncovered_warning(rb, "MATLAB", "gives the middle of the output range")
    return "\n".join(out) + "\n", warnings


def _variable_lines(source: Source, where: str, var: Variable, constants: bool) -> list[str]:
    lo, hi = var.range
    lines = [f"Name='{var.name}'", f"Range=[{format_number(lo)} {format_number(hi)}]",
             f"NumMFs={len(var.terms)}"]
    for k, (name, term) in enumerate(var.terms.items(), start=1):
        lines.append(f"MF{k}='{name}':" + _mf(source, term, lo, hi, constants,
                                                (where, var.name, "terms", name)))
    return lines


def _mf(source: Source, term: FuzzyNumber, lo: float, hi: float, constant: bool, path) -> str:
    def vector(kind, values):
        return f"'{kind}',[{' '.join(format_number(v) for v in values)}]"

    if constant and not term.depends_on_inputs:  # a Sugeno output is read at its centre only
        return vector("constant", [term.centre(lo, hi)])
    try:
        return vector(*term.to_fis(lo, hi))
    except FuzzyNumberError as exc:
        raise source.error(exc.message, path) from None
