"""Cross-check `lnhd convert` against pyfuzzylite and Octave's fuzzy-logic-toolkit.

Random rule bases (every shape and inference option FLL and .fis share, Takagi-Sugeno
linear outputs among them) are written as FLL and .fis; pyfuzzylite and Octave evaluate
them on inputs inside the ranges, and their outputs are compared with lnhd's engine. Also checks that
reading each written file back gives identical lnhd outputs, and runs Octave's own
example .fis files through both.

    pip install --no-deps pyfuzzylite        # pyfuzzylite 8 declares numpy<2; it runs on numpy 2
    apt-get install -y octave octave-fuzzy-logic-toolkit
    python benchmarks/interchange.py [--cases 40] [--rows 100] [--seed 1] [--results docs/results/interchange.md]

Octave's evalfis is slow (about 70 ms a row on 2 cores): 40 cases of 100 rows take
about 5 minutes. Either tool missing is reported and skipped (``--results`` needs both).
``--results FILE`` also writes the figures README.md quotes as a results file (docs/cli.md,
"Results files"), then ``python -m lnhd_cli.experiments.results refresh README.md docs/*.md``.
"""

from __future__ import annotations

import argparse
import re
import sys
import time
from collections import defaultdict
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from lnhd_cli.fuzzy.engine import Engine  # noqa: E402
from lnhd_cli.fuzzy.interchange import Source, read_rule_base, write_rule_base  # noqa: E402
from lnhd_cli.fuzzy.interchange.crosscheck import (disagreement, fuzzylite_outputs,  # noqa: E402
                                                   have_octave, octave_outputs, random_rule_base,
                                                   sample_inputs)
from lnhd_cli.experiments.results import Block, write_results  # noqa: E402

SOURCES = ["benchmarks/interchange.py", "lnhd_cli/fuzzy/interchange/crosscheck.py",
           "lnhd_cli/fuzzy/interchange/fll.py", "lnhd_cli/fuzzy/interchange/fis.py"]
TOOLS = {"octave": "Octave", "fuzzylite": "pyfuzzylite"}


def random_cases(args, use_fuzzylite: bool) -> tuple[list, list]:
    """The random rule bases with lnhd's outputs (both round trips checked) and fuzzylite's."""
    rng = np.random.default_rng(args.seed)
    cases, rows = [], []
    for _ in range(args.cases):
        rule_base = random_rule_base(rng)
        x = sample_inputs(rule_base, rng, args.rows)
        ours = Engine(rule_base)(x)
        source = Source(rule_base, "<random>", "yaml")
        texts = {fmt: write_rule_base(source, fmt)[0] for fmt in ("fll", "fis")}
        for fmt, text in texts.items():
            back = Engine(read_rule_base(text, f"<{fmt}>", fmt).rule_base)(x)
            if not np.array_equal(ours, back, equal_nan=True):
                raise SystemExit(f"round trip through {fmt} changed the outputs:\n{rule_base.to_yaml()}")
        row = {"defuzzifier": rule_base.inference.defuzzifier, "rule_base": rule_base, "ours": ours}
        if use_fuzzylite:
            row["fuzzylite"] = fuzzylite_outputs(texts["fll"], x)
        cases.append((texts["fis"], x, rule_base.inference.resolution))
        rows.append(row)
    return cases, rows


def agreement(rows: list, tool: str) -> dict:
    """Per defuzzifier: the largest |difference| / output range, rows beyond 1 %, rows
    compared; and the rows with a value from one side only."""
    worst, beyond, counted = defaultdict(float), defaultdict(int), defaultdict(int)
    only_theirs = only_ours = 0
    for row in rows:
        rule_base, ours, theirs = row["rule_base"], row["ours"], row[tool]
        error, theirs_only, ours_only = disagreement(rule_base, ours, theirs)
        name = row["defuzzifier"]
        worst[name] = max(worst[name], error)
        lo, hi = rule_base.output.range
        both = ~np.isnan(ours) & ~np.isnan(theirs)
        beyond[name] += int((np.abs(ours[both] - theirs[both]) > 0.01 * (hi - lo)).sum())
        counted[name] += int(both.sum())
        only_theirs += theirs_only
        only_ours += ours_only
    print(f"{tool}: by defuzzifier, largest |difference| / output range and rows beyond 1 %:")
    for name in sorted(worst):
        print(f"  {name:9s} {100 * worst[name]:7.2f} %   {beyond[name]:4d} of {counted[name]} rows")
    print(f"  rows with a value only from {tool}: {only_theirs} (lnhd counts a firing strength "
          f"below 1e-12 as none); only from lnhd: {only_ours}")
    return {"worst": dict(worst), "beyond": dict(beyond), "counted": dict(counted),
            "only_theirs": only_theirs, "only_ours": only_ours}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=40)
    parser.add_argument("--rows", type=int, default=100)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--results", default=None, metavar="FILE",
                        help="write the figures as a results file (needs both tools)")
    args = parser.parse_args()
    try:
        import fuzzylite  # noqa: F401
        use_fuzzylite = True
    except ImportError:
        use_fuzzylite = False
        print("pyfuzzylite not installed: skipped")
    use_octave = have_octave()
    if not use_octave:
        print("octave with fuzzy-logic-toolkit not installed: skipped")
    if args.results and not (use_octave and use_fuzzylite):
        raise SystemExit("--results needs both pyfuzzylite and Octave's toolkit")
    cases, rows = random_cases(args, use_fuzzylite)
    print(f"{args.cases} random rule bases, {args.rows} rows each: YAML -> FLL -> YAML and "
          "YAML -> FIS -> YAML give identical lnhd outputs")
    if use_octave:
        start = time.perf_counter()
        for row, values in zip(rows, octave_outputs(cases)):
            row["octave"] = values
        print(f"octave: {time.perf_counter() - start:.0f} s")
    found = {tool: agreement(rows, tool) for tool in ("fuzzylite", "octave") if tool in rows[0]}
    examples = octave_examples(args.rows) if use_octave else []
    if args.results:
        write_interchange_results(args, found, examples)


def octave_examples(rows: int) -> list[dict]:
    """Octave's toolkit's own .fis files: each output lnhd converts, against Octave's evalfis."""
    from glob import glob

    from lnhd_cli.errors import InputError

    files = sorted(glob("/usr/share/octave/packages/fuzzy-logic-toolkit-*/*.fis"))
    print(f"Octave's own example files ({len(files)}), {rows} rows each:")
    found = []
    for path in files:
        text = open(path).read()
        outputs = re.findall(r"\[Output\d+\]\s*Name\s*=\s*'([^']*)'", text)
        for column, name in enumerate(outputs):
            file = path.rsplit('/', 1)[-1]
            try:
                source = read_rule_base(text, path, "fis",
                                        output_variable=name if len(outputs) > 1 else None)
            except InputError as exc:
                print(f"  {file:28s} {name:16s} refused: {exc.message}")
                found.append({"file": file, "output": name, "refused": exc.message})
                continue
            rule_base = source.rule_base
            x = sample_inputs(rule_base, np.random.default_rng(0), rows)
            theirs = octave_outputs([(text, x, rule_base.inference.resolution)])[0]
            theirs = theirs.reshape(len(x), -1)[:, column]
            error, _, _ = disagreement(rule_base, Engine(rule_base)(x), theirs)
            noted = " (warned: " + "; ".join(w.split(": ", 1)[1][:60] + "..." for w in source.warnings) \
                + ")" if source.warnings else ""
            print(f"  {file:28s} {name:16s} largest |difference| / range "
                  f"{100 * error:6.2f} %{noted}")
            found.append({"file": file, "output": name, "error": error,
                          "warned": bool(source.warnings)})
    return found


def interchange_blocks(args, found: dict, examples: list[dict]) -> list[Block]:
    """The round trips, the agreement per defuzzifier with each tool, Octave's own files."""
    names = sorted(set().union(*(f["worst"] for f in found.values())))
    table = ["| defuzzifier | " + " | ".join(f"{TOOLS[t]}: largest difference (% of range) | "
                                             f"{TOOLS[t]}: rows beyond 1 %" for t in TOOLS) + " |",
             "| --- |" + " --- |" * (2 * len(TOOLS))]
    for name in names:
        table.append(f"| {name} | " + " | ".join(
            f"{100 * found[t]['worst'][name]:.2f} | {found[t]['beyond'][name]} of "
            f"{found[t]['counted'][name]}" for t in TOOLS) + " |")
    rows = args.cases * args.rows
    only = "; ".join(f"{found[t]['only_theirs']} of {rows} rows have a value only from "
                     f"{TOOLS[t]}, {found[t]['only_ours']} only from lnhd" for t in TOOLS)
    trips = (f"On {args.cases} random rule bases x {args.rows} rows (seed {args.seed}) both round "
             "trips (YAML -> FLL -> YAML, YAML -> .fis -> YAML) give identical lnhd outputs.")
    files = ["| Octave's file | output | largest difference (% of range) | lnhd warns |",
             "| --- | --- | --- | --- |"]
    files += [f"| `{e['file']}` | {e['output']} | " + (
        f"{100 * e['error']:.2f} | {'yes' if e['warned'] else 'no'} |" if "error" in e
        else f"refused: {e['refused']} | - |") for e in examples]
    return [Block("round-trips", trips), Block("agreement", "\n".join(table) + f"\n\n{only}."),
            Block("octave-examples", "\n".join(files))]


def octave_toolkit() -> str:
    """The toolkit's folder name, which carries its version."""
    from glob import glob

    return ", ".join(Path(p).name for p in sorted(glob("/usr/share/octave/packages/fuzzy-logic-toolkit-*")))


def write_interchange_results(args, found: dict, examples: list[dict]) -> None:
    import fuzzylite

    given = [f"--{k} {v}" for k, v, default in (("cases", args.cases, 40), ("rows", args.rows, 100),
                                                ("seed", args.seed, 1)) if v != default]
    command = " ".join(["python benchmarks/interchange.py", *given, "--results", args.results])
    write_results(args.results, "interchange", command, interchange_blocks(args, found, examples),
                  options={"cases": args.cases, "rows": args.rows, "seed": args.seed,
                           "pyfuzzylite": fuzzylite.__version__, "octave": octave_toolkit()},
                  sources=SOURCES, probes=("engine",), inputs=False,
                  title="lnhd convert judged by pyfuzzylite and Octave",
                  intro="Largest |difference| between lnhd's output and the tool's, as a share "
                        "of the output's range, and the rows that differ by more than 1 % of it.")


if __name__ == "__main__":
    main()
