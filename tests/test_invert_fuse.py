import json

import numpy as np
import pytest
from hypothesis import given, strategies as st

from lnhd_cli.errors import InputError, MismatchError
from lnhd_cli.fuzzy.rulebase import load_rule_base
from lnhd_cli.knowledge.fuse import fuse
from lnhd_cli.knowledge.fusion_operators import COMPROMISE, CONJUNCTIVE, DISJUNCTIVE, OPERATORS, get_operator
from lnhd_cli.knowledge.invert import invert

from conftest import ROOT, rule_base_text

FIVE = ["NM", "NS", "ZE", "PS", "PM"]


def model(table: list[list[str]]):
    cells = [f"IF X is {FIVE[i]} AND u is {FIVE[j]} THEN Xn is {table[i][j]}"
             for i in range(5) for j in range(5) if table[i][j] != "-"]
    text = rule_base_text({"X": (-1, 1, FIVE), "u": (-1, 1, FIVE)}, ("Xn", (-1, 1, FIVE)), cells)
    return load_rule_base(text.replace("kind: DR", "kind: IR"))


def test_inverting_a_monotone_model_round_trips():
    ir = load_rule_base((ROOT / "rules/sagittal_model_ir.yaml").read_text())
    dr, report = invert(ir, "swing")
    assert dr.kind == "DR" and dr.input_names == ["X", "X_next"] and dr.output.name == "swing"
    assert report["non_monotone"] == []
    table = {(r.antecedent["X"], r.antecedent["swing"]): r.consequent
             for r in ir.rules}
    for rule in dr.rules:  # the controller's control, applied through the model, hits the target
        assert table[(rule.antecedent["X"], rule.consequent)] == rule.antecedent["X_next"]
    # X is NM can't be pushed to PS or PM by any swing: reported, not guessed
    assert {"X": "NM", "X_next": "PM"} in report["unreachable"]
    assert {"X": "NM", "X_next": "PM"} not in [r.antecedent for r in dr.rules]
    # X is NM reaches NM with swing ZE, PS or PM: the plateau is resolved by DOB (ZE has 1.0)
    plateau = [p for p in report["plateaus"] if p["X"] == "NM" and p["X_next"] == "NM"][0]
    assert plateau["controls"] == ["ZE", "PS", "PM"] and plateau["chosen"] == "ZE"


def test_a_non_monotone_state_is_reported_and_gets_no_rules():
    rows = [["PM", "PS", "ZE", "NS", "NM"] for _ in range(5)]
    rows[2] = ["NS", "ZE", "PS", "ZE", "NS"]  # X is ZE: up then down along u
    dr, report = invert(model(rows), "u")
    assert report["non_monotone"] == [{"state": {"X": "ZE"}, "next_by_control": {
        "NM": "NS", "NS": "ZE", "ZE": "PS", "PS": "ZE", "PM": "NS"}}]
    assert not [r for r in dr.rules if r.antecedent["X"] == "ZE"]
    assert len([r for r in dr.rules if r.antecedent["X"] == "NM"]) == 5


def test_invert_refuses_a_dr_and_an_unknown_control():
    dr = load_rule_base((ROOT / "rules/sagittal_expert.yaml").read_text())
    with pytest.raises(InputError, match="is a DR rule base: invert takes IR"):
        invert(dr, "DX")
    with pytest.raises(InputError, match=r"control v: not an input of sagittal-model \(inputs are X, swing\)"):
        invert(load_rule_base((ROOT / "rules/sagittal_model_ir.yaml").read_text()), "v")


TWO = {"L": "tri(0, 0, 1)", "H": "tri(0, 1, 1)"}


def base(rules, **kw):
    return load_rule_base(rule_base_text({"X": (0, 1, TWO), "Y": (0, 1, TWO)},
                                         ("u", (0, 1, TWO)), rules, **kw))


EXPERT = base(["IF X is L AND Y is L THEN u is L WITH 0.8",
               "IF X is H AND Y is H THEN u is H WITH 0.6",
               "IF X is L AND Y is H THEN u is L WITH 0.9"])
DATA = base(["IF X is L AND Y is L THEN u is L WITH 0.4",
             "IF X is H AND Y is H THEN u is H WITH 1.0",
             "IF X is L AND Y is H THEN u is H WITH 0.5"])


def dobs(rule_base):
    return {(tuple(r.antecedent.values()), r.consequent): r.dob for r in rule_base.rules}


def test_fuse_with_max():
    fused, report = fuse([EXPERT, DATA], ["expert", "data"], op="max", normalize=False)
    assert dobs(fused)[(("L", "L"), "L")] == 0.8 and dobs(fused)[(("H", "H"), "H")] == 1.0
    assert fused.source == "fused"
    assert report["rules"][0] == {"if": {"X": "L", "Y": "L"}, "then": "L", "op": "max", "dob": 0.8,
                                  "sources": {"expert": 0.8, "data": 0.4}}


@pytest.mark.parametrize("alpha, expected", [(0.0, [0.4, 1.0]), (0.5, [0.6, 0.8]), (1.0, [0.8, 0.6])])
def test_weighted_mean_alpha(alpha, expected):
    fused, _ = fuse([EXPERT, DATA], ["expert", "data"], op="wavg", alpha=alpha)
    got = dobs(fused)
    assert [got[(("L", "L"), "L")], got[(("H", "H"), "H")]] == pytest.approx(expected)


def test_a_conflict_keeps_the_highest_fused_dob_and_is_reported():
    fused, report = fuse([EXPERT, DATA], ["expert", "data"], op="max", normalize=False)
    rule = [r for r in fused.rules if r.antecedent == {"X": "L", "Y": "H"}]
    assert len(rule) == 1 and rule[0].consequent == "L" and rule[0].dob == 0.9
    assert report["conflicts"] == [{"if": {"X": "L", "Y": "H"}, "chosen": "L", "candidates": [
        {"then": "L", "dob": 0.9, "sources": {"expert": 0.9, "data": None}},
        {"then": "H", "dob": 0.5, "sources": {"expert": None, "data": 0.5}}]}]
    assert rule[0].meta["conflict"] == ["H"]


def test_normalized_sources_give_every_operator_a_dob_from_each_and_say_what_they_said():
    # where the expert says L (0.9) and the data H (0.5), normalized each also half allows
    # the other's term (Poss(L, H) = 0.5): min now sees 0.9 and 0.25 for L, 0.45 and 0.5
    # for H, and keeps H; without normalizing each consequent keeps its one DOB and L wins
    plain, _ = fuse([EXPERT, DATA], ["expert", "data"], op="min", normalize=False)
    fused, report = fuse([EXPERT, DATA], ["expert", "data"], op="min")
    cell = {"X": "L", "Y": "H"}
    assert [(r.consequent, r.dob) for r in plain.rules if r.antecedent == cell] == [("L", 0.9)]
    [rule] = [r for r in fused.rules if r.antecedent == cell]
    assert (rule.consequent, rule.dob) == ("H", pytest.approx(0.45))
    [decision] = [d for d in report["rules"] if d["if"] == cell]
    assert decision["before"] == {"expert": {"then": "L", "dob": 0.9, "how": "rule"},
                                  "data": {"then": "H", "dob": 0.5, "how": "rule"}}
    assert decision["sources"] == {"expert": pytest.approx(0.45), "data": 0.5}
    assert report["normalized"] is True and fused.meta["normalized"] is True
    assert [c["then"] for c in report["conflicts"][0]["candidates"]] == ["H", "L"]
    # the cell no source covers stays a gap; max still keeps the expert's L there
    assert report["gaps"] == [{"X": "H", "Y": "L"}]
    assert fuse([EXPERT, DATA], ["expert", "data"], op="max")[0].rules[1].consequent == "L"


def test_a_source_is_completed_from_its_neighbours_where_another_source_has_a_rule():
    from lnhd_cli.knowledge.normalize import normalize

    sparse = base(["IF X is L AND Y is L THEN u is H WITH 0.8"])
    full = base(["IF X is L AND Y is L THEN u is L", "IF X is H AND Y is H THEN u is H"])
    graded, said = normalize(sparse, {("L", "L"), ("H", "H")})
    assert said[("H", "H")] == {"then": "H", "dob": pytest.approx(0.4), "how": "completed",
                                "distance": 1}  # 0.8 x 0.5 per step of distance
    assert ("L", "H") not in said  # a cell not asked for is not completed
    assert {(tuple(r.antecedent.values()), r.consequent): r.dob for r in graded.rules} == \
        pytest.approx({(("L", "L"), "H"): 0.8, (("L", "L"), "L"): 0.4,
                       (("H", "H"), "H"): 0.4, (("H", "H"), "L"): 0.2})
    _, report = fuse([full, sparse], ["full", "sparse"], op="mean")
    assert report["rules"][1]["before"]["sparse"]["how"] == "completed"


def test_gaps_are_reported_and_filled_only_when_asked():
    fused, report = fuse([EXPERT, DATA], ["expert", "data"], op="max")
    assert report["gaps"] == [{"X": "H", "Y": "L"}] and len(fused.rules) == 3
    filled, report = fuse([EXPERT, DATA], ["expert", "data"], op="max", fill="nearest")
    new = [r for r in filled.rules if r.meta.get("filled")]
    assert len(new) == 1 and new[0].antecedent == {"X": "H", "Y": "L"}
    assert new[0].meta["from"] == [{"X": "L", "Y": "L"}, {"X": "L", "Y": "H"}, {"X": "H", "Y": "H"}]


def test_reliability_scales_each_source():
    fused, _ = fuse([EXPERT, DATA], ["e", "d"], op="max", reliability=[1.0, 0.5])
    assert dobs(fused)[(("H", "H"), "H")] == pytest.approx(0.6)


def test_mismatched_terms_are_an_error_that_says_which():
    other = load_rule_base(rule_base_text({"X": (0, 1, {"L": "tri(0, 0, 0.8)", "H": "tri(0, 1, 1)"}),
                                           "Y": (0, 1, TWO)}, ("u", (0, 1, TWO)),
                                          ["IF X is L THEN u is L"]))
    with pytest.raises(MismatchError) as info:
        fuse([EXPERT, other], ["expert", "other"])
    assert info.value.message == ("term L of X differs: expert has tri(0, 0, 1); "
                                  "other has tri(0, 0, 0.8)")


values = st.lists(st.floats(0, 1), min_size=2, max_size=5)


@given(values, st.floats(0, 1))
def test_every_operator_keeps_its_class(vs, param):
    v = np.array(vs)
    for op in OPERATORS.values():
        kwargs = {}
        if op.name == "wavg":
            kwargs = {"weights": np.linspace(1, 2, len(v))} if len(v) != 2 else {"alpha": param}
        elif op.name == "owa":
            kwargs = {"weights": np.linspace(2, 1, len(v))}
        elif op.name == "median":
            kwargs = {"median_a": param}
        result = float(op(v, **kwargs))
        if op.cls == CONJUNCTIVE:
            assert result <= v.min() + 1e-12, op.name
        elif op.cls == DISJUNCTIVE:
            assert result >= v.max() - 1e-12, op.name
        else:
            assert op.cls == COMPROMISE
            if op.name == "median":  # med(x, y, a) lies between the smallest and largest of all three
                assert min(v.min(), param) - 1e-12 <= result <= max(v.max(), param) + 1e-12
            else:
                assert v.min() - 1e-12 <= result <= v.max() + 1e-12, op.name


def test_operators_by_hand():
    assert get_operator("lukasiewicz")([0.7, 0.6]) == pytest.approx(0.3)
    assert get_operator("probsum")([0.5, 0.5]) == pytest.approx(0.75)
    assert get_operator("boundedsum")([0.7, 0.6]) == 1.0
    assert get_operator("harmonic")([0.5, 1.0]) == pytest.approx(2 / 3)
    assert get_operator("median")([0.2, 0.9], median_a=0.5) == 0.5
    assert get_operator("owa")([0.2, 0.9], weights=[0.75, 0.25]) == pytest.approx(0.725)
    with pytest.raises(InputError, match="unknown fusion operator 'avg'"):
        get_operator("avg")


def test_extract_pipes_into_fuse_and_back_into_check(run, tmp_path):
    nfrb = run("extract", ROOT / "data/sagittal_dd_synthetic.csv", "--schema",
               ROOT / "rules/sagittal_expert.yaml")
    assert nfrb.exit_code == 0, nfrb.stderr
    report = tmp_path / "r.json"
    ufrb = run("fuse", ROOT / "rules/sagittal_expert.yaml", "-", "--op", "wavg", "--alpha", "0.5",
               "--report", report, input=nfrb.stdout)
    assert ufrb.exit_code == 0, ufrb.stderr
    checked = run("check", "-", "--json", input=ufrb.stdout)
    assert checked.exit_code == 0 and json.loads(checked.stdout)["rules"] == 25
    decisions = json.loads(report.read_text())
    assert decisions["op"] == "wavg" and len(decisions["rules"]) == 25
    assert decisions["sources"][1]["label"] == "stdin"
    again = run("check", "-", input=load_rule_base(ufrb.stdout).to_yaml())
    assert load_rule_base(ufrb.stdout).to_yaml() == ufrb.stdout and again.exit_code == 0


def test_cli_errors_for_fuse_and_extract(run):
    result = run("fuse", ROOT / "rules/sagittal_expert.yaml", ROOT / "rules/frontal_expert.yaml")
    assert result.exit_code == 2
    assert result.stderr == ("error: inputs differ: sagittal_expert has X, DX; "
                             "frontal_expert has Y, DY\n")
    result = run("fuse", ROOT / "rules/sagittal_expert.yaml", ROOT / "rules/sagittal_expert.yaml",
                 "--op", "wavg", "--alpha", "2")
    assert result.exit_code == 2 and result.stderr == "error: --alpha 2: must be in [0, 1]\n"
    result = run("extract", ROOT / "data/sagittal_id.csv", "--schema", ROOT / "rules/sagittal_expert.yaml")
    assert result.exit_code == 2
    assert result.stderr == (f"error: {ROOT / 'data/sagittal_id.csv'} has kind ID, but "
                             f"{ROOT / 'rules/sagittal_expert.yaml'} is a DR rule base: DD logs go "
                             "with DR rules (an ID log reads as DD against an inverted rule base "
                             "with --kind DD)\n")
    result = run("invert", ROOT / "rules/sagittal_model_ir.yaml", "--for", "swing", "-o", "-")
    assert result.exit_code == 0 and "warning: 6 (state, target) cells no control reaches" in result.stderr



def test_invert_at_one_target_gives_a_controller_of_the_state_alone(run, tmp_path):
    """--at ZE: the rules that aim every state at a zero next error, the target input
    dropped, so that the biped walks the inverted model; only that target's unreachable
    cells are warned about; a term the output lacks is exit 2 naming --at."""
    from lnhd_cli.fuzzy.rulebase import load_rule_base

    model = ROOT / "rules/sagittal_model_ir.yaml"
    result = run("invert", model, "--for", "swing", "--at", "ZE", "-o", tmp_path / "dr.yaml")
    assert (result.exit_code, result.stderr) == (0, "sagittal-model-inverted-at-ZE: 5 rules\n")
    dr = load_rule_base((tmp_path / "dr.yaml").read_text())
    assert dr.input_names == ["X"] and dr.output.name == "swing"
    assert [(r.antecedent, r.consequent) for r in dr.rules] == [
        ({"X": t}, t) for t in ("NM", "NS", "ZE", "PS", "PM")]
    result = run("invert", model, "--for", "swing", "--at", "PM", "-o", tmp_path / "pm.yaml")
    assert result.stderr.splitlines()[0] == (
        "warning: 2 (state, target) cells no control reaches: X is NM AND X_next is PM; "
        "X is NS AND X_next is PM")
    result = run("invert", model, "--for", "swing", "--at", "BIG", "-o", tmp_path / "no.yaml")
    assert (result.exit_code, result.stderr) == (
        2, "error: --at BIG: not a term of X_next (terms are NM, NS, ZE, PS, PM)\n")
    assert not (tmp_path / "no.yaml").exists()


def test_fuse_messages_are_sentences():
    from lnhd_cli.cli import _fusion_messages as report_lines
    from lnhd_cli.knowledge.fuse import source_labels

    _, report = fuse([EXPERT, DATA], ["expert", "data"], op="max", normalize=False)
    assert report_lines(report) == [
        "conflict where X is L AND Y is H: L (0.9), H (0.5); kept L",
        "1 uncovered cells left open (--fill nearest fills them)"]
    _, report = fuse([EXPERT, DATA], ["expert", "data"], op="max", fill="nearest")
    assert report_lines(report)[-1] == "1 uncovered cells filled"
    assert source_labels(["a/x.yaml", "-", "b/y.yaml"]) == ["x", "stdin", "y"]
    assert source_labels(["a/x.yaml", "b/x.yaml"]) == ["1:x", "2:x"]


def test_the_report_lists_the_parameters_in_effect_under_their_names():
    assert fuse([EXPERT, DATA], ["e", "d"], op="median")[1]["params"] == {"median_a": 0.5}
    assert fuse([EXPERT, DATA], ["e", "d"], op="wavg")[1]["params"] == {"alpha": 0.5}
    assert fuse([EXPERT, DATA], ["e", "d"], op="wavg", weights=[1, 3])[1]["params"] == {
        "weights": [1.0, 3.0]}
    assert fuse([EXPERT, DATA], ["e", "d"], op="max")[1]["params"] == {}


@pytest.mark.parametrize("kwargs, message", [
    ({"op": "max", "alpha": 0.3}, "alpha is used only by op wavg, not max"),
    ({"op": "mean", "weights": [1, 1]}, "weights is used only by op wavg or owa, not mean"),
    ({"op": "wavg", "alpha": 0.3, "weights": [1, 1]},
     "alpha and weights both set wavg's weights: give one of them"),
    ({"op": "wavg", "weights": [1]}, "weights 1: needs 2 numbers (one per rule base), got 1"),
    ({"op": "owa", "weights": [0, 0]}, "weights 0,0: the weights need a positive sum"),
    ({"op": "owa"}, "op owa needs weights (one per rule base, the largest DOB's first)"),
    ({"op": "median", "median_a": 1.5}, "median_a 1.5: must be in [0, 1]"),
    ({"op": "avg"}, "op avg: unknown fusion operator; use one of min, prod, lukasiewicz, max, "
                    "probsum, boundedsum, mean, geometric, harmonic, quadratic, median, wavg, owa"),
    ({"op": "max", "reliability": [1.0]},
     "reliability was given 1 times for 2 rule bases: give one per rule base, in order"),
    ({"op": "max", "fill": "zero"}, "fill zero: use nearest"),
])
def test_fusion_parameters_are_checked_in_one_place_naming_the_parameter(kwargs, message):
    """What lnhd fuse says with the options' names (tests/test_bad_inputs.py), Python says with
    the parameters' names."""
    with pytest.raises(InputError) as info:
        fuse([EXPERT, DATA], ["expert", "data"], **kwargs)
    assert str(info.value) == message


def test_fuse_report_says_per_rule_what_each_source_said_before_and_after(run, tmp_path):
    (tmp_path / "expert.yaml").write_text(EXPERT.to_yaml())
    (tmp_path / "data.yaml").write_text(DATA.to_yaml())
    files = [tmp_path / "expert.yaml", tmp_path / "data.yaml"]
    result = run("fuse", *files, "--op", "min", "--report", tmp_path / "r.json")
    assert result.exit_code == 0, result.stderr
    report = json.loads((tmp_path / "r.json").read_text())
    assert all(set(d["before"]) == {"expert", "data"} for d in report["rules"])
    assert report["rules"][1]["then"] == "H" and report["rules"][1]["op"] == "min"
    plain = run("fuse", *files, "--op", "min", "--no-normalize", "--report", tmp_path / "p.json")
    assert plain.exit_code == 0, plain.stderr
    report = json.loads((tmp_path / "p.json").read_text())
    assert report["normalized"] is False and "before" not in report["rules"][0]
    assert [d["op"] for d in report["rules"]] == ["min", "min", "kept"]  # L: the expert only
    assert load_rule_base(plain.stdout).rules[2].consequent == "L"


# ----------------------------------------------------------------------------- docs/extending.md
# A process whose lnhd has the operator of docs/extending.md ("A new fusion operator") added as
# the docs say, before the command line (whose options come from the declarations) is built.
WITH_DOCUMENTED_OPERATOR = """\
import sys
from pathlib import Path
from lnhd_cli.knowledge import fusion_operators as fusion
function, entry = Path(sys.argv.pop(1)).read_text().split("\\n# entry\\n")
namespace = vars(fusion)
exec(function, namespace)
operator = eval(entry.strip().rstrip(","), namespace)
fusion.OPERATORS[operator.name] = operator
from lnhd_cli.cli import main
sys.argv[0] = "lnhd"
main()
"""


def _documented_operator_blocks() -> list[str]:
    section = (ROOT / "docs/extending.md").read_text().split("## A new fusion operator", 1)[1]
    section = section.split("\n## ", 1)[0]
    return [b.split("```", 1)[0] for b in section.split("```python\n")[1:]]


def test_the_documented_operator_works_as_docs_extending_says(tmp_path, monkeypatch):
    """The worked example's code, added as written, passes the worked example's own test, and
    `lnhd fuse --op hamacher --hamacher-gamma 2` fuses with it."""
    import subprocess
    import sys
    from types import SimpleNamespace

    from lnhd_cli.knowledge import fusion_operators as fusion

    function, entry, test = _documented_operator_blocks()
    assert "hamacher" not in OPERATORS  # the example is not shipped: the docs add it
    blocks = tmp_path / "operator.py"
    blocks.write_text(function + "\n# entry\n" + entry)
    script = tmp_path / "lnhd_with_operator.py"
    script.write_text(WITH_DOCUMENTED_OPERATOR)

    def run(*args):
        done = subprocess.run([sys.executable, str(script), str(blocks), *map(str, args)],
                              capture_output=True, text=True)
        return SimpleNamespace(exit_code=done.returncode, stdout=done.stdout, stderr=done.stderr)

    namespace = dict(vars(fusion))
    exec(function, namespace)
    monkeypatch.setitem(OPERATORS, "hamacher", eval(entry.strip().rstrip(","), namespace))
    exec(test, globals_ := {"get_operator": get_operator, "pytest": pytest, "ROOT": ROOT})
    globals_["test_hamacher_by_hand"](run)

    # two sources that believe their rules 0.6 and 0.9: the command line fuses as fuse() does
    expert = load_rule_base((ROOT / "rules/sagittal_expert.yaml").read_text())
    sources = []
    for k, belief in enumerate((0.6, 0.9)):
        base = expert.replace(rules=[r.model_copy(update={"dob": belief}) for r in expert.rules])
        sources.append(base)
        (tmp_path / f"source{k}.yaml").write_text(base.to_yaml())
    fused = run("fuse", tmp_path / "source0.yaml", tmp_path / "source1.yaml", "--op", "hamacher",
                "--hamacher-gamma", "2", "--no-normalize")
    assert fused.exit_code == 0, fused.stderr
    expected, _ = fuse(sources, ["source0", "source1"], op="hamacher", hamacher_gamma=2.0,
                       normalize=False)
    assert [r.dob for r in load_rule_base(fused.stdout).rules] == \
        pytest.approx([r.dob for r in expected.rules])
    assert expected.rules[0].dob == pytest.approx(0.54 / (2.0 - (1.5 - 0.54)))  # 0.6 and 0.9, g = 2
