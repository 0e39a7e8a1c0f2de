# Expert gait-phase rules, frontal plane: a FIRST DRAFT, written from intuition
# about walking before any tuning on the robot (and left untuned: the learner
# starts from it, fused with the data).
# The output's words were widened to seven terms, 5 mm apart, over its whole range
# (issue 15), so that rules from data can say what the robot did up to +-15 mm; the
# draft's rules keep their words (PS now 5 mm where it was 4, PM 10 where it was 8).
#
# The rules are written for a step on the LEFT foot (sway positive: hip to the
# left, towards the support foot); `mirror: foot` makes the controller reflect
# them on steps on the right foot.
# - Both feet down at the start of a step: the weight is moving over to the new
#   support foot; leave it alone.
# - In single support the ZMP tends to stay short of the support foot, on the
#   inside: shift the hip towards the support foot, most in early and mid
#   single support, less as the next step nears.
# - Standing: no phase rule (the integral rules, frontal_integral_expert.yaml,
#   take the standing offset).
# These rules add to the error map's hip shift (rules/frontal_expert.yaml).
lnhd: 1
name: frontal-phase
kind: DR
source: expert
description: Gait-phase rules, frontal plane (expert's draft, untuned; written for the left foot).
inputs:
  phase:
    range: [-1, 1]
    terms:
      Double: tri(-0.25, 0, 0.25)
      Early: tri(0, 0.25, 0.5)
      Mid: tri(0.25, 0.5, 0.75)
      Late: tri(0.5, 0.75, 1)
      End: tri(0.75, 1, 1.25)
outputs:
  sway:
    range: [-0.015, 0.015]
    unit: m
    mirror: foot
    terms: [NB, NM, NS, ZE, PS, PM, PB]   # 5 mm apart over the range
inference:
  defuzzifier: wavg
rules:
  - IF phase is Double THEN sway is ZE
  - IF phase is Early THEN sway is PM
  - IF phase is Mid THEN sway is PM
  - IF phase is Late THEN sway is PS
  - IF phase is End THEN sway is ZE
