# Expert balance rules, sagittal plane: TUNED on the PyBullet biped.
#
# The expert's first words are in sagittal_expert_draft.yaml. Tuning on the
# robot (lnhd simulate, default and payload scenarios) changed three things:
# - X's range narrowed from +-6 cm to +-2.5 cm: the walking ZMP error is
#   mostly within +-2.5 cm, and the wide terms gave too little gain near zero;
# - DX's range narrowed to +-1 cm, and the consequent no longer depends on DX:
#   every DX dependence tried (either sign) made the error larger, because the
#   COP's change over one tick is dominated by touchdown spikes, not by a trend;
# - the sign is kept: ZMP ahead (X positive) -> hip forward (swing positive).
#   The plant is non-minimum-phase (docs/biped.md, "The plant's sign"); with the simulator's
#   0.2 s actuator lag this static map acts as a leaky integral of X.
# Measured: docs/biped.md, "The controllers on the shipped scenarios" (lnhd simulate).
lnhd: 1
name: sagittal-balance
kind: DR
source: expert
description: Balancing knowledge, sagittal plane (expert's rules tuned on the robot).
inputs:
  X:
    range: [-0.025, 0.025]
    unit: m
    terms: [NM, NS, ZE, PS, PM]
  DX:
    range: [-0.01, 0.01]
    unit: m
    terms: [NM, NS, ZE, PS, PM]
outputs:
  swing:
    range: [-0.01, 0.01]
    unit: m
    terms: [NM, NS, ZE, PS, PM]
inference:
  and: min
  implication: min
  aggregation: max
  defuzzifier: centroid
table:
  rows: X
  cols: DX
  cells:
    #  DX: NM  NS  ZE  PS  PM
    - [NM, NM, NM, NM, NM]   # X is NM
    - [NS, NS, NS, NS, NS]   # X is NS
    - [ZE, ZE, ZE, ZE, ZE]   # X is ZE
    - [PS, PS, PS, PS, PS]   # X is PS
    - [PM, PM, PM, PM, PM]   # X is PM
