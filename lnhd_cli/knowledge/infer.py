"""``lnhd infer`` as a library call: a rule base over the rows of a numeric CSV."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lnhd_cli.errors import shown_name
from lnhd_cli.fuzzy.engine import Engine
from lnhd_cli.fuzzy.numbers import format_number
from lnhd_cli.fuzzy.rulebase import RuleBase
from lnhd_cli.knowledge.logs import csv_line, read_numeric_table, table_rows


@dataclass
class InferredTable:
    """The input rows with the output column appended, and what to tell the user."""

    text: str  # CSV: the header and the rows as read, plus the output column
    rows: int
    unfired: int  # rows whose output cell is empty (no rule fired, or an input was missing)
    warnings: list[str] = field(default_factory=list)


def result_column(output: str, header: list[str]) -> str:
    """The name of the column the results go in: the output's, else ``OUTPUT_inferred``,
    else the first of ``OUTPUT_inferred_2``, ``_3``, ... that the header does not have (the
    numbering of relabelled terms' ``beyond_NAME_2``), so no column is written twice."""
    if output not in header:
        return output
    name, k = f"{output}_inferred", 1
    while name in header:
        k += 1
        name = f"{output}_inferred_{k}"
    return name


def infer_table(rule_base: RuleBase, text: str, file: str) -> InferredTable:
    """Evaluate ``rule_base`` on every row of the CSV ``text`` (columns by name).

    The rows are copied cell by cell, quoted where CSV needs it (``#`` metadata lines
    are dropped); only the input columns must hold numbers; the
    output column is named after the rule base's output (:func:`result_column` when the
    input already has such a column).
    """
    _, header, table, _ = read_numeric_table(text, file, columns=rule_base.input_names)
    x = table[:, [header.index(n) for n in rule_base.input_names]]
    values = Engine(rule_base)(x) if len(x) else np.zeros(0)
    warnings = []
    out_name = result_column(rule_base.output.name, header)
    if out_name != rule_base.output.name:
        warnings.append(f"{shown_name(file)} already has a column {rule_base.output.name}; "
                        f"the result is written as {out_name}")
    rows = table_rows(text, file)
    lines = [csv_line(header + [out_name])]
    lines += [csv_line(row + ["" if np.isnan(v) else format_number(v)]) for row, v in zip(rows, values)]
    unfired = int(np.isnan(values).sum())
    if unfired:
        warnings.append(f"no rule fired (or an input was missing) on {unfired} of {len(values)} "
                        "rows: their output cell is empty")
    return InferredTable("\n".join(lines) + "\n", len(values), unfired, warnings)
