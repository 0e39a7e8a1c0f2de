# Expert gait-phase rules, frontal plane: a FIRST DRAFT, written from intuition
# about walking before any tuning on the robot (and left untuned: the learner
# starts from it, fused with the demonstrator's data).
#
# The rules are written for a step on the LEFT foot (sway positive: hip to the
# left, towards the support foot); `mirror: foot` makes the controller reflect
# them on steps on the right foot.
# - Both feet down at the start of a step: the weight is moving over to the new
#   support foot; leave it alone.
# - In single support the ZMP tends to stay short of the support foot, on the
#   inside: shift the hip towards the support foot, most in early and mid
#   single support, less as the next step nears.
# - Standing: no phase correction.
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
      Standing: tri(-1.5, -1, -0.5)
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
    terms:
      ZE: tri(-0.004, 0, 0.004)
      PS: tri(0, 0.004, 0.008)
      PM: tri(0.004, 0.008, 0.012)
inference:
  defuzzifier: wavg
rules:
  - IF phase is Standing THEN sway is ZE
  - IF phase is Double THEN sway is ZE
  - IF phase is Early THEN sway is PM
  - IF phase is Mid THEN sway is PM
  - IF phase is Late THEN sway is PS
  - IF phase is End THEN sway is ZE
