"""Fusion of rule bases into one uniform fuzzy rule base (UFRB).

Sources are rule bases over the same variables and terms (checked: a mismatch
names the variable and term). Each source's DOBs are first multiplied by its
reliability. Then, per antecedent (its full key, inputs left out included):

- a (antecedent, consequent) given by several sources gets the fusion operator
  applied to their DOBs; one given by a single source keeps that DOB;
- several consequents for one antecedent are a conflict: the one of highest
  fused DOB is kept (ties: the earlier source), and the conflict is reported;
- antecedent cells no rule covers are gaps: reported, and with
  ``fill="nearest"`` given a rule from the nearest covered cells of the grid
  (Chebyshev distance over term indices): their consequent indices averaged
  with DOB weights and rounded, their DOBs averaged; marked ``filled``.
"""

from __future__ import annotations

import itertools

import numpy as np

from lnhd_cli.errors import InputError, MismatchError
from lnhd_cli.fuzzy.check import uncovered_cells
from lnhd_cli.fuzzy.rulebase import Rule, RuleBase
from lnhd_cli.knowledge.fusion import OPERATORS, get_operator


def check_same_variables(bases: list[RuleBase], labels: list[str]) -> None:
    first, label = bases[0], labels[0]
    for other, other_label in zip(bases[1:], labels[1:]):
        if other.kind != first.kind:
            raise MismatchError(f"{other_label} is {other.kind} but {label} is {first.kind}")
        if set(other.inputs) != set(first.inputs):
            raise MismatchError(f"inputs differ: {label} has {', '.join(first.inputs)}; "
                                f"{other_label} has {', '.join(other.inputs)}")
        if other.output.name != first.output.name:
            raise MismatchError(f"outputs differ: {label} has {first.output.name}; "
                                f"{other_label} has {other.output.name}")
        for name, var in first.variables.items():
            theirs = other.variables[name]
            if var.term_names != theirs.term_names:
                raise MismatchError(f"terms of {name} differ: {label} has "
                                    f"{', '.join(var.term_names)}; {other_label} has "
                                    f"{', '.join(theirs.term_names)}")
            for term, shape in var.terms.items():
                if theirs.terms[term] != shape:
                    raise MismatchError(f"term {term} of {name} differs: {label} has {shape}; "
                                        f"{other_label} has {theirs.terms[term]}")
            if tuple(var.range) != tuple(theirs.range):
                raise MismatchError(f"range of {name} differs between {label} and {other_label}")


def check_fuse_options(n_sources: int, *, op: str, alpha: float | None = None,
                       weights: str | None = None, median_a: float = 0.5,
                       reliability: list[float] | None = None, fill: str | None = None,
                       given: set[str] | frozenset[str] = frozenset()) -> list[float] | None:
    """The command line's fusion options, checked together before any file is read.

    Refuses an option the operator does not use (``--alpha`` but not wavg), options
    that say the same thing twice (``--alpha`` and ``--weights``), counts that do not
    match the rule bases, and numbers that are not finite or out of range. ``given``
    names the options typed with a default (``median_a``). Returns the weights.
    """
    from lnhd_cli import options

    if n_sources < 2:
        raise InputError("fuse needs at least two rule bases")
    try:
        name = get_operator(op).name
    except InputError:
        raise InputError(f"--op {op}: unknown fusion operator; use one of "
                         f"{', '.join(OPERATORS)}") from None
    options.finite(alpha, "--alpha", low=0.0, high=1.0)
    options.refuse("--alpha", f"is used only by --op wavg, not {name}",
                   when=alpha is not None and name != "wavg")
    options.refuse("--weights", f"is used only by --op wavg or owa, not {name}",
                   when=weights is not None and name not in ("wavg", "owa"))
    options.refuse("--alpha", "and --weights both set wavg's weights: give one of them",
                   when=alpha is not None and weights is not None)
    parsed = options.number_list(weights, "--weights", count=n_sources, low=0.0)
    if parsed is not None and sum(parsed) <= 0:
        raise InputError(f"--weights {weights}: the weights need a positive sum")
    options.refuse("--op", f"wavg without --weights fuses exactly two rule bases (--alpha); give "
                   f"--weights for {n_sources}", when=name == "wavg" and parsed is None
                   and n_sources != 2)
    options.refuse("--op", "owa needs --weights (one per rule base, the largest DOB's first)",
                   when=name == "owa" and parsed is None)
    options.finite(median_a, "--median-a", low=0.0, high=1.0)
    options.refuse("--median-a", f"is used only by --op median, not {name}",
                   when="median_a" in given and name != "median")
    if reliability:
        if len(reliability) != n_sources:
            raise InputError(f"--reliability was given {len(reliability)} times for "
                             f"{n_sources} rule bases: give one per rule base, in order")
        options.each(reliability, "--reliability", low=0.0, high=1.0)
    options.choice(fill, "--fill", ("nearest",))
    return parsed


def fuse(bases: list[RuleBase], labels: list[str], *, op: str = "max",
         alpha: float | None = None, weights: list[float] | None = None, a: float = 0.5,
         reliability: list[float] | None = None, fill: str | None = None) -> tuple[RuleBase, dict]:
    """Fuse two or more rule bases; returns the UFRB and a report of every decision."""
    if len(bases) < 2:
        raise InputError("fuse needs at least two rule bases")
    if len(set(labels)) != len(labels):
        raise InputError("source labels must be unique")
    reliability = [1.0] * len(bases) if reliability is None else list(reliability)
    if len(reliability) != len(bases):
        raise InputError(f"--reliability was given {len(reliability)} times for "
                         f"{len(bases)} rule bases: give one per rule base, in order")
    for value in reliability:
        if not 0.0 <= value <= 1.0:
            raise InputError(f"reliability {value} is outside [0, 1]")
    if fill not in (None, "nearest"):
        raise InputError(f"unknown --fill '{fill}': the only way to fill is 'nearest'")
    check_same_variables(bases, labels)
    operator = get_operator(op)
    params = {}
    if operator.name == "wavg":
        params = {"alpha": alpha, "weights": weights}
    elif operator.name == "owa":
        params = {"weights": weights}
    elif operator.name == "median":
        params = {"a": a}
    first = bases[0]
    names = first.input_names
    n = len(bases)
    # antecedent key -> consequent -> per-source DOB (NaN where the source has no such rule)
    table: dict[tuple, dict[str, np.ndarray]] = {}
    order: list[tuple] = []
    for s, base in enumerate(bases):
        for rule in base.rules:
            key = rule.key(names)
            if key not in table:
                table[key] = {}
                order.append(key)
            dobs = table[key].setdefault(rule.consequent, np.full(n, np.nan))
            value = rule.dob * reliability[s]
            dobs[s] = value if np.isnan(dobs[s]) else max(dobs[s], value)  # within-source duplicate
    decisions, conflicts, rules = [], [], []
    for key in order:
        candidates = []
        for consequent, dobs in table[key].items():
            present = ~np.isnan(dobs)
            if present.sum() > 1:
                fused_dob = float(_fuse_present(operator, dobs, present, params))
                how = operator.name
            else:
                fused_dob, how = float(dobs[present][0]), "kept"
            sources = {labels[s]: (None if np.isnan(dobs[s]) else round(float(dobs[s]), 12))
                       for s in range(n)}
            first_source = int(np.flatnonzero(present)[0])
            candidates.append((fused_dob, -first_source, consequent, sources, how))
        candidates.sort(key=lambda c: (c[0], c[1]), reverse=True)
        fused_dob, _, consequent, sources, how = candidates[0]
        antecedent = {nm: t for nm, t in zip(names, key) if t is not None}
        decisions.append({"if": antecedent, "then": consequent, "sources": sources,
                          "op": how, "dob": round(fused_dob, 12)})
        if len(candidates) > 1:
            conflicts.append({"if": antecedent, "chosen": consequent, "candidates": [
                {"then": c[2], "dob": round(c[0], 12), "sources": c[3]} for c in candidates]})
        meta = {"sources": sources, "op": how}
        if len(candidates) > 1:
            meta["conflict"] = [c[2] for c in candidates[1:]]
        rules.append(Rule(antecedent=antecedent, consequent=consequent,
                          dob=min(1.0, max(0.0, fused_dob)), meta=meta))
    fused = first.replace(
        name="+".join(b.name for b in bases) if len(bases) <= 3 else f"fused-{len(bases)}",
        source="fused", rules=rules,
        description=f"Uniform rule base fused from {', '.join(labels)} with {operator.name}.",
        meta=None)
    gaps = uncovered_cells(fused)
    filled = []
    if fill == "nearest" and gaps:
        filled = _fill_nearest(fused, gaps)
        fused = fused.replace(rules=rules + filled)
    report = {
        "op": operator.name, "class": operator.cls,
        "params": {k: v for k, v in params.items() if v is not None},
        "sources": [{"label": lb, "name": b.name, "rules": len(b.rules), "reliability": r}
                    for lb, b, r in zip(labels, bases, reliability)],
        "rules": decisions, "conflicts": conflicts, "gaps": gaps,
        "filled": [{"if": r.antecedent, "then": r.consequent, "dob": r.dob,
                    "from": r.meta["from"]} for r in filled],
    }
    fused = fused.replace(meta={"fused_from": labels, "op": operator.name,
                                "conflicts": len(conflicts), "gaps": gaps,
                                "filled": len(filled)})
    return fused, report


def _fuse_present(operator, dobs, present, params):
    """The operator over the sources that have the rule (weights follow their sources)."""
    p = dict(params)
    if p.get("weights") is not None:
        p["weights"] = np.asarray(p["weights"], dtype=float)[present]
    return operator(dobs[present], **p)


def _fill_nearest(rule_base: RuleBase, gaps: list[dict[str, str]]) -> list[Rule]:
    names = rule_base.input_names
    out_terms = rule_base.output.term_names
    index = {n: {t: k for k, t in enumerate(rule_base.inputs[n].term_names)} for n in names}
    covered = {}
    for cell in itertools.product(*(rule_base.inputs[n].term_names for n in names)):
        best = None
        for rule in rule_base.rules:
            if all(t is None or t == c for t, c in zip(rule.key(names), cell)):
                if best is None or rule.dob > best.dob:
                    best = rule
        if best is not None:
            covered[cell] = best
    if not covered:
        return []
    cells = list(covered)
    coords = np.array([[index[n][t] for n, t in zip(names, c)] for c in cells])
    filled = []
    for gap in gaps:
        point = np.array([index[n][gap[n]] for n in names])
        distance = np.abs(coords - point).max(axis=1)
        nearest = np.flatnonzero(distance == distance.min())
        dobs = np.array([covered[cells[k]].dob for k in nearest])
        terms = np.array([out_terms.index(covered[cells[k]].consequent) for k in nearest])
        weights = dobs if dobs.sum() > 0 else np.ones(len(dobs))
        term = out_terms[int(np.floor(np.average(terms, weights=weights) + 0.5))]
        filled.append(Rule(antecedent=dict(gap), consequent=term, dob=float(dobs.mean()),
                           meta={"filled": "nearest", "distance": int(distance.min()),
                                 "from": [dict(zip(names, cells[k])) for k in nearest]}))
    return filled
