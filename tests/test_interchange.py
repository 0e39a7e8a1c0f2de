"""lnhd convert: FLL and .fis both ways, judged by lnhd's engine and, where installed,
by pyfuzzylite and Octave's fuzzy-logic-toolkit."""

import shutil

import numpy as np
import pytest

from conftest import ROOT, rule_base_text
from lnhd_cli.errors import RuleBaseError
from lnhd_cli.fuzzy.engine import Engine
from lnhd_cli.fuzzy.interchange import Source, read_rule_base, write_rule_base
from lnhd_cli.fuzzy.interchange.crosscheck import (disagreement, random_rule_base, sample_inputs)
from lnhd_cli.fuzzy.numbers import FuzzyNumber
from lnhd_cli.fuzzy.rulebase import Inference, load_rule_base

SHIPPED = sorted((ROOT / "rules").rglob("*.yaml"))
TOOLKIT = ROOT / "tests" / "interchange"


def _grid_csv(rule_base, path, rows=150):
    x = sample_inputs(rule_base, np.random.default_rng(3), rows)
    lines = [",".join(rule_base.input_names)] + [",".join(repr(float(v)) for v in row) for row in x]
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.mark.parametrize("fmt", ["fll", "fis"])
@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: str(p.relative_to(ROOT / "rules")))
def test_every_shipped_rule_base_round_trips_with_identical_infer_output(run, tmp_path, path, fmt):
    grid = _grid_csv(load_rule_base(path.read_text()), tmp_path / "grid.csv")
    converted, back = tmp_path / f"rules.{fmt}", tmp_path / "back.yaml"
    assert run("convert", path, "-o", converted).exit_code == 0
    assert run("convert", converted, "-o", back).exit_code == 0
    before, after = run("infer", path, grid), run("infer", back, grid)
    assert before.exit_code == after.exit_code == 0
    assert after.stdout == before.stdout
    back_base, original = load_rule_base(back.read_text()), load_rule_base(path.read_text())
    assert back_base.meta == {"converted_from": {"format": fmt, "file": str(converted)}}
    assert back_base.output.mirror == original.output.mirror  # the controller's, in the comment


@pytest.mark.parametrize("seed", range(12))
def test_random_rule_bases_round_trip_exactly(seed):
    rule_base = random_rule_base(np.random.default_rng(seed))
    x = sample_inputs(rule_base, np.random.default_rng(seed), 200)
    expected = Engine(rule_base)(x)
    for fmt in ("fll", "fis"):
        text, _ = write_rule_base(Source(rule_base, "<random>", "yaml"), fmt)
        back = read_rule_base(text, f"<{fmt}>", fmt).rule_base
        np.testing.assert_array_equal(Engine(back)(x), expected)
        assert [r.dob for r in back.rules] == [r.dob for r in rule_base.rules]  # DOBs as weights


def test_a_pipeline_through_stdin_and_stdout_gives_the_same_rule_base(run):
    path = ROOT / "rules" / "sagittal_model_ir.yaml"
    fis = run("convert", path, "--to", "fis")
    assert fis.stdout.startswith("% lnhd: {") and "[System]" in fis.stdout
    fll = run("convert", "-", "--to", "fll", input=fis.stdout)
    assert fll.stdout.startswith("# lnhd: {") and "\nEngine: sagittal_model\n" in fll.stdout
    back = load_rule_base(run("convert", "-", input=fll.stdout).stdout)
    original = load_rule_base(path.read_text())
    assert (back.name, back.kind, back.inference) == (original.name, original.kind, original.inference)
    assert back.rules == original.rules
    assert {n: v.unit for n, v in back.variables.items()} == {n: v.unit for n, v in original.variables.items()}


def test_shoulders_are_written_so_that_octave_accepts_them_and_read_back_as_shoulders():
    text = rule_base_text({"X": (-1, 1, {"L": "tri(-1, -1, 0)", "M": "tri(-1, 0, 1)",
                                          "H": "trap(0, 0.5, 1, 1)"})},
                          ("u", (0, 1, ["lo", "hi"])), ["IF X is L THEN u is lo", "IF X is H THEN u is hi"])
    source = read_rule_base(text, "t.yaml", "yaml")
    fis, _ = write_rule_base(source, "fis")
    assert "MF1='L':'trimf',[-3 -1 0]" in fis
    assert "MF3='H':'trapmf',[0 0.5 1 3]" in fis
    fll, _ = write_rule_base(source, "fll")
    assert "term: L Triangle -inf -1 0" in fll and "term: H Trapezoid 0 0.5 1 inf" in fll
    for back in (read_rule_base(fis, "t.fis", "fis"), read_rule_base(fll, "t.fll", "fll")):
        assert back.rule_base.inputs["X"].terms == source.rule_base.inputs["X"].terms


FIS = """[System]
Name='t'
Type='mamdani'
Version=2.0
NumInputs=2
NumOutputs=1
NumRules={n}
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='{agg}'
DefuzzMethod='centroid'

[Input1]
Name='a'
Range=[1 10]
NumMFs=2
MF1='bad':'trapmf',[0 1 3 7]
MF2='good':'trapmf',[3 7 10 11]

[Input2]
Name='b'
Range=[0 1]
NumMFs=2
MF1='low':'trimf',[-1 0 1]
MF2='high':'trimf',[0 1 2]

[Output1]
Name='y'
Range=[0 30]
NumMFs=2
MF1='small':'gaussmf',[3 5]
MF2='big':'gaussmf',[3 25]

[Rules]
{rules}
"""


def _fis(rules, agg="max"):
    return FIS.format(n=len(rules), agg=agg, rules="\n".join(rules))


def test_a_matlab_file_reads_with_its_shoulders_weights_and_dont_cares():
    source = read_rule_base(_fis(["1 0, 1 (0.5) : 1", "2 2, 2 (1) : 1"]), "t.fis", "fis")
    rb = source.rule_base
    assert rb.inputs["a"].terms == {"bad": FuzzyNumber("trap", (1, 1, 3, 7)),
                                    "good": FuzzyNumber("trap", (3, 7, 10, 10))}
    assert rb.output.terms["small"] == FuzzyNumber("gauss", (5, 3))
    assert [(r.antecedent, r.consequent, r.dob) for r in rb.rules] == [
        ({"a": "bad"}, "small", 0.5), ({"a": "good", "b": "high"}, "big", 1.0)]
    assert rb.inference.resolution == 101  # MATLAB's evalfis default


def test_an_or_rule_with_max_aggregation_becomes_one_rule_per_condition():
    rb = read_rule_base(_fis(["1 2, 2 (0.8) : 2"]), "t.fis", "fis").rule_base
    assert [(r.antecedent, r.dob) for r in rb.rules] == [({"a": "bad"}, 0.8), ({"b": "high"}, 0.8)]
    x = sample_inputs(rb, np.random.default_rng(0), 50)
    # the OR rule by hand: strength 0.8 max(a is bad, b is high), min implication, centroid
    a_bad, b_high = rb.inputs["a"].terms["bad"], rb.inputs["b"].terms["high"]
    strength = 0.8 * np.maximum(a_bad.membership(x[:, 0]), b_high.membership(x[:, 1]))
    grid = np.linspace(0, 30, 101)
    clipped = np.minimum(strength[:, None], rb.output.terms["big"].membership(grid)[None, :])
    np.testing.assert_allclose(Engine(rb)(x), clipped @ grid / clipped.sum(axis=1), rtol=1e-9)


@pytest.mark.parametrize("rules, agg, where, message", [
    (["1 -2, 1 (1) : 1"], "max", "36:1", "a negative index is NOT, which lnhd rules do not have"),
    (["1 2, 2 (1) : 2"], "probor", "36:14",
     "an OR rule converts only with OrMethod 'max', AggMethod 'max' and a Mamdani defuzzifier "
     "(it is then one rule per condition)"),
    (["1.2 2, 2 (1) : 1"], "max", "36:1", "antecedent: 1.2 has a hedge (a fraction), which lnhd "
                                          "does not have"),
    (["1 2, 2 (1.5) : 1"], "max", "36:9", "weight 1.5 is outside [0, 1]"),
    (["1 2, 3 (1) : 1"], "max", "36:5", "consequent 3: y has 2 terms"),
    (["1 2, 2 (1) : 1"], "einstein_sum", "11:11", "AggMethod 'einstein_sum' does not convert: "
                                                  "use max, probor, sum"),
])
def test_what_a_fis_says_that_lnhd_cannot_is_refused_at_its_line(run, tmp_path, rules, agg, where,
                                                                  message):
    path = tmp_path / "bad.fis"
    path.write_text(_fis(rules, agg))
    result = run("convert", path, "-o", tmp_path / "out.yaml")
    assert result.exit_code == 2
    assert result.stderr == f"error: {path}:{where}: {message}\n"
    assert not (tmp_path / "out.yaml").exists()


def test_a_malformed_fis_names_its_line(run, tmp_path):
    path = tmp_path / "bad.fis"
    path.write_text(_fis(["1 1, 1 (1) : 1"]).replace("Range=[0 1]", "Range=[1 0]"))
    result = run("convert", path, "--to", "yaml")
    assert (result.exit_code, result.stdout) == (2, "")
    assert result.stderr == f"error: {path}:23:7: Range must be [min max] with min < max\n"
    path.write_text(_fis(["1 1, 1 (1) : 1"]).replace("MF1='low':'trimf',[-1 0 1]",
                                                     "MF1='low':'trimf',[0.2 0.2 1]"))
    result = run("convert", path, "--to", "yaml")
    assert result.stderr == (f"error: {path}:25:12: trimf [0.2 0.2 1]: a vertical edge at 0.2, "
                             "inside the range [0, 1], has no lnhd equivalent\n")


def test_several_outputs_are_refused_unless_one_is_chosen(run, tmp_path):
    text = _fis(["1 1, 1 2 (1) : 1", "2 2, 0 1 (1) : 1"]).replace("NumOutputs=1", "NumOutputs=2")
    text = text.replace("[Rules]", "[Output2]\nName='z'\nRange=[0 1]\nNumMFs=2\n"
                        "MF1='n':'trimf',[-1 0 1]\nMF2='p':'trimf',[0 1 2]\n\n[Rules]")
    path = tmp_path / "two.fis"
    path.write_text(text)
    result = run("convert", path)
    assert result.exit_code == 2
    assert result.stderr == (f"error: {path}:6:12: 2 outputs (y, z): an lnhd rule base has one; "
                             "choose it with --output-variable\n")
    y = load_rule_base(run("convert", path, "--output-variable", "y").stdout)
    z = load_rule_base(run("convert", path, "--output-variable", "z").stdout)
    assert [r.consequent for r in y.rules] == ["small"]  # the second rule says nothing about y
    assert [r.consequent for r in z.rules] == ["p", "n"]


def test_a_sugeno_system_with_constants_is_wavg_and_wavg_is_written_as_one():
    text = (_fis(["1 1, 1 (0.5) : 1", "2 2, 2 (1) : 1"]).replace("'mamdani'", "'sugeno'")
            .replace("'centroid'", "'wtaver'").replace("AggMethod='max'", "AggMethod='sum'")
            .replace("'gaussmf',[3 5]", "'constant',[5]").replace("'gaussmf',[3 25]", "'constant',[25]"))
    rb = read_rule_base(text, "s.fis", "fis").rule_base
    assert rb.inference.defuzzifier == "wavg"
    assert rb.output.terms == {"small": FuzzyNumber("singleton", (5,)),
                               "big": FuzzyNumber("singleton", (25,))}
    written, _ = write_rule_base(Source(rb, "s.yaml", "yaml"), "fis")
    assert "Type='sugeno'" in written and "MF2='big':'constant',[25]" in written
    linear = text.replace("'constant',[25]", "'linear',[1 2 3]")  # Takagi-Sugeno: 1 a + 2 b + 3
    assert read_rule_base(linear, "s.fis", "fis").rule_base.output.terms["big"] == \
        FuzzyNumber("linear", (1, 2, 3))
    with pytest.raises(RuleBaseError) as caught:
        read_rule_base(text.replace("'constant',[25]", "'linear',[1 2]"), "s.fis", "fis")
    assert caught.value.located() == ("s.fis:33:6: term big of y: linear(1, 2): linear takes 3 "
                                      "numbers here (one per input and a constant), got 2")
    with pytest.raises(RuleBaseError) as caught:
        read_rule_base(text.replace("'trimf',[-1 0 1]", "'linear',[1 2 3]"), "s.fis", "fis")
    assert caught.value.located() == ("s.fis:25:12: membership function 'linear' does not convert "
                                      "here: use trimf, trapmf, gaussmf, gbellmf, sigmf, gauss2mf, "
                                      "dsigmf, psigmf, smf, zmf, pimf")


def test_what_fis_cannot_state_is_refused_at_the_yaml_line(run, tmp_path):
    path = tmp_path / "r.yaml"
    path.write_text(rule_base_text({"X": (-1, 1, ["N", "P"])}, ("u", (0, 1, ["lo", "hi"])),
                                   ["IF X is N THEN u is lo"], {"and": "lukasiewicz"}))
    result = run("convert", path, "-o", tmp_path / "r.fis")
    assert result.exit_code == 2
    assert result.stderr == (f"error: {path}:13:3: and: lukasiewicz has no MATLAB AndMethod: "
                             "use min or prod\n")
    assert not (tmp_path / "r.fis").exists()
    assert run("convert", path, "-o", tmp_path / "r.fll").exit_code == 0  # fuzzylite has it


def test_approximations_are_warnings_on_stderr(run, tmp_path):
    path = ROOT / "rules" / "sagittal_expert.yaml"
    result = run("convert", path, "-o", tmp_path / "s.fis")
    assert result.exit_code == 0
    assert result.stderr == ("warning: resolution 201: MATLAB and Octave sample the output at 101 "
                             "points unless evalfis is given 201\n")


FLL = """Engine: t
InputVariable: a
  enabled: true
  range: 0 1
  lock-range: true
  term: lo Triangle -inf 0 1
  term: hi Triangle 0 1 inf
InputVariable: b
  enabled: true
  range: 0 1
  lock-range: true
  term: lo Triangle -inf 0 1
  term: hi Triangle 0 1 inf
OutputVariable: y
  enabled: true
  range: 0 1
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: nan
  lock-previous: false
  term: lo Triangle -inf 0 1
  term: hi Triangle 0 1 inf
RuleBlock: r
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: {rule}
"""


def test_an_fll_rule_with_any_leaves_the_input_out():
    rb = read_rule_base(FLL.format(rule="if a is lo and b is any then y is hi with 0.25"),
                        "t.fll", "fll").rule_base
    assert [(r.antecedent, r.consequent, r.dob) for r in rb.rules] == [({"a": "lo"}, "hi", 0.25)]
    assert rb.inference.resolution == 100


@pytest.mark.parametrize("rule, message", [
    ("if a is very lo then y is hi", "rule: the hedge 'very' does not convert"),
    ("if a is lo and b is hi or a is hi then y is hi",
     "rule: a rule with both 'and' and 'or' does not convert"),
    ("if a is lo then y is huge", "rule: unknown term 'huge' of y"),
    ("if a is lo or b is any then y is hi", "rule: 'is any' in an 'or' rule does not convert"),
    ("if a is lo then y is hi with 2", "rule: weight 2 is outside [0, 1]"),
])
def test_what_an_fll_says_that_lnhd_cannot_is_refused_at_its_line(run, tmp_path, rule, message):
    path = tmp_path / "bad.fll"
    path.write_text(FLL.format(rule=rule))
    result = run("convert", path)
    assert result.exit_code == 2
    assert result.stderr == f"error: {path}:30:9: {message}\n"


def test_a_malformed_fll_names_its_line(run, tmp_path):
    path = tmp_path / "bad.fll"
    path.write_text(FLL.format(rule="if a is lo then y is hi").replace("Triangle 0 1 inf\nInputVariable: b",
                                                                       "Triangle 0 x inf\nInputVariable: b"))
    result = run("convert", path)
    assert result.exit_code == 2
    assert result.stderr == f"error: {path}:7:9: term hi: parameters must be numbers\n"


# ----------------------------------------------------------------------------- the real tools
# mom, som and lom are left to benchmarks/interchange.py: where two separate maxima tie
# exactly, rounding decides which one they pick, in lnhd as in the others.
DEFUZZIFIERS = ("centroid", "bisector", "wavg")


def _tolerance(rule_base) -> float:
    """1 % of the output range; for the bisector, which picks a grid point, at least 2.5
    steps (fuzzylite samples the midpoints of equal steps, lnhd both ends, and where the
    output is low around the half-area point a sliver of area moves it by a step or two)."""
    step = 1.0 / (rule_base.inference.resolution - 1)
    return max(0.01, 2.5 * step) if rule_base.inference.defuzzifier == "bisector" else 0.01


def test_pyfuzzylite_infers_what_lnhd_infers_from_the_fll_it_writes():
    pytest.importorskip("fuzzylite")
    from lnhd_cli.fuzzy.interchange.crosscheck import fuzzylite_outputs

    rng = np.random.default_rng(11)
    for k in range(12):
        rule_base = random_rule_base(rng, DEFUZZIFIERS[k % 3])
        if k % 4 == 3:  # fuzzylite also has lukasiewicz (BoundedDifference), .fis does not
            settings = rule_base.inference.model_dump(by_alias=True)
            rule_base = rule_base.replace(inference=Inference(**{**settings, "and": "lukasiewicz"}))
        x = sample_inputs(rule_base, rng, 60)
        lows, highs = (np.array([v.range[i] for v in rule_base.inputs.values()]) for i in (0, 1))
        x = np.vstack([x, 2 * lows - highs, 2 * highs - lows])  # outside: both tools clip
        fll, _ = write_rule_base(Source(rule_base, "<random>", "yaml"), "fll")
        error, _, only_ours = disagreement(rule_base, Engine(rule_base)(x), fuzzylite_outputs(fll, x))
        assert error <= _tolerance(rule_base) and only_ours == 0, rule_base.to_yaml()


def test_octave_reads_every_fis_written_and_infers_what_lnhd_infers():
    from lnhd_cli.fuzzy.interchange.crosscheck import have_octave, octave_outputs

    if shutil.which("octave") is None or not have_octave():
        pytest.skip("octave with the fuzzy-logic-toolkit is not installed")
    rng = np.random.default_rng(5)
    bases, cases = [], []
    for k in range(3):  # evalfis takes about 70 ms a row
        rule_base = random_rule_base(rng, DEFUZZIFIERS[k % 3])
        x = sample_inputs(rule_base, rng, 5)
        fis, _ = write_rule_base(Source(rule_base, "<random>", "yaml"), "fis")
        bases.append((rule_base, x))
        cases.append((fis, x, rule_base.inference.resolution))
    # and the other way: a file written for MATLAB/Octave, read by lnhd (both its outputs)
    tip = (TOOLKIT / "two_outputs.fis").read_text()
    x = np.array([[0, 0], [10, 10], [3.5, 8.2], [6, 2.5], [8, 7], [1, 9]], dtype=float)
    for name in ("tip", "mood"):
        bases.append((read_rule_base(tip, "two_outputs.fis", "fis", output_variable=name).rule_base, x))
    cases.append((tip, x, 101))
    results = octave_outputs(cases)
    results.append(results[-1])
    for (rule_base, x), values in zip(bases, results):
        column = 1 if rule_base.output.name == "mood" else 0
        values = values.reshape(len(x), -1)[:, column]
        error, _, only_ours = disagreement(rule_base, Engine(rule_base)(x), values)
        assert error <= _tolerance(rule_base) and only_ours == 0, rule_base.to_yaml()


def test_the_target_format_comes_from_to_or_the_extension(run, tmp_path):
    path = ROOT / "rules" / "evaluation.yaml"
    result = run("convert", path, "-o", tmp_path / "rules.txt")
    assert result.exit_code == 2
    assert result.stderr == (f"error: -o {tmp_path / 'rules.txt'}: cannot tell the format from the "
                             "extension: give --to yaml|fll|fis\n")
    assert run("convert", path, "--to", "matlab").stderr == "error: --to matlab: use yaml, fll, fis\n"
    assert run("convert", path, "-o", tmp_path / "rules.txt", "--to", "FLL").exit_code == 0
    assert (tmp_path / "rules.txt").read_text().startswith("# lnhd: ")
