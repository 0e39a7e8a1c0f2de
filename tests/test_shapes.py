"""The term shapes of lnhd_cli/fuzzy/shapes.py: each class's notation, membership, peak,
mirror and move, in the engine and in extraction."""

import math
import re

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


# ----------------------------------------------------------------------------- every shape
import shutil  # noqa: E402

import numpy as np  # noqa: E402

from conftest import rule_base_text  # noqa: E402
from lnhd_cli.fuzzy.engine import Engine  # noqa: E402
from lnhd_cli.fuzzy.interchange import Source, read_rule_base, write_rule_base  # noqa: E402
from lnhd_cli.fuzzy.interchange.crosscheck import (disagreement, drawn_shapes,  # noqa: E402
                                                   random_rule_base, sample_inputs)
from lnhd_cli.fuzzy.numbers import (SHAPES, FuzzyNumber, TermBank, interval_possibility,  # noqa: E402
                                    possibility, term_notation_pattern)
from lnhd_cli.fuzzy.rulebase import load_rule_base, rule_base_json_schema  # noqa: E402

EXAMPLES = {kind: cls.example(np.random.default_rng(2), 0.5, 0.3) for kind, cls in SHAPES.items()
            if cls.example(np.random.default_rng(2), 0.5, 0.3) is not None}
GRID = np.linspace(-1.5, 2.5, 40001)


def test_every_term_shape_but_the_points_and_linear_has_an_example():
    assert set(SHAPES) - set(EXAMPLES) == {"singleton", "interval", "crisp", "linear"}


@pytest.mark.parametrize("kind", EXAMPLES)
def test_the_notation_reads_back_in_any_case(kind):
    term = EXAMPLES[kind]
    assert parse_fuzzy_number(str(term)) == term
    assert parse_fuzzy_number(str(term).upper()) == term
    assert re.fullmatch(term_notation_pattern(), str(term).upper())  # what the schema accepts


@pytest.mark.parametrize("kind", EXAMPLES)
def test_peak_top_centre_and_support_agree_with_the_membership(kind):
    term = EXAMPLES[kind]
    mu = term.membership(GRID)
    assert mu.shape == GRID.shape and np.all((mu >= 0) & (mu <= 1))
    assert term.top() == pytest.approx(mu.max(), abs=2e-4)
    lo, hi = 0.0, 1.0
    inside = (GRID >= lo) & (GRID <= hi)
    assert float(term.membership(term.centre(lo, hi))) == pytest.approx(mu[inside].max(), abs=2e-3)
    left, right = term.support()
    assert not np.any((mu > 1e-6) & ((GRID < left) | (GRID > right)))  # gbell: 1e-6
    assert term.trapezoid() is None or np.allclose(TermBank([term])(GRID)[:, 0], mu)


@pytest.mark.parametrize("kind", EXAMPLES)
def test_mirror_shift_and_scale_move_the_membership(kind):
    term = EXAMPLES[kind]
    np.testing.assert_allclose(term.negated().membership(-GRID), term.membership(GRID), atol=1e-12)
    np.testing.assert_allclose(term.shifted(0.25).membership(GRID + 0.25), term.membership(GRID),
                               atol=1e-6)
    # other units (a robot of another size); the circles' sqrt magnifies rounding at their feet
    np.testing.assert_allclose(term.scaled(2.5).membership(2.5 * GRID), term.membership(GRID),
                               atol=1e-6)


@pytest.mark.parametrize("kind", EXAMPLES)
def test_possibility_and_interval_possibility_are_the_sup_of_the_minimum(kind):
    term = EXAMPLES[kind]
    for other in ("tri(0.2, 0.4, 0.6)", "gauss(0.7, 0.05)", "trap(-1, -1, 0, 0.1)"):
        other = parse_fuzzy_number(other)
        value = possibility(term, other)
        on_grid = np.max(np.minimum(term.membership(GRID), other.membership(GRID)))
        assert value >= on_grid - 1e-9 and value <= on_grid + 2e-3, other
    low = np.array([-0.5, 0.1, 0.45, 0.8, 0.3])
    high = np.array([0.0, 0.2, 0.55, 1.4, 0.31])
    sampled = [term.membership(np.linspace(a, b, 20001)).max() for a, b in zip(low, high)]
    np.testing.assert_allclose(interval_possibility(low, high, term), sampled, atol=2e-3)


@pytest.mark.parametrize("text, message", [
    ("gauss2(0, 0, 1, 1)", "gauss2(mean1, sigma1, mean2, sigma2) needs sigmas > 0"),
    ("dsigmoid(0, 1, 2, 3)", "dsigmoid(slope1, center1, slope2, center2) needs slopes != 0"),
    ("sshape(1, 1)", "sshape(a, b) needs a < b"),
    ("pishape(0, 2, 1, 3)", "pishape(a, b, c, d) needs a < b <= c < d"),
    ("ramp(1, 1)", "ramp(start, end) needs start != end"),
    ("rectangle(2, 1)", "rectangle(2, 1) is out of order: need start <= end"),
    ("binary(0, 2)", "binary(start, side) needs side 1 (upwards) or -1 (downwards)"),
    ("concave(1, 1)", "concave(inflection, end) needs inflection != end"),
    ("spike(0, 0)", "spike(center, width) needs width > 0"),
    ("discrete(0, 1, 1)", "discrete takes pairs x, y, got 3 numbers"),
    ("discrete(1, 0, 0, 1)", "discrete(1, 0, 0, 1): the x are out of order"),
    ("discrete(0, 0, 1, 2)", "discrete(0, 0, 1, 2): the y must lie in [0, 1], not all 0"),
])
def test_each_shape_checks_its_parameters(text, message):
    with pytest.raises(FuzzyNumberError) as info:
        parse_fuzzy_number(text)
    assert info.value.message == message


def test_the_schema_lists_every_shape_and_accepts_every_shipped_term(root):
    terms = rule_base_json_schema()["$defs"]["VariableFile"]["properties"]["terms"]
    pattern = terms["anyOf"][1]["additionalProperties"]["pattern"]
    assert all(f"{kind}(" in terms["description"] for kind in EXAMPLES)
    for path in sorted((root / "rules").rglob("*.yaml")):
        for var in load_rule_base(path.read_text()).variables.values():
            assert all(re.fullmatch(pattern, str(t)) for t in var.terms.values()), path
    assert not re.fullmatch(pattern, "blob(1, 2)") and not re.fullmatch(pattern, "[0, 1]")


# ----------------------------------------------------------------------------- in the engine
def _every_shape_rule_base(kinds, defuzzifier="centroid") -> str:
    terms = {f"S{k}": str(EXAMPLES[kind]) for k, kind in enumerate(kinds)}
    out = {"lo": "tri(0, 0, 0.5)", "mid": "tri(0, 0.5, 1)", "hi": "tri(0.5, 1, 1)"}
    rules = [f"IF x is S{k} THEN y is {list(out)[k % 3]}" for k in range(len(kinds))]
    return rule_base_text({"x": (0, 1, terms)}, ("y", (0, 1, out)), rules,
                          {"defuzzifier": defuzzifier, "resolution": 501})


def test_non_trapezoid_inputs_and_outputs_infer_through_the_grid_and_agree_with_by_hand():
    rb = load_rule_base(_every_shape_rule_base(list(EXAMPLES)))
    x = np.linspace(0, 1, 37)
    engine = Engine(rb)
    grid = np.linspace(0, 1, 501)
    strengths = np.stack([rb.inputs["x"].terms[f"S{k}"].membership(x) for k in range(len(EXAMPLES))], 1)
    shapes = np.stack([rb.output.terms[r.consequent].membership(grid) for r in rb.rules])
    agg = np.max(np.minimum(strengths[:, :, None], shapes[None]), axis=1)
    np.testing.assert_allclose(engine(x[:, None]), agg @ grid / agg.sum(axis=1), rtol=1e-9)
    # the output terms of every shape, sampled on the output grid (fast path or not)
    out_terms = {f"O{k}": str(t) for k, t in enumerate(EXAMPLES.values())}
    text = rule_base_text({"x": (0, 1, ["a", "b"])}, ("y", (0, 1, out_terms)),
                          [f"IF x is {'ab'[k % 2]} THEN y is O{k}" for k in range(len(out_terms))],
                          {"aggregation": "max", "resolution": 301})
    rb = load_rule_base(text)
    ys = Engine(rb)(x[:, None])
    grid = np.linspace(0, 1, 301)
    s = np.stack([rb.inputs["x"].terms["ab"[k % 2]].membership(x) for k in range(len(out_terms))], 1)
    shapes = np.stack([t.membership(grid) for t in rb.output.terms.values()])
    agg = np.max(np.minimum(s[:, :, None], shapes[None]), axis=1)
    np.testing.assert_allclose(ys, agg @ grid / agg.sum(axis=1), rtol=1e-9)


def test_a_ramp_takes_the_fast_paths_and_evaluate_one_agrees():
    text = rule_base_text({"x": (0, 1, {"lo": "ramp(0.6, 0.1)", "hi": "ramp(0.3, 0.9)"}),
                           "v": (0, 1, ["N", "P"])},
                          ("y", (0, 1, ["lo", "hi"])),
                          ["IF x is lo AND v is N THEN y is lo", "IF x is hi THEN y is hi"])
    engine = Engine(load_rule_base(text))
    assert engine._one is not None  # every input term a trapezoid: the one-sample tables
    x = np.random.default_rng(0).uniform(0, 1, (50, 2))
    np.testing.assert_array_equal([engine.evaluate_one(*row) for row in x], engine(x))


def test_takagi_sugeno_linear_outputs_by_hand(run, tmp_path):
    text = rule_base_text({"a": (0, 10, ["lo", "hi"]), "b": (-1, 1, ["n", "p"])},
                          ("y", (0, 50, {"flat": "linear(0, 0, 5)", "up": "linear(2, 10, 1)",
                                         "c": "singleton(30)"})),
                          ["IF a is lo THEN y is flat", "IF a is hi AND b is p THEN y is up WITH 0.5",
                           "IF b is n THEN y is c"], {"defuzzifier": "wavg"})
    rb = load_rule_base(text)
    x = np.array([[2.0, 0.5], [8.0, 0.5], [5.0, -0.2], [12.0, 3.0]])
    a, b = np.clip(x[:, 0], 0, 10), np.clip(x[:, 1], -1, 1)
    w = np.stack([1 - a / 10, 0.5 * np.minimum(a / 10, (b + 1) / 2), (1 - b) / 2], 1)
    z = np.stack([np.full(4, 5.0), 2 * a + 10 * b + 1, np.full(4, 30.0)], 1)
    np.testing.assert_allclose(Engine(rb)(x), (w * z).sum(1) / w.sum(1), rtol=1e-12)
    engine = Engine(rb)
    np.testing.assert_array_equal([engine.evaluate_one(*row) for row in x], engine(x))
    for fmt in ("fll", "fis"):
        written, _ = write_rule_base(Source(rb, "r.yaml", "yaml"), fmt)
        back = read_rule_base(written, f"r.{fmt}", fmt).rule_base
        assert back.output.terms["up"] == FuzzyNumber("linear", (2, 10, 1))
        np.testing.assert_array_equal(Engine(back)(x), Engine(rb)(x))
    path = tmp_path / "ts.yaml"
    for old, new, where, message in [
        ("linear(2, 10, 1)", "linear(2, 1)", "16:7",
         "term up of y: linear(2, 1): linear takes 3 numbers here (one per input and a constant), got 2"),
        ("defuzzifier: wavg", "defuzzifier: centroid", "15:7",
         "term flat of y: linear(0, 0, 5): a linear term needs defuzzifier wavg (Takagi-Sugeno)")]:
        path.write_text(text.replace(old, new))
        result = run("check", path)
        assert result.exit_code == 2
        assert result.stderr == f"error: {path}:{where}: {message}\n"


def test_extraction_matches_data_with_every_shape_and_refuses_a_linear_output(run, tmp_path):
    terms = {f"S{k}": str(t) for k, t in enumerate(EXAMPLES.values())}
    schema = tmp_path / "schema.yaml"
    schema.write_text(rule_base_text({"x": (0, 1, terms)}, ("y", (0, 1, ["lo", "hi"])),
                                     ["IF x is S0 THEN y is lo"]))
    log = tmp_path / "log.csv"
    rows = [f"{v:.3f},{v:.3f}" for v in np.linspace(0, 1, 41)] + ['"[0.2, 0.4]",lo', '"sshape(0.5, 0.9)",hi']
    log.write_text("# kind: DD\nx,y\n" + "\n".join(rows) + "\n")
    result = run("extract", log, "--schema", schema)
    assert result.exit_code == 0, result.stderr
    extracted = load_rule_base(result.stdout)
    x = np.linspace(0, 1, 41)
    best = TermBank(list(load_rule_base(schema.read_text()).inputs["x"].terms.values()))(x).argmax(1)
    assert {r.antecedent["x"] for r in extracted.rules} >= {f"S{k}" for k in set(best.tolist())}
    schema.write_text(schema.read_text().replace("terms: [lo, hi]", "terms: {lo: 'linear(0, 1)'}")
                      .replace("inputs:", "inference: {defuzzifier: wavg}\ninputs:"))
    log.write_text("# kind: DD\nx,y\n" + "\n".join(rows[:41]) + "\n")
    result = run("extract", log, "--schema", schema)
    assert result.exit_code == 2
    assert result.stderr.startswith("error: ") and "linear(0, 1) is a Takagi-Sugeno output: its value " \
        "depends on the inputs, so it has no membership to match data with" in result.stderr


# ----------------------------------------------------------------------------- both formats
@pytest.mark.parametrize("fmt", ["fll", "fis"])
def test_every_shape_a_format_states_round_trips_with_identical_outputs(run, tmp_path, fmt):
    kinds = [cls.kind for cls in drawn_shapes((fmt,))]
    assert {"gauss2", "dsigmoid", "psigmoid", "pishape", "sshape", "zshape", "ramp"} <= set(kinds)
    if fmt == "fll":
        assert {"rectangle", "binary", "concave", "arc", "semiellipse", "spike", "cosine",
                "discrete"} <= set(kinds)
    path = tmp_path / "all.yaml"
    path.write_text(_every_shape_rule_base(kinds))
    grid = tmp_path / "x.csv"
    grid.write_text("x\n" + "\n".join(f"{v:.4f}" for v in np.linspace(0, 1, 101)) + "\n")
    converted, back = tmp_path / f"all.{fmt}", tmp_path / "back.yaml"
    assert run("convert", path, "-o", converted).exit_code == 0
    assert run("convert", converted, "-o", back).exit_code == 0
    assert run("infer", back, grid).stdout == run("infer", path, grid).stdout


def test_what_matlab_has_no_function_for_is_refused_at_its_line(run, tmp_path):
    path = tmp_path / "r.yaml"
    path.write_text(_every_shape_rule_base(["tri", "cosine"]))
    result = run("convert", path, "--to", "fis")
    assert result.exit_code == 2
    assert result.stderr == (f"error: {path}:9:7: cosine(0.5, 0.3): MATLAB has no cosine "
                             "membership function\n")


def test_fuzzylite_infers_what_lnhd_infers_for_every_shape():
    pytest.importorskip("fuzzylite")
    from lnhd_cli.fuzzy.interchange.crosscheck import fuzzylite_outputs

    rng = np.random.default_rng(4)
    for k in range(8):
        rule_base = random_rule_base(rng, ("centroid", "wavg")[k % 2], formats=("fll",))
        x = sample_inputs(rule_base, rng, 60)
        fll, _ = write_rule_base(Source(rule_base, "<random>", "yaml"), "fll")
        error, _, only_ours = disagreement(rule_base, Engine(rule_base)(x), fuzzylite_outputs(fll, x))
        assert error <= 0.01 and only_ours == 0, rule_base.to_yaml()


def test_octave_infers_what_lnhd_infers_for_every_fis_shape():
    from lnhd_cli.fuzzy.interchange.crosscheck import have_octave, octave_outputs

    if shutil.which("octave") is None or not have_octave():
        pytest.skip("octave with the fuzzy-logic-toolkit is not installed")
    kinds = [cls.kind for cls in drawn_shapes(("fis",))]
    bases = [load_rule_base(_every_shape_rule_base(kinds, "centroid")),
             load_rule_base(rule_base_text({"a": (0, 10, ["lo", "hi"]), "b": (-1, 1, ["n", "p"])},
                                           ("y", (0, 50, {"f": "linear(1, -3, 4)", "g": "linear(2, 10, 1)"})),
                                           ["IF a is lo THEN y is f", "IF a is hi AND b is p THEN y is g"],
                                           {"defuzzifier": "wavg"}))]
    cases = []
    for rule_base in bases:
        x = sample_inputs(rule_base, np.random.default_rng(1), 6)
        fis, _ = write_rule_base(Source(rule_base, "<all>", "yaml"), "fis")
        cases.append((fis, x, rule_base.inference.resolution))
    for rule_base, (_, x, _), theirs in zip(bases, cases, octave_outputs(cases)):
        error, _, only_ours = disagreement(rule_base, Engine(rule_base)(x), theirs)
        assert error <= 0.005 and only_ours == 0, rule_base.to_yaml()
