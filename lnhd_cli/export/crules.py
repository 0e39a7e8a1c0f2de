"""One rule base as C: its tables (read from the engine lnhd evaluates it with), its
memberships function, its public ``NAME_eval`` and the header's account of it.

Which way the output is computed is the engine's: ``wavg`` from the rules' strengths
and each term's centre (or Takagi-Sugeno function); the engine's fast centroid (min
implication, max or sum aggregation) from its clip tables, in double (in float they would
outweigh the grid: the grid's sum then); every other defuzzifier on the engine's own
output grid, the terms sampled there by the engine (``Engine.term_grid``), stored from the
first to the last point where each is above 0.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lnhd_cli.errors import WorkError
from lnhd_cli.export import cshapes
from lnhd_cli.export.cengine import EMPTY_AREA, OPERATORS, aggregation_key
from lnhd_cli.export.ctext import Real, block, comment, identifier, integers
from lnhd_cli.fuzzy.engine import Engine
from lnhd_cli.fuzzy.numbers import format_number
from lnhd_cli.fuzzy.rulebase import RuleBase

# the eval function's own names and the functions it calls: no input is called so
LOCALS = ("x", "mu", "s", "f", "value", "clip", "wavg", "linear_values", "fire_max", "fire_sum",
          "fire_rules", "strengths_min", "strengths_prod", "strengths_lukasiewicz", "centroid",
          "bisector", "maximum", "NAN")


# what a rule base's tables and functions are called after its symbol (SYMBOL_columns, ...)
TABLE_NAMES = ("memberships", "columns", "weights", "terms", "rules", "first", "count", "start",
               "values", "grid", "centres", "coefficients", "constants", "eval", "size", "offset",
               "m", "cum_m", "cum_ym", "cum_y", "subset_terms", "sign", "tables")

# defuzzifiers whose output jumps from one grid point to another: a float cannot follow them
JUMPING = ("bisector", "mom", "som", "lom")


@dataclass
class RuleBaseC:
    """A rule base ready to write as C: ``symbol`` prefixes its names (``symbol_eval``)."""

    rule_base: RuleBase
    symbol: str
    source: str  # where it was read from, for the comments
    real: Real
    engine: Engine = field(init=False)
    parameters: list[str] = field(init=False)  # the C names of its inputs, in input order
    helpers: set[str] = field(default_factory=set)  # the membership helpers it calls

    def __post_init__(self):
        self.inference = self.rule_base.inference
        self._check_operators()
        self.engine = Engine(self.rule_base)
        if self.real.single and self.inference.defuzzifier in JUMPING:
            raise self.rule_base.error(
                f"defuzzifier {self.inference.defuzzifier} in single precision: it picks grid points "
                "by ties lnhd decides to 1e-9 and a float to 1e-7, so its output would jump a grid "
                "step where lnhd's does not; export it in double", ("inference", "defuzzifier"))
        self.parameters = _parameter_names(self.rule_base.input_names)
        self._tables: list[str] = []
        self._memberships = self._membership_lines()

    def _check_operators(self) -> None:
        """A located error for an operator of the registries (lnhd_cli/fuzzy/operators.py)
        that the C has no form of (one registered after these were written)."""
        chosen = {"and": self.inference.and_, "implication": self.inference.implication,
                  "aggregation": self.inference.aggregation,
                  "defuzzifier": self.inference.defuzzifier}
        for key, name in chosen.items():
            if name not in OPERATORS[key]:
                raise self.rule_base.error(
                    f"{key} {name} has no C form in lnhd export (it writes "
                    f"{', '.join(OPERATORS[key])}; lnhd_cli/export/cengine.py)", ("inference", key))

    # ----- what the shared engine must provide
    @property
    def grid(self) -> bool:
        """Sampled on the output grid (every defuzzifier but wavg)."""
        return self.inference.defuzzifier != "wavg"

    @property
    def fire(self) -> str:
        """How its output terms fire: per term by max or sum, or rule by rule."""
        e = self.engine
        if self.inference.aggregation == "max":
            return "max"
        return "sum" if self.inference.aggregation == "sum" and self.inference.implication == "prod" \
            else "rule"

    @property
    def clip(self) -> str | None:
        """``max`` or ``sum`` where the engine takes its fast centroid (clip tables) and the C
        does too: in double (in float the tables would outweigh the grid's), else None."""
        e = self.engine
        if self.real.single or e._fast is None:
            return None
        return self.inference.aggregation

    @property
    def aggregation(self) -> str:
        return aggregation_key(self.inference.aggregation, self.inference.implication)

    @property
    def defuzzifier(self) -> str:
        kind = self.inference.defuzzifier
        return "maximum" if kind in ("mom", "som", "lom") else kind

    @property
    def linear(self) -> bool:
        return self.engine._linear is not None

    @property
    def fired_size(self) -> int:
        """The most (term, level) pairs that can fire at once."""
        return max(len(self.engine.output_terms), self.engine.n_rules)

    # ----- the C
    def _membership_lines(self) -> list[str]:
        """One line per input term: mu[column] = its membership at the clipped input."""
        lines, column = [], 0
        for i, (name, var) in enumerate(self.rule_base.inputs.items()):
            bank = self.engine._banks[i][0]
            for k, (term_name, term) in enumerate(var.terms.items()):
                try:
                    helper, call = cshapes.membership_call(
                        term, bank, k, f"x[{i}]", self.real, self._tables,
                        f"{self.symbol}_term{column}")
                except cshapes.NoCForm:
                    raise self.rule_base.error(
                        f"term {term_name} of {name}: {term} has no C form in lnhd export (a "
                        f"{term.kind} term; lnhd_cli/export/cshapes.py lists the shapes it writes)",
                        ("inputs", name, "terms", term_name)) from None
                self.helpers.add(helper)
                lines.append(f"    mu[{column}] = {call};  /* {comment(f'{name} is {term_name}: {term}')} */")
                column += 1
        lines.append(f"    mu[{column}] = 1;  /* an input a rule leaves out counts as 1 */")
        return lines

    def tables(self, aggregation_index: int) -> str:
        """The static tables and the memberships function."""
        e, real, sym = self.engine, self.real, self.symbol
        n, r = e.n_inputs, e.n_rules
        parts = [f"/* ----- {comment(self.rule_base.name)} ({comment(self.source)}) */"] + self._tables
        parts.append(f"static void {sym}_memberships(const real *x, real *mu)\n{{\n"
                     + "\n".join(self._memberships) + "\n}")
        if r:
            weights = "its DOB" if self.rule_base.inference.weights == "multiply" else \
                "1 (weights: ignore)"
            terms = comment(", ".join(f"{k} {t}" for k, t in enumerate(e.output_terms)))
            parts += [f"/* per rule, the membership column of each input ({e._ones_column}: "
                      "an input the rule leaves out, 1) */",
                      f"static const column_index {sym}_columns[{r * n}] = "
                      f"{integers(e.rule_inputs.ravel())};",
                      f"/* per rule: {weights} */",
                      f"static const real {sym}_weights[{r}] = "
                      f"{real.array(real.value(w) for w in e.rule_weight)};",
                      f"/* per rule: its consequent ({terms}) */",
                      f"static const term_index {sym}_terms[{r}] = {integers(e.rule_output)};"]
        parts.append(f"static const struct rules {sym}_rules = {{{r}, {n}, {len(e.output_terms)}, "
                     + (f"{sym}_columns, {sym}_weights, {sym}_terms}};" if r else "0, 0, 0};"))
        parts += self._output_tables(aggregation_index)
        return "\n".join(parts) + "\n"

    def _output_tables(self, aggregation_index: int) -> list[str]:
        e, real, sym = self.engine, self.real, self.symbol
        terms = len(e.output_terms)
        if not self.grid:
            if self.linear:
                coefficients, constants = e._linear
                return [f"/* Takagi-Sugeno: each term's coefficients of the inputs, and its "
                        "constant (a term that is not linear: 0s and its centre) */",
                        f"static const real {sym}_coefficients[{terms * e.n_inputs}] = "
                        f"{real.array(real.value(v) for v in coefficients.T.ravel())};",
                        f"static const real {sym}_constants[{terms}] = "
                        f"{real.array(real.value(v) for v in constants)};"]
            return [f"/* each term's centre, its mean of maximum on the output's range */",
                    f"static const real {sym}_centres[{terms}] = "
                    f"{real.array(real.value(v) for v in e.term_centres)};"]
        if self.clip:
            return self._clip_tables()
        first, count, values = _supports(e.term_grid)
        start = np.concatenate([[0], np.cumsum(count)[:-1]])
        lo, hi = e.rule_base.output.range
        step = _grid_step(e.grid, lo, hi)
        empty = EMPTY_AREA if e._fast is not None else 0.0  # the engine's test of an empty output
        return [f"/* {comment(e.rule_base.output.name)} on {len(e.grid)} points of "
                f"[{format_number(lo)}, {format_number(hi)}]: each term's memberships there "
                "(the engine's term_grid), from its first point above 0 to its last */",
                f"static const long {sym}_first[{terms}] = {integers(first)};",
                f"static const long {sym}_count[{terms}] = {integers(count)};",
                f"static const long {sym}_start[{terms}] = {integers(start)};",
                f"static const real {sym}_values[{max(len(values), 1)}] = "
                f"{real.array(real.value(v) for v in values) if len(values) else '{0}'};",
                f"static const struct grid {sym}_grid = {{{len(e.grid)}, "
                f"{real.literal(real.value(lo))}, {real.literal(real.value(hi))}, "
                f"{real.literal(real.value(step))}, {sym}_first, {sym}_count, {sym}_start, "
                f"{sym}_values, {real.literal(empty)}, {aggregation_index}}};"]

    def _clip_tables(self) -> list[str]:
        """The engine's tables of its fast centroid: per subset of overlapping terms (max), or
        per term (sum), the sorted memberships and their cumulated sums."""
        from lnhd_cli.fuzzy.engine import _ClipTables

        e, real, sym = self.engine, self.real, self.symbol
        if self.clip == "max":
            tables, subsets = e._subset_tables, e._subsets
        else:  # the engine's summed path builds them from the sampled terms, as here
            tables = _ClipTables(list(e.term_grid), e.grid)
            subsets = [(t,) for t in range(len(e.output_terms))]
        m, cum_m, cum_ym, cum_y, size, offset = [], [], [], [], [], []
        for k in range(len(subsets)):
            values, cm, cym, cy = tables.table(k)
            offset.append(len(m))
            size.append(len(values))
            m += values
            cum_m, cum_ym, cum_y = cum_m + cm, cum_ym + cym, cum_y + cy
        first = np.concatenate([[0], np.cumsum([len(c) for c in subsets])[:-1]])
        terms = [int(t) for c in subsets for t in c]
        signs = [1.0 if len(c) % 2 else -1.0 for c in subsets]
        arrays = [(f"{sym}_size", "long", size), (f"{sym}_offset", "long", offset),
                  (f"{sym}_m", "real", m), (f"{sym}_cum_m", "real", cum_m),
                  (f"{sym}_cum_ym", "real", cum_ym), (f"{sym}_cum_y", "real", cum_y),
                  (f"{sym}_first", "int", first), (f"{sym}_count", "int", [len(c) for c in subsets]),
                  (f"{sym}_subset_terms", "term_index", terms), (f"{sym}_sign", "real", signs)]
        lines = [f"/* {comment(e.rule_base.output.name)}: the engine's fast centroid on {len(e.grid)} "
                 f"points, {len(subsets)} tables (" + ("the sets of terms that overlap on the grid"
                                                     if self.clip == "max" else "one per term") + ") */"]
        for name, kind, values in arrays:
            text = real.array(real.value(v) for v in values) if kind == "real" else integers(values)
            lines.append(f"static const {kind} {name}[{max(len(values), 1)}] = {text};")
        lines.append(f"static const struct clip_tables {sym}_tables = {{{sym}_size, {sym}_offset, "
                     f"{sym}_m, {sym}_cum_m, {sym}_cum_ym, {sym}_cum_y, {len(subsets)}, {sym}_first, "
                     f"{sym}_count, {sym}_subset_terms, {sym}_sign}};")
        return lines

    def signature(self) -> str:
        args = ", ".join(f"{self.real.name} {p}" for p in self.parameters)
        return f"{self.real.name} {self.symbol}_eval({args})"

    def function(self) -> str:
        """The public evaluation: clip, memberships, strengths, the output."""
        e, real, sym = self.engine, self.real, self.symbol
        missing = " || ".join(f"{p} != {p}" for p in self.parameters)
        if not e.n_rules:
            unused = " ".join(f"(void){p};" for p in self.parameters)
            return f"{self.signature()}\n{{\n    {unused}\n    return NAN;  /* no rules */\n}}\n"
        lines = [f"    real x[{e.n_inputs}], mu[{e._ones_column + 1}], s[{e.n_rules}];"]
        if self.grid and not self.clip:
            lines.append("    struct fired f;")
        elif self.linear:
            lines.append(f"    real value[{len(e.output_terms)}];")
        lines += [f"    if ({missing})", "        return NAN;  /* a missing input is no evidence for any rule */"]
        for i, (p, (lo, hi)) in enumerate(zip(self.parameters, zip(e.lows, e.highs))):
            lines.append(f"    x[{i}] = clip({p}, {real.literal(real.value(lo))}, "
                         f"{real.literal(real.value(hi))});")
        lines += [f"    {sym}_memberships(x, mu);",
                  f"    strengths_{self.inference.and_}(&{sym}_rules, mu, s);"]
        lines += self._output_lines()
        return f"{self.signature()}\n{{\n" + "\n".join(lines) + "\n}\n"

    def _output_lines(self) -> list[str]:
        sym = self.symbol
        if not self.grid:
            if self.linear:
                return [f"    linear_values(&{sym}_rules, x, {sym}_coefficients, {sym}_constants, value);",
                        f"    return wavg(&{sym}_rules, s, value);"]
            return [f"    return wavg(&{sym}_rules, s, {sym}_centres);"]
        if self.clip:
            return [f"    return centroid_tables_{self.clip}(&{sym}_tables, &{sym}_rules, s);"]
        fire = {"max": "fire_max", "sum": "fire_sum", "rule": "fire_rules"}[self.fire]
        call = {"mom": "maximum(&{g}, &f, 0)", "som": "maximum(&{g}, &f, 1)",
                "lom": "maximum(&{g}, &f, 2)"}.get(self.inference.defuzzifier,
                                                    f"{self.inference.defuzzifier}(&{{g}}, &f)")
        return [f"    {fire}(&{sym}_rules, s, &f);",
                f"    return {call.format(g=f'{sym}_grid')};"]

    def header(self) -> str:
        """The declaration, with what each input and the output are."""
        rb, e, sym = self.rule_base, self.engine, self.symbol
        inf = rb.inference
        how = (f"the weighted average of the terms' {'functions' if self.linear else 'centres'}"
               if not self.grid else f"implication {inf.implication}, aggregation "
               f"{inf.aggregation}, {inf.defuzzifier} on {len(e.grid)} points")
        paragraphs = [f"{sym}_eval: rule base {rb.name} ({self.source}), {rb.kind}, "
                      f"{len(rb.rules)} rules.", ""]
        for p, var in zip(self.parameters, rb.inputs.values()):
            named = p if p == var.name else f"{p} (input {var.name})"
            paragraphs.append(f"    {named}: {_variable_text(var)}")
        paragraphs += ["An input beyond its range counts as the range's end; a NaN input gives "
                       f"NaN. Returns {rb.output.name} ({_variable_text(rb.output)}), or NaN where "
                       f"no rule fires. Inference: AND {inf.and_}, {how}; the DOBs "
                       f"{'multiply the strengths' if inf.weights == 'multiply' else 'are ignored'}."]
        lines = [block(paragraphs), f"{self.signature()};"]
        upper = sym.upper()
        for p, var in zip(self.parameters, rb.inputs.values()):
            lines += [f"#define {upper}_{p.upper()}_MIN ({_number(var.range[0])})",
                      f"#define {upper}_{p.upper()}_MAX ({_number(var.range[1])})"]
        return "\n".join(lines) + "\n"


def _number(value: float) -> str:
    text = format_number(value)
    return text if any(c in text for c in ".e") else text + ".0"


def _variable_text(var) -> str:
    unit = f"{comment(var.unit)}, " if var.unit else "no unit, "
    lo, hi = (format_number(v) for v in var.range)
    return f"{unit}range [{lo}, {hi}]"


def _parameter_names(names: list[str]) -> list[str]:
    """The inputs' names as distinct C parameters, none of the eval function's own names;
    distinct in any case too, since their range macros are upper case."""
    taken, result = set(), []
    for k, name in enumerate(names):
        c_name = identifier(name, "input")
        while c_name.lower() in taken or c_name in LOCALS:
            c_name = f"{c_name}_{k + 1}"
        taken.add(c_name.lower())
        result.append(c_name)
    return result


def _supports(term_grid: np.ndarray) -> tuple[list[int], list[int], np.ndarray]:
    """Per sampled term: its first point above 0 and how many points from there to its last
    one; and those memberships, term after term."""
    first, count, values = [], [], []
    for row in term_grid:
        above = np.flatnonzero(row > 0)
        if len(above):
            first.append(int(above[0]))
            count.append(int(above[-1] - above[0] + 1))
            values.append(row[above[0]:above[-1] + 1])
        else:
            first.append(0)
            count.append(0)
    return first, count, np.concatenate(values) if values else np.zeros(0)


def _grid_step(grid: np.ndarray, lo: float, hi: float) -> float:
    """The step with which k step + lo (the last point hi) is the engine's grid, to the bit."""
    step = (hi - lo) / (len(grid) - 1)
    again = np.arange(len(grid)) * step + lo
    again[-1] = hi
    if not np.array_equal(again, grid):  # numpy changed linspace: the C would sample elsewhere
        raise WorkError("the engine's output grid is not k (hi - lo) / (n - 1) + lo: "
                            "lnhd export cannot reproduce it")
    return step
