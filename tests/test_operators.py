"""The inference operators' registries (lnhd_cli/fuzzy/operators.py): what every entry must be,
what reads them, and the worked example of docs/extending.md ("A new inference operator")."""

import itertools
import json

import numpy as np
import pytest

from lnhd_cli.fuzzy import operators
from lnhd_cli.fuzzy.engine import Engine
from lnhd_cli.fuzzy.operators import (AGGREGATIONS, AND_NORMS, DEFUZZIFIERS, IMPLICATIONS,
                                      INFERENCE_OPERATORS, AndNorm)
from lnhd_cli.fuzzy.rulebase import Inference, RuleBaseError, load_rule_base, rule_base_json_schema

from conftest import ROOT, rule_base_text

RNG = np.random.default_rng(3)
# memberships with exact 0s and 1s among them, (N, R, n_inputs)
MEMBERSHIPS = np.where(RNG.random((60, 4, 3)) < 0.15, RNG.integers(0, 2, (60, 4, 3)),
                       RNG.random((60, 4, 3)))
TINY = 1e-12


def check_and_norm(norm):
    """A t-norm on the engine's (N, R, n_inputs) memberships: in [0, the smallest], and an
    input at 1 (one a rule leaves out) changes nothing."""
    strengths = norm.combine(MEMBERSHIPS)
    assert strengths.shape == MEMBERSHIPS.shape[:2]
    assert np.all(strengths >= -TINY) and np.all(strengths <= MEMBERSHIPS.min(axis=2) + TINY)
    ones = np.ones_like(MEMBERSHIPS)
    ones[:, :, 1] = MEMBERSHIPS[:, :, 1]
    assert np.allclose(norm.combine(ones), MEMBERSHIPS[:, :, 1], atol=TINY)
    assert np.allclose(norm.combine(MEMBERSHIPS[:, :, :1]), MEMBERSHIPS[:, :, 0], atol=TINY)


@pytest.mark.parametrize("name", AND_NORMS)
def test_every_and_norm_is_a_t_norm(name):
    check_and_norm(AND_NORMS[name])
    assert AND_NORMS[name].minimum == np.array_equal(AND_NORMS[name].combine(MEMBERSHIPS),
                                                     MEMBERSHIPS.min(axis=2))


@pytest.mark.parametrize("name", IMPLICATIONS)
def test_every_implication_shapes_the_term_below_strength_and_term(name):
    implication = IMPLICATIONS[name]
    h, m = RNG.random((50, 1)), RNG.random((1, 30))
    shaped = implication.apply(h, m)
    assert np.all(shaped <= np.minimum(h, m) + TINY) and np.all(shaped >= 0)
    assert np.allclose(implication.apply(np.ones((1, 1)), m), m)
    assert np.array_equal(implication.apply(np.zeros((1, 1)), m), np.zeros_like(m))
    if implication.clips:
        assert np.array_equal(shaped, np.minimum(h, m))
    if implication.scales:
        assert np.allclose(implication.apply(2 * h, m), 2 * shaped)


@pytest.mark.parametrize("name", AGGREGATIONS)
def test_every_aggregation_is_at_least_the_maximum_and_what_its_properties_say(name):
    aggregation = AGGREGATIONS[name]
    sets = RNG.random((20, 4, 30))
    combined = aggregation.combine(sets)
    assert combined.shape == (20, 30)
    assert np.all(combined >= sets.max(axis=1) - TINY)
    assert np.allclose(aggregation.combine(sets[:, :1]), sets[:, 0])
    if aggregation.ufunc is not None:
        assert np.allclose(aggregation.ufunc.reduce(sets, axis=1), combined)
    if aggregation.union:
        assert np.array_equal(combined, sets.max(axis=1))
    if aggregation.additive:
        assert np.allclose(combined, sets.sum(axis=1))
    assert not (aggregation.union and aggregation.additive)
    assert aggregation.ufunc is not None or not (aggregation.union or aggregation.additive)


@pytest.mark.parametrize("name", DEFUZZIFIERS)
def test_every_defuzzifier_gives_a_point_of_the_range_and_a_single_points_place(name):
    defuzzifier = DEFUZZIFIERS[name]
    grid = np.linspace(-1.0, 3.0, 41)
    if defuzzifier.reads_centres:
        centres = np.array([-1.0, 0.5, 2.0])
        assert np.allclose(defuzzifier.of_centres(np.eye(3) * 0.4, centres, None), centres)
        values = RNG.uniform(-1, 3, (5, 3))
        assert np.allclose(defuzzifier.of_centres(np.eye(3)[[0, 1, 2, 0, 1]], centres, values),
                           values[np.arange(5), [0, 1, 2, 0, 1]])
        assert np.isnan(defuzzifier.of_centres(np.zeros((1, 3)), centres, None)).all()
        if defuzzifier.weighted_mean:
            s = RNG.random((5, 3))
            assert np.allclose(defuzzifier.of_centres(s, centres, None), s @ centres / s.sum(axis=1))
        return
    sets = RNG.random((30, len(grid)))
    result = defuzzifier.on_grid(sets, grid, sets.sum(axis=1))
    assert np.all((result >= grid[0]) & (result <= grid[-1]))
    spikes = np.eye(len(grid))[[0, 7, 40]] * 0.6
    assert np.allclose(defuzzifier.on_grid(spikes, grid, spikes.sum(axis=1)), grid[[0, 7, 40]])
    if defuzzifier.fast_centroid:
        assert np.allclose(result, sets @ grid / sets.sum(axis=1))


@pytest.mark.parametrize("key", INFERENCE_OPERATORS)
def test_the_model_and_the_schema_take_exactly_the_registered_names(key):
    registry = INFERENCE_OPERATORS[key]
    field = "and_" if key == "and" else key
    for name in registry:
        assert getattr(Inference(**{key: name}), field) == name
        assert registry[name].name == name
    quoted = [repr(n) for n in registry]
    text = rule_base_text({"X": (0, 1, ["L", "H"])}, ("u", (0, 1, ["L", "H"])),
                          ["IF X is L THEN u is L"], {key: "nothing"})
    with pytest.raises(RuleBaseError) as caught:
        load_rule_base(text)
    assert caught.value.message.endswith(
        f"Input should be {', '.join(quoted[:-1])} or {quoted[-1]}")
    properties = rule_base_json_schema()["$defs"]["Inference"]["properties"]
    assert properties[key]["enum"] == list(registry)


@pytest.mark.parametrize("key", INFERENCE_OPERATORS)
def test_each_tools_names_are_unique_and_map_back(key):
    registry = INFERENCE_OPERATORS[key]
    for fmt in operators.FORMATS:
        named = [op.name_in(fmt) for op in registry.values() if op.name_in(fmt) is not None]
        assert len(named) == len(set(named)), (key, fmt)
        assert {registry[name].name_in(fmt): name for name in registry.named_in(fmt).values()} \
            == dict(registry.named_in(fmt))


TWO_INPUTS = rule_base_text({"X": (-1, 1, ["N", "Z", "P"]), "Y": (0, 2, ["L", "H"])},
                            ("u", (-1, 1, ["N", "Z", "P"])),
                            ["IF X is N AND Y is L THEN u is P", "IF X is Z THEN u is Z",
                             "IF X is P AND Y is H THEN u is N WITH 0.7",
                             "IF X is N AND Y is H THEN u is Z", "IF Y is H THEN u is P WITH 0.4"])


def test_every_combination_of_operators_infers_a_batch_as_its_rows():
    """The engine's paths (fast centroid, the grid by term or by rule, the one-sample path)
    agree for every combination of the registered operators."""
    x = np.column_stack([RNG.uniform(-1.2, 1.2, 25), RNG.uniform(-0.2, 2.2, 25)])
    for names in itertools.product(*(list(r) for r in INFERENCE_OPERATORS.values())):
        inference = dict(zip(INFERENCE_OPERATORS, names), resolution=51)
        engine = Engine(load_rule_base(TWO_INPUTS.replace("rules:", "inference: "
                                                          + json.dumps(inference) + "\nrules:")))
        batch = engine(x)
        assert np.allclose(batch, [engine(row[None, :])[0] for row in x], equal_nan=True,
                           atol=1e-12), names
        assert np.allclose(batch, [engine.evaluate_one(*row) for row in x], equal_nan=True,
                           atol=1e-9), names
        assert np.all(np.isnan(batch) | ((batch >= -1 - 1e-9) & (batch <= 1 + 1e-9))), names


# ----------------------------------------------------------------------------- docs/extending.md
def _documented_blocks() -> list[str]:
    section = (ROOT / "docs/extending.md").read_text().split("## A new inference operator", 1)[1]
    section = section.split("\n## ", 1)[0]
    return [b.split("```", 1)[0] for b in section.split("```python\n")[1:]]


def documented_operator() -> AndNorm:
    """The worked example's function and entry, as written there."""
    function, entry, _ = _documented_blocks()
    namespace = dict(vars(operators))
    exec(function, namespace)
    return eval(entry.strip().rstrip(","), namespace)


def test_the_documented_operator_works_as_docs_extending_says(run, tmp_path):
    einstein = documented_operator()
    assert "einstein" not in AND_NORMS  # the example is not shipped: the docs add it
    *_, test = _documented_blocks()
    with AND_NORMS.extended(einstein):
        check_and_norm(einstein)
        exec(test, names := {"rule_base_text": rule_base_text, "Engine": Engine,
                             "load_rule_base": load_rule_base, "pytest": pytest})
        names["test_einstein_by_hand"]()
        path = tmp_path / "r.yaml"
        path.write_text(rule_base_text({"X": (-1, 1, ["N", "P"]), "Y": (-1, 1, ["N", "P"])},
                                       ("u", (0, 1, ["lo", "hi"])),
                                       ["IF X is N AND Y is N THEN u is lo",
                                        "IF X is P AND Y is P THEN u is hi"], {"and": "einstein"}))
        assert run("check", path).exit_code == 0
        assert '"einstein"' in run("schema").stdout
        fll = run("convert", path, "-o", tmp_path / "r.fll")
        assert fll.exit_code == 0, fll.stderr
        assert "  conjunction: EinsteinProduct\n" in (tmp_path / "r.fll").read_text()
        back = run("convert", tmp_path / "r.fll")
        assert back.exit_code == 0 and load_rule_base(back.stdout).inference.and_ == "einstein"
        fis = run("convert", path, "-o", tmp_path / "r.fis")
        assert fis.exit_code == 2
        assert fis.stderr == (f"error: {path}:16:3: and: einstein has no MATLAB AndMethod: use "
                              "min or prod\n")
        _pyfuzzylite_agrees(einstein)
    assert "einstein" not in AND_NORMS
    assert run("check", path).exit_code == 2


def _pyfuzzylite_agrees(norm):
    """pyfuzzylite infers what lnhd infers with the AND ``norm`` on random rule bases."""
    try:
        from lnhd_cli.fuzzy.interchange.crosscheck import fuzzylite_outputs
        import fuzzylite  # noqa: F401
    except ImportError:
        return
    from lnhd_cli.fuzzy.interchange import Source, write_rule_base
    from lnhd_cli.fuzzy.interchange.crosscheck import (disagreement, random_rule_base,
                                                       sample_inputs)

    rng = np.random.default_rng(7)
    for defuzzifier in ("centroid", "wavg", "centroid"):
        rule_base = random_rule_base(rng, defuzzifier)
        settings = rule_base.inference.model_dump(by_alias=True)
        rule_base = rule_base.replace(inference=Inference(**{**settings, "and": norm.name}))
        x = sample_inputs(rule_base, rng, 60)
        text, _ = write_rule_base(Source(rule_base, "<random>", "yaml"), "fll")
        error, _, only_ours = disagreement(rule_base, Engine(rule_base)(x), fuzzylite_outputs(text, x))
        assert error <= 0.01 and only_ours == 0, rule_base.to_yaml()
