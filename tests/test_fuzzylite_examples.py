"""pyfuzzylite's own example files: a sample of the 61 (all of them:
benchmarks/fuzzylite_examples.py) converts and agrees with fuzzylite, or is refused at
the line of what lnhd does not have."""

import pytest

fuzzylite = pytest.importorskip("fuzzylite")

from lnhd_cli.fuzzy.interchange.crosscheck import fuzzylite_example, fuzzylite_examples  # noqa: E402

EXAMPLES = {str(path).split("/examples/")[-1]: path for path in fuzzylite_examples()}


def test_pyfuzzylite_ships_the_61_examples_the_benchmark_counts():
    assert len(EXAMPLES) == 61


@pytest.mark.parametrize("name, outputs", [
    ("mamdani/all_terms.fll", 1),                      # every fuzzylite shape, in and out
    ("hybrid/obstacle_avoidance.fll", 2),              # a rule block per output, Ramps
    ("takagi_sugeno/octave/linear_tip_calculator.fll", 1),  # Takagi-Sugeno Linear
    ("takagi_sugeno/obstacle_avoidance.fll", 1),       # aggregation Maximum, no shared term
    ("terms/binary.fll", 1),                           # Binary's infinite direction
    ("terms/discrete.fll", 1),
])
def test_a_sample_converts_and_agrees_with_fuzzylite_within_1_percent(name, outputs):
    results = fuzzylite_example(EXAMPLES[name], rows=120)
    assert len(results) == outputs
    for result in results:
        assert "refused" not in result, result
        assert result["error"] <= 0.01 and result["only_ours"] == 0, result


@pytest.mark.parametrize("name, refusal", [
    ("mamdani/laundry.fll", "mamdani/laundry.fll:41:9: rule: the hedge 'not' does not convert"),
    ("tsukamoto/tsukamoto.fll", "tsukamoto/tsukamoto.fll:17:9: term type Ramp does not convert "
                                "here: use Constant, Linear"),
    ("takagi_sugeno/matlab/tippersg.fll", "takagi_sugeno/matlab/tippersg.fll:32:9: an 'or' rule "
                                          "converts only with disjunction Maximum"),
    ("terms/function.fll", "terms/function.fll:19:9: term type Function does not convert: use "
                           "Triangle, Trapezoid,"),
])
def test_the_others_are_refused_at_their_line(name, refusal):
    result = fuzzylite_example(EXAMPLES[name], rows=10)[0]
    assert result["refused"].split("/examples/")[-1].startswith(refusal), result
