"""Fuzzy logic: fuzzy numbers, the rule-base model, the vectorized inference engine and
the completeness and consistency checks."""

from lnhd_cli.fuzzy.numbers import FuzzyNumber, format_number, parse_fuzzy_number, possibility
from lnhd_cli.fuzzy import shapes as _shapes  # noqa: F401  (registers every shape in SHAPES)
from lnhd_cli.fuzzy.rulebase import (Inference, Rule, RuleBase, Variable, condition_text,
                                     load_rule_base, rule_base_json_schema)
from lnhd_cli.fuzzy.engine import Engine
from lnhd_cli.fuzzy.check import check_report, conflicts, format_report
from lnhd_cli.fuzzy.relabel import relabel

__all__ = [
    "Engine", "FuzzyNumber", "Inference", "Rule", "RuleBase", "Variable",
    "check_report", "condition_text", "conflicts", "format_number", "format_report",
    "load_rule_base", "parse_fuzzy_number", "possibility", "relabel", "rule_base_json_schema",
]
