"""Remake rules/start/, the default LNHD start, and rules/start_without_experience/ (the
start for a robot other than the shipped biped), from the shipped expert rules and logs:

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
from lnhd_cli.knowledge.start import (DEFAULT_DATA, START_WITHOUT_EXPERIENCE, build_start,
                                      start_rule_bases)

rules = Path(__file__).resolve().parent
parts = build_start()
for part in parts:
    atomic_write(rules / "start" / f"{part.name}.yaml", part.ufrb.to_yaml())
    print(f"rules/start/{part.name}.yaml: {len(part.ufrb.rules)} rules, the expert's with the "
          f"{DEFAULT_DATA[part.name]}'s ({len(part.fusion['conflicts'])} conflicts resolved)")
# for any other robot: the experience is the shipped biped's, so every part is the expert's
# rules fused with the demonstrator's data
folder = Path(START_WITHOUT_EXPERIENCE).name
(rules / folder).mkdir(exist_ok=True)
for part, base in zip(parts, start_rule_bases(parts, "both")):
    atomic_write(rules / folder / f"{part.name}.yaml", base.to_yaml())
    print(f"rules/{folder}/{part.name}.yaml: {len(base.rules)} rules, the expert's with the "
          "demonstrator's")
