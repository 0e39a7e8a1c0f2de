# Expert balance rules, sagittal plane (the expert's first draft, before tuning on the robot).
#
# X is the ZMP error x_zmp - x_zmp_desired, DX its change over one control
# period. The biped is non-minimum-phase: moving the hip forward first moves the
# ZMP backward. So when the ZMP runs ahead (X positive) the rules swing the hip
# FORWARD (positive), which pulls the ZMP back at once; the naive opposite sign
# (ZMP ahead, hip back) makes the error grow and the robot fall (docs/biped.md).
lnhd: 1
name: sagittal-balance-draft
kind: DR
source: expert
description: Intuitive balancing knowledge, sagittal plane (expert's first draft).
inputs:
  X:
    range: [-0.06, 0.06]
    unit: m
    terms: [NM, NS, ZE, PS, PM]
  DX:
    range: [-0.02, 0.02]
    unit: m
    terms:
      NM: trap(-0.02, -0.02, -0.015, -0.008)
      NS: tri(-0.015, -0.008, 0)
      ZE: tri(-0.008, 0, 0.008)
      PS: tri(0, 0.008, 0.015)
      PM: trap(0.008, 0.015, 0.02, 0.02)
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
  resolution: 201
  weights: multiply
rules:
  - IF X is NM AND DX is NM THEN swing is NM
  - IF X is NM AND DX is NS THEN swing is NM
  - IF X is NM AND DX is ZE THEN swing is NM WITH 0.9
  - IF X is NM AND DX is PS THEN swing is NS WITH 0.8
  - IF X is NM AND DX is PM THEN swing is ZE WITH 0.7
  - IF X is NS AND DX is NM THEN swing is NM
  - IF X is NS AND DX is NS THEN swing is NS
  - IF X is NS AND DX is ZE THEN swing is NS WITH 0.9
  - IF X is NS AND DX is PS THEN swing is ZE WITH 0.8
  - IF X is NS AND DX is PM THEN swing is PS WITH 0.7
  - IF X is ZE AND DX is NM THEN swing is NS WITH 0.8
  - IF X is ZE AND DX is NS THEN swing is NS WITH 0.8
  - IF X is ZE AND DX is ZE THEN swing is ZE
  - IF X is ZE AND DX is PS THEN swing is PS WITH 0.8
  - IF X is ZE AND DX is PM THEN swing is PS WITH 0.8
  - IF X is PS AND DX is NM THEN swing is NS WITH 0.7
  - IF X is PS AND DX is NS THEN swing is ZE WITH 0.8
  - IF X is PS AND DX is ZE THEN swing is PS WITH 0.9
  - IF X is PS AND DX is PS THEN swing is PS
  - IF X is PS AND DX is PM THEN swing is PM
  - IF X is PM AND DX is NM THEN swing is ZE WITH 0.7
  - IF X is PM AND DX is NS THEN swing is PS WITH 0.8
  - IF X is PM AND DX is ZE THEN swing is PM WITH 0.9
  - IF X is PM AND DX is PS THEN swing is PM
  - IF X is PM AND DX is PM THEN swing is PM
