"""Rule bases too large for a table lnhd would build are refused, saying why, before the
table is allocated; large ones that fit take the slower path that fits."""

import numpy as np

from lnhd_cli import yamlio
from lnhd_cli.fuzzy.engine import Engine
from lnhd_cli.fuzzy.rulebase import MAX_CELLS, load_rule_base


def _big(inputs: int, terms: int, rules: list[str], inference: str = "") -> str:
    names = "[" + ", ".join(f"T{k}" for k in range(terms)) + "]"
    lines = ["lnhd: 1", "name: big", "kind: DR", "inputs:"]
    lines += [f"  x{i}: {{range: [0, 1], terms: {names}}}" for i in range(inputs)]
    lines += ["outputs:", f"  u: {{range: [0, 1], terms: {names}}}"]
    if inference:
        lines.append(f"inference: {{{inference}}}")
    return "\n".join(lines + ["rules:"] + [f"  - {r}" for r in rules]) + "\n"


def test_three_inputs_of_1000_terms_are_refused_where_the_grid_is_enumerated(run, tmp_path):
    path = tmp_path / "big.yaml"
    path.write_text(_big(3, 1000, ["IF x0 is T1 AND x1 is T2 AND x2 is T3 THEN u is T4",
                                   "IF x0 is T5 THEN u is T6"]))
    result = run("check", path)
    assert result.exit_code == 2
    assert result.stderr == (f"error: {path}:4:1: 3 inputs of 1000 x 1000 x 1000 terms make "
                             f"1,000,000,000 antecedent cells: lnhd enumerates at most {MAX_CELLS:,} "
                             "(their grid would not fit in memory)\n")
    converted = run("convert", path, "--to", "fis")  # the conversion fits; only its gap check does not
    assert converted.exit_code == 0
    assert ("warning: the antecedent cells are too many to look for one without a rule: where no "
            "rule fires lnhd gives no value, MATLAB gives the middle of the output range") in converted.stderr
    probe = tmp_path / "probe.csv"
    probe.write_text("x0,x1,x2\n0.001,0.002,0.003\n")
    inferred = run("infer", path, probe)  # the engine's tables fit
    assert inferred.exit_code == 0 and inferred.stdout.startswith("x0,x1,x2,u\n0.001,0.002,0.003,0.00")


def test_rules_that_cover_too_many_cells_are_refused_at_the_rules(run, tmp_path):
    path = tmp_path / "wide.yaml"
    path.write_text(_big(2, 1000, ["IF x0 is T1 THEN u is T1"]))  # 10^6 cells, and 1000 more
    result = run("check", path)
    assert result.exit_code == 2
    assert result.stderr == (f"error: {path}:9:1: the rules cover 1,000 antecedent cells (a rule "
                             "that leaves an input out covers each of its terms): lnhd enumerates "
                             f"at most {MAX_CELLS:,}\n")


def test_an_output_grid_too_large_to_hold_is_refused_at_the_resolution(run, tmp_path):
    path = tmp_path / "fine.yaml"
    path.write_text(_big(1, 1000, ["IF x0 is T1 THEN u is T1"], "resolution: 100000"))
    probe = tmp_path / "probe.csv"
    probe.write_text("x0\n0.5\n")
    result = run("infer", path, probe)
    assert result.exit_code == 2
    assert result.stderr == (f"error: {path}:8:13: the output's 1000 terms on 100000 grid points "
                             "would take 763 MB: the engine holds at most 256 MB in one table "
                             "(fewer terms, rules or grid points)\n")
    path.write_text(path.read_text().replace("resolution: 100000", "resolution: 100000, "
                                             "defuzzifier: wavg"))  # wavg holds no grid
    probe.write_text("x0\n0.001\n")
    inferred = run("infer", path, probe)
    assert inferred.exit_code == 0
    assert float(inferred.stdout.splitlines()[1].split(",")[1]) == 0.001001001001  # T1's centre


def test_inclusion_exclusion_tables_too_large_fall_back_to_the_grid():
    terms = ", ".join(f"T{k}: 'gbell(2, 1, {k / 10})'" for k in range(10))  # all ten overlap everywhere
    text = (_big(1, 3, [f"IF x0 is T{k % 3} THEN u is T{k}" for k in range(10)], "resolution: 100000")
            .replace("  u: {range: [0, 1], terms: [T0, T1, T2]}", f"  u: {{range: [0, 1], terms: {{{terms}}}}}"))
    engine = Engine(load_rule_base(text))
    assert engine._fast is None  # 1023 subset tables of 100001 points: 2.4 GB
    x = np.linspace(0, 1, 7)[:, None]
    grid = engine._defuzzify_grid(engine._aggregate_grid(engine.strengths(x)))
    np.testing.assert_allclose(engine(x), grid, rtol=1e-12)  # in chunks: to rounding


def test_a_yaml_file_of_too_many_values_is_refused_at_the_first_one_over(run, tmp_path, monkeypatch):
    # a 1000 x 1000 table took half a minute to load before lnhd check refused its cells;
    # the limit keeps the largest table whose cells lnhd enumerates (grid and rules: 2 x 500,000)
    assert MAX_CELLS // 2 <= yamlio.MAX_NODES < MAX_CELLS
    monkeypatch.setattr(yamlio, "MAX_NODES", 70)  # the same check on a table that loads in ms
    terms = "[" + ", ".join(f"T{k}" for k in range(6)) + "]"
    table = _big(2, 6, []).replace("rules:\n", "table:\n  rows: x0\n  cols: x1\n  cells:\n")
    path = tmp_path / "table.yaml"
    path.write_text(table + f"    - {terms}\n" * 6)
    result = run("check", path)
    assert (result.exit_code, result.stderr) == (
        2, f"error: {path}:14:12: more than 70 YAML nodes (keys and values): lnhd reads at most that "
           "many in one file\n")
