"""Cross-check `lnhd convert` against pyfuzzylite and Octave's fuzzy-logic-toolkit.

Random rule bases (every shape and inference option FLL and .fis share, Takagi-Sugeno
linear outputs among them) are written as FLL and .fis; pyfuzzylite and Octave evaluate
them on inputs inside the ranges, and their outputs are compared with lnhd's engine. Also checks that
reading each written file back gives identical lnhd outputs, and runs Octave's own
example .fis files through both.

    pip install --no-deps pyfuzzylite        # pyfuzzylite 8 declares numpy<2; it runs on numpy 2
    apt-get install -y octave octave-fuzzy-logic-toolkit
    python benchmarks/interchange.py [--cases 40] [--rows 100] [--seed 1]

Octave's evalfis is slow (about 70 ms a row on 2 cores): 40 cases of 100 rows take
about 5 minutes. Either tool missing is reported and skipped.
"""

from __future__ import annotations

import argparse
import re
import time
from collections import defaultdict

import numpy as np

from lnhd_cli.fuzzy.engine import Engine
from lnhd_cli.fuzzy.interchange import Source, read_rule_base, write_rule_base
from lnhd_cli.fuzzy.interchange.crosscheck import (disagreement, fuzzylite_outputs, have_octave,
                                                   octave_outputs, random_rule_base, sample_inputs)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=40)
    parser.add_argument("--rows", type=int, default=100)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    try:
        import fuzzylite  # noqa: F401
        use_fuzzylite = True
    except ImportError:
        use_fuzzylite = False
        print("pyfuzzylite not installed: skipped")
    use_octave = have_octave()
    if not use_octave:
        print("octave with fuzzy-logic-toolkit not installed: skipped")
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
    print(f"{args.cases} random rule bases, {args.rows} rows each: YAML -> FLL -> YAML and "
          "YAML -> FIS -> YAML give identical lnhd outputs")
    if use_octave:
        start = time.perf_counter()
        for row, values in zip(rows, octave_outputs(cases)):
            row["octave"] = values
        print(f"octave: {time.perf_counter() - start:.0f} s")
    for tool in ("fuzzylite", "octave"):
        if tool not in rows[0]:
            continue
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
    if use_octave:
        octave_examples(args.rows)

def octave_examples(rows: int) -> None:
    """Octave's toolkit's own .fis files: each output lnhd converts, against Octave's evalfis."""
    from glob import glob

    from lnhd_cli.errors import InputError

    files = sorted(glob("/usr/share/octave/packages/fuzzy-logic-toolkit-*/*.fis"))
    print(f"Octave's own example files ({len(files)}), {rows} rows each:")
    for path in files:
        text = open(path).read()
        outputs = re.findall(r"\[Output\d+\]\s*Name\s*=\s*'([^']*)'", text)
        for column, name in enumerate(outputs):
            try:
                source = read_rule_base(text, path, "fis",
                                        output_variable=name if len(outputs) > 1 else None)
            except InputError as exc:
                print(f"  {path.rsplit('/', 1)[-1]:28s} {name:16s} refused: {exc.message}")
                continue
            rule_base = source.rule_base
            x = sample_inputs(rule_base, np.random.default_rng(0), rows)
            theirs = octave_outputs([(text, x, rule_base.inference.resolution)])[0]
            theirs = theirs.reshape(len(x), -1)[:, column]
            error, _, _ = disagreement(rule_base, Engine(rule_base)(x), theirs)
            noted = " (warned: " + "; ".join(w.split(": ", 1)[1][:60] + "..." for w in source.warnings) \
                + ")" if source.warnings else ""
            print(f"  {path.rsplit('/', 1)[-1]:28s} {name:16s} largest |difference| / range "
                  f"{100 * error:6.2f} %{noted}")


if __name__ == "__main__":
    main()
