"""lnhd export's C against lnhd's engine: speed side by side in one run, agreement, and the
bytes of code and tables an export takes (does it fit a microcontroller?).

For each rule base (default: the LNHD start, rules/start/*.yaml): one evaluation by
``Engine.evaluate_one`` (the controller's path, each input vector new), by the batch
engine (per row of 100,000) and by the exported C in double and single precision (the C
harness timing itself over the same rows), with the ratios; then the largest difference
of the C's outputs from the engine's over 100,000 random inputs (inside, at and beyond
the ranges, NaN), as a share of the output's range. Then the size of each export's
object file (``size -A``: code, constant tables, and what is writable: an export has
nothing writable), unwind tables left out: the shipped controller (``lnhd export
--controller``) and each rule base alone, in double and float.

    python benchmarks/export.py [--rules R.yaml ...] [--cc CC] [--flags=-O2] [--rows N]
    python benchmarks/export.py --agreement   # every shipped and learned rule base

Each time is the best of three runs (the least disturbed by other work on the machine);
still, run it on a quiet machine: the figures are wall times of one core.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))

from lnhd_cli.export import export_controller, export_rules, harness  # noqa: E402
from lnhd_cli.export.rules import symbols  # noqa: E402
from lnhd_cli.fuzzy.engine import Engine  # noqa: E402
from lnhd_cli.fuzzy.rulebase import load_rule_base  # noqa: E402

START = [f"rules/start/{name}.yaml" for name in ("sagittal", "frontal", "sagittal_phase",
                                                  "frontal_phase", "sagittal_integral",
                                                  "frontal_integral")]


def random_inputs(engine: Engine, rows: int, seed: int) -> np.ndarray:
    """The test's inputs (tests/test_export.py): inside, at and beyond the ranges, NaN."""
    from test_export import inputs

    return inputs(engine, rows, seed)


def one_by_one(engine: Engine, rows: np.ndarray) -> float:
    """Microseconds per Engine.evaluate_one call on new inputs (no answer from memory)."""
    values = [tuple(r) for r in rows.tolist()]
    start = time.perf_counter()
    for v in values:
        engine._last_one = (None, 0.0)  # a new input vector every call, as on the robot
        engine.evaluate_one(*v)
    return (time.perf_counter() - start) / len(values) * 1e6


def batch(engine: Engine, rows: np.ndarray) -> float:
    start = time.perf_counter()
    engine(rows)
    return (time.perf_counter() - start) / len(rows) * 1e6


def build(paths, bases, precision, folder, cc, flags):
    export = export_rules(bases, paths, precision=precision)
    _, names = symbols(paths, None, always_prefixed=False)
    functions = [(name, len(b.inputs)) for name, b in zip(names, bases)]
    program = harness.build(export, harness.rules_main(export, functions, precision), folder,
                            flags=flags, cc=cc)
    return program, max(n for _, n in functions)


def speed_table(paths, bases, programs, rows: int) -> list[str]:
    lines = ["| rule base | evaluate_one (us) | batch (us/row) | C double (us) | C float (us) "
             "| evaluate_one / C | batch / C | largest difference, double / float (of the range) |",
             "| --- | ---: | ---: | ---: | ---: | ---: | ---: | --- |"]
    for k, (path, base) in enumerate(zip(paths, bases)):
        engine = Engine(base)
        inside = np.random.default_rng(k).uniform(engine.lows, engine.highs,
                                                  size=(20_000, engine.n_inputs))
        engine._answers = None  # timed as a rule base of two inputs would be: no memory
        # the best of three runs of each: the least disturbed by the machine's other work
        one = min(one_by_one(engine, inside) for _ in range(3))
        many = min(batch(Engine(base), random_inputs(engine, rows, k)) for _ in range(3))
        c = {p: min(harness.nanoseconds(prog, k, inside, width, 50) for _ in range(3)) / 1000
             for p, (prog, width) in programs.items()}
        x = random_inputs(engine, rows, 1000 + k)
        expected = Engine(base)(x)
        lo, hi = base.output.range
        differences = []
        for p, (prog, width) in programs.items():
            got = harness.run(prog, k, x, width)
            same_nan = np.array_equal(np.isnan(got), np.isnan(expected))
            both = ~np.isnan(expected)
            differences.append(f"{np.max(np.abs(got[both] - expected[both])) / (hi - lo):.1e}"
                               + ("" if same_nan else " (NaN differs!)"))
        lines.append(f"| {path} | {one:.2f} | {many:.3f} | {c['double']:.3f} | {c['float']:.3f} | "
                     f"{one / c['double']:.0f}x | {many / c['double']:.1f}x | "
                     f"{' / '.join(differences)} |")
    return lines


def step_line(paths, bases, folder: Path, cc, flags) -> str:
    """Microseconds per tick of the shipped controller's lnhd_step, double and float, on the
    ticks of a walk's observations drawn at random (every rule base evaluated each tick)."""
    from lnhd_cli.robot.biped import load_robot
    from lnhd_cli.robot.scenario import Scenario

    scenario = Scenario()
    robot = load_robot(scenario.robot)
    rng = np.random.default_rng(0)
    ticks = np.column_stack([rng.uniform(-0.03, 0.03, 20_000), rng.uniform(-0.01, 0.01, 20_000),
                             rng.uniform(-0.02, 0.02, 20_000), rng.uniform(-0.01, 0.01, 20_000),
                             rng.uniform(0, 1, 20_000), rng.choice([-1.0, 1.0], 20_000),
                             np.full(20_000, 1 / 60)])
    times = {}
    for precision in ("double", "float"):
        export = export_controller(bases, paths, robot, scenario, precision=precision)
        program = harness.build(export, harness.controller_main(export, "lnhd"),
                                folder / f"step_{precision}", flags=flags, cc=cc)
        times[precision] = min(harness.nanoseconds(program, 0, ticks, 7, 20) for _ in range(3)) / 1000
    return (f"lnhd_step of the shipped controller ({len(bases)} rule bases): "
            f"{times['double']:.2f} us a tick in double, {times['float']:.2f} us in float")


def size_table(paths, bases, folder: Path, cc, flags) -> list[str]:
    from lnhd_cli.robot.biped import load_robot
    from lnhd_cli.robot.scenario import Scenario

    scenario = Scenario()
    robot = load_robot(scenario.robot)
    lines = ["| export | double: code + tables (bytes) | float: code + tables (bytes) | "
             "writable data (bytes) |", "| --- | ---: | ---: | ---: |"]
    targets = ([("the shipped controller (lnhd export --controller)", None)] if paths == START
               else []) + [(path, k) for k, path in enumerate(paths)]
    for label, k in targets:
        sizes, writable = {}, 0
        for precision in ("double", "float"):
            if k is None:
                export = export_controller(bases, paths, robot, scenario, precision=precision)
                main = harness.controller_main(export, "lnhd")
            else:
                export = export_rules([bases[k]], [paths[k]], precision=precision)
                main = harness.rules_main(export, [(export.name, len(bases[k].inputs))], precision)
            where = folder / f"size_{k}_{precision}"
            harness.build(export, main, where, flags=flags, cc=cc)
            found = harness.object_size(where, export.name)
            sizes[precision] = (f"{found['code'] + found['tables']:,} ({found['code']:,} + "
                                f"{found['tables']:,})" if "code" in found else
                                f"{found['object']:,} (the .o file)")
            writable += found.get("writable", 0)
        lines.append(f"| {label} | {sizes['double']} | {sizes['float']} | {writable} |")
    return lines


def agreement_table(folder: Path, cc, flags, rows: int) -> list[str]:
    """Every shipped rule base (rules/**/*.yaml) and the learned ones of tests/test_export.py:
    the largest difference from the engine on ``rows`` random inputs, over the output's range,
    and whether NaN stands exactly where lnhd has none."""
    from test_export import LEARNED, SHIPPED, agreement, learned_bases

    bases = [load_rule_base((ROOT / p).read_text(), p) for p in SHIPPED] + learned_bases()
    names = SHIPPED + LEARNED
    programs = {p: build(names, bases, p, folder / f"all_{p}", cc, flags) for p in ("double", "float")}
    lines = ["| rule base | double | float | NaN (no rule fires, or a NaN input) |",
             "| --- | ---: | ---: | --- |"]
    for k, (name, base) in enumerate(zip(names, bases)):
        engine = Engine(base)
        x = random_inputs(engine, rows, k)
        expected = engine(x)
        found = [agreement(base, x, expected, harness.run(prog, k, x, width))
                 for prog, width in programs.values()]  # asserts NaN where, and only where
        lines.append(f"| {name} | {found[0]:.1e} | {found[1]:.1e} | "
                     f"{int(np.isnan(expected).sum()):,} of {rows:,}, the same |")
    return lines


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rules", nargs="+", default=START, help="rule bases (default: the start)")
    parser.add_argument("--cc", default=None, help="C compiler (default: $CC, cc, gcc, clang)")
    parser.add_argument("--flags", default="-O2", help="optimization flags (default -O2)")
    parser.add_argument("--rows", type=int, default=100_000, help="rows of the batch and the check")
    parser.add_argument("--agreement", action="store_true", help="only the agreement of every "
                        "shipped and learned rule base, double and float")
    args = parser.parse_args()
    cc = args.cc or harness.compiler()
    if cc is None:
        sys.exit("no C compiler found: set CC or --cc")
    flags = tuple(args.flags.split())
    paths = args.rules
    bases = [load_rule_base((ROOT / p if not Path(p).is_absolute() else Path(p)).read_text(), p)
             for p in paths]
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        if args.agreement:
            print("\n".join(agreement_table(folder, cc, flags, args.rows)))
            return
        programs = {p: build(paths, bases, p, folder / p, cc, flags) for p in ("double", "float")}
        print(f"C: {cc} {' '.join(harness.STRICT + list(flags))}\n")
        print("\n".join(speed_table(paths, bases, programs, args.rows)) + "\n")
        if paths == START:
            print(step_line(paths, bases, folder, cc, flags) + "\n")
        print("\n".join(size_table(paths, bases, folder, cc, flags)))


if __name__ == "__main__":
    main()
