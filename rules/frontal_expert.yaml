# Expert balance rules, frontal plane: TUNED on the PyBullet biped.
#
# The expert's first words are in frontal_expert_draft.yaml. Tuning on the
# robot (lnhd simulate, default and payload scenarios) changed three things:
# - Y's range narrowed from +-4 cm to +-1.5 cm: the walking ZMP error is
#   mostly within +-1.5 cm, and the wide terms gave too little gain near zero;
# - DY's range narrowed to +-1 cm, and the consequent no longer depends on DY:
#   every DY dependence tried (either sign) made the error larger, because the
#   COP's change over one tick is dominated by touchdown spikes, not by a trend;
# - the sign is kept: ZMP to the left (Y positive) -> hip to the left (sway positive).
#   The plant is non-minimum-phase (docs/biped.md, "The plant's sign"); with the simulator's
#   0.2 s actuator lag this static map acts as a leaky integral of Y.
# Measured: docs/biped.md, "The controllers on the shipped scenarios" (lnhd simulate).
lnhd: 1
name: frontal-balance
kind: DR
source: expert
description: Balancing knowledge, frontal plane (expert's rules tuned on the robot).
inputs:
  Y:
    range: [-0.015, 0.015]
    unit: m
    terms: [NM, NS, ZE, PS, PM]
  DY:
    range: [-0.01, 0.01]
    unit: m
    terms: [NM, NS, ZE, PS, PM]
outputs:
  sway:
    range: [-0.01, 0.01]
    unit: m
    terms: [NM, NS, ZE, PS, PM]
inference:
  and: min
  implication: min
  aggregation: max
  defuzzifier: centroid
table:
  rows: Y
  cols: DY
  cells:
    #  DY: NM  NS  ZE  PS  PM
    - [NM, NM, NM, NM, NM]   # Y is NM
    - [NS, NS, NS, NS, NS]   # Y is NS
    - [ZE, ZE, ZE, ZE, ZE]   # Y is ZE
    - [PS, PS, PS, PS, PS]   # Y is PS
    - [PM, PM, PM, PM, PM]   # Y is PM
