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

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lnhd_cli.errors import InputError, MismatchError
from lnhd_cli.fuzzy.rulebase import Rule, RuleBase, condition_text
from lnhd_cli.knowledge.fusion import OPERATORS, FusionOperator, get_operator

FILL_METHODS = ("nearest",)
NAMED_SOURCES = 3  # a fused rule base is named after its sources up to this many


def source_labels(paths: list[str]) -> list[str]:
    """Short unique names for the sources: file stems (``stdin`` for ``-``), numbered on a clash."""
    stems = ["stdin" if p == "-" else Path(p).stem for p in paths]
    if len(set(stems)) == len(stems):
        return stems
    return [f"{i + 1}:{s}" for i, s in enumerate(stems)]


def check_same_variables(bases: list[RuleBase], labels: list[str], *, outputs: bool = True) -> None:
    """A :class:`MismatchError` naming the variable or term where two sources differ
    (``outputs=False``: only the output's name is compared, not its terms and range)."""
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
        for name, var in (first.variables if outputs else first.inputs).items():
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
    """Fuse two or more rule bases; returns the UFRB and a report of every decision.

    ``labels`` name the sources in the report (see :func:`source_labels`); ``op`` is a
    fusion operator of :mod:`lnhd_cli.knowledge.fusion` with its parameter (``alpha`` or
    ``weights`` for wavg, ``weights`` for owa, ``a`` for median); ``reliability`` holds
    one factor per source for its DOBs; ``fill="nearest"`` fills the uncovered cells.
    """
    reliability = _check_sources(bases, labels, reliability, fill)
    operator = get_operator(op)
    params = _operator_params(operator, alpha=alpha, weights=weights, a=a)
    names = bases[0].input_names
    table = _dobs_by_antecedent(bases, reliability, names)
    decisions = [_decide(key, table[key], operator, params, labels, names) for key in table]
    rules = [d.rule for d in decisions]
    fused = bases[0].replace(
        name="+".join(b.name for b in bases) if len(bases) <= NAMED_SOURCES else f"fused-{len(bases)}",
        source="fused", rules=rules,
        description=f"Uniform rule base fused from {', '.join(labels)} with {operator.name}.",
        meta=None)
    gaps = fused.uncovered_cells()
    filled = _fill_nearest(fused, gaps) if fill == "nearest" and gaps else []
    conflicts = [d.conflict for d in decisions if d.conflict is not None]
    report = {
        "op": operator.name, "class": operator.cls,
        "params": {k: v for k, v in params.items() if v is not None},
        "sources": [{"label": lb, "name": b.name, "rules": len(b.rules), "reliability": r}
                    for lb, b, r in zip(labels, bases, reliability)],
        "rules": [d.decision for d in decisions], "conflicts": conflicts, "gaps": gaps,
        "filled": [{"if": r.antecedent, "then": r.consequent, "dob": r.dob,
                    "from": r.meta["from"]} for r in filled],
    }
    fused = fused.replace(rules=rules + filled,
                          meta={"fused_from": labels, "op": operator.name,
                                "conflicts": len(conflicts), "gaps": gaps, "filled": len(filled)})
    return fused, report


def _check_sources(bases, labels, reliability, fill) -> list[float]:
    """The sources and options checked; returns one reliability per source."""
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
    if fill is not None and fill not in FILL_METHODS:
        raise InputError(f"unknown --fill '{fill}': the only way to fill is 'nearest'")
    check_same_variables(bases, labels)
    return reliability


def _operator_params(operator: FusionOperator, *, alpha, weights, a) -> dict:
    """The parameters the operator takes, and only those."""
    if operator.name == "wavg":
        return {"alpha": alpha, "weights": weights}
    if operator.name == "owa":
        return {"weights": weights}
    if operator.name == "median":
        return {"a": a}
    return {}


def _dobs_by_antecedent(bases, reliability, names) -> dict[tuple, dict[str, np.ndarray]]:
    """Antecedent key -> consequent -> per-source DOB x reliability (NaN: no such rule).

    Keys keep the order in which the sources first give them; a source giving one rule
    twice counts with its higher DOB.
    """
    table: dict[tuple, dict[str, np.ndarray]] = {}
    for s, base in enumerate(bases):
        for rule in base.rules:
            dobs = table.setdefault(rule.key(names), {}).setdefault(
                rule.consequent, np.full(len(bases), np.nan))
            value = rule.dob * reliability[s]
            dobs[s] = value if np.isnan(dobs[s]) else max(dobs[s], value)
    return table


@dataclass
class _Decision:
    rule: Rule
    decision: dict
    conflict: dict | None


def _decide(key, by_consequent, operator, params, labels, names) -> _Decision:
    """One antecedent: fuse each consequent's DOBs, keep the highest (ties: earlier source)."""
    candidates = []
    for consequent, dobs in by_consequent.items():
        present = ~np.isnan(dobs)
        if present.sum() > 1:
            fused_dob, how = float(_fuse_present(operator, dobs, present, params)), operator.name
        else:
            fused_dob, how = float(dobs[present][0]), "kept"
        sources = {label: (None if np.isnan(d) else round(float(d), 12))
                   for label, d in zip(labels, dobs)}
        first_source = int(np.flatnonzero(present)[0])
        candidates.append((fused_dob, -first_source, consequent, sources, how))
    candidates.sort(key=lambda c: (c[0], c[1]), reverse=True)
    fused_dob, _, consequent, sources, how = candidates[0]
    antecedent = {name: term for name, term in zip(names, key) if term is not None}
    decision = {"if": antecedent, "then": consequent, "sources": sources, "op": how,
                "dob": round(fused_dob, 12)}
    meta = {"sources": sources, "op": how}
    conflict = None
    if len(candidates) > 1:
        meta["conflict"] = [c[2] for c in candidates[1:]]
        conflict = {"if": antecedent, "chosen": consequent, "candidates": [
            {"then": c[2], "dob": round(c[0], 12), "sources": c[3]} for c in candidates]}
    rule = Rule(antecedent=antecedent, consequent=consequent,
                dob=min(1.0, max(0.0, fused_dob)), meta=meta)
    return _Decision(rule, decision, conflict)


def _fuse_present(operator, dobs, present, params):
    """The operator over the sources that have the rule (weights follow their sources)."""
    p = dict(params)
    if p.get("weights") is not None:
        p["weights"] = np.asarray(p["weights"], dtype=float)[present]
    return operator(dobs[present], **p)


def _fill_nearest(rule_base: RuleBase, gaps: list[dict[str, str]]) -> list[Rule]:
    """A rule for each gap from the covered cells at the least Chebyshev distance."""
    names = rule_base.input_names
    out_terms = rule_base.output.term_names
    index = {n: {t: k for k, t in enumerate(rule_base.inputs[n].term_names)} for n in names}
    best = rule_base.best_rules()
    if not best:
        return []
    cells = [cell for cell in rule_base.cells() if cell in best]  # grid order
    covering = [rule_base.rules[best[c]] for c in cells]
    coords = np.array([[index[n][t] for n, t in zip(names, c)] for c in cells])
    filled = []
    for gap in gaps:
        point = np.array([index[n][gap[n]] for n in names])
        distance = np.abs(coords - point).max(axis=1)
        nearest = np.flatnonzero(distance == distance.min())
        dobs = np.array([covering[k].dob for k in nearest])
        terms = np.array([out_terms.index(covering[k].consequent) for k in nearest])
        weights = dobs if dobs.sum() > 0 else np.ones(len(dobs))
        term = out_terms[int(np.floor(np.average(terms, weights=weights) + 0.5))]
        filled.append(Rule(antecedent=dict(gap), consequent=term, dob=float(dobs.mean()),
                           meta={"filled": "nearest", "distance": int(distance.min()),
                                 "from": [dict(zip(names, cells[k])) for k in nearest]}))
    return filled


def report_lines(report: dict) -> list[str]:
    """The messages ``lnhd fuse`` prints: each conflict and its choice, and the gaps."""
    lines = []
    for clash in report["conflicts"]:
        others = ", ".join(f"{c['then']} ({c['dob']:.3g})" for c in clash["candidates"])
        lines.append(f"conflict where {condition_text(clash['if'])}: {others}; "
                     f"kept {clash['chosen']}")
    if report["gaps"]:
        state = "filled" if report["filled"] else "left open (--fill nearest fills them)"
        lines.append(f"{len(report['gaps'])} uncovered cells {state}")
    return lines
