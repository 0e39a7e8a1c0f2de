"""Property tests of the engine on random rule bases."""

import numpy as np
from hypothesis import given, settings, strategies as st

from lnhd_cli.fuzzy.engine import Engine
from lnhd_cli.fuzzy.operators import AGGREGATIONS, AND_NORMS, DEFUZZIFIERS, IMPLICATIONS
from lnhd_cli.fuzzy.rulebase import Inference, Rule, RuleBase, Variable, shorthand_terms

NAMES = ["A", "B", "C", "D", "E", "F"]


@st.composite
def rule_bases(draw, single_consequent=False, implication=None, defuzzifier=None):
    n_inputs = draw(st.integers(1, 3))
    inputs = {}
    for i in range(n_inputs):
        lo = draw(st.floats(-5, 4))
        hi = lo + draw(st.floats(0.1, 5))
        names = NAMES[:draw(st.integers(2, 5))]
        inputs[f"x{i}"] = Variable(name=f"x{i}", range=(lo, hi), terms=shorthand_terms(names, lo, hi))
    lo = draw(st.floats(-5, 4))
    hi = lo + draw(st.floats(0.1, 5))
    out_names = NAMES[:draw(st.integers(2, 5))]
    output = Variable(name="y", range=(lo, hi), terms=shorthand_terms(out_names, lo, hi))
    fixed = draw(st.sampled_from(out_names))
    rules = []
    for _ in range(draw(st.integers(1, 12))):
        antecedent = {name: draw(st.sampled_from(var.term_names)) for name, var in inputs.items()
                      if draw(st.booleans()) or n_inputs == 1}
        consequent = fixed if single_consequent else draw(st.sampled_from(out_names))
        rules.append(Rule(antecedent=antecedent, consequent=consequent,
                          dob=draw(st.floats(0.05, 1.0))))
    inference = Inference(**{
        "and": draw(st.sampled_from(AND_NORMS.names())),
        "implication": implication or draw(st.sampled_from(IMPLICATIONS.names())),
        # one shared consequent: the aggregations under which its rules make the term's level
        "aggregation": draw(st.sampled_from(AGGREGATIONS.names() if not single_consequent
                                            else AGGREGATIONS.names(lambda a: a.union or a.additive))),
        "defuzzifier": defuzzifier or draw(st.sampled_from(DEFUZZIFIERS.names())),
        "resolution": draw(st.integers(11, 301)),
    })
    return RuleBase(name="random", kind="DR", inputs=inputs, output=output, rules=rules,
                    inference=inference)


def random_inputs(engine, seed, n=40):
    rng = np.random.default_rng(seed)
    span = engine.highs - engine.lows
    return rng.uniform(engine.lows - 0.2 * span, engine.highs + 0.2 * span,
                       size=(n, engine.n_inputs))


@settings(max_examples=150, deadline=None)
@given(rule_bases(), st.integers(0, 1000))
def test_outputs_stay_inside_the_output_range(rb, seed):
    engine = Engine(rb)
    out = engine(random_inputs(engine, seed))
    lo, hi = rb.output.range
    fired = ~np.isnan(out)
    assert np.all((out[fired] >= lo - 1e-9) & (out[fired] <= hi + 1e-9))
    # an output implies a fired rule (a fired term can still have no area on a coarse grid)
    assert np.all(engine.fired(random_inputs(engine, seed))[fired])


@settings(max_examples=150, deadline=None)
@given(rule_bases(single_consequent=True, implication="prod"), st.integers(0, 1000))
def test_one_shared_consequent_gives_that_terms_own_value(rb, seed):
    engine = Engine(rb)
    out = engine(random_inputs(engine, seed))
    term = rb.rules[0].consequent
    # a rule without conditions fires fully everywhere: its output is the term's own value
    alone = Engine(rb.replace(rules=[Rule(antecedent={}, consequent=term)]))(
        np.array([engine.lows]))[0]
    fired = ~np.isnan(out)
    assert np.allclose(out[fired], alone, atol=1e-9 * (1 + abs(alone)))


@settings(max_examples=150, deadline=None)
@given(rule_bases(), st.integers(0, 1000))
def test_a_batch_equals_its_rows_one_by_one(rb, seed):
    engine = Engine(rb)
    x = random_inputs(engine, seed, n=25)
    batch = engine(x)
    single = np.array([engine(row[None, :])[0] for row in x])
    one = np.array([engine.evaluate_one(*row) for row in x])
    assert np.allclose(batch, single, equal_nan=True, atol=1e-12)
    assert np.allclose(batch, one, equal_nan=True, atol=1e-9)
    if rb.inference.defuzzifier == "wavg":  # the single-sample path ends in the same numpy calls
        assert np.array_equal(single, one, equal_nan=True)


@settings(max_examples=150, deadline=None)
@given(rule_bases(defuzzifier="centroid", implication="min"), st.integers(0, 1000))
def test_fast_centroid_equals_the_grid_computation(rb, seed):
    engine = Engine(rb)
    x = random_inputs(engine, seed)
    assert np.allclose(engine(x), grid_centroid(engine, x), equal_nan=True,
                       atol=1e-9 * (1 + np.abs(rb.output.range).max()))


def grid_centroid(engine, x):
    """Mamdani with min implication by the book, on the engine's output grid."""
    s = engine.strengths(x)
    clipped = np.minimum(s[:, :, None], engine.term_grid[engine.rule_output][None, :, :])
    aggregation = engine.rule_base.inference.aggregation
    if aggregation == "max":
        output = clipped.max(axis=1)
    elif aggregation == "sum":
        output = clipped.sum(axis=1)
    else:
        output = 1.0 - np.prod(1.0 - clipped, axis=1)
    area = output.sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(area > 0, (output @ engine.grid) / area, np.nan)
