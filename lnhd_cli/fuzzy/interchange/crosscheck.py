"""Judge the converters with the real implementations: pyfuzzylite and Octave.

:func:`random_rule_base` draws rule bases that use every shape (each class's
``example``) and inference option both formats share; :func:`fuzzylite_outputs` runs pyfuzzylite on an FLL
text and :func:`octave_outputs` runs Octave's fuzzy-logic-toolkit (``readfis`` and
``evalfis``) on several ``.fis`` texts in one Octave process. Both are optional:
:func:`have_octave` tells whether Octave and the toolkit are installed, and
pyfuzzylite is imported where used.
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from lnhd_cli.errors import FuzzyNumberError
from lnhd_cli.fuzzy.numbers import SHAPES, FuzzyNumber
from lnhd_cli.fuzzy.operators import AGGREGATIONS, AND_NORMS, DEFUZZIFIERS, IMPLICATIONS
from lnhd_cli.fuzzy.rulebase import Inference, Rule, RuleBase, Variable, shorthand_terms

_OCTAVE_PACKAGE = "fuzzy-logic-toolkit"


def _rounded(value: float) -> float:
    return float(f"{value:.6g}")


def drawn_shapes(formats: tuple[str, ...] = ("fll", "fis"), smooth: bool = True) -> list[type]:
    """The shape classes (:data:`~lnhd_cli.fuzzy.numbers.SHAPES`) with an example that every
    one of ``formats`` states; without ``smooth``, only those the engine takes as trapezoids."""
    chosen = []
    for cls in SHAPES.values():
        term = cls.example(np.random.default_rng(0), 0.0, 1.0) if cls.term else None
        if term is None or (not smooth and term.trapezoid() is None):
            continue
        try:
            for fmt in formats:
                (term.to_fll if fmt == "fll" else term.to_fis)(-10.0, 10.0)
        except FuzzyNumberError:
            continue
        chosen.append(cls)
    return chosen


def _random_terms(rng: np.random.Generator, lo: float, hi: float, count: int, smooth: bool,
                  formats: tuple[str, ...]) -> dict:
    names = [f"T{k}" for k in range(count)]
    if rng.random() < 0.4:
        return shorthand_terms(names, lo, hi)
    width = hi - lo
    shapes = drawn_shapes(formats, smooth)
    centres = np.sort(rng.uniform(lo, hi, count))
    return {name: shapes[int(rng.integers(len(shapes)))].example(rng, _rounded(centre),
                                                                 width * rng.uniform(0.15, 0.6))
            for name, centre in zip(names, centres)}


def _linear_terms(rng: np.random.Generator, inputs: dict, lo: float, hi: float, count: int) -> dict:
    """Takagi-Sugeno outputs that stay near [lo, hi] over the inputs' ranges."""
    terms = {}
    for k in range(count):
        slopes = [_rounded(rng.uniform(-0.5, 0.5) * (hi - lo) / (v.range[1] - v.range[0]))
                  for v in inputs.values()]
        middle = sum(c * 0.5 * (v.range[0] + v.range[1]) for c, v in zip(slopes, inputs.values()))
        terms[f"T{k}"] = FuzzyNumber("linear", (*slopes, _rounded(rng.uniform(lo, hi) - middle)))
    return terms


def _in_both_formats(registry) -> list[str]:
    """The operators of ``registry`` that fuzzylite and MATLAB both have."""
    return registry.names(lambda op: op.fll is not None and op.fis is not None)


def random_rule_base(rng: np.random.Generator, defuzzifier: str | None = None,
                     formats: tuple[str, ...] = ("fll", "fis")) -> RuleBase:
    """A random Mamdani rule base (or wavg, then half the time Takagi-Sugeno linear) of 1-3
    inputs, its terms of every shape that all of ``formats`` can state."""
    n_inputs = int(rng.integers(1, 4))
    inputs = {}
    for k in range(n_inputs):
        lo = _rounded(rng.uniform(-5, 5))
        hi = _rounded(lo + rng.uniform(0.5, 10))
        inputs[f"x{k}"] = Variable(name=f"x{k}", range=(lo, hi),
                                   terms=_random_terms(rng, lo, hi, int(rng.integers(2, 6)), True,
                                                       formats))
    lo = _rounded(rng.uniform(-5, 5))
    hi = _rounded(lo + rng.uniform(0.5, 10))
    # the default (centroid) twice: the common case, drawn most
    defuzzifier = defuzzifier or str(rng.choice([Inference().defuzzifier,
                                                 *_in_both_formats(DEFUZZIFIERS)]))
    count = int(rng.integers(2, 6))
    if DEFUZZIFIERS[defuzzifier].reads_centres and rng.random() < 0.5:
        out_terms = _linear_terms(rng, inputs, lo, hi, count)
    else:
        out_terms = _random_terms(rng, lo, hi, count, rng.random() < 0.3, formats)
    output = Variable(name="y", range=(lo, hi), terms=out_terms)
    inference = Inference(**{"and": str(rng.choice(_in_both_formats(AND_NORMS))),
                             "implication": str(rng.choice(_in_both_formats(IMPLICATIONS))),
                             "aggregation": str(rng.choice(_in_both_formats(AGGREGATIONS))),
                             "defuzzifier": defuzzifier,
                             "resolution": int(rng.choice([101, 201, 301]))})
    names = list(inputs)
    rules = []
    cells = np.array(np.meshgrid(*[np.arange(len(v.terms)) for v in inputs.values()],
                                 indexing="ij")).reshape(n_inputs, -1).T
    for cell in cells:
        if rng.random() < 0.2:
            continue  # a gap
        antecedent = {name: inputs[name].term_names[i] for name, i in zip(names, cell)
                      if n_inputs == 1 or rng.random() > 0.15}
        if not antecedent:
            antecedent = {names[0]: inputs[names[0]].term_names[cell[0]]}
        rules.append(Rule(antecedent=antecedent,
                          consequent=output.term_names[int(rng.integers(len(output.terms)))],
                          dob=_rounded(rng.uniform(0.3, 1.0)) if rng.random() < 0.6 else 1.0))
    while len(rules) < 2:  # Octave's toolkit 0.4.6 aggregates a single rule over the grid
        cell = cells[len(rules) % len(cells)]
        rules.append(Rule(antecedent={name: inputs[name].term_names[i] for name, i in zip(names, cell)},
                          consequent=output.term_names[int(rng.integers(len(output.terms)))]))
    return RuleBase(name="random", kind="DR", inputs=inputs, output=output,
                    inference=inference, rules=rules)


def sample_inputs(rule_base: RuleBase, rng: np.random.Generator, rows: int) -> np.ndarray:
    """Inputs inside the ranges, both ends included."""
    x = np.column_stack([rng.uniform(*v.range, rows) for v in rule_base.inputs.values()])
    for i, var in enumerate(rule_base.inputs.values()):
        x[:2, i] = var.range
    return x


def fuzzylite_outputs(fll_text: str, x: np.ndarray) -> np.ndarray:
    """pyfuzzylite's outputs for the rows of ``x``."""
    import fuzzylite as fl

    engine = fl.FllImporter().from_string(fll_text)
    engine.input_values = np.asarray(x, dtype=float)
    engine.process()
    return np.asarray(engine.output_values, dtype=float)[:, 0]


def have_octave() -> bool:
    """Is Octave with its fuzzy-logic toolkit installed and loadable?"""
    if shutil.which("octave") is None:
        return False
    done = subprocess.run(["octave", "--no-gui", "--quiet", "--eval",
                           f"pkg load {_OCTAVE_PACKAGE}; disp(42)"],
                          capture_output=True, text=True, timeout=120)
    return done.returncode == 0 and "42" in done.stdout


def octave_outputs(cases: list[tuple[str, np.ndarray, int]]) -> list[np.ndarray]:
    """Octave's ``evalfis`` on each (fis text, inputs, points), all in one Octave process."""
    with tempfile.TemporaryDirectory(prefix="lnhd-octave-") as tmp:
        folder = Path(tmp)
        # MATLAB's probor (AggMethod) is the toolkit's algebraic_sum under another name
        (folder / "probor.m").write_text("function y = probor (x, varargin)\n"
                                         "  y = algebraic_sum (x, varargin{:});\nendfunction\n")
        script = [f"pkg load {_OCTAVE_PACKAGE}; addpath('{folder}');"]
        for k, (text, x, points) in enumerate(cases):
            (folder / f"c{k}.fis").write_text(text)
            np.savetxt(folder / f"c{k}.in", np.asarray(x, dtype=float), delimiter=",", fmt="%.17g")
            script.append(f"fis = readfis('{folder / f'c{k}.fis'}'); x = dlmread('{folder / f'c{k}.in'}');"
                          f" y = evalfis(x, fis, {points});"
                          # toolkit 0.4.6's bisector returns the grid index, not the grid point
                          " if strcmp(fis.defuzzMethod, 'bisector'), r = fis.output(1).range;"
                          f" y = r(1) + (y - 1) * (r(2) - r(1)) / ({points} - 1); end;"
                          f" dlmwrite('{folder / f'c{k}.out'}', y, "
                          "'precision', 17);")
        (folder / "run.m").write_text("\n".join(script) + "\n")
        done = subprocess.run(["octave", "--no-gui", "--quiet", str(folder / "run.m")],
                              capture_output=True, text=True, timeout=1800)
        results = []
        for k in range(len(cases)):
            out = folder / f"c{k}.out"
            if not out.exists():
                raise RuntimeError(f"Octave failed on case {k}: {done.stderr.strip()[-2000:]}")
            results.append(np.atleast_1d(np.genfromtxt(out, delimiter=",")).reshape(-1))
        return results


def disagreement(rule_base: RuleBase, ours: np.ndarray, theirs: np.ndarray) -> tuple[float, int, int]:
    """(largest |difference| / output range where both give a value, rows where only the other
    tool gives one, rows where only lnhd does).

    The first count is expected to be small but not zero: lnhd counts a firing strength
    below 1e-12 as no firing (a Gaussian's far tail), the others do not.
    """
    lo, hi = rule_base.output.range
    both = ~np.isnan(ours) & ~np.isnan(theirs)
    error = float(np.max(np.abs(ours[both] - theirs[both])) / (hi - lo)) if both.any() else 0.0
    return error, int((np.isnan(ours) & ~np.isnan(theirs)).sum()), \
        int((~np.isnan(ours) & np.isnan(theirs)).sum())


def fuzzylite_example(path, rows: int = 200) -> list[dict]:
    """Every output of an FLL file (one of pyfuzzylite's examples, say): read by lnhd and
    compared with pyfuzzylite on ``rows`` inputs inside the ranges, or refused.

    Each output gives ``{"output": name}`` plus either ``"refused"`` (the error line) or
    ``"error"``, ``"only_theirs"``, ``"only_ours"`` (:func:`disagreement`) and ``"warnings"``.
    """
    import fuzzylite as fl

    from lnhd_cli.errors import InputError
    from lnhd_cli.fuzzy.engine import Engine
    from lnhd_cli.fuzzy.interchange import read_rule_base

    text = Path(path).read_text()
    engine = fl.FllImporter().from_string(text)
    results = []
    for column, variable in enumerate(engine.output_variables):
        try:
            source = read_rule_base(text, str(path), "fll", output_variable=variable.name)
        except InputError as exc:
            results.append({"output": variable.name, "refused": exc.located()})
            continue
        rule_base = source.rule_base
        x = sample_inputs(rule_base, np.random.default_rng(0), rows)
        engine.input_values = x
        engine.process()
        theirs = np.asarray(engine.output_values, dtype=float)[:, column]
        error, only_theirs, only_ours = disagreement(rule_base, Engine(rule_base)(x), theirs)
        results.append({"output": variable.name, "error": error, "only_theirs": only_theirs,
                        "only_ours": only_ours, "warnings": source.warnings})
    return results


def fuzzylite_examples() -> list[Path]:
    """pyfuzzylite's own example FLL files (61 in pyfuzzylite 8)."""
    import fuzzylite

    return sorted((Path(fuzzylite.__file__).parent / "examples").rglob("*.fll"))
