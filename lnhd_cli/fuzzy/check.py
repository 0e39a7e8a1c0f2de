"""Completeness and consistency of a rule base (``lnhd check``)."""

from __future__ import annotations

from lnhd_cli.errors import shown_name
from lnhd_cli.fuzzy.rulebase import RuleBase, condition_text


def conflicts(rule_base: RuleBase) -> list[dict]:
    """Groups of rules with the same antecedent and different consequents."""
    names = rule_base.input_names
    groups: dict[tuple, list[int]] = {}
    for index, rule in enumerate(rule_base.rules):
        groups.setdefault(rule.key(names), []).append(index)
    found = []
    for key, indices in groups.items():
        consequents = sorted({rule_base.rules[i].consequent for i in indices})
        if len(consequents) > 1:
            found.append({"if": {n: t for n, t in zip(names, key) if t is not None},
                          "consequents": consequents, "rules": [i + 1 for i in indices]})
    return found


def check_report(rule_base: RuleBase, file: str) -> dict:
    """What ``lnhd check`` prints as JSON for one file: validity, completeness, consistency."""
    gaps = rule_base.uncovered_cells()
    clashes = conflicts(rule_base)
    return {
        "file": file,
        "valid": True,
        "name": rule_base.name,
        "kind": rule_base.kind,
        "inputs": rule_base.input_names,
        "output": rule_base.output.name,
        "rules": len(rule_base.rules),
        "cells": len(rule_base.cells()),
        "uncovered": gaps,
        "conflicts": clashes,
        "complete": not gaps,
        "consistent": not clashes,
    }


def format_report(report: dict) -> str:
    """The report of :func:`check_report` as the lines ``lnhd check`` prints."""
    lines = [f"{shown_name(report['file'])}: valid {report['kind']} rule base '{report['name']}', "
             f"{report['rules']} rules over {', '.join(report['inputs'])} -> {report['output']}"]
    if report["complete"]:
        lines.append(f"  complete: all {report['cells']} antecedent cells covered")
    else:
        lines.append(f"  incomplete: {len(report['uncovered'])} of {report['cells']} "
                     "antecedent cells covered by no rule:")
        for gap in report["uncovered"]:
            lines.append("    " + condition_text(gap))
    if report["consistent"]:
        lines.append("  consistent: no antecedent has two consequents")
    else:
        lines.append(f"  inconsistent: {len(report['conflicts'])} antecedents with different "
                     "consequents:")
        for clash in report["conflicts"]:
            cond = condition_text(clash["if"]) or "(always)"
            lines.append(f"    {cond}: {' / '.join(clash['consequents'])} "
                         f"(rules {', '.join(map(str, clash['rules']))})")
    return "\n".join(lines)
