import numpy as np
import pytest

from lnhd_cli.errors import DataError
from lnhd_cli.fuzzy.rulebase import load_rule_base
from lnhd_cli.knowledge.extract import RuleExtractor
from lnhd_cli.knowledge.logs import read_log

from conftest import ROOT, rule_base_text

TWO = {"L": "tri(0, 0, 1)", "H": "tri(0, 1, 1)"}
SCHEMA = load_rule_base(rule_base_text({"X": (0, 1, TWO)}, ("u", (0, 1, TWO)),
                                       ["IF X is L THEN u is L"]))


def extract(text, schema=SCHEMA, **kw):
    return RuleExtractor(**kw).fit(read_log(text, "log.csv", schema), schema)


def by_cell(rule_base):
    return {tuple(r.antecedent.values()): r for r in rule_base.rules}


def test_dobs_on_a_ten_row_log_by_hand():
    rows = ["0.1,0.2", "0.2,0.1", "0.3,0.9", "0,0", "0.4,0.4",
            "0.9,0.8", "0.7,0.6", "0.6,0.3", "1,0.9", "0.8,1"]
    fitted = extract("# kind: DD\n# reliability: 0.5\nX,u\n" + "\n".join(rows) + "\n")
    rules = by_cell(fitted.rule_base_)
    # cell L: L->L from rows 1, 2, 4, 5 (best degree 1 x 1 at row 4); L->H only .7 x .9 = .63
    assert rules[("L",)].consequent == "L"
    assert rules[("L",)].meta == {"support": 4, "raw": 0.5, "disagreeing": 1}
    # cell H: H->H best at row 9: 1 x .9 = .9, times reliability .5; H->L only .6 x .7 = .42
    assert rules[("H",)].consequent == "H"
    assert rules[("H",)].meta == {"support": 4, "raw": 0.45, "disagreeing": 1}
    assert rules[("L",)].dob == 1.0 and rules[("H",)].dob == pytest.approx(0.9)
    assert fitted.report_["rows_used"] == 10 and fitted.rule_base_.source == "data"


def test_intervals_words_and_fuzzy_numbers_follow_the_possibility_definition():
    text = 'X,u\n"[0.1, 0.3]",H\n"tri(0.6, 0.8, 1)","[0.45, 0.48]"\n'
    rules = by_cell(extract(text).rule_base_)
    # [0.1, 0.3] vs L: sup on the interval = L(0.1) = .9; the word H matches H with 1
    assert rules[("L",)].consequent == "H" and rules[("L",)].meta["raw"] == pytest.approx(0.9)
    # tri(.6,.8,1) vs H: H rises to 1 at 1 where the triangle falls: crossing at 0.9 / 1.2 ~ .8333
    # [.45, .48] vs L: L(.45) = .55 beats H(.48) = .48
    assert rules[("H",)].consequent == "L"
    assert rules[("H",)].meta["raw"] == pytest.approx((1 / 1.2) * 0.55, abs=1e-6)


def test_heuristic_counts_a_row_in_every_cell_above_the_threshold():
    text = "X,u\n0.4,0.4\n0.45,0.1\n"
    fitted = extract(text, method="heuristic", threshold=0.35, aggregate="sum")
    rules = by_cell(fitted.rule_base_)
    # row 1: X L .6 / H .4, u L .6 / H .4: all four (cell, consequent) pairs pass .35
    # row 2: X L .55 / H .45, u L .9 only
    # cell L: L->L .36 + .495 = .855, L->H .24; cell H: H->L .24 + .405 = .645, H->H .16
    assert rules[("L",)].consequent == "L" and rules[("L",)].meta["raw"] == pytest.approx(0.855)
    assert rules[("H",)].consequent == "L" and rules[("H",)].meta["raw"] == pytest.approx(0.645)
    assert rules[("L",)].meta["support"] == 2
    mean = by_cell(extract(text, method="heuristic", threshold=0.35, aggregate="mean").rule_base_)
    assert mean[("L",)].meta["raw"] == pytest.approx(0.855 / 2)


def test_extraction_reproduces_a_known_function():
    # the draft schema: wide ranges and uneven DX terms
    schema = load_rule_base((ROOT / "rules/sagittal_expert_draft.yaml").read_text())
    rng = np.random.default_rng(3)
    x, dx = rng.uniform(-0.06, 0.06, 20000), rng.uniform(-0.02, 0.02, 20000)

    def f(a, b):
        return np.clip(0.1 * a + 0.3 * b, -0.01, 0.01)

    lines = ["X,DX,swing"] + [f"{float(a)!r},{float(b)!r},{float(c)!r}" for a, b, c in zip(x, dx, f(x, dx))]
    nfrb = extract("\n".join(lines) + "\n", schema).rule_base_
    out = schema.output
    checked = 0
    for rule in nfrb.rules:
        if rule.meta["support"] < 20:
            continue
        xc = schema.inputs["X"].terms[rule.antecedent["X"]].centre(*schema.inputs["X"].range)
        dc = schema.inputs["DX"].terms[rule.antecedent["DX"]].centre(*schema.inputs["DX"].range)
        expected = out.term_names[int(np.argmax([t.membership(f(xc, dc)) for t in out.terms.values()]))]
        assert rule.consequent == expected, rule
        checked += 1
    assert checked >= 20 and len(nfrb.rules) == 25


def test_missing_cells_are_skipped_and_counted():
    fitted = extract("X,u\n0.1,\n,0.2\n0.2,0.2\n")
    assert fitted.report_["rows_missing"] == 2 and fitted.report_["rows_used"] == 1


def test_unreached_cells_are_listed():
    fitted = extract("X,u\n0.1,0.1\n")
    assert fitted.report_["unreached"] == [{"X": "H"}]
    assert fitted.rule_base_.meta["unreached"] == [{"X": "H"}]


@pytest.mark.parametrize("text, message", [
    ("X,u\n0.1,0.1\n0.2,fast\n", "log.csv:3:2: column u: unknown term 'fast': terms are L, H"),
    ('X,u\n0.1,0.1\n0.2,"tri(1, 0)"\n', "log.csv:3:2: column u: tri takes 3 numbers, got 2"),
    ("X,u\n0.1,0.1\n0.2,tri(1,0)\n", "log.csv:3: row has 3 cells, the header has 2"),
    ('X,u\n"[0.3, 0.1]",0.1\n', "log.csv:2:1: column X: interval(0.3, 0.1) is out of order: need a <= b"),
    ("X,u\n0.1,0.1,7\n", "log.csv:2: row has 3 cells, the header has 2"),
    ("X\n0.1\n", "log.csv:1: missing column u (columns are X)"),
    ("# reliability: 2\nX,u\n0.1,0.1\n", "log.csv:1:1: metadata reliability: '2' is not a number in [0, 1]"),
    ("# only metadata\n", "log.csv:1: no header line with column names"),
])
def test_bad_logs_name_file_row_and_column(text, message):
    with pytest.raises(DataError) as info:
        read_log(text, "log.csv", SCHEMA)
    assert str(info.value) == message


def test_numeric_fast_path_equals_the_row_by_row_path():
    rng = np.random.default_rng(0)
    rows = rng.uniform(0, 1, (200, 2))
    text = "X,u\n" + "\n".join(f"{float(a)!r},{float(b)!r}" for a, b in rows) + "\n0.5,\n"
    fast = read_log(text, "a", SCHEMA)
    slow = read_log(text.replace("0.5,\n", "0.5,\n,L\n"), "b", SCHEMA)  # a word forces the slow path
    assert np.array_equal(fast.columns["X"].low, slow.columns["X"].low[:201], equal_nan=True)
    assert fast.rows_missing == 1 and slow.rows_missing == 2


def test_chunked_best_match_equals_the_full_match_matrix():
    schema = load_rule_base((ROOT / "rules/sagittal_expert.yaml").read_text())
    rng = np.random.default_rng(5)
    values = rng.uniform(-0.08, 0.08, 100_003)
    values[::97] = np.nan
    text = "X,DX,swing\n" + "\n".join(f"{float(v)!r},0,0" if v == v else ",0,0" for v in values) + "\n"
    column = read_log(text, "a", schema).columns["X"]
    index, degree = column.best_match(schema.inputs["X"], chunk=4096)
    full = column.match(schema.inputs["X"])
    assert np.array_equal(index[~np.isnan(values)], full.argmax(axis=1)[~np.isnan(values)])
    assert np.allclose(degree, full.max(axis=1))


def test_the_kind_of_a_log_must_go_with_the_schema():
    from lnhd_cli.errors import InputError
    from lnhd_cli.knowledge.extract import check_log_kind

    names = {"log_file": "log.csv", "schema_file": "s.yaml"}
    assert check_log_kind(SCHEMA, "dd", None, **names) == []
    assert check_log_kind(SCHEMA, None, "dd", **names) == []
    assert check_log_kind(SCHEMA, "ID", "DD", **names) == [
        "log.csv says kind ID; read as DD (columns by name)"]
    with pytest.raises(InputError) as info:
        check_log_kind(SCHEMA, "ID", None, **names)
    assert info.value.message.startswith("log.csv has kind ID, but s.yaml is a DR rule base")
    with pytest.raises(InputError) as info:
        check_log_kind(SCHEMA, None, "ID", **names)
    assert str(info.value) == "kind ID does not go with the DR rule base s.yaml: use kind DD"
    with pytest.raises(InputError) as info:
        check_log_kind(SCHEMA, None, "xx", **names)
    assert str(info.value) == "kind xx: use DD or ID"  # the command line says --kind


def test_infer_table_renames_a_clashing_output_column_and_counts_unfired_rows():
    from lnhd_cli.knowledge.infer import infer_table

    done = infer_table(SCHEMA, "# kind: DD\nX,u\n0,9\n,9\n", "in.csv")
    assert done.text.splitlines()[0] == "X,u,u_inferred"
    assert done.text.splitlines()[2] == ",9,"
    assert (done.rows, done.unfired) == (2, 1)
    assert done.warnings == ["in.csv already has a column u; the result is written as u_inferred",
                             "no rule fired (or an input was missing) on 1 of 2 rows: their "
                             "output cell is empty"]


def test_several_logs_are_pooled_row_after_row_when_they_agree(run, tmp_path):
    rows = ["0.1,0.2", "0.2,0.1", "0.3,0.9", "0,0", "0.4,0.4", "0.9,0.8", "0.7,0.6", "0.6,0.3"]
    (tmp_path / "schema.yaml").write_text(SCHEMA.to_yaml())
    (tmp_path / "all.csv").write_text("# kind: DD\nX,u\n" + "\n".join(rows) + "\n")
    (tmp_path / "a.csv").write_text("# kind: DD\nX,u\n" + "\n".join(rows[:3]) + "\n")
    (tmp_path / "b.csv").write_text("# kind: DD\nu,X\n" + "\n".join(
        ",".join(reversed(r.split(","))) for r in rows[3:]) + "\n")  # columns by name
    one = run("extract", tmp_path / "all.csv", "--schema", tmp_path / "schema.yaml")
    two = run("extract", tmp_path / "a.csv", tmp_path / "b.csv", "--schema", tmp_path / "schema.yaml")
    assert one.exit_code == two.exit_code == 0, two.stderr
    pooled, alone = load_rule_base(two.stdout), load_rule_base(one.stdout)
    assert pooled.rules == alone.rules and pooled.rules
    assert pooled.meta["extracted_from"] == f"{tmp_path / 'a.csv'} + {tmp_path / 'b.csv'}"
    (tmp_path / "c.csv").write_text("# kind: DD\n# reliability: 0.5\nX,u\n0.5,0.5\n")
    bad = run("extract", tmp_path / "a.csv", tmp_path / "c.csv", "--schema", tmp_path / "schema.yaml")
    assert bad.exit_code == 2 and bad.stdout == ""
    assert bad.stderr == (f"error: {tmp_path / 'c.csv'}: reliability 0.5 differs from "
                          f"{tmp_path / 'a.csv'}'s 1.0: logs are pooled only when they agree "
                          "(extract them apart and fuse the rule bases, with a reliability each)\n")


def test_a_log_without_the_columns_a_rule_base_needs_is_exit_2_and_writes_nothing(run, tmp_path):
    log = tmp_path / "dd.csv"
    log.write_text("# kind: DD\nX,DX,swing,phase,foot\n0.001,0,0.002,0.5,1\n")
    out = tmp_path / "nfrb.yaml"
    result = run("extract", log, "--schema", ROOT / "rules/sagittal_integral_expert.yaml", "-o", out)
    assert result.exit_code == 2 and not out.exists()
    assert result.stderr.count("\n") == 1 and "IX" in result.stderr, result.stderr
