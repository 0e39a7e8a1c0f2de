"""Remake rules/start/, the default LNHD start, from the shipped expert rules and log:

    python rules/make_start.py

Each file is the expert's rule base fused (weighted mean, alpha 0.5) with the rules
Wang-Mendel extraction finds in data/biped_demo_dd.csv; the same as, per part,

    lnhd extract data/biped_demo_dd.csv --schema rules/sagittal_phase_expert.yaml \\
      | lnhd fuse rules/sagittal_phase_expert.yaml - --op wavg --alpha 0.5
"""

from pathlib import Path

from lnhd_cli.artifacts import atomic_write
from lnhd_cli.knowledge.start import build_start

here = Path(__file__).resolve().parent / "start"
for part in build_start():
    atomic_write(here / f"{part.name}.yaml", part.ufrb.to_yaml())
    print(f"rules/start/{part.name}.yaml: {len(part.ufrb.rules)} rules "
          f"({len(part.fusion['conflicts'])} conflicts resolved)")
