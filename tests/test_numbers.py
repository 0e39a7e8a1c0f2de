import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from lnhd_cli.errors import FuzzyNumberError
from lnhd_cli.fuzzy.numbers import FuzzyNumber, interval_possibility, parse_fuzzy_number, possibility


def test_parse_every_shape_and_print_back():
    for text in ["tri(-1, 0, 1)", "trap(0, 1, 2, 3)", "gauss(0.5, 0.1)", "gbell(1, 2, 0)",
                 "sigmoid(10, 0.5)", "singleton(0.25)"]:
        assert str(parse_fuzzy_number(text)) == text
    assert str(parse_fuzzy_number("[0.01, 0.02]", data=True)) == "[0.01, 0.02]"
    assert parse_fuzzy_number("0.031", data=True) == FuzzyNumber("crisp", (0.031,))
    assert parse_fuzzy_number(" TRI( 0 ,1, 2 ) ").kind == "tri"


@pytest.mark.parametrize("text, message", [
    ("tri(0, 2, 1)", "tri(0, 2, 1) is out of order: need a <= b <= c"),
    ("trap(0, 1, 2)", "trap takes 4 numbers, got 3"),
    ("gauss(0, -1)", "gauss(mean, sigma) needs sigma > 0"),
    ("blob(1)", "unknown fuzzy number 'blob': expected one of tri, trap, gauss, gbell, sigmoid, "
                "singleton, gauss2, dsigmoid, psigmoid, sshape, zshape, pishape, ramp, rectangle, "
                "binary, concave, arc, semiellipse, spike, cosine, discrete, linear"),
    ("tri(0, x, 1)", "tri: 'x' is not a number"),
    ("[0.1, 0.2]", "an interval ([0.1, 0.2]) is only a datum, not a term"),
])
def test_parse_errors(text, message):
    with pytest.raises(FuzzyNumberError) as info:
        parse_fuzzy_number(text)
    assert info.value.message == message


def test_membership_values_by_hand():
    x = np.array([-1.0, -0.5, 0.0, 0.5, 1.0, 2.0])
    assert np.allclose(parse_fuzzy_number("tri(-1, 0, 1)").membership(x), [0, 0.5, 1, 0.5, 0, 0])
    assert np.allclose(parse_fuzzy_number("trap(-1, 0, 0.5, 1)").membership(x), [0, 0.5, 1, 1, 0, 0])
    # shoulders are open to their side
    assert np.allclose(parse_fuzzy_number("tri(0, 0, 1)").membership(x), [1, 1, 1, 0.5, 0, 0])
    assert np.allclose(parse_fuzzy_number("tri(0, 1, 1)").membership(x), [0, 0, 0, 0.5, 1, 1])
    assert np.allclose(parse_fuzzy_number("gauss(0, 1)").membership(np.array([0.0, 1.0])),
                       [1, np.exp(-0.5)])
    assert np.allclose(parse_fuzzy_number("gbell(1, 1, 0)").membership(np.array([0.0, 1.0])), [1, 0.5])
    assert np.allclose(parse_fuzzy_number("sigmoid(2, 0)").membership(np.array([0.0])), [0.5])
    assert np.allclose(parse_fuzzy_number("singleton(0.5)").membership(x), [0, 0, 0, 1, 0, 0])


def test_possibility_by_hand():
    a = parse_fuzzy_number("tri(0, 1, 2)")
    b = parse_fuzzy_number("tri(1, 2, 3)")
    assert possibility(a, b) == pytest.approx(0.5)
    assert possibility(a, parse_fuzzy_number("tri(2, 3, 4)")) == pytest.approx(0.0)
    assert possibility(a, FuzzyNumber("crisp", (0.5,))) == pytest.approx(0.5)
    assert possibility(FuzzyNumber("interval", (1.5, 5.0)), a) == pytest.approx(0.5)
    assert possibility(FuzzyNumber("interval", (0.5, 1.5)), a) == pytest.approx(1.0)
    # smooth shapes: two unit gaussians two apart cross at exp(-0.5)
    g1, g2 = parse_fuzzy_number("gauss(0, 1)"), parse_fuzzy_number("gauss(2, 1)")
    assert possibility(g1, g2) == pytest.approx(np.exp(-0.5), abs=1e-6)


finite = st.floats(-10, 10, allow_nan=False)


@settings(deadline=None)  # two memberships on a 200,001-point grid per example
@given(st.lists(finite, min_size=3, max_size=3), st.lists(finite, min_size=3, max_size=3))
def test_possibility_is_symmetric_bounded_and_matches_a_fine_grid(p, q):
    a, b = FuzzyNumber("tri", tuple(sorted(p))), FuzzyNumber("tri", tuple(sorted(q)))
    value = possibility(a, b)
    assert 0.0 <= value <= 1.0
    assert value == pytest.approx(possibility(b, a), abs=1e-9)
    grid = np.linspace(-12, 12, 200001)
    assert value >= np.max(np.minimum(a.membership(grid), b.membership(grid))) - 1e-9


@given(st.floats(-2, 2), st.floats(0, 2))
def test_interval_possibility_matches_the_general_definition(low, width):
    term = parse_fuzzy_number("tri(-1, 0, 1)")
    fast = interval_possibility(np.array([low]), np.array([low + width]), term)[0]
    assert fast == pytest.approx(possibility(FuzzyNumber("interval", (low, low + width)), term), abs=1e-9)
