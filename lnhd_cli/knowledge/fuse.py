"""Fusion of rule bases into one uniform fuzzy rule base (UFRB).

Sources are rule bases over the same variables and terms (checked: a mismatch
names the variable and term). By default each source is first *normalized*
(:mod:`lnhd_cli.knowledge.normalize`: complete, consistent, and a DOB for every
output term of every cell), so that every operator sees a DOB from every
source; ``normalize=False`` fuses the rules as written (the behaviour before
issue 15). Each source's DOBs are then multiplied by its reliability. Then, per
antecedent (its full key, inputs left out included):

- a (antecedent, consequent) given by several sources gets the fusion operator
  applied to their DOBs; one given by a single source keeps that DOB (without
  normalizing only: normalized, every source gives every one);
- the consequent of highest fused DOB is kept (ties: the earlier source's); an
  antecedent where the sources said different consequents (normalized: before
  grading) is a conflict, and reported;
- antecedent cells no rule covers are gaps: reported, and with
  ``fill="nearest"`` given a rule from the nearest covered cells of the grid
  (Chebyshev distance over term indices): their consequent indices averaged
  with DOB weights and rounded, their DOBs averaged; marked ``filled``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lnhd_cli import fields
from lnhd_cli.errors import InputError, MismatchError
from lnhd_cli.fuzzy.rulebase import Rule, RuleBase
from lnhd_cli.knowledge.fusion_operators import OPERATORS, FusionOperator, get_operator
from lnhd_cli.knowledge.normalize import normalize as normalized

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


def check_fusion(n_sources: int, *, op: str, reliability: list[float] | None = None,
                 fill: str | None = None, **params) -> tuple[FusionOperator, dict, list[float]]:
    """Every parameter of a fusion of ``n_sources`` rule bases, checked before any is read.

    ``params`` are the operator's parameters by name (None: not given), checked against
    its declaration (:meth:`FusionOperator.resolve`): a parameter the operator does not
    take, two that say the same thing, counts that do not match the rule bases and
    numbers out of their bounds are refused, naming the field. Returns the operator, its
    parameters as it takes them and one reliability per rule base.
    """
    if n_sources < 2:
        raise InputError("fuse needs at least two rule bases")
    try:
        operator = get_operator(op)
    except InputError:
        raise InputError(f"{op}: unknown fusion operator; use one of {', '.join(OPERATORS)}",
                         field="op") from None
    resolved = operator.resolve(n_sources, params)
    if reliability is None:
        reliability = [1.0] * n_sources
    if len(reliability) != n_sources:
        raise InputError(f"was given {len(reliability)} times for {n_sources} rule bases: give "
                         "one per rule base, in order", field="reliability")
    fields.each(reliability, "reliability", low=0.0, high=1.0)
    fields.choice(fill, "fill", FILL_METHODS)
    return operator, resolved, list(reliability)


def fuse(bases: list[RuleBase], labels: list[str], *, op: str = "max",
         reliability: list[float] | None = None, fill: str | None = None,
         normalize: bool = True, **params) -> tuple[RuleBase, dict]:
    """Fuse two or more rule bases; returns the UFRB and a report of every decision.

    ``labels`` name the sources in the report (see :func:`source_labels`); ``op`` is a
    fusion operator of :mod:`lnhd_cli.knowledge.fusion_operators` and ``params`` its parameters by
    name (``alpha`` or ``weights`` for wavg, ``weights`` for owa, ``median_a`` for median;
    :func:`check_fusion` checks them); ``reliability`` holds one factor per source for its
    DOBs; ``fill="nearest"`` fills the uncovered cells; ``normalize`` normalizes the
    sources first (the report then says, per rule, what each source said before).
    """
    operator, params, reliability = check_fusion(len(bases), op=op, reliability=reliability,
                                                 fill=fill, **params)
    if len(set(labels)) != len(labels):
        raise InputError("source labels must be unique")
    check_same_variables(bases, labels)
    names = bases[0].input_names
    said = None
    if normalize:
        covered = set().union(*(base.best_rules() for base in bases))  # the same cells for all
        graded, said = zip(*(normalized(base, covered) for base in bases))
        table = _dobs_by_antecedent(list(graded), reliability, names)
    else:
        table = _dobs_by_antecedent(bases, reliability, names)
    decisions = [_decide(key, table[key], operator, params, labels, names) for key in table]
    if said is not None:
        decisions = [_before(d, key, said, labels) for d, key in zip(decisions, table)]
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
        "op": operator.name, "class": operator.cls, "normalized": normalize,
        "params": {k: v for k, v in params.items() if v is not None},
        "sources": [{"label": lb, "name": b.name, "rules": len(b.rules), "reliability": r}
                    for lb, b, r in zip(labels, bases, reliability)],
        "rules": [d.decision for d in decisions], "conflicts": conflicts, "gaps": gaps,
        "filled": [{"if": r.antecedent, "then": r.consequent, "dob": r.dob,
                    "from": r.meta["from"]} for r in filled],
    }
    fused = fused.replace(rules=rules + filled,
                          meta={"fused_from": labels, "op": operator.name,
                                "normalized": normalize,
                                "conflicts": len(conflicts), "gaps": gaps, "filled": len(filled)})
    return fused, report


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


def _before(decision: _Decision, key: tuple, said: tuple[dict, ...], labels) -> _Decision:
    """A decision over normalized sources, with what each source said at the cell before
    normalizing (its consequent, DOB and whether a rule or its neighbours said it); a
    conflict is a cell where they said different consequents."""
    before = {label: (None if key not in beliefs else
                      {"then": beliefs[key]["then"], "dob": round(beliefs[key]["dob"], 12),
                       "how": beliefs[key]["how"]})
              for label, beliefs in zip(labels, said)}
    decision.decision["before"] = before
    decision.rule.meta["before"] = {label: None if b is None else f"{b['then']} {b['dob']:.6g}"
                                    + (" (completed)" if b["how"] == "completed" else "")
                                    for label, b in before.items()}
    proposed = list(dict.fromkeys(b["then"] for b in before.values() if b is not None))
    if len(proposed) > 1 or decision.rule.consequent not in proposed:
        fused = {c["then"]: c for c in decision.conflict["candidates"]}
        decision.conflict["candidates"] = [fused[t] for t in
                                           dict.fromkeys([decision.rule.consequent, *proposed])]
        decision.rule.meta["conflict"] = [t for t in proposed if t != decision.rule.consequent]
    else:
        decision.conflict = None
        decision.rule.meta.pop("conflict", None)
    return decision


def _fuse_present(operator, dobs, present, params):
    """The operator over the sources that have the rule (weights follow their sources)."""
    per_source = {p.name for p in operator.parameters if p.per_source}
    return operator.apply(dobs[present], {
        k: np.asarray(v, dtype=float)[present] if k in per_source and v is not None else v
        for k, v in params.items()})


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
