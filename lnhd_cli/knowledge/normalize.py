"""Normalizing rule bases before their DOBs are fused.

Zhou and Meng fuse the NFRB and the EFRB after "normalizing NFRB and EFRB to
ensure the completeness and consistency of the fuzzy rule bases". Without it a
rule only one source gives keeps its DOB under every operator, so a t-norm
cannot say that the sources disagree. Normalizing makes every source state a
DOB for every rule the fusion can choose:

- **consistent**: one consequent per antecedent cell, the source's rule of
  highest DOB there (the first on ties); a rule leaving an input out covers
  every term of it;
- **complete**: a cell the source leaves uncovered (of the cells to complete,
  in a fusion those some source covers) gets the consequent of its
  nearest covered cells (Chebyshev distance over term indices, their
  consequents' indices averaged with DOB weights and rounded half up, as
  filling a gap ``nearest`` does) with their mean DOB times ``COMPLETED`` per
  step of distance: a guess from the neighbours is believed less than a rule;
- **graded**: per cell the source's belief in every term t of the output is
  its DOB times the possibility that its consequent and t name the same value,
  Poss(T_c, T_t) = sup_y min(T_c(y), T_t(y)) (1 for its own term, 0.5 for an
  evenly spaced neighbour, 0 for terms that do not overlap).

A normalized source has one rule per cell and output term (DOB 0 where it
excludes the term), so every operator sees a DOB from every source for every
candidate; the fusion then keeps, per cell, the term of highest fused DOB.
"""

from __future__ import annotations

import numpy as np

from lnhd_cli.fuzzy.numbers import possibility
from lnhd_cli.fuzzy.rulebase import Rule, RuleBase

COMPLETED = 0.5  # DOB factor per step of distance for a cell completed from its neighbours


def term_similarity(base: RuleBase) -> np.ndarray:
    """(terms, terms): Poss(T_a, T_b) between the output's terms."""
    shapes = list(base.output.terms.values())
    return np.array([[possibility(a, b) for b in shapes] for a in shapes])


def cell_beliefs(base: RuleBase, cells=None) -> dict[tuple[str, ...], dict]:
    """Per full antecedent cell: the source's consequent, DOB and how it got there
    (``rule``: its own rule; ``completed``: from the nearest covered cells, with the
    distance); ``cells``: those to complete (default: every cell of the grid)."""
    names = base.input_names
    out_terms = base.output.term_names
    best = base.best_rules()
    beliefs = {}
    for cell, index in best.items():
        rule = base.rules[index]
        beliefs[cell] = {"then": rule.consequent, "dob": rule.dob, "how": "rule"}
    if not best:
        return beliefs
    index = {n: {t: k for k, t in enumerate(base.inputs[n].term_names)} for n in names}
    covered = [cell for cell in base.cells() if cell in best]
    coords = np.array([[index[n][t] for n, t in zip(names, c)] for c in covered])
    wanted = set(base.cells() if cells is None else cells)
    for cell in base.cells():
        if cell in best or cell not in wanted:
            continue
        point = np.array([index[n][t] for n, t in zip(names, cell)])
        distance = np.abs(coords - point).max(axis=1)
        nearest = np.flatnonzero(distance == distance.min())
        dobs = np.array([beliefs[covered[k]]["dob"] for k in nearest])
        terms = np.array([out_terms.index(beliefs[covered[k]]["then"]) for k in nearest])
        weights = dobs if dobs.sum() > 0 else np.ones(len(dobs))
        term = out_terms[int(np.floor(np.average(terms, weights=weights) + 0.5))]
        step = int(distance.min())
        beliefs[cell] = {"then": term, "dob": float(dobs.mean()) * COMPLETED ** step,
                         "how": "completed", "distance": step}
    return beliefs


def normalize(base: RuleBase, cells=None) -> tuple[RuleBase, dict]:
    """The source complete (over ``cells``, default every cell of the grid), consistent and
    graded (see the module); returns it and its cell beliefs (what it said at each cell
    before grading)."""
    similarity = term_similarity(base)
    out_terms = base.output.term_names
    names = base.input_names
    beliefs = cell_beliefs(base, cells)
    rules = []
    for cell in base.cells():
        said = beliefs.get(cell)
        if said is None:
            continue
        own = out_terms.index(said["then"])
        # its own consequent first, then by closeness: ties in the fusion go to what it said
        for k in sorted(range(len(out_terms)), key=lambda k: (-similarity[own, k], abs(k - own))):
            term = out_terms[k]
            rules.append(Rule(antecedent=dict(zip(names, cell)), consequent=term,
                              dob=float(said["dob"] * similarity[own, k])))
    return base.replace(rules=rules), beliefs
