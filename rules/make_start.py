"""Remake rules/start/, the default LNHD start, from the shipped expert rules and logs:

    python rules/make_start.py

Per part, the expert's rule base fused (normalized weighted mean) with the rules heuristic
extraction finds in the data that knows that part: the error maps with the demonstrator's
log (alpha 0.5), the phase and integral rules with lnhd's experience logs (alpha 0.25;
docs/learning.md, "The default start"). The same as, for example,

    lnhd extract data/experience/*_dd.csv --schema rules/sagittal_phase_expert.yaml \\
        --method heuristic | lnhd fuse rules/sagittal_phase_expert.yaml - --op wavg --alpha 0.25
"""

from pathlib import Path

from lnhd_cli.artifacts import atomic_write
from lnhd_cli.knowledge.start import DEFAULT_DATA, build_start

here = Path(__file__).resolve().parent / "start"
for part in build_start():
    atomic_write(here / f"{part.name}.yaml", part.ufrb.to_yaml())
    print(f"rules/start/{part.name}.yaml: {len(part.ufrb.rules)} rules, the expert's with the "
          f"{DEFAULT_DATA[part.name]}'s ({len(part.fusion['conflicts'])} conflicts resolved)")
