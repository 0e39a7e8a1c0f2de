# Indirect rules: how the biped's sagittal ZMP error responds to the hip swing.
# An expert's model, not a controller: IF state AND control THEN next state.
# Non-minimum-phase: swinging the hip forward by 1 cm moves the ZMP back about
# 6 cm at first (docs/biped.md, "The plant's sign"), so X_next falls as swing rises. At the
# ends of the range the error saturates, so several controls reach the same
# extreme term (plateaus that `lnhd invert` reports and resolves).
lnhd: 1
name: sagittal-model
kind: IR
source: expert
description: Expert's model of the ZMP response to the hip swing, sagittal plane.
inputs:
  X:
    range: [-0.06, 0.06]
    unit: m
    terms: [NM, NS, ZE, PS, PM]
  swing:
    range: [-0.01, 0.01]
    unit: m
    terms: [NM, NS, ZE, PS, PM]
outputs:
  X_next:
    range: [-0.06, 0.06]
    unit: m
    terms: [NM, NS, ZE, PS, PM]
table:
  rows: X
  cols: swing
  cells:
    # swing: NM  NS  ZE  PS  PM
    - [ZE, NS, NM, NM, NM]     # X is NM
    - [PS, ZE, NS, NM, NM]     # X is NS
    - [PM, PS, ZE, NS, NM]     # X is ZE
    - [PM, PM, PS, ZE, NS]     # X is PS
    - [PM, PM, PM, PS, ZE]     # X is PM
  dob_table:
    - [0.8, 0.9, 1.0, 0.7, 0.6]
    - [0.8, 0.9, 1.0, 0.9, 0.7]
    - [0.7, 0.9, 1.0, 0.9, 0.7]
    - [0.7, 0.9, 1.0, 0.9, 0.8]
    - [0.6, 0.7, 1.0, 0.9, 0.8]
