"""``lnhd diff``: two rule bases over the same inputs, rule by rule."""

import json

import pytest

from conftest import ROOT, rule_base_text

BEFORE = rule_base_text({"X": (-1, 1, ["N", "Z", "P"])},
                        ("u", (-0.01, 0.01, ["NS", "ZE", "PS"])),
                        ["IF X is N THEN u is PS", "IF X is Z THEN u is ZE WITH 0.9",
                         "IF X is P THEN u is NS", "IF X is Z THEN u is PS WITH 0.2"])
AFTER = rule_base_text({"X": (-1, 1, ["N", "Z", "P"])},
                       ("u", (-0.01, 0.01, {"ZE": "tri(-0.005, 0, 0.005)",
                                            "PS": "tri(0, 0.005, 0.01)",
                                            "PB": "tri(0.0045, 0.0085, 0.01)"})),
                       ["IF X is N THEN u is PB", "IF X is Z THEN u is ZE WITH 0.5",
                        "THEN u is ZE WITH 0.25", "IF X is Z THEN u is PS WITH 0.2"])


def _pair(tmp_path):
    (tmp_path / "a.yaml").write_text(BEFORE.replace("    range: [-0.01, 0.01]\n",
                                                    "    range: [-0.01, 0.01]\n    unit: m\n"))
    (tmp_path / "b.yaml").write_text(AFTER.replace("    range: [-0.01, 0.01]\n",
                                                   "    range: [-0.01, 0.01]\n    unit: m\n"))
    return tmp_path / "a.yaml", tmp_path / "b.yaml"


def test_diff_prints_each_rule_before_and_after(run, tmp_path):
    a, b = _pair(tmp_path)
    result = run("diff", a, b)
    assert result.exit_code == 0, result.stderr
    assert result.stdout == (
        f"A: {a}; B: {b}. Values of u in 1e-3 m; range [-10.00, 10.00] in both.\n\n"
        "| rule (A / B) | IF | THEN in A | THEN in B | change | DOB in A | DOB in B |\n"
        "| --- | --- | --- | --- | --- | --- | --- |\n"
        "| 1 / 1 | X is N | PS (+10.00) | PB (+8.50) | -1.50 | 1 | 1 |\n"
        "| 2 / 2 | X is Z | ZE (+0.00) | ZE (+0.00) | DOB | 0.9 | 0.5 |\n"
        "| 3 / - | X is P | NS (-10.00) | - | removed | 1 | - |\n"
        "| 4 / 4 | X is Z | PS (+10.00) | PS (+5.00) | -5.00 | 0.2 | 0.2 |\n"
        "| - / 3 | (always) | - | ZE (+0.00) | added | - | 0.25 |\n\n"
        "5 rules: 3 changed, 0 same, 1 removed, 1 added.\n")
    assert result.stderr == "5 rules: 3 changed, 0 same, 1 removed, 1 added\n"


def test_diff_json_from_stdin_into_a_file(run, tmp_path):
    a, b = _pair(tmp_path)
    out = tmp_path / "diff.json"
    result = run("--quiet", "diff", a, "-", "--json", "-o", out, input=b.read_text())
    assert result.exit_code == 0 and result.stdout == "" and result.stderr == ""
    done = json.loads(out.read_text())
    assert done["b"] == "<stdin>" and done["counts"] == {"same": 0, "changed": 3, "removed": 1,
                                                          "added": 1}
    assert done["output"] == {"name": "u", "unit": "m", "range_a": [-0.01, 0.01],
                              "range_b": [-0.01, 0.01], "display_scale": 0.001}
    assert done["rules"][0] == {"status": "changed", "rule_a": 1, "rule_b": 1, "if": {"X": "N"},
                                "before": {"term": "PS", "value": 0.01, "dob": 1.0},
                                "after": {"term": "PB", "value": 0.0085, "dob": 1.0}}
    assert done["rules"][4]["before"] is None and done["rules"][4]["if"] == {}


def test_diff_without_a_unit_says_so(run, tmp_path):
    (tmp_path / "b.yaml").write_text(AFTER)
    result = run("diff", "-", tmp_path / "b.yaml", input=BEFORE)
    assert result.exit_code == 0, result.stderr
    assert result.stdout.splitlines()[0] == (
        f"A: <stdin>; B: {tmp_path / 'b.yaml'}. Values of u in units of 1e-3 (no unit stated); "
        "range [-10.00, 10.00] in both.")
    wide = BEFORE.replace("[-0.01, 0.01]", "[-2, 2]")
    (tmp_path / "a.yaml").write_text(wide)
    result = run("--quiet", "diff", tmp_path / "a.yaml", "-", input=wide.replace("WITH 0.9", ""))
    assert result.stdout.splitlines()[0].endswith(
        "Values of u in the files' numbers; range [-2.000, 2.000] in both.")
    assert "| 2 / 2 | X is Z | ZE (+0.000) | ZE (+0.000) | DOB | 0.9 | 1 |" in result.stdout


def test_diff_of_a_rule_base_with_itself_is_all_same(run):
    path = ROOT / "rules/start/sagittal.yaml"
    result = run("diff", path, path, "--json")
    assert result.exit_code == 0
    assert json.loads(result.stdout)["counts"] == {"same": 25, "changed": 0, "removed": 0,
                                                   "added": 0}


@pytest.mark.parametrize("changes, message", [
    ({"[N, Z, P]": "[N, P]", "X is Z": "X is P"}, "terms of X differ: {a} has N, Z, P; {b} has N, P"),
    ({"range: [-1, 1]": "range: [-2, 1]"},
     "term N of X differs: {a} has tri(-1, -1, 0); {b} has tri(-2, -2, -0.5)"),
    ({"  X:\n": "  Y:\n", "X is": "Y is"}, "inputs differ: {a} has X; {b} has Y"),
    ({"  u:\n": "  v:\n", "THEN u": "THEN v"}, "outputs differ: {a} has u; {b} has v"),
    ({"unit: m": "unit: mm"}, "unit of u differs: {a} has m; {b} has mm"),
    ({"kind: DR": "kind: IR"}, "{b} is IR but {a} is DR"),
])
def test_diff_of_rule_bases_over_other_inputs_is_exit_2_and_writes_nothing(run, tmp_path, changes,
                                                                         message):
    a, b = _pair(tmp_path)
    text = b.read_text()
    for old, new in changes.items():
        text = text.replace(old, new)
    b.write_text(text)
    out = tmp_path / "never.md"
    result = run("diff", a, b, "-o", out)
    assert result.exit_code == 2
    assert result.stderr == f"error: {message.format(a=a, b=b)}\n"
    assert result.stdout == "" and not out.exists()


def test_diff_reads_stdin_once_only(run, tmp_path):
    result = run("diff", "-", "-", input=BEFORE)
    assert result.exit_code == 2
    assert result.stderr == "error: standard input ('-') can be read only once\n"
