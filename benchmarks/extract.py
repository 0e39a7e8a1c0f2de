"""Rows per second of `lnhd extract --method direct` on a 1,000,000-row numeric log,
side by side with the time numpy (and pandas, if installed) take just to read it.

    python benchmarks/extract.py [--rows 1000000]

Target: extraction within 3 times numpy's bare read of the same file.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent


def make_log(path: Path, rows: int) -> None:
    rng = np.random.default_rng(0)
    x = rng.uniform(-0.06, 0.06, rows)
    dx = rng.uniform(-0.02, 0.02, rows)
    swing = np.clip(0.12 * x + 0.25 * dx + rng.normal(0, 3e-4, rows), -0.01, 0.01)
    with open(path, "w") as handle:
        handle.write("# kind: DD\nX,DX,swing\n")
        np.savetxt(handle, np.column_stack([x, dx, swing]), delimiter=",", fmt="%.6g")


def best_of(fn, repeats=3):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", type=int, default=1_000_000)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        log = Path(tmp) / "big_dd.csv"
        make_log(log, args.rows)
        size_mb = log.stat().st_size / 1e6
        read_numpy = best_of(lambda: np.loadtxt(log, delimiter=",", skiprows=2))
        try:
            import pandas as pd
            read_pandas = best_of(lambda: pd.read_csv(log, comment="#"))
        except ImportError:
            read_pandas = None

        from lnhd_cli.artifacts import read_text
        from lnhd_cli.fuzzy.rulebase import load_rule_base
        from lnhd_cli.knowledge.extract import RuleExtractor
        from lnhd_cli.knowledge.logs import read_log

        schema = load_rule_base((ROOT / "rules/sagittal_expert.yaml").read_text())

        def library():
            text, name = read_text(str(log))
            RuleExtractor().fit(read_log(text, name, schema), schema).rule_base_.to_yaml()

        in_library = best_of(library)
        command = [sys.executable, "-m", "lnhd_cli", "--quiet", "extract", str(log), "--schema",
                   str(ROOT / "rules/sagittal_expert.yaml"), "-o", str(Path(tmp) / "nfrb.yaml")]
        whole = best_of(lambda: subprocess.run(command, check=True))
    print(f"log: {args.rows:,} rows, {size_mb:.1f} MB")
    print(f"{'what':44s} {'seconds':>8s} {'rows/s':>12s} {'x numpy read':>13s}")
    rows = [("numpy.loadtxt (bare read)", read_numpy)]
    if read_pandas is not None:
        rows.append(("pandas.read_csv (bare read)", read_pandas))
    rows += [("lnhd extract, in the library (read + rules)", in_library),
             ("lnhd extract, the whole command", whole)]
    for what, seconds in rows:
        print(f"{what:44s} {seconds:8.3f} {args.rows / seconds:12,.0f} {seconds / read_numpy:13.2f}")


if __name__ == "__main__":
    main()
