# Expert balance rules, frontal plane (first draft: the expert's own words).
#
# Y is the ZMP error y_zmp - y_zmp_desired, DY its change over one control
# period; the output is the lateral trunk / hip swing. Same sign convention as
# the sagittal rules (ZMP too far left -> swing left), for the same
# non-minimum-phase reason. Written as a table with degrees of belief.
lnhd: 1
name: frontal-balance-draft
kind: DR
source: expert
description: Intuitive balancing knowledge, frontal plane (expert's first draft).
inputs:
  Y:
    range: [-0.04, 0.04]
    unit: m
    terms: [NM, NS, ZE, PS, PM]
  DY:
    range: [-0.02, 0.02]
    unit: m
    terms: [NM, NS, ZE, PS, PM]
outputs:
  sway:
    range: [-0.008, 0.008]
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
    - [NM, NM, NM, NS, ZE]   # Y is NM
    - [NM, NS, NS, ZE, PS]   # Y is NS
    - [NS, NS, ZE, PS, PS]   # Y is ZE
    - [NS, ZE, PS, PS, PM]   # Y is PS
    - [ZE, PS, PM, PM, PM]   # Y is PM
  dob_table:
    - [1.0, 1.0, 0.9, 0.8, 0.7]
    - [1.0, 1.0, 0.9, 0.8, 0.7]
    - [0.8, 0.8, 1.0, 0.8, 0.8]
    - [0.7, 0.8, 0.9, 1.0, 1.0]
    - [0.7, 0.8, 0.9, 1.0, 1.0]
