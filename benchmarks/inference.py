"""Throughput of lnhd's inference engine against scikit-fuzzy, pyfuzzylite and ferrifuzz.

One rule base for all: 2 inputs x 5 triangular terms, 25 rules, min AND, min
implication, max aggregation, centroid on 1,000 output points. Batches of 1,
1,000 and 100,000 inputs, side by side in one run. Prints evaluations per
second, the ratio to lnhd, and the largest difference of each library's outputs
from ours. Slow libraries are timed on at most ``--cap`` rows of a batch (said
in the table); ferrifuzz is run once on all cores and once on one thread.

    pip install -e '.[bench]'
    python benchmarks/inference.py [--cap 2000]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time

import numpy as np

from lnhd_cli.fuzzy.engine import Engine
from lnhd_cli.fuzzy.rulebase import load_rule_base

TERMS = ["NM", "NS", "ZE", "PS", "PM"]
TABLE = [["NM", "NM", "NM", "NS", "ZE"],
         ["NM", "NM", "NS", "ZE", "PS"],
         ["NM", "NS", "ZE", "PS", "PM"],
         ["NS", "ZE", "PS", "PM", "PM"],
         ["ZE", "PS", "PM", "PM", "PM"]]
X_RANGE, DX_RANGE, U_RANGE = (-0.06, 0.06), (-0.02, 0.02), (-0.01, 0.01)
POINTS = 1000

RULES_YAML = f"""lnhd: 1
name: bench
kind: DR
inputs:
  X: {{range: [{X_RANGE[0]}, {X_RANGE[1]}], terms: [{', '.join(TERMS)}]}}
  DX: {{range: [{DX_RANGE[0]}, {DX_RANGE[1]}], terms: [{', '.join(TERMS)}]}}
outputs:
  u: {{range: [{U_RANGE[0]}, {U_RANGE[1]}], terms: [{', '.join(TERMS)}]}}
inference: {{and: min, implication: min, aggregation: max, defuzzifier: centroid, resolution: {POINTS}}}
table:
  rows: X
  cols: DX
  cells:
""" + "".join(f"    - [{', '.join(row)}]\n" for row in TABLE)


def tri_params(lo, hi):
    step = (hi - lo) / 4
    peaks = [lo + k * step for k in range(5)]
    return [(peaks[max(k - 1, 0)], peaks[k], peaks[min(k + 1, 4)]) for k in range(5)]


def rule_pairs():
    return [(TERMS[i], TERMS[j], TABLE[i][j]) for i in range(5) for j in range(5)]


# ----------------------------------------------------------------------------- contenders
def lnhd_batch():
    engine = Engine(load_rule_base(RULES_YAML, "bench"))
    return lambda x: engine(x)


def lnhd_single():
    engine = Engine(load_rule_base(RULES_YAML, "bench"))
    return lambda x: np.array([engine.evaluate_one(a, b) for a, b in x])


def skfuzzy_loop():
    import skfuzzy as fuzz
    from skfuzzy import control as ctrl

    X = ctrl.Antecedent(np.linspace(*X_RANGE, POINTS), "X")
    DX = ctrl.Antecedent(np.linspace(*DX_RANGE, POINTS), "DX")
    u = ctrl.Consequent(np.linspace(*U_RANGE, POINTS), "u", defuzzify_method="centroid")
    for var, rng in ((X, X_RANGE), (DX, DX_RANGE), (u, U_RANGE)):
        for name, p in zip(TERMS, tri_params(*rng)):
            var[name] = fuzz.trimf(var.universe, list(p))
    rules = [ctrl.Rule(X[a] & DX[b], u[c]) for a, b, c in rule_pairs()]
    sim = ctrl.ControlSystemSimulation(ctrl.ControlSystem(rules), cache=False)

    def run(x):
        out = np.empty(len(x))
        for k, (a, b) in enumerate(x):
            sim.input["X"], sim.input["DX"] = a, b
            sim.compute()
            out[k] = sim.output["u"]
        return out
    return run


def fuzzylite_engine(vectorized: bool):
    import fuzzylite as fl

    def variable(cls, name, rng, **kw):
        return cls(name=name, minimum=rng[0], maximum=rng[1], lock_range=True,
                   terms=[fl.Triangle(t, *p) for t, p in zip(TERMS, tri_params(*rng))], **kw)

    engine = fl.Engine(
        input_variables=[variable(fl.InputVariable, "X", X_RANGE),
                         variable(fl.InputVariable, "DX", DX_RANGE)],
        output_variables=[variable(fl.OutputVariable, "u", U_RANGE, aggregation=fl.Maximum(),
                                   defuzzifier=fl.Centroid(POINTS))],
        rule_blocks=[fl.RuleBlock(conjunction=fl.Minimum(), implication=fl.Minimum(),
                                  activation=fl.General(),
                                  rules=[fl.Rule.create(f"if X is {a} and DX is {b} then u is {c}")
                                         for a, b, c in rule_pairs()])])
    X, DX = engine.input_variables
    u = engine.output_variables[0]

    def run(x):
        if vectorized:
            X.value, DX.value = x[:, 0].copy(), x[:, 1].copy()
            engine.process()
            return np.asarray(u.value, dtype=float)
        out = np.empty(len(x))
        for k, (a, b) in enumerate(x):
            X.value, DX.value = float(a), float(b)
            engine.process()
            out[k] = float(np.asarray(u.value).ravel()[0])
        return out
    return run


def ferrifuzz_system(batch: bool):
    import ferrifuzz as ff

    system = ff.FuzzySystem(and_method="min", or_method="max", defuzz_method="centroid",
                            resolution=POINTS - 1, implication="mamdani")
    for name, rng, add in (("X", X_RANGE, system.add_input), ("DX", DX_RANGE, system.add_input),
                           ("u", U_RANGE, system.add_output)):
        var = ff.Variable(name, *rng)
        for term, p in zip(TERMS, tri_params(*rng)):
            var[term] = ff.mf.triangle(*p)
        add(var)
    for a, b, c in rule_pairs():
        system += f"IF X IS {a} AND DX IS {b} THEN u IS {c}"

    def run(x):
        if batch:
            return np.asarray(system.compute_batch({"X": x[:, 0], "DX": x[:, 1]})["u"], dtype=float)
        return np.array([system.evaluate([float(a), float(b)])[0] for a, b in x])
    return run


CONTENDERS = {
    "lnhd (batch)": (lnhd_batch, None),
    "lnhd (evaluate_one loop)": (lnhd_single, None),
    "scikit-fuzzy (loop)": (skfuzzy_loop, 300),
    "pyfuzzylite (loop)": (lambda: fuzzylite_engine(False), 3000),
    "pyfuzzylite (numpy)": (lambda: fuzzylite_engine(True), None),
    "ferrifuzz (evaluate loop)": (lambda: ferrifuzz_system(False), None),
    "ferrifuzz (batch, all cores)": (lambda: ferrifuzz_system(True), None),
}


def timed(run, x, min_seconds=0.3):
    """Best-of repeated timing, at least min_seconds of work in all."""
    out = run(x)
    best, spent, repeats = float("inf"), 0.0, 0
    while spent < min_seconds or repeats < 3:
        start = time.perf_counter()
        run(x)
        elapsed = time.perf_counter() - start
        best, spent, repeats = min(best, elapsed), spent + elapsed, repeats + 1
        if repeats >= 50:
            break
    return out, best


def measure(names, batches, cap):
    rng = np.random.default_rng(0)
    inputs = np.column_stack([rng.uniform(*X_RANGE, max(batches)), rng.uniform(*DX_RANGE, max(batches))])
    reference = lnhd_batch()(inputs)
    rows = []
    for name in names:
        factory, own_cap = CONTENDERS[name]
        try:
            run = factory()
        except ImportError as exc:
            rows.append((name, None, None, None, f"not installed ({exc.name})"))
            continue
        for n in batches:
            limit = min(n, cap if own_cap is None else min(cap, own_cap)) if name != "lnhd (batch)" else n
            if "batch" in name or "numpy" in name:
                limit = n
            x = inputs[:limit]
            out, seconds = timed(run, x)
            diff = float(np.nanmax(np.abs(out - reference[:limit])))
            rows.append((name, n, limit, limit / seconds, diff))
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cap", type=int, default=20000, help="most rows timed for per-row loops")
    parser.add_argument("--only", nargs="*", help=argparse.SUPPRESS)
    parser.add_argument("--batches", nargs="*", type=int, default=[1, 1000, 100000])
    args = parser.parse_args()
    names = args.only or list(CONTENDERS)
    rows = measure(names, args.batches, args.cap)
    if not args.only:
        # ferrifuzz on one thread: a fresh process, so its pool starts with one worker
        rows += _one_thread(args.batches, args.cap)
    ours = {n: rate for name, n, _, rate, _ in rows if name == "lnhd (batch)"}
    print(f"{'library':34s} {'batch':>8s} {'timed rows':>10s} {'evals/s':>12s} "
          f"{'lnhd batch / it':>15s} {'max |diff|':>11s}")
    for name, n, limit, rate, diff in rows:
        if rate is None:
            print(f"{name:34s} {diff}")
            continue
        print(f"{name:34s} {n:8d} {limit:10d} {rate:12,.0f} {ours[n] / rate:15.2f} {diff:11.2e}")
    single = [r for r in rows if r[0] == "lnhd (evaluate_one loop)" and r[1] == 1]
    if single:
        print(f"\nlnhd single evaluation from Python: {1e6 / single[0][3]:.1f} microseconds")


def _one_thread(batches, cap):
    env = dict(os.environ, RAYON_NUM_THREADS="1")
    code = ("import sys; sys.path.insert(0, %r); import inference as b; "
            "rows = b.measure(['ferrifuzz (batch, all cores)'], %r, %d); "
            "print(repr([('ferrifuzz (batch, 1 thread)',) + tuple(r[1:]) for r in rows]))"
            % (os.path.dirname(os.path.abspath(__file__)), list(batches), cap))
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    if done.returncode != 0:
        return [("ferrifuzz (batch, 1 thread)", None, None, None, done.stderr.strip().splitlines()[-1])]
    return eval(done.stdout.strip().splitlines()[-1])


if __name__ == "__main__":
    main()
