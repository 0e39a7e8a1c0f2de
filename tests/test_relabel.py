"""Learned terms named by their place on the output's scale (``relabel``)."""

import numpy as np
import pytest

from lnhd_cli.fuzzy.engine import Engine
from lnhd_cli.fuzzy.relabel import relabel
from lnhd_cli.fuzzy.rulebase import load_rule_base
from lnhd_cli.learning.actor import RuleBaseActor

from conftest import ROOT, rule_base_text

START = {n: load_rule_base((ROOT / "rules/start" / f"{n}.yaml").read_text())
         for n in ("sagittal", "frontal", "sagittal_phase", "frontal_phase")}
WAVG = {"defuzzifier": "wavg"}


def _scale_base(names_and_centres: dict, values: list[float], lo=-15, hi=15, own=True):
    """A rule base over u (one term per rule); with ``own`` each rule ends on a term of its
    own (T1, T2, ...) at the given value, as a learner leaves it; else on the named terms."""
    letters = [chr(ord("A") + k) for k in range(len(values))]
    if own:
        terms = {f"T{k + 1}": f"tri({v - 4}, {v}, {v + 4})" for k, v in enumerate(values)}
        rules = [f"IF u is {a} THEN y is T{k + 1}" for k, a in enumerate(letters)]
    else:
        terms = {n: f"tri({c - 4}, {c}, {c + 4})" for n, c in names_and_centres.items()}
        rules = [f"IF u is {a} THEN y is {v}" for a, v in zip(letters, values)]
    return load_rule_base(rule_base_text({"u": (0, 1, letters)}, ("y", (lo, hi, terms)), rules, WAVG))


def _named(base):
    lo, hi = base.output.range
    return [(r.consequent, base.output.terms[r.consequent].centre(lo, hi)) for r in base.rules]


def test_moved_terms_take_the_name_of_the_nearest_point_of_the_extended_scale():
    original = _scale_base({"NS": -4, "ZE": 0, "PS": 4}, ["ZE"] * 8, own=False)
    learned = _scale_base({}, [5.1, 2.2, 5.8, -1.2, 15, 15, -11, 4.5])
    named = relabel(learned, original)
    # the scale NS ZE PS goes on as PM 8, PB 12 and NM -8, NB -12; beyond PB from 14
    assert _named(named) == [("PS_hi", 5.1), ("PS_lo", 2.2), ("PS_hi2", 5.8), ("ZE", -1.2),
                             ("beyond_PB", 15), ("beyond_PB", 15), ("NB", -11), ("PS", 4.5)]
    # rules on one value share a term; NS, which no rule ends on, stays as the expert drew it
    assert named.output.term_names == ["NB", "NS", "ZE", "PS_lo", "PS", "PS_hi", "PS_hi2",
                                       "beyond_PB"]
    assert str(named.output.terms["NS"]) == "tri(-8, -4, 0)"
    grid = np.linspace(0, 1, 1001)[:, None]
    assert np.array_equal(Engine(named)(grid), Engine(learned)(grid), equal_nan=True)
    assert relabel(named, original).to_yaml() == named.to_yaml()


def test_names_outside_the_usual_vocabulary_are_not_continued():
    original = _scale_base({"Low": 0, "High": 10}, ["Low"] * 5, lo=-5, hi=20, own=False)
    learned = _scale_base({}, [12, 17, 19, -4, 0], lo=-5, hi=20)
    assert _named(relabel(learned, original)) == [
        ("High", 12), ("beyond_High", 17), ("beyond_High_2", 19), ("Low_lo", -4), ("Low", 0)]


def test_a_derived_name_never_takes_a_name_the_original_uses():
    original = _scale_base({"ZE": 0, "ZE_hi": 3}, ["ZE"] * 3, own=False)
    learned = _scale_base({}, [0, 0.5, 3])  # ZE_hi would be 0.5's name, but 3 is ZE_hi
    assert _named(relabel(learned, original)) == [("ZE", 0), ("ZE_hi_", 0.5), ("ZE_hi", 3)]


@pytest.mark.parametrize("name", sorted(START))
def test_relabelling_changes_no_inference_and_names_say_the_sign(name):
    original = START[name]
    actor = RuleBaseActor(original)
    lo, hi = original.output.range
    rng = np.random.default_rng(7)
    rows = np.column_stack([rng.uniform(v.range[0] - 0.1, v.range[1] + 0.1, 2000)
                            for v in original.inputs.values()])
    if "phase" in original.inputs:
        rows = np.append(-1.0, np.linspace(0, 1, 401))[:, None]  # the values the channel takes
    assert relabel(actor.template, actor.template).to_yaml() == actor.template.to_yaml()
    for draw in range(3):
        centres = actor.randomized(rng)
        # as the learner once wrote it: every rule on a term of its own, at its centre
        own = {f"T{r + 1}": actor.template.output.terms[rule.consequent].moved_to(c, lo, hi)
               for r, (rule, c) in enumerate(zip(actor.template.rules, centres))}
        learned = actor.template.replace(
            output=actor.template.output.with_terms(own),
            rules=[rule.model_copy(update={"consequent": f"T{r + 1}"})
                   for r, rule in enumerate(actor.template.rules)])
        named = relabel(learned, actor.template)
        assert np.array_equal(Engine(named)(rows), Engine(learned)(rows), equal_nan=True)
        # a name per distinct learned term (two rules at one centre may hold different shapes:
        # a moved shoulder and a moved triangle), besides the original's own names
        shapes = {(t.kind, tuple(float(p) for p in t.params)) for t in own.values()}
        assert len(named.output.terms) <= len(shapes) + len(actor.template.output.terms)
        for term, value in _named(named):
            assert term[0] in "NPZb", term
            if term.startswith("N") or term.startswith("beyond_N"):
                assert value < 0, (term, value)
            if term.startswith("P") or term.startswith("beyond_P"):
                assert value > 0, (term, value)
        assert [r.consequent for r in actor.rule_base(centres).rules] == \
            [r.consequent for r in named.rules]
