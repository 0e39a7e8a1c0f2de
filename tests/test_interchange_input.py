"""What an FLL or .fis file may say, and how lnhd reads what it leaves unsaid: the lnhd
comment, numbers, fuzzylite's defaults, names, and where Octave's toolkit parts from
MATLAB."""

import re
import shutil

import numpy as np
import pytest

from conftest import ROOT
from lnhd_cli.fuzzy.engine import Engine
from lnhd_cli.fuzzy.interchange import read_rule_base
from lnhd_cli.fuzzy.interchange.crosscheck import disagreement, fuzzylite_outputs, sample_inputs
from lnhd_cli.fuzzy.numbers import OVERFLOWS

OCTAVE_EXAMPLES = ROOT / "tests" / "interchange"
HEART = "/usr/share/octave/packages/fuzzy-logic-toolkit-0.4.6/heart_disease_risk.fis"


def _converted(run, tmp_path, fmt):
    path = tmp_path / f"rules.{fmt}"
    assert run("convert", ROOT / "rules" / "evaluation.yaml", "-o", path).exit_code == 0
    return path


@pytest.mark.parametrize("fmt", ["fis", "fll"])
@pytest.mark.parametrize("field, message", [
    ('"units": "m"', "units: expected a mapping, got 'm'"),
    ('"units": {"Q": "m"}', "units: no variable called Q"),
    ('"kind": 5', "kind: Input should be 'DR' or 'IR'"),
    ('"resolution": "201"', "resolution: expected a whole number, got '201'"),
    ('"resolution": 2.5', "resolution: expected a whole number, got 2.5"),
    ('"resolution": 2', "resolution: Input should be greater than or equal to 3"),
    ('"name": ["a"]', 'name: expected text, got ["a"]'),
    ('"mirror": "hand"', "mirror: Input should be 'foot'"),
    ('"colour": "red"', "colour: unknown field"),
])
def test_a_wrong_field_of_the_lnhd_comment_is_exit_2_at_its_line(run_fast, tmp_path, fmt, field, message):
    run = run_fast
    path = _converted(run, tmp_path, fmt)
    lines = path.read_text().splitlines()
    lines[0] = f"{lines[0][0]} lnhd: {{{field}}}"
    path.write_text("\n".join(lines) + "\n")
    result = run("convert", path)
    assert result.exit_code == 2
    assert result.stderr == f"error: {path}:1: the lnhd comment: {message}\n"


@pytest.mark.parametrize("fmt, old, new, where, message", [
    ("fis", "Range=[0 0.08]", "Range=[0 {v}]", "17:7", "expected [numbers], got [0 {v}]"),
    ("fis", "'trimf',[-0.08 0 0.015]", "'trimf',[-0.08 0 {v}]", "19:21",
     "expected [numbers], got [-0.08 0 {v}]"),
    ("fis", "NumRules=3", "NumRules={v}", "8:10", "expected a number, got {v}"),
    ("fis", "1, 3 (1) : 1", "1, 3 ({v}) : 1", "32:7", "weight and connection must be numbers"),
    ("fll", "range: 0 0.08", "range: 0 {v}", "6:10", "range '0 {v}': expected two numbers"),
    ("fll", "Triangle -inf 0 0.015", "Triangle -inf 0 {v}", "8:9",
     "term Small: parameters must be numbers"),
    ("fll", "Excellent with 1", "Excellent with {v}", "28:9", "rule: weight '{v}' is not a number"),
    ("fll", "WeightedAverage TakagiSugeno", "Centroid {v}", "16:16",
     "resolution '{v}' is not a whole number"),
])
@pytest.mark.parametrize("spelled", ["0.2_5", "1_0", "１", "١"])  # separators, full-width, Arabic-Indic
def test_numbers_follow_the_one_number_rule(run_fast, tmp_path, fmt, old, new, where, message, spelled):
    run = run_fast
    path = _converted(run, tmp_path, fmt)
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new.format(v=spelled), 1))
    result = run("convert", path)
    assert result.exit_code == 2
    assert result.stderr == f"error: {path}:{where}: {message.format(v=spelled)}\n"


@pytest.mark.parametrize("fmt, old, new, where, message", [
    # a connection is 1 (AND) or 2 (OR): 1.5 is neither, and no hedge
    ("fis", "1, 3 (1) : 1", "1, 3 (1) : 1.5", "32:12", "connection 1.5: 1 is AND, 2 is OR"),
    ("fis", "1, 3 (1) : 1", "1, 3 (1) : 15e-1", "32:12", "connection 15e-1: 1 is AND, 2 is OR"),
    ("fis", "NumRules=3", "NumRules=2.5", "8:10", "expected a whole number, got 2.5"),
    # a resolution is lnhd's (inference.resolution: 3 to 100000 points) or refused at its line
    ("fll", "Centroid 201", "Centroid 0", "27:16", "resolution: Input should be greater than or equal to 3"),
    ("fll", "Centroid 201", "Centroid -5", "27:16", "resolution: Input should be greater than or equal to 3"),
    ("fll", "Centroid 201", "Bisector 100001", "27:16",
     "resolution: Input should be less than or equal to 100000"),
    ("fll", "Centroid 201", "Centroid 100.5", "27:16", "resolution '100.5' is not a whole number"),
])
def test_a_number_out_of_its_bounds_is_refused_at_its_line(run_fast, tmp_path, fmt, old, new, where,
                                                           message):
    run = run_fast
    path = _converted(run, tmp_path, fmt) if fmt == "fis" else _mamdani_fll(run, tmp_path)
    text = re.sub(r', "resolution": [0-9]+', "", path.read_text())  # not the lnhd comment's
    assert old in text
    path.write_text(text.replace(old, new, 1))
    result = run("convert", path)
    assert (result.exit_code, result.stderr) == (2, f"error: {path}:{where}: {message}\n")


@pytest.mark.parametrize("fmt, old, new, where, message", [
    ("fis", "Range=[0 0.08]", "Range=[-1e308 1e308]", "17:7",
     f"range of E is [-1e+308, 1e+308]: its width max - min {OVERFLOWS}"),
    ("fis", "'trimf',[-0.08 0 0.015]", "'trimf',[-1e308 0.04 1e308]", "19:14",
     f"tri(-1e+308, 0.04, 1e+308): its width c - a {OVERFLOWS}"),
    ("fll", "range: 0 0.08", "range: -1e308 1e308", "6:10",
     f"range of E is [-1e+308, 1e+308]: its width max - min {OVERFLOWS}"),
    ("fll", "Triangle -inf 0 0.015", "Triangle -1e308 0.04 1e308", "8:9",
     f"tri(-1e+308, 0.04, 1e+308): its width c - a {OVERFLOWS}"),
])
def test_a_width_that_overflows_is_refused_at_its_line(run_fast, tmp_path, fmt, old, new, where, message):
    run = run_fast
    path = _converted(run, tmp_path, fmt)
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))
    result = run("convert", path)
    assert (result.exit_code, result.stderr) == (2, f"error: {path}:{where}: {message}\n")


def _mamdani_fll(run, tmp_path):
    path = tmp_path / "rules.fll"
    assert run("convert", ROOT / "rules" / "sagittal_expert.yaml", "-o", path).exit_code == 0
    return path


def test_a_defuzzifier_without_a_resolution_is_fuzzylites_1000_points(run, tmp_path):
    path = _mamdani_fll(run, tmp_path)
    text = re.sub(r"defuzzifier: Centroid [0-9]+", "defuzzifier: Centroid", path.read_text())
    text = re.sub(r', "resolution": [0-9]+', "", text)
    assert read_rule_base(text, str(path), "fll").rule_base.inference.resolution == 1000


def test_pyfuzzylites_own_export_reads_with_its_resolution_and_agrees(run, tmp_path):
    fuzzylite = pytest.importorskip("fuzzylite")
    path = _mamdani_fll(run, tmp_path)
    engine = fuzzylite.FllImporter().from_file(str(path))
    engine.output_variables[0].defuzzifier = fuzzylite.Centroid()  # pyfuzzylite 8 writes none
    exported = fuzzylite.FllExporter().to_string(engine)
    assert re.search(r"defuzzifier: Centroid\s*$", exported, re.M)
    rule_base = read_rule_base(exported, "exported.fll", "fll").rule_base
    assert rule_base.inference.resolution == 1000
    x = sample_inputs(rule_base, np.random.default_rng(0), 200)
    # (pyfuzzylite's exporter rounds to 3 decimals: both read the exported text)
    error, _, only_ours = disagreement(rule_base, Engine(rule_base)(x), fuzzylite_outputs(exported, x))
    assert error < 0.001 and only_ours == 0


def test_a_term_called_none_goes_to_fll_and_back(run, tmp_path):
    path = tmp_path / "none.yaml"
    path.write_text((ROOT / "rules" / "evaluation.yaml").read_text().replace("Small", "none"))
    fll, back = tmp_path / "none.fll", tmp_path / "back.yaml"
    assert run("convert", path, "-o", fll).exit_code == 0
    assert "term: none Triangle" in fll.read_text() and "if E is none then" in fll.read_text()
    assert run("convert", fll, "-o", back).exit_code == 0
    assert "none:" in back.read_text()


def test_octaves_sugeno_aggregation_is_named_where_it_parts_from_matlab(run, tmp_path):
    """Octave's toolkit combines rules that give the same output by AggMethod; MATLAB's
    wtaver (and lnhd) averages over all rules."""
    if not __import__("os").path.exists(HEART):
        pytest.skip("Octave's fuzzy-logic-toolkit is not installed")
    result = run("convert", HEART)
    assert result.exit_code == 0
    assert result.stderr == (f"warning: {HEART}:38: AggMethod 'max': lnhd averages over all rules, as "
                             "MATLAB documents wtaver; Octave's fuzzy-logic-toolkit first combines "
                             "the rules that give the same output by max (13 of the 15 rules share an "
                             "output with another), so its evalfis differs from lnhd's\n")
    from lnhd_cli.fuzzy.interchange.crosscheck import have_octave, octave_outputs

    if shutil.which("octave") is None or not have_octave():
        pytest.skip("octave is not installed")
    text = open(HEART).read()
    rule_base = read_rule_base(text, HEART, "fis").rule_base
    x = np.array([[100.0, 30.0], [130.0, 40.0], [165.0, 60.0], [195.0, 50.0], [250.0, 90.0]])
    as_max, as_sum = octave_outputs([(text, x, 101),
                                     (text.replace("AggMethod = 'max'", "AggMethod = 'sum'"), x, 101)])
    ours = Engine(rule_base)(x)
    np.testing.assert_allclose(ours, as_sum, atol=1e-9)  # MATLAB's wtaver
    assert np.max(np.abs(ours - as_max)) > 0.05  # of a range of 10
