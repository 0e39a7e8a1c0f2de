# Expert integral rules, frontal plane: written from the physics before any tuning,
# and left untuned (issue 15; docs/learning.md, "Leaky integrals").
#
# IY is the leaky integral of the ZMP error (time constant 1 s, so it reads as the
# error of about the last second). While the robot stands, a ZMP that has stayed
# to the right of the reference (IY negative) is a static offset: move the hip to the left (sway positive),
# as much as the offset (a static hip shift moves the ZMP the same way in the end).
# The rules fire only while standing (phase is Standing), so they leave the walk
# itself to the error map and the phase rules.
lnhd: 1
name: frontal-integral
kind: DR
source: expert
description: Integral rules, frontal plane (expert's, untuned), while standing.
inputs:
  phase:
    range: [-1, 1]
    terms: {Standing: 'tri(-1.5, -1, -0.5)'}
  IY:
    range: [-0.015, 0.015]
    unit: m s
    terms: [NM, NS, ZE, PS, PM]
outputs:
  sway:
    range: [-0.015, 0.015]
    unit: m
    terms: [NM, NS, ZE, PS, PM]
inference:
  defuzzifier: wavg
rules:
  - IF phase is Standing AND IY is NM THEN sway is PM
  - IF phase is Standing AND IY is NS THEN sway is PS
  - IF phase is Standing AND IY is ZE THEN sway is ZE
  - IF phase is Standing AND IY is PS THEN sway is NS
  - IF phase is Standing AND IY is PM THEN sway is NM
