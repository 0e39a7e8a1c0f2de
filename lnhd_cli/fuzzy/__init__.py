"""Fuzzy logic: fuzzy numbers, the rule-base model and the vectorized inference engine."""

from lnhd_cli.fuzzy.numbers import FuzzyNumber, parse_fuzzy_number, possibility
from lnhd_cli.fuzzy.rulebase import Inference, Rule, RuleBase, Variable, load_rule_base
from lnhd_cli.fuzzy.engine import Engine

__all__ = [
    "Engine", "FuzzyNumber", "Inference", "Rule", "RuleBase", "Variable",
    "load_rule_base", "parse_fuzzy_number", "possibility",
]
