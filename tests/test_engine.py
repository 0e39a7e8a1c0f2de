"""The engine against values worked out by hand on a five-point output grid."""

import numpy as np
import pytest

from lnhd_cli.fuzzy.engine import Engine
from lnhd_cli.fuzzy.rulebase import load_rule_base

from conftest import rule_base_text
from test_engine_properties import grid_centroid

TWO = {"L": "tri(0, 0, 1)", "H": "tri(0, 1, 1)"}


def one_input(**inference):
    inference.setdefault("resolution", 5)
    return Engine(load_rule_base(rule_base_text(
        {"X": (0, 1, TWO)}, ("u", (0, 1, TWO)),
        ["IF X is L THEN u is L", "IF X is H THEN u is H"], inference)))


# x = 0.25: L fires 0.75, H 0.25; grid y = 0, .25, .5, .75, 1
@pytest.mark.parametrize("inference, expected", [
    # clipped .75,.75,.5,.25,.25: moment .875 / area 2.5
    ({}, 0.35),
    # scaled .75,.5625,.375,.1875,.25: .71875 / 2.125
    ({"implication": "prod"}, 0.71875 / 2.125),
    # a + b - ab: .75,.8125,.625,.4375,.25: 1.09375 / 2.875
    ({"aggregation": "probsum"}, 1.09375 / 2.875),
    # sum: .75,1,.75,.5,.25: 1.25 / 3.25
    ({"aggregation": "sum"}, 1.25 / 3.25),
    # sum of scaled: .75,.625,.5,.375,.25: .9375 / 2.5
    ({"aggregation": "sum", "implication": "prod"}, 0.375),
    # half of 2.5 is reached at the second point
    ({"defuzzifier": "bisector"}, 0.25),
    ({"defuzzifier": "mom"}, 0.125),
    ({"defuzzifier": "som"}, 0.0),
    ({"defuzzifier": "lom"}, 0.25),
    # centres 0 and 1 weighted .75 and .25
    ({"defuzzifier": "wavg"}, 0.25),
])
def test_one_input_by_hand(inference, expected):
    engine = one_input(**inference)
    assert engine([[0.25]])[0] == pytest.approx(expected, abs=1e-12)
    assert engine.evaluate_one(0.25) == pytest.approx(expected, abs=1e-12)


def two_inputs(**inference):
    return Engine(load_rule_base(rule_base_text(
        {"X": (0, 1, TWO), "Y": (0, 1, TWO)}, ("u", (0, 1, TWO)),
        ["IF X is L AND Y is L THEN u is L WITH 0.5", "IF X is H AND Y is H THEN u is H"],
        inference)))


@pytest.mark.parametrize("norm, expected", [
    ("min", [0.4 * 0.5, 0.25]), ("prod", [0.3 * 0.5, 0.15]), ("lukasiewicz", [0.15 * 0.5, 0.0])])
def test_and_norms_and_dob_weighting(norm, expected):
    # x = .25: L .75, H .25; y = .6: L .4, H .6
    assert np.allclose(two_inputs(**{"and": norm}).strengths([[0.25, 0.6]])[0], expected)


def test_weights_ignore_drops_the_dob():
    assert np.allclose(two_inputs(weights="ignore").strengths([[0.25, 0.6]])[0], [0.4, 0.25])


def test_inputs_outside_the_range_are_clipped():
    engine = one_input()
    assert engine([[-3.0]])[0] == engine([[0.0]])[0]
    assert engine([[7.0]])[0] == engine([[1.0]])[0]


def test_no_rule_fired_gives_nan():
    engine = Engine(load_rule_base(rule_base_text(
        {"X": (0, 1, TWO)}, ("u", (0, 1, TWO)), ["IF X is H THEN u is H"])))
    assert np.isnan(engine([[0.0]])[0])
    assert np.isnan(engine.evaluate_one(0.0))
    assert not engine.fired([[0.0]])[0] and engine.fired([[0.5]])[0]
    assert np.isnan(engine([[np.nan]])[0])


def test_rule_leaving_out_an_input_ignores_it():
    engine = Engine(load_rule_base(rule_base_text(
        {"X": (0, 1, TWO), "Y": (0, 1, TWO)}, ("u", (0, 1, TWO)), ["{if: {X: H}, then: H}"])))
    assert np.allclose(engine.strengths([[0.3, 0.0], [0.3, 1.0]])[:, 0], [0.3, 0.3])


def test_fast_centroid_equals_the_grid_on_the_shipped_rules(root):
    for name in ("sagittal_expert.yaml", "frontal_expert.yaml"):
        engine = Engine(load_rule_base((root / "rules" / name).read_text()))
        rng = np.random.default_rng(1)
        x = rng.uniform(engine.lows * 1.2, engine.highs * 1.2, size=(2000, 2))
        assert np.allclose(engine(x), grid_centroid(engine, x), atol=1e-12, equal_nan=True)
