"""lnhd convert on pyfuzzylite's own 61 example FLL files, judged by pyfuzzylite itself.

Each output of each file is read by lnhd (`--output-variable` picks it) and both
engines evaluate it on inputs inside the ranges; a file converts when every one
of its outputs does and agrees within 1 % of the output range. The others are
refused with the line of what does not convert.

    pip install --no-deps pyfuzzylite
    python benchmarks/fuzzylite_examples.py [--rows 200] [--verbose]
"""

from __future__ import annotations

import argparse
from collections import Counter

from lnhd_cli.fuzzy.interchange.crosscheck import fuzzylite_example, fuzzylite_examples

AGREE = 0.01  # of the output range


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", type=int, default=200)
    parser.add_argument("--verbose", action="store_true", help="print the warnings too")
    args = parser.parse_args()
    files = fuzzylite_examples()
    root = files[0].parents[len(files[0].relative_to(files[0].parents[0]).parts)]
    converted, outputs, agreed, reasons = 0, 0, 0, Counter()
    for path in files:
        results = fuzzylite_example(path, args.rows)
        name = str(path.relative_to(path.parents[0].parent.parent)) if False else \
            str(path).split("/examples/")[-1]
        good = [r for r in results if "error" in r and r["error"] <= AGREE and not r["only_ours"]]
        converted += len(good) == len(results)
        outputs += len(results)
        agreed += len(good)
        for r in results:
            if "refused" in r:
                reason = r["refused"].split(": ", 1)[-1]
                reasons[reason.split(":")[0][:60]] += 1
                print(f"{name:46s} {r['output']:14s} refused: {r['refused'].split('/examples/')[-1]}")
            else:
                print(f"{name:46s} {r['output']:14s} worst {100 * r['error']:6.3f} %  "
                      f"(value only from fuzzylite: {r['only_theirs']}, only from lnhd: {r['only_ours']})")
                if args.verbose:
                    for warning in r["warnings"]:
                        print(f"{'':61s} warning: {warning.split('/examples/')[-1]}")
    print(f"\n{converted} of {len(files)} files convert with every output within {100 * AGREE:g} % "
          f"of fuzzylite ({agreed} of {outputs} outputs); the rest are refused with their line")
    del root


if __name__ == "__main__":
    main()
