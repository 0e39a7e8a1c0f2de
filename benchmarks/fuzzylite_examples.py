"""lnhd convert on pyfuzzylite's own 61 example FLL files, judged by pyfuzzylite itself.

Each output of each file is read by lnhd (`--output-variable` picks it) and both
engines evaluate it on inputs inside the ranges; a file converts when every one
of its outputs does and agrees within 1 % of the output range. The others are
refused with the line of what does not convert.

    pip install --no-deps pyfuzzylite
    python benchmarks/fuzzylite_examples.py [--rows 200] [--verbose] [--results docs/results/fuzzylite_examples.md]

``--results FILE`` also writes the figures README.md quotes as a results file (docs/cli.md,
"Results files"), then ``python -m lnhd_cli.experiments.results refresh README.md docs/*.md``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from lnhd_cli.fuzzy.interchange.crosscheck import fuzzylite_example, fuzzylite_examples  # noqa: E402
from lnhd_cli.experiments.results import Block, write_results  # noqa: E402

AGREE = 0.01  # of the output range
SOURCES = ["benchmarks/fuzzylite_examples.py", "lnhd_cli/fuzzy/interchange/crosscheck.py",
           "lnhd_cli/fuzzy/interchange/fll.py"]


def _short(name: str, message: str) -> str:
    """A refusal without its file and without the list of what does convert."""
    line = message.split("/examples/")[-1]
    where, _, said = line.partition(": ")
    return f"line {where.split(':')[1]}: {said.split(': use ')[0]}"


def measured(rows: int, verbose: bool) -> dict:
    """Every file's outputs against fuzzylite (printed as they come) and the totals."""
    files = fuzzylite_examples()
    found = {"files": len(files), "converted": 0, "outputs": 0, "agreed": 0, "worst": 0.0,
             "refused": {}}
    for path in files:
        name = str(path).split("/examples/")[-1]
        results = fuzzylite_example(path, rows)
        good = [r for r in results if "error" in r and r["error"] <= AGREE and not r["only_ours"]]
        found["outputs"] += len(results)
        found["agreed"] += len(good)
        if len(good) == len(results):
            found["converted"] += 1
            found["worst"] = max([found["worst"], *(r["error"] for r in good)])
        else:
            first = next(r for r in results if r not in good)
            found["refused"][name] = (_short(name, first["refused"]) if "refused" in first
                                      else f"{100 * first['error']:.2f} % of the range apart")
        for r in results:
            if "refused" in r:
                print(f"{name:46s} {r['output']:16s} refused: {r['refused'].split('/examples/')[-1]}")
                continue
            print(f"{name:46s} {r['output']:16s} worst {100 * r['error']:6.3f} %  (a value only "
                  f"from fuzzylite: {r['only_theirs']} rows, only from lnhd: {r['only_ours']})")
            for warning in r["warnings"] if verbose else []:
                print(f"{'':63s} warning: {warning.split('/examples/')[-1]}")
    return found


def blocks(f: dict, rows: int) -> list[Block]:
    summary = (f"Of pyfuzzylite's own {f['files']} example files, {f['converted']} convert with "
               f"every output within {100 * f['worst']:.2f} % of fuzzylite's (the largest "
               f"difference, as a share of the output's range, on {rows} inputs per output); the other "
               f"{f['files'] - f['converted']} are refused at the line of what lnhd does not have.")
    table = ["| refused file | at |", "| --- | --- |"]
    table += [f"| `{name}` | {reason} |" for name, reason in f["refused"].items()]
    return [Block("summary", summary), Block("refused", "\n".join(table))]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", type=int, default=200)
    parser.add_argument("--verbose", action="store_true", help="print the warnings too")
    parser.add_argument("--results", default=None, metavar="FILE",
                        help="write the figures as a results file")
    args = parser.parse_args()
    f = measured(args.rows, args.verbose)
    print(f"\n{f['converted']} of {f['files']} files convert with every output within "
          f"{100 * AGREE:g} % of fuzzylite ({f['agreed']} of {f['outputs']} outputs); the rest "
          "are refused with their line")
    if args.results:
        import fuzzylite

        command = "python benchmarks/fuzzylite_examples.py" + (
            f" --rows {args.rows}" if args.rows != 200 else "") + f" --results {args.results}"
        write_results(args.results, "fuzzylite_examples", command, blocks(f, args.rows),
                      options={"rows": args.rows, "pyfuzzylite": fuzzylite.__version__},
                      sources=SOURCES, probes=("engine",), inputs=False,
                      title="lnhd convert on pyfuzzylite's example files",
                      intro="Each output of each file read by lnhd and evaluated by both "
                            "engines; a file converts when every output agrees within "
                            f"{100 * AGREE:g} % of its range.")


if __name__ == "__main__":
    main()
