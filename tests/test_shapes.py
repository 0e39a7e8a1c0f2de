"""The term shapes of lnhd_cli/fuzzy/shapes.py: each class's notation, membership, peak,
mirror and move, in the engine and in extraction."""

import math

import pytest
from hypothesis import given, strategies as st

from lnhd_cli.errors import FuzzyNumberError
from lnhd_cli.fuzzy.numbers import parse_fuzzy_number


@pytest.mark.parametrize("text, centre, moved", [
    ("tri(0.2, 0.2, 0.5)", 0.3, "tri(0, 0.3, 0.6)"),          # open shoulder inside the range
    ("tri(0.5, 0.8, 0.8)", 0.6, "tri(0.3, 0.6, 0.9)"),        # the same on the right
    ("tri(0, 0, 0.5)", 0.3, "tri(-0.2, 0.3, 0.8)"),           # a shoulder at the range's end
    ("trap(0.2, 0.2, 0.4, 0.6)", 0.5, "trap(0.2, 0.4, 0.6, 0.8)"),
    ("trap(0, 0.1, 0.9, 1)", 0.9, None),                      # the range cuts the moved core
    ("gauss(2, 0.5)", 0.5, "gauss(0.5, 0.5)"),                # a peak outside the range
])
def test_moved_to_puts_the_mean_of_maximum_inside_the_range_at_the_centre(text, centre, moved):
    term = parse_fuzzy_number(text).moved_to(centre, 0.0, 1.0)
    assert term.centre(0.0, 1.0) == pytest.approx(centre, abs=1e-12)
    assert term.kind == parse_fuzzy_number(text).kind
    if moved is not None:
        assert term.params == pytest.approx(parse_fuzzy_number(moved).params, abs=1e-12)


@given(st.floats(0.05, 0.95), st.floats(0.0, 1.0), st.sampled_from(
    ["tri(0.3, 0.3, 0.6)", "tri(0.1, 0.4, 0.4)", "trap(0, 0, 0.2, 0.5)", "trap(0.2, 0.5, 0.9, 0.9)",
     "tri(0.1, 0.5, 0.7)", "trap(0.1, 0.2, 0.8, 0.95)", "gbell(0.1, 2, 0.3)", "singleton(0.4)"]))
def test_moved_to_reaches_every_centre_of_the_range(lo, target, text):
    hi = 1.0
    centre = lo + target * (hi - lo)
    assert parse_fuzzy_number(text).moved_to(centre, lo, hi).centre(lo, hi) == pytest.approx(
        centre, abs=1e-9)


@pytest.mark.parametrize("text", ["trap(0, 0, 1, 1)", "sigmoid(4, 0.5)"])
def test_a_peak_reaching_to_infinity_cannot_be_moved(text):
    with pytest.raises(FuzzyNumberError) as info:
        parse_fuzzy_number(text).moved_to(0.3, 0.0, 1.0)
    assert info.value.message == (f"{text}: its highest membership reaches to infinity, so it "
                                  "has no centre to move")


def test_a_move_without_a_range_is_a_plain_shift():
    term = parse_fuzzy_number("tri(0, 1, 3)").moved_to(2.0)
    assert term == parse_fuzzy_number("tri(1, 2, 4)")
    assert math.isclose(parse_fuzzy_number("gauss(0, 1)").moved_to(-3.0).params[0], -3.0)
