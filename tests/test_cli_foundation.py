import json
import subprocess
import sys

import pytest

from conftest import ROOT

BAD = sorted((ROOT / "tests" / "bad_rules").glob("*.yaml"))

EXPECTED = {
    "unknown_term.yaml": ":14:5: unknown term 'Q' of X: terms are N, Z, P",
    "unknown_variable.yaml": ":14:5: unknown variable 'Z' in a rule: inputs are X",
    "dob_too_big.yaml": ":14:5: degree of belief 1.5 is outside [0, 1]",
    "dob_negative.yaml": ":14:5: degree of belief -0.1 is outside [0, 1]",
    "reversed_range.yaml": ":6:5: range of X is [1, -1]: need min < max",
    "out_of_order_triangle.yaml": ":9:7: term Z of X: tri(0.5, 0, 0.5) is out of order: need a <= b <= c",
    "duplicate_key.yaml": ":8:3: duplicate key 'X'",
    "yaml_syntax.yaml": ":7:10: YAML syntax error: did not find expected ',' or ']'",
    "wrong_type.yaml": ":6:5: inputs.X.range: expected a list, got 'wide'",
    "empty.yaml": ":1:1: the file is empty",
    "unknown_field.yaml": ":4:1: colour: unknown field",
    "unknown_output.yaml": ":14:5: unknown output 'v': the output is u",
    "bad_rule_syntax.yaml": ":14:5: cannot read condition 'X is N OR X is P' in rule "
                            "'IF X is N OR X is P THEN u is Z': expected 'VARIABLE is TERM'",
    "wrong_version.yaml": ":1:1: lnhd: Input should be 1",
    "bad_table.yaml": ":15:14: unknown term 'Q' of u: terms are N, Z, P",
    "gauss_zero_sigma.yaml": ":9:7: term P of X: gauss(mean, sigma) needs sigma > 0",
}


def test_every_bad_file_has_an_expectation():
    assert sorted(p.name for p in BAD) == sorted(EXPECTED)


@pytest.mark.parametrize("path", BAD, ids=lambda p: p.name)
def test_bad_rule_files_exit_2_with_one_located_line(run, path, tmp_path):
    result = run("check", path)
    assert result.exit_code == 2
    assert result.stdout == ""
    assert result.stderr == f"error: {path}{EXPECTED[path.name]}\n"
    out = tmp_path / "out.csv"
    result = run("infer", path, "-", "-o", out, input="X\n0\n")
    assert result.exit_code == 2 and not out.exists()


def test_bad_file_from_stdin_is_named_stdin(run):
    result = run("check", "-", input=(ROOT / "tests/bad_rules/dob_too_big.yaml").read_text())
    assert result.exit_code == 2
    assert result.stderr == "error: <stdin>:14:5: degree of belief 1.5 is outside [0, 1]\n"


def test_check_reports_gaps_and_conflicts(run, tmp_path):
    path = tmp_path / "gappy.yaml"
    path.write_text("""lnhd: 1
name: gappy
kind: DR
inputs:
  X: {range: [-1, 1], terms: [N, Z, P]}
outputs:
  u: {range: [-1, 1], terms: [N, Z, P]}
rules:
  - IF X is N THEN u is P
  - IF X is N THEN u is Z WITH 0.4
""")
    result = run("check", path, "--json")
    assert result.exit_code == 0
    report = json.loads(result.stdout)
    assert report["uncovered"] == [{"X": "Z"}, {"X": "P"}]
    assert report["conflicts"] == [{"if": {"X": "N"}, "consequents": ["P", "Z"], "rules": [1, 2]}]
    text = run("check", path).stdout
    assert "incomplete: 2 of 3 antecedent cells covered by no rule:" in text
    assert "    X is N: P / Z (rules 1, 2)" in text


def test_check_shipped_rules_are_complete(run):
    result = run("check", *sorted((ROOT / "rules").glob("*.yaml")), "--json")
    assert result.exit_code == 0
    reports = json.loads(result.stdout)
    assert all(r["complete"] and r["consistent"] for r in reports)


def test_infer_appends_the_output_column(run, tmp_path):
    rules = ROOT / "rules/sagittal_expert.yaml"
    result = run("infer", rules, "-", input="# kind: DD\nX,DX,note\n0.05,0.01,7\n-0.05,-0.01,8\n")
    assert result.exit_code == 0, result.stderr
    lines = result.stdout.splitlines()
    assert lines[0] == "X,DX,note,swing"
    assert lines[1].startswith("0.05,0.01,7,0.00")
    assert float(lines[1].split(",")[-1]) == pytest.approx(-float(lines[2].split(",")[-1]))
    out = tmp_path / "o.csv"
    assert run("infer", rules, "-", "-o", out, input="X,DX\n0,0\n").exit_code == 0
    assert out.read_text().startswith("X,DX,swing\n0,0,")


def test_infer_errors(run):
    rules = ROOT / "rules/sagittal_expert.yaml"
    result = run("infer", rules, "-", input="X,DX\n0,0\n0.1,abc\n")
    assert result.exit_code == 2
    assert result.stderr == "error: <stdin>:3:2: column DX: 'abc' is not a number\n"
    result = run("infer", rules, "-", input="X\n0\n")
    assert result.exit_code == 2
    assert result.stderr == "error: <stdin>:1: missing input column DX (columns are X)\n"
    result = run("infer", rules, "nope.csv")
    assert result.exit_code == 2 and result.stderr == "error: nope.csv: no such file: nope.csv\n"
    result = run("infer", "-", "-")
    assert result.exit_code == 2
    assert result.stderr == "error: standard input ('-') can be read only once\n"


def test_schema_is_json_and_describes_the_format(run):
    schema = json.loads(run("schema").stdout)
    assert schema["title"] == "lnhd rule base (format v1)"
    assert {"lnhd", "name", "kind", "inputs", "outputs"} <= set(schema["required"])
    assert schema["additionalProperties"] is False


def test_version_and_help(run):
    from lnhd_cli import __version__

    result = run("--version")
    assert result.exit_code == 0 and result.stdout == f"lnhd {__version__}\n"
    result = run("infer", "--help")  # every command's example is run in test_docs.py
    assert result.exit_code == 0 and result.stdout.startswith("Usage: lnhd infer ")
    result = run("bogus")
    assert result.exit_code == 2 and "No such command 'bogus'" in result.stderr


def test_help_and_infer_do_not_import_heavy_modules(tmp_path):
    probe = ("import sys, runpy; sys.argv = ['lnhd'] + sys.argv[1:]\n"
             "from lnhd_cli.cli import app\n"
             "try:\n    app()\nexcept SystemExit:\n    pass\n"
             "heavy = [m for m in ('pybullet', 'scipy', 'matplotlib') if m in sys.modules]\n"
             "print('HEAVY', heavy, file=sys.stderr)\n")
    for args in (["--help"], ["infer", str(ROOT / "rules/sagittal_expert.yaml"), "-"],
                 ["check", str(ROOT / "rules/sagittal_expert.yaml")]):
        done = subprocess.run([sys.executable, "-c", probe, *args], input="X,DX\n0,0\n",
                              capture_output=True, text=True, cwd=tmp_path)
        assert "HEAVY []" in done.stderr, (args, done.stderr)


def test_library_errors_about_a_field_name_the_option_on_the_command_line():
    from lnhd_cli.errors import InputError

    error = InputError("must be at least 1", field="trials")
    assert error.located() == "trials must be at least 1"  # the library's own name
    assert error.located("--trials") == "--trials must be at least 1"
    located = InputError("must be at least 1", file="spec.yaml", line=3, column=9, field="trials")
    assert located.located() == "spec.yaml:3:9: trials must be at least 1"


def test_fields_a_message_mentions_are_named_as_the_error_s_own_field():
    from lnhd_cli.errors import InputError, mention

    error = InputError(f"and {mention('weights')} both set the weights", field="alpha")
    assert error.message == "and weights both set the weights"  # without the marks
    assert str(error) == "alpha and weights both set the weights"
    options = {"alpha": "--alpha", "weights": "--weights"}.get
    assert error.located(options) == "--alpha and --weights both set the weights"
    assert error.located("--alpha") == "--alpha and weights both set the weights"
    unnamed = InputError(f"{mention('resume')}: no state here", file="s.json")
    assert unnamed.located(options) == "s.json: resume: no state here"
