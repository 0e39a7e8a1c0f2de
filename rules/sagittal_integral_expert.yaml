# Expert integral rules, sagittal plane: written from the physics before any tuning,
# and left untuned (issue 15; docs/learning.md, "Leaky integrals").
#
# IX is the leaky integral of the ZMP error (time constant 1 s, so it reads as the
# error of about the last second). While the robot stands, a ZMP that has stayed
# behind the reference (IX negative) is a static offset: move the hip forward (swing positive),
# as much as the offset (a static hip shift moves the ZMP the same way in the end).
# The rules fire only while standing (phase is Standing), so they leave the walk
# itself to the error map and the phase rules.
lnhd: 1
name: sagittal-integral
kind: DR
source: expert
description: Integral rules, sagittal plane (expert's, untuned), while standing.
inputs:
  phase:
    range: [-1, 1]
    terms: {Standing: 'tri(-1.5, -1, -0.5)'}
  IX:
    range: [-0.015, 0.015]
    unit: m s
    terms: [NM, NS, ZE, PS, PM]
outputs:
  swing:
    range: [-0.015, 0.015]
    unit: m
    terms: [NM, NS, ZE, PS, PM]
inference:
  defuzzifier: wavg
rules:
  - IF phase is Standing AND IX is NM THEN swing is PM
  - IF phase is Standing AND IX is NS THEN swing is PS
  - IF phase is Standing AND IX is ZE THEN swing is ZE
  - IF phase is Standing AND IX is PS THEN swing is NS
  - IF phase is Standing AND IX is PM THEN swing is NM
