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
from lnhd_cli.fuzzy.interchange.crosscheck import fuzzylite_example, fuzzylite_examples

AGREE = 0.01  # of the output range


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", type=int, default=200)
    parser.add_argument("--verbose", action="store_true", help="print the warnings too")
    args = parser.parse_args()
    files = fuzzylite_examples()
    converted = outputs = agreed = 0
    for path in files:
        name = str(path).split("/examples/")[-1]
        results = fuzzylite_example(path, args.rows)
        good = [r for r in results if "error" in r and r["error"] <= AGREE and not r["only_ours"]]
        converted += len(good) == len(results)
        outputs += len(results)
        agreed += len(good)
        for r in results:
            if "refused" in r:
                print(f"{name:46s} {r['output']:16s} refused: {r['refused'].split('/examples/')[-1]}")
                continue
            print(f"{name:46s} {r['output']:16s} worst {100 * r['error']:6.3f} %  (a value only "
                  f"from fuzzylite: {r['only_theirs']} rows, only from lnhd: {r['only_ours']})")
            for warning in r["warnings"] if args.verbose else []:
                print(f"{'':63s} warning: {warning.split('/examples/')[-1]}")
    print(f"\n{converted} of {len(files)} files convert with every output within {100 * AGREE:g} % "
          f"of fuzzylite ({agreed} of {outputs} outputs); the rest are refused with their line")


if __name__ == "__main__":
    main()
