"""lnhd export: freestanding C that computes what lnhd computes.

Every export is compiled with ``cc -std=c99 -Wall -Wextra -Werror -pedantic`` (skipped
where no C compiler is found) and run in one process per rule base on rows of random
inputs inside, at and beyond the ranges, at the terms' breakpoints, infinite and NaN:
its outputs are the engine's (what ``lnhd infer`` writes) within 1e-9 of the output's
range in double and 1e-4 with ``--float``, NaN exactly where lnhd has no value. 100,000
rows for every shipped and learned rule base; the rule bases of every shape and
operator, 2,000 rows each (100,000 with LNHD_SLOW=1). The exported controller replays a
recorded walk of the shipped biped and of a test robot: its commands and hip shifts
are the Python controller's and the walker's tick by tick, within 1e-9 m.
"""

import itertools
import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from lnhd_cli.export import export_controller, export_rules, harness
from lnhd_cli.export.rules import symbols
from lnhd_cli.fuzzy.engine import Engine
from lnhd_cli.fuzzy.numbers import SHAPES, FuzzyNumber, term_kinds
from lnhd_cli.fuzzy.rulebase import Inference, Rule, RuleBase, Variable, load_rule_base

from conftest import ROOT

pytestmark = pytest.mark.skipif(harness.compiler() is None, reason="no C compiler (cc, gcc, "
                                "clang or $CC): the C lnhd export writes is not compiled here")

ROWS = 100_000
SLOW = bool(os.environ.get("LNHD_SLOW"))
OPERATOR_ROWS = ROWS if SLOW else 2_000
OTHER_ROWS = ROWS if SLOW else 10_000  # the shipped rule bases beyond the default start
FLAGS = ("-O1",)  # the shipped rule bases: half -O2's compile time for a few million evaluations
FEW = ("-O0",)  # the operators and the controllers: their few thousand evaluations
TOLERANCE = {"double": 1e-9, "float": 1e-4}  # of the output's range
SHIPPED = sorted(p.relative_to(ROOT).as_posix() for p in (ROOT / "rules").rglob("*.yaml"))
STARTS = ("sagittal", "frontal", "sagittal_phase", "frontal_phase", "sagittal_integral",
          "frontal_integral")


def inputs(engine: Engine, rows: int, seed: int) -> np.ndarray:
    """Random rows: inside the ranges, at their ends, at the terms' breakpoints, beyond them
    (up to a range-width away, and 1e300 and infinity), a few NaN."""
    rng = np.random.default_rng(seed)
    lo, hi = engine.lows, engine.highs
    width = hi - lo
    x = rng.uniform(lo, hi, size=(rows, engine.n_inputs))
    kind = rng.random(x.shape)
    beyond = rng.uniform(0, width, size=x.shape)
    x = np.where(kind < 0.05, lo, np.where(kind < 0.1, hi, x))
    x = np.where((kind >= 0.1) & (kind < 0.15), lo - beyond, np.where((kind >= 0.15) & (kind < 0.2),
                                                                       hi + beyond, x))
    for i, var in enumerate(engine.rule_base.inputs.values()):
        points = [p for term in var.terms.values() for p in term.breakpoints()
                  if np.isfinite(p)]
        at = (kind[:, i] >= 0.2) & (kind[:, i] < 0.25)
        x[at, i] = rng.choice(points, size=int(at.sum()))
    far = rng.choice([-np.inf, -1e300, 1e300, np.inf], size=x.shape)
    x = np.where((kind >= 0.25) & (kind < 0.26), far, x)
    x[rng.random(x.shape) < 0.004] = np.nan
    return x


class Build:
    """Rule bases exported into one file in one precision, compiled once, each function run
    on its rows once."""

    def __init__(self, bases: list[RuleBase], sources: list[str], precision: str, folder: Path,
                 flags=FLAGS):
        self.bases, self.precision = bases, precision
        self.export = export_rules(bases, sources, precision=precision)
        _, self.symbols = symbols(sources, None, always_prefixed=False)
        functions = [(s, len(b.inputs)) for s, b in zip(self.symbols, bases)]
        self.width = max(n for _, n in functions)
        self.program = harness.build(self.export, harness.rules_main(self.export, functions, precision),
                                     folder, flags=flags)

    def outputs(self, k: int, x: np.ndarray) -> np.ndarray:
        return harness.run(self.program, k, x, self.width)


def agreement(base: RuleBase, x: np.ndarray, expected: np.ndarray, got: np.ndarray) -> float:
    """The largest difference where both have a value, over the output's range; asserts that
    NaN stands where lnhd has none, and only there."""
    lo, hi = base.output.range
    missing = np.isnan(expected)
    assert np.array_equal(missing, np.isnan(got)), (
        f"NaN differs at {x[missing != np.isnan(got)][:3]}: lnhd {expected[missing != np.isnan(got)][:3]}, "
        f"C {got[missing != np.isnan(got)][:3]}")
    both = ~missing
    return float(np.max(np.abs(expected[both] - got[both])) / (hi - lo)) if both.any() else 0.0


# ----------------------------------------------------------------------------- shipped and learned
def learned_bases() -> list[RuleBase]:
    """What lnhd train writes: the start's rule bases as the learner walks them (weighted
    averages), their consequents moved, named by place, ``source: learned``."""
    from lnhd_cli.learning.actor import RuleBaseActor

    rng = np.random.default_rng(7)
    bases = []
    for name in STARTS:
        actor = RuleBaseActor(load_rule_base((ROOT / f"rules/start/{name}.yaml").read_text()))
        lo, hi = actor.template.output.range
        moved = actor.centres_ + rng.normal(0, 0.1 * (hi - lo), actor.n_rules)
        bases.append(actor.rule_base(actor.quantize(moved), source="learned"))
    return bases


LEARNED = [f"learned/{name}.yaml" for name in STARTS]


def test_learned_rule_bases_are_learned_and_moved():
    for base, name in zip(learned_bases(), STARTS):
        start = load_rule_base((ROOT / f"rules/start/{name}.yaml").read_text())
        assert base.source == "learned" and base.inference.defuzzifier == "wavg"
        assert base.output.terms != start.output.terms


def test_every_shipped_and_learned_rule_base_agrees_with_lnhd(tmp_path):
    """One test for both precisions: one worker builds both and draws the engine's outputs
    once (parametrized, the suite's workers would each do both)."""
    names = [*SHIPPED, *LEARNED]
    bases = [load_rule_base((ROOT / p).read_text(), p) for p in SHIPPED] + learned_bases()
    builds = {precision: Build(bases, names, precision, tmp_path / precision)
              for precision in ("double", "float")}
    found, wrong = {}, []
    for k, (name, base) in enumerate(zip(names, bases)):
        rows = ROWS if name.startswith(("rules/start/", "learned/")) else OTHER_ROWS
        engine = Engine(base)
        x = inputs(engine, rows, seed=k)
        expected = engine(x)
        for precision, build in builds.items():
            got = build.outputs(k, x)
            assert len(got) == rows, name
            found[name, precision] = agreement(base, x, expected, got)
            if found[name, precision] > TOLERANCE[precision]:
                wrong.append(f"{name} ({precision}): {found[name, precision]:.2g}")
    assert not wrong, wrong
    assert len(found) == 2 * len(names) == 2 * 28


# ----------------------------------------------------------------------------- every shape and operator
SAMPLED = ("centroid", "bisector", "mom", "som", "lom")
ANDS = ("min", "prod", "lukasiewicz")
KINDS = [k for k in term_kinds() if SHAPES[k].example(np.random.default_rng(0), 0.0, 1.0) is not None]


def _terms(rng, kinds: list[str], lo: float, hi: float) -> dict:
    terms = {}
    for k, kind in enumerate(kinds):
        centre = lo + (hi - lo) * (k + 0.5) / len(kinds)
        terms[f"T{k}_{kind}"] = SHAPES[kind].example(rng, centre, (hi - lo) / 3)
    return terms


def _operator_base(rng, k: int, inference: dict, linear: bool = False, inputs_: int = 2) -> RuleBase:
    kinds = itertools.cycle(np.roll(KINDS, 3 * k))
    variables = {}
    for i in range(inputs_):
        lo = float(i) - 1.0
        terms = _terms(rng, [next(kinds) for _ in range(5)], lo, lo + 2.0)
        if i == 0:  # the points: a singleton and a triangle of one point
            terms.update(P=FuzzyNumber("singleton", (lo + 0.5,)), Q=FuzzyNumber("tri", (lo, lo, lo)))
        variables[f"in{i}"] = Variable(name=f"in{i}", range=(lo, lo + 2.0), unit="m", terms=terms)
    if inference.get("defuzzifier") == "wavg":
        out = _terms(rng, ["tri", "trap", "gauss"], -1.0, 1.0)
        out["S"] = FuzzyNumber("singleton", (0.25,))
        if linear:
            out["L"] = FuzzyNumber("linear", tuple(rng.uniform(-0.3, 0.3, inputs_ + 1)))
    else:
        out = _terms(rng, [next(kinds) for _ in range(5)], -1.0, 1.0)
    rules = []
    for _ in range(12):
        antecedent = {name: str(rng.choice(list(var.terms))) for name, var in variables.items()
                      if rng.random() < 0.85}  # some rules leave inputs out
        rules.append(Rule(antecedent=antecedent, consequent=str(rng.choice(list(out))),
                          dob=float(rng.choice([1.0, rng.uniform(0.05, 1.0)]))))
    return RuleBase(name=f"operators-{k}", kind="DR", inputs=variables,
                    output=Variable(name="u", range=(-1.0, 1.0), terms=out),
                    inference=Inference(**inference), rules=rules)


# each sampled defuzzifier with every aggregation and every implication; centroid with every
# pair (the engine's fast paths and its grid)
COMBINATIONS = {"centroid": list(itertools.product(("min", "prod"), ("max", "sum", "probsum"))),
                "bisector": [("min", "max"), ("prod", "sum"), ("min", "probsum")],
                "mom": [("prod", "max"), ("min", "sum"), ("prod", "probsum")],
                "som": [("min", "max"), ("prod", "probsum"), ("min", "sum")],
                "lom": [("prod", "max"), ("min", "sum"), ("prod", "probsum")]}


def operator_bases() -> list[RuleBase]:
    """Every AND, implication, aggregation and defuzzifier, every shape as an input term and
    as an output term, Takagi-Sugeno terms, rules that leave inputs out, a rule base of nine
    inputs and one of no rules."""
    rng = np.random.default_rng(3)
    bases, k = [], 0
    for d, pairs in COMBINATIONS.items():
        for imp, agg in pairs:
            bases.append(_operator_base(rng, k, {"and": ANDS[k % 3], "implication": imp,
                                                 "aggregation": agg, "defuzzifier": d,
                                                 "resolution": int(rng.choice([3, 51, 104, 201])),
                                                 "weights": ("multiply", "ignore")[k % 2]}))
            k += 1
    for and_ in ANDS:
        bases.append(_operator_base(rng, k, {"and": and_, "defuzzifier": "wavg"}, linear=k % 2 == 0))
        k += 1
    bases.append(_operator_base(rng, k, {"and": "prod", "defuzzifier": "wavg"}, linear=True))
    bases.append(_operator_base(rng, k + 1, {"and": "lukasiewicz"}, inputs_=9))  # numpy's 8-way sums
    bases.append(_operator_base(rng, k + 2, {"defuzzifier": "wavg"}, inputs_=3).replace(rules=[]))
    return bases


@pytest.fixture(scope="module", params=["double", "float"])
def operator_build(request, tmp_path_factory):
    """The operators' rule bases in one precision (float: those it takes), built where a test
    of that precision runs."""
    bases = operator_bases()
    if request.param == "float":
        bases = [b for b in bases if b.inference.defuzzifier not in SAMPLED[1:]]
    folder = tmp_path_factory.mktemp(f"operators_{request.param}")
    return Build(bases, [f"operators_{k}.yaml" for k in range(len(bases))], request.param,
                 folder, FEW)


def test_the_operator_rule_bases_cover_every_shape_and_operator():
    bases = operator_bases()
    inference = {(b.inference.and_, b.inference.implication, b.inference.aggregation,
                  b.inference.defuzzifier) for b in bases}
    assert {i[0] for i in inference if i[3] in SAMPLED} == set(ANDS)
    assert {(i[1], i[2]) for i in inference if i[3] == "centroid"} == set(COMBINATIONS["centroid"])
    for d in SAMPLED:
        assert {i[1] for i in inference if i[3] == d} == {"min", "prod"}
        assert {i[2] for i in inference if i[3] == d} == {"max", "sum", "probsum"}
    assert {i[0] for i in inference if i[3] == "wavg"} == set(ANDS)
    used = {t.kind for b in bases for v in b.inputs.values() for t in v.terms.values()}
    sampled = {t.kind for b in bases if b.inference.defuzzifier != "wavg"
               for t in b.output.terms.values()}
    assert used >= set(KINDS) | {"singleton"} and sampled >= set(KINDS)
    assert sum(t.kind == "linear" for b in bases for t in b.output.terms.values()) >= 2
    assert any(len(r.antecedent) < len(b.inputs) for b in bases for r in b.rules)


def test_every_shape_and_operator_agrees_with_lnhd(operator_build):
    build, precision = operator_build, operator_build.precision
    worst, grid = {}, 0
    for k, base in enumerate(build.bases):
        engine = Engine(base)
        x = inputs(engine, OPERATOR_ROWS, seed=100 + k)
        with np.errstate(invalid="ignore"):  # the engine's mom divides by 0 on a NaN row
            expected = engine(x)
        got = build.outputs(k, x)
        worst[base.name] = agreement(base, x, expected, got)
        if precision == "double" and engine._fast is None and base.inference.defuzzifier != "wavg":
            grid += 1  # where the engine sums its grid, the C's sums are its sums, to the bit
            assert np.array_equal(expected, got, equal_nan=True), base.name
    assert max(worst.values()) <= TOLERANCE[precision], worst
    assert grid >= (15 if precision == "double" else 0)


# ----------------------------------------------------------------------------- the controller
def _replay(folder: Path, scenario, rule_bases, sources, robot, precisions=("double",)):
    """A walk of the Python controller, then its observations through the exported step:
    (the observations, C's rows of swing, sway, shift_x, shift_y per precision, the
    controller's commands, the walker's shifts)."""
    from lnhd_cli.robot.controllers import FuzzyController
    from lnhd_cli.robot.simulate import walk

    walker, ticks = walk(scenario, FuzzyController(rule_bases))
    rows, before = [], 0.0
    for obs, _ in ticks[:-1]:  # the last observation ends the walk: no command follows it
        rows.append([obs.zmp_error[0], obs.zmp_error_change[0], obs.zmp_error[1],
                     obs.zmp_error_change[1], obs.phase, obs.foot, obs.time - before])
        before = obs.time  # the integrals' dt: obs.time minus the last tick's, as lnhd's
    rows = np.array(rows)
    got = {}
    for precision in precisions:
        export = export_controller(rule_bases, sources, robot, scenario, precision=precision)
        program = harness.build(export, harness.controller_main(export, "lnhd"),
                                folder / precision, flags=FEW)
        got[precision] = harness.run(program, 0, rows, len(harness.OBSERVATION)).reshape(-1, 4)
    commands = np.array([command for _, command in ticks[:-1]])
    shifts = walker.trajectory()[:, 14:16]  # swing_x, swing_y: the shift after each tick
    return rows, got, commands, shifts


@pytest.mark.parametrize("robot_name", ["biped", "kid"])
def test_the_exported_controller_replays_a_walk_tick_by_tick(tmp_path, robot_name):
    from lnhd_cli.knowledge.start import scaled_for_robot, start_paths
    from lnhd_cli.robot.biped import load_robot
    from lnhd_cli.robot.scenario import Scenario, load_scenario
    from lnhd_cli.robot.walker import TRAJECTORY_COLUMNS

    if robot_name == "biped":
        scenario = Scenario(duration=2.0)
    else:
        path = ROOT / "tests/robots/kid_default.yaml"
        scenario = load_scenario(path.read_text(), str(path), path.parent).with_changes(duration=2.0)
    robot = load_robot(scenario.robot)
    paths = start_paths(robot)
    assert ("start_without_experience" in paths[0]) == (robot_name == "kid")
    bases = scaled_for_robot([load_rule_base(Path(p).read_text(), p) for p in paths], robot)
    rows, got, commands, shifts = _replay(tmp_path, scenario, bases, paths, robot,
                                          ("double", "float"))
    assert TRAJECTORY_COLUMNS[14:16] == ["swing_x", "swing_y"]
    assert len(rows) == 120 and set(rows[:, 5]) == {-1, 0, 1}  # both feet, and standing
    assert np.abs(commands).max() > 0.01 * robot.scale[0]
    assert np.abs(got["double"][:, :2] - commands).max() <= 1e-9
    assert np.abs(got["double"][:, 2:] - shifts).max() <= 1e-9
    # single precision: within 1e-4 of the output's range (swing's: 0.02 m, scaled)
    assert np.abs(got["float"][:, :2] - commands).max() <= 1e-4 * 0.02 * min(robot.scale)
    assert np.abs(got["float"][:, 2:] - shifts).max() <= 1e-4 * 0.02 * min(robot.scale)


BANG_BANG = """\
lnhd: 1
name: bang-bang
kind: DR
inputs:
  foot: {range: [-1, 1], terms: {R: 'tri(-1, -1, 1)', L: 'tri(-1, 1, 1)'}}
outputs:
  swing: {range: [-0.05, 0.05], terms: {N: 'singleton(-0.05)', P: 'singleton(0.05)'}}
inference: {defuzzifier: wavg}
rules:
  - IF foot is R THEN swing is N
  - IF foot is L THEN swing is P
"""


def test_the_exported_controller_bounds_and_rate_limits_as_the_walker(tmp_path):
    """A controller that asks for 5 cm forward on a step on the left foot and back on the
    right: the walker bounds it, and where the foot changes the hip shift runs into the rate
    limit; the C does the same."""
    from lnhd_cli.robot.biped import load_robot
    from lnhd_cli.robot.scenario import Scenario
    from lnhd_cli.robot.walker import RATE_LIMIT

    scenario = Scenario(duration=2.0)
    base = load_rule_base(BANG_BANG, "bang_bang.yaml")
    rows, got, commands, shifts = _replay(tmp_path, scenario, [base], ["bang_bang.yaml"],
                                          load_robot(scenario.robot))
    step = np.abs(np.diff(shifts[:, 0]))
    assert np.abs(commands[:, 0]).max() > 0.04 and np.abs(shifts).max() <= 0.02
    assert step.max() == pytest.approx(RATE_LIMIT / 60)  # the rate limit, all four steps of a tick
    assert np.abs(got["double"][:, :2] - commands).max() <= 1e-9
    assert np.abs(got["double"][:, 2:] - shifts).max() <= 1e-9


# ----------------------------------------------------------------------------- the command line
def test_export_writes_the_pair_and_its_header_documents_the_inputs(run, tmp_path):
    result = run("export", ROOT / "rules/start/sagittal.yaml", "-o", tmp_path / "out")
    assert result.exit_code == 0, result.stderr
    assert result.stderr == f"sagittal.c and sagittal.h in {tmp_path / 'out'}: double precision, " \
                            "1 rule base\n"
    header = (tmp_path / "out/sagittal.h").read_text()
    assert "double sagittal_eval(double X, double DX);" in header
    assert " *     X: m, range [-0.025, 0.025]\n *     DX: m, range [-0.01, 0.01]\n" in header
    assert "#define SAGITTAL_X_MIN (-0.025)" in header
    source = (tmp_path / "out/sagittal.c").read_text()
    assert re.findall(r"#include\s*(\S+)", source) == ["<math.h>", '"sagittal.h"']
    for text in (source, header):
        assert not re.search(r"\b(malloc|calloc|realloc|free)\b", text)
        # every file-scope static is a function or a constant: no state between calls
        assert all("(" in line for line in re.findall(r"^static (?!const).*$", text, re.M))
    stdout = run("export", ROOT / "rules/start/sagittal.yaml", "-o", "-")
    assert stdout.exit_code == 0 and '#include "sagittal.h"' not in stdout.stdout
    assert stdout.stdout.startswith("/* sagittal.h: generated by lnhd ")


def test_the_single_file_on_stdout_and_the_header_in_cxx_compile(run, tmp_path):
    result = run("export", "--controller", "--float", "-o", "-")
    assert result.exit_code == 0, result.stderr
    (tmp_path / "one.c").write_text(result.stdout)
    cc = harness.compiler()
    done = subprocess.run([cc, *harness.STRICT, "-c", "one.c"], cwd=tmp_path, capture_output=True,
                          text=True)
    assert done.returncode == 0, done.stderr
    cxx = shutil.which("c++") or shutil.which("g++") or shutil.which("clang++")
    if cxx:  # a ROS 2 plugin includes the header from C++
        run("export", "--controller", "-o", tmp_path)
        (tmp_path / "use.cpp").write_text('#include "lnhd.h"\nint main() { lnhd_state s; '
                                          'lnhd_init(&s); return 0; }\n')
        done = subprocess.run([cxx, "-std=c++11", "-Wall", "-Wextra", "-Werror", "-pedantic",
                               "-fsyntax-only", "use.cpp"], cwd=tmp_path, capture_output=True,
                              text=True)
        assert done.returncode == 0, done.stderr


def test_names_come_from_the_files_or_the_prefix(run, tmp_path):
    files = [ROOT / "rules/start/sagittal.yaml", ROOT / "rules/start_without_experience/sagittal.yaml",
             ROOT / "rules/evaluation.yaml"]
    assert run("export", *files, "-o", tmp_path).exit_code == 0
    header = (tmp_path / "lnhd.h").read_text()
    assert re.findall(r"^double (\w+)\(", header, re.M) == [
        "lnhd_sagittal_eval", "lnhd_sagittal_2_eval", "lnhd_evaluation_eval"]
    assert run("export", files[2], "--prefix", "reward", "-o", tmp_path).exit_code == 0
    assert "double reward_eval(double E);" in (tmp_path / "reward.h").read_text()
    controller = run("export", "--controller", "--prefix", "biped", "-o", tmp_path)
    assert controller.exit_code == 0, controller.stderr
    header = (tmp_path / "biped.h").read_text()
    assert "void biped_step(biped_state *state, const biped_observation *observation, " \
           "biped_command *command);" in header
    assert "#define BIPED_RATE_HZ 60" in header and "double biped_frontal_phase_eval(double phase);" in header


BAD_MOM = """\
lnhd: 1
name: m
kind: DR
inputs:
  X: {range: [-1, 1], terms: [N, Z, P]}
outputs:
  u: {range: [-1, 1], terms: [N, Z, P]}
inference:
  defuzzifier: mom
rules:
  - IF X is N THEN u is P
"""


@pytest.mark.parametrize("args, message", [
    ([], "give the rule bases to export (RULES...), or --controller"),
    (["--rules", "rules/start/sagittal.yaml"], "--rules is used only by --controller"),
    (["rules/start/sagittal.yaml", "--robot", "robots/urdf/biped.urdf"],
     "--robot is used only by --controller"),
    (["--controller", "--robot", "robots/urdf/biped.urdf", "--scenario", "robots/scenarios/push.yaml"],
     "--robot and --scenario both give the robot: the scenario names one"),
    (["rules/start/sagittal.yaml", "--prefix", "9lives"],
     "--prefix '9lives' is not a C identifier (a letter, then letters, digits and single "
     "underscores, not ending in one; no C keyword)"),
    (["rules/start/sagittal.yaml", "--to", "rust"], "--to rust: use c"),
    (["rules/start/sagittal.yaml", "-o", "rules/start/sagittal.yaml"],
     "-o rules/start/sagittal.yaml: exists and is not a folder"),
    (["--controller", "rules/evaluation.yaml"], "rules/evaluation.yaml:12:3: input E is not an "
     "observation channel: channels are X, DX, Y, DY, phase, foot, IX, IY"),
])
def test_export_refuses_with_one_line(run, monkeypatch, args, message):
    monkeypatch.chdir(ROOT)
    result = run("export", *args)
    assert result.exit_code == 2, result.stdout
    assert result.stderr == f"error: {message}\n"


def test_a_jumping_defuzzifier_in_float_is_refused_at_its_line(run, tmp_path):
    (tmp_path / "mom.yaml").write_text(BAD_MOM)
    assert run("export", tmp_path / "mom.yaml", "-o", tmp_path).exit_code == 0
    result = run("export", tmp_path / "mom.yaml", "--float", "-o", tmp_path)
    assert result.exit_code == 2
    assert result.stderr == (
        f"error: {tmp_path / 'mom.yaml'}:9:3: defuzzifier mom in single precision: it picks grid "
        "points by ties lnhd decides to 1e-9 and a float to 1e-7, so its output would jump a grid "
        "step where lnhd's does not; export it in double\n")


def test_a_shape_without_a_c_form_is_refused_at_its_term(run, tmp_path):
    class Bump(FuzzyNumber):  # a new shape (docs/extending.md) that lnhd export does not know
        kind = "bump"
        arity = 1

        def membership(self, x):
            return np.exp(-np.square(np.asarray(x, dtype=float) - self.params[0]))

    try:
        (tmp_path / "bump.yaml").write_text(BAD_MOM.replace("terms: [N, Z, P]}\noutputs",
                                                            "terms: {N: 'bump(0)'}}\noutputs")
                                            .replace("mom", "centroid"))
        result = run("export", tmp_path / "bump.yaml", "-o", tmp_path)
    finally:
        del SHAPES["bump"]
    assert result.exit_code == 2
    assert result.stderr == (
        f"error: {tmp_path / 'bump.yaml'}:5:31: term N of X: bump(0) has no C form in lnhd export "
        "(a bump term; lnhd_cli/export/cshapes.py lists the shapes it writes)\n")


def test_a_channel_without_a_c_form_is_refused_at_its_input(run, tmp_path):
    from lnhd_cli.robot.channels import CHANNELS, Channel

    (tmp_path / "tilt.yaml").write_text(BAD_MOM.replace("  X: ", "  tilt: ").replace("X is", "tilt is")
                                        .replace("u: ", "swing: ").replace("u is", "swing is")
                                        .replace("mom", "centroid"))
    with CHANNELS.extended(Channel("tilt", "rad", -1.0, 1.0, "trunk pitch", read=lambda obs: 0.0)):
        result = run("export", "--controller", tmp_path / "tilt.yaml", "-o", tmp_path)
    assert result.exit_code == 2
    assert result.stderr == (
        f"error: {tmp_path / 'tilt.yaml'}:5:3: input tilt: the channel tilt has no C form in lnhd "
        "export (it writes X, DX, Y, DY, phase, foot, IX, IY)\n")


def test_the_program_of_docs_deploy_compiles_and_steps_the_controller(run, tmp_path):
    """docs/deploy.md's twenty lines of C, with the exported controller, print the walker's
    hip shifts for the observations they read."""
    text = (ROOT / "docs/deploy.md").read_text()
    program = text.split("```c\n", 1)[1].split("```", 1)[0]
    assert len(program.splitlines()) <= 25
    assert run("export", "--controller", "-o", tmp_path / "controller").exit_code == 0
    (tmp_path / "balance.c").write_text(program)
    cc = harness.compiler()
    done = subprocess.run([cc, *harness.STRICT, "-O2", "-Icontroller", "balance.c",
                           "controller/lnhd.c", "-lm", "-o", "balance"], cwd=tmp_path,
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    ticks = "0 0 0 0 -1 0 0\n0.004 0.004 -0.002 -0.002 0.3 1 0.016666666666666666\n"
    done = subprocess.run([str(tmp_path / "balance")], input=ticks, capture_output=True, text=True)
    shifts = [[float(v) for v in line.split()] for line in done.stdout.splitlines()]
    stepped = harness.run(harness.build(*_controller_program(tmp_path)), 0,
                          np.array([[float(v) for v in line.split()] for line in ticks.splitlines()]),
                          len(harness.OBSERVATION)).reshape(-1, 4)
    assert np.allclose(shifts, stepped[:, 2:], atol=1e-9) and np.abs(stepped[1, 2:]).max() > 0


def _controller_program(folder: Path):
    from lnhd_cli.robot.biped import load_robot
    from lnhd_cli.robot.scenario import Scenario
    from lnhd_cli.knowledge.start import start_paths

    scenario = Scenario()
    paths = start_paths()
    export = export_controller([load_rule_base(Path(p).read_text(), p) for p in paths], paths,
                               load_robot(scenario.robot), scenario)
    return export, harness.controller_main(export, "lnhd"), folder / "harness"


def test_a_name_the_c_has_of_its_own_is_refused(run, tmp_path):
    text = (ROOT / "rules/start/sagittal.yaml").read_text().replace("aggregation: max",
                                                                    "aggregation: probsum")
    (tmp_path / "fire.yaml").write_text(text)  # its tables would be fire_rules, ...
    result = run("export", tmp_path / "fire.yaml", "-o", tmp_path)
    assert result.exit_code == 2
    assert result.stderr == (f"error: {tmp_path / 'fire.yaml'}: its C name fire makes fire_rules, "
                             "a function the C has of its own: give the export a prefix\n")
    assert run("export", tmp_path / "fire.yaml", "--prefix", "firing", "-o", tmp_path).exit_code == 0


def test_an_operator_without_a_c_form_is_refused_at_its_line(run, tmp_path):
    from lnhd_cli.fuzzy.operators import AGGREGATIONS, Aggregation

    einstein = Aggregation(name="einstein", doc="Einstein sum (x + y) / (1 + xy)",
                           combine=lambda sets: sets.max(axis=1))  # a new operator (docs/extending.md)
    (tmp_path / "e.yaml").write_text(BAD_MOM.replace("defuzzifier: mom", "aggregation: einstein"))
    with AGGREGATIONS.extended(einstein):
        assert run("check", tmp_path / "e.yaml").exit_code == 0  # lnhd infers with it
        result = run("export", tmp_path / "e.yaml", "-o", tmp_path)
    assert result.exit_code == 2
    assert result.stderr == (
        f"error: {tmp_path / 'e.yaml'}:9:3: aggregation einstein has no C form in lnhd export (it "
        "writes max, sum, probsum; lnhd_cli/export/cengine.py)\n")
