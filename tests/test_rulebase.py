import pytest

from lnhd_cli.errors import RuleBaseError
from lnhd_cli.fuzzy.rulebase import Rule, RuleBase, load_rule_base

from conftest import ROOT, rule_base_text

SHIPPED = sorted((ROOT / "rules").glob("*.yaml"))


def test_every_rule_form_gives_the_same_rules():
    text = """
lnhd: 1
name: forms
kind: dr
inputs:
  X: {range: [-1, 1], terms: [N, Z, P]}
  Y:
    range: [-1, 1]
    terms: {N: 'tri(-1, -1, 0)', Z: 'tri(-1, 0, 1)', P: 'tri(0, 1, 1)'}
outputs:
  u: {range: [-1, 1], terms: [N, Z, P]}
rules:
  - IF X is N AND Y is N THEN u is N WITH 0.5
  - if X is Z and Y is Z then u is Z
  - {if: {X: P, Y: P}, then: P, dob: 0.7}
  - {if: {X: P, Y: N}, then: {u: Z}}
table:
  rows: X
  cols: Y
  cells:
    - [N, -, null]
    - [~, Z, Z]
    - [Z, Z, P]
"""
    rb = load_rule_base(text, "forms.yaml")
    assert rb.kind == "DR"
    assert rb.inputs["X"].terms == rb.inputs["Y"].terms  # shorthand == explicit triangles
    assert [r.text("u") for r in rb.rules[:4]] == [
        "IF X is N AND Y is N THEN u is N WITH 0.5",
        "IF X is Z AND Y is Z THEN u is Z WITH 1",
        "IF X is P AND Y is P THEN u is P WITH 0.7",
        "IF X is P AND Y is N THEN u is Z WITH 1",
    ]
    table = [(r.antecedent, r.consequent) for r in rb.rules[4:]]
    assert table[0] == ({"X": "N", "Y": "N"}, "N")
    assert len(table) == 6  # '-', null and ~ are empty cells


def test_shorthand_terms_are_even_triangles_with_shoulders():
    rb = load_rule_base(rule_base_text({"X": (-0.06, 0.06, ["NM", "NS", "ZE", "PS", "PM"])},
                                       ("u", (0, 1, ["L", "H"])), ["IF X is ZE THEN u is L"]))
    assert [str(t) for t in rb.inputs["X"].terms.values()] == [
        "tri(-0.06, -0.06, -0.03)", "tri(-0.06, -0.03, 0)", "tri(-0.03, 0, 0.03)",
        "tri(0, 0.03, 0.06)", "tri(0.03, 0.06, 0.06)"]


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_writing_is_canonical(path):
    first = load_rule_base(path.read_text(), str(path)).to_yaml()
    second = load_rule_base(first, "again").to_yaml()
    assert first == second


def test_every_rule_is_written_on_one_line_of_its_own(root):
    """docs/formats.md: one rule per line, however few the rules or long the line."""
    long_names = {f"Term{'x' * 30}{k}": f"tri({k - 1}, {k}, {k + 1})" for k in range(3)}
    text = rule_base_text({"Alpha" * 8: (0, 2, long_names), "B": (0, 1, ["L", "H"])},
                          ("u", (0, 1, ["L", "H"])),
                          [f"IF {'Alpha' * 8} is {name} AND B is L THEN u is H WITH 0.123456789"
                           for name in long_names]
                          + ["{if: {B: H}, then: L, dob: 0.5, meta: {sources: {a: 1.0, b: null}, "
                             "conflict: [H, L], note: 'a long note that goes on and on'}}"])
    written = load_rule_base(text).to_yaml()
    body = written.split("\nrules:\n", 1)[1].splitlines()
    assert len(body) == 4 and all(line.startswith("- ") for line in body), written
    assert body[0].endswith("AND B is L THEN u is H WITH 0.123456789") and len(body[0]) > 100
    assert body[3] == ("- {if: {B: H}, then: L, dob: 0.5, meta: {sources: {a: 1.0, b: null}, conflict: "
                       "[H, L], note: a long note that goes on and on}}")
    assert load_rule_base(written).to_yaml() == written
    for path in sorted((root / "rules" / "start").glob("*.yaml")):  # written by rules/make_start.py
        assert load_rule_base(path.read_text()).to_yaml() == path.read_text(), path


def test_meta_round_trips_and_forces_mapping_form():
    rb = load_rule_base(rule_base_text({"X": (0, 1, ["L", "H"])}, ("u", (0, 1, ["L", "H"])),
                                       ["{if: {X: L}, then: H, dob: 0.25, meta: {support: 3, raw: 0.5}}"]))
    text = rb.to_yaml()
    assert "meta: {support: 3, raw: 0.5}" in text
    assert load_rule_base(text).rules[0].meta == {"support": 3, "raw": 0.5}


def test_programmatic_rule_bases_are_validated_too():
    rb = load_rule_base(rule_base_text({"X": (0, 1, ["L", "H"])}, ("u", (0, 1, ["L", "H"])),
                                       ["IF X is L THEN u is H"]))
    with pytest.raises(RuleBaseError, match="unknown term 'M' of X"):
        rb.replace(rules=[Rule(antecedent={"X": "M"}, consequent="H")])
    with pytest.raises(RuleBaseError, match=r"degree of belief 2 is outside \[0, 1\]"):
        RuleBase(**{**{k: getattr(rb, k) for k in RuleBase.model_fields},
                    "rules": [Rule(antecedent={"X": "L"}, consequent="H", dob=2.0)]})


def test_yes_no_on_off_stay_names():
    rb = load_rule_base(rule_base_text({"X": (0, 1, ["NO", "ON"])}, ("u", (0, 1, ["OFF", "YES"])),
                                       ["IF X is NO THEN u is OFF", "{if: {X: ON}, then: YES}"]))
    assert rb.input_names == ["X"] and rb.output.term_names == ["OFF", "YES"]
    assert rb.rules[1].consequent == "YES"


def test_cells_a_rule_covers_and_the_best_rule_of_each_cell():
    rb = load_rule_base(rule_base_text(
        {"X": (0, 1, ["L", "H"]), "Y": (0, 1, ["L", "H"])}, ("u", (0, 1, ["L", "H"])),
        ["IF X is L THEN u is L WITH 0.5",              # covers (L, L) and (L, H)
         "IF X is L AND Y is H THEN u is H WITH 0.9",   # beats it on (L, H)
         "IF X is L AND Y is L THEN u is H WITH 0.5"])) # ties on (L, L): the first rule stays
    assert list(rb.cells_of(rb.rules[0])) == [("L", "L"), ("L", "H")]
    assert rb.best_rules() == {("L", "L"): 0, ("L", "H"): 1}
    assert rb.uncovered_cells() == [{"X": "H", "Y": "L"}, {"X": "H", "Y": "H"}]
