"""Inversion of indirect knowledge: IR (a model of the robot) into DR (a controller).

An IR rule says IF state AND control THEN next state. For every state cell the
rules map control terms (in term order) to next-state terms. Where that map is
monotone, each reachable target term is produced by one control term, or by a
run of neighbouring ones (a plateau: the one of highest DOB is taken, ties to
the middle of the run). The DR rule is IF state AND target THEN control, with
the DOB of the IR rule it came from. A state whose map is not monotone, and a
target no control reaches, are reported and get no rule: they are not guessed.

The DR's target variable is the IR's output variable under the same name, so
an ID log (state, control; next state) reads as a DD log (state, target;
control) against the inverted rule base without renaming a column.
"""

from __future__ import annotations

import itertools

from lnhd_cli.errors import InputError
from lnhd_cli.fuzzy.rulebase import Rule, RuleBase, condition_text

MAX_LISTED = 8  # unreachable cells named in one warning line; the report has them all


def invert(ir: RuleBase, control: str) -> tuple[RuleBase, dict]:
    """Turn an IR rule base into a DR one for the input ``control``; returns (DR, report)."""
    if ir.kind != "IR":
        raise InputError(f"{ir.name} is a {ir.kind} rule base: invert takes IR (a model)")
    if control not in ir.inputs:
        raise InputError(f"{control}: not an input of {ir.name} "
                         f"(inputs are {', '.join(ir.inputs)})", field="control")
    if len(ir.inputs) < 2:
        raise InputError(f"{ir.name} has only the control as input: there is no state")
    names = ir.input_names
    states = [n for n in names if n != control]
    control_terms = ir.inputs[control].term_names
    targets = ir.output.term_names
    best_rule = ir.best_rules()
    rules, non_monotone, unreachable, plateaus = [], [], [], []
    for state in itertools.product(*(ir.inputs[n].term_names for n in states)):
        where = dict(zip(states, state))
        path = []  # (control index, target index, dob) along the control terms
        for k, term in enumerate(control_terms):
            cell = tuple(where[n] if n != control else term for n in names)
            if cell in best_rule:
                rule = ir.rules[best_rule[cell]]
                path.append((k, targets.index(rule.consequent), rule.dob))
        steps = [b[1] - a[1] for a, b in zip(path, path[1:])]
        if any(s > 0 for s in steps) and any(s < 0 for s in steps):
            non_monotone.append({"state": where, "next_by_control": {
                control_terms[k]: targets[t] for k, t, _ in path}})
            continue
        for t_index, target in enumerate(targets):
            run = [(k, dob) for k, t, dob in path if t == t_index]
            if not run:
                unreachable.append({**where, ir.output.name: target})
                continue
            best = max(dob for _, dob in run)
            tied = [k for k, dob in run if dob == best]
            k = tied[(len(tied) - 1) // 2]
            if len(run) > 1:
                plateaus.append({**where, ir.output.name: target,
                                 "controls": [control_terms[j] for j, _ in run],
                                 "chosen": control_terms[k]})
            rules.append(Rule(antecedent={**where, ir.output.name: target},
                              consequent=control_terms[k], dob=best))
    inputs = {n: ir.inputs[n] for n in states}
    inputs[ir.output.name] = ir.output
    report = {"source": ir.name, "control": control, "rules": len(rules),
              "non_monotone": non_monotone, "unreachable": unreachable, "plateaus": plateaus}
    dr = RuleBase(
        name=f"{ir.name}-inverted", kind="DR", source=ir.source,
        description=f"Controller for {control} obtained by inverting the IR rule base {ir.name}.",
        inputs=inputs, output=ir.inputs[control], inference=ir.inference, rules=rules,
        meta={"inverted_from": ir.name, "control": control,
              "non_monotone_states": [s["state"] for s in non_monotone],
              "unreachable": unreachable})
    return dr, report


def at_target(dr: RuleBase, target: str, term: str) -> RuleBase:
    """An inverted DR taken at one target: the rules whose input ``target`` is ``term`` (or
    that leave it out), that input dropped. The controller that aims every state at that
    next state (for example zero error: ``at_target(dr, "X_next", "ZE")``)."""
    if target not in dr.inputs:
        raise InputError(f"{target}: not an input of {dr.name} "
                         f"(inputs are {', '.join(dr.inputs)})", field="target")
    if term not in dr.inputs[target].terms:
        raise InputError(f"{term}: not a term of {target} "
                         f"(terms are {', '.join(dr.inputs[target].term_names)})", field="term")
    if len(dr.inputs) < 2:
        raise InputError(f"{dr.name} has only {target} as input: nothing is left at one target")
    rules = [rule.model_copy(update={"antecedent": {n: t for n, t in rule.antecedent.items()
                                                    if n != target}})
             for rule in dr.rules if rule.antecedent.get(target, term) == term]
    inputs = {n: v for n, v in dr.inputs.items() if n != target}
    meta = dict(dr.meta or {}, target={target: term})
    return dr.replace(name=f"{dr.name}-at-{term}", inputs=inputs, rules=rules, meta=meta)


def report_lines(report: dict) -> list[str]:
    """The warnings ``lnhd invert`` prints: non-monotone states and unreachable targets."""
    control = report["control"]
    lines = []
    for item in report["non_monotone"]:
        path = ", ".join(f"{k}->{v}" for k, v in item["next_by_control"].items())
        lines.append(f"not monotone in {control} where {condition_text(item['state'])} "
                     f"({path}): no rules there")
    unreachable = report["unreachable"]
    if unreachable:
        listed = "; ".join(condition_text(cell) for cell in unreachable[:MAX_LISTED])
        more = " ..." if len(unreachable) > MAX_LISTED else ""
        lines.append(f"{len(unreachable)} (state, target) cells no control reaches: {listed}{more}")
    return lines
