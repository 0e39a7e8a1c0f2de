# Expert gait-phase rules, sagittal plane: a FIRST DRAFT, written from intuition
# about walking before any tuning on the robot (and left untuned: the learner
# starts from it, fused with the data).
# The output's words were widened to seven terms, 5 mm apart, over its whole range
# (issue 15), so that rules from data can say what the robot did up to +-15 mm; the
# draft's rules keep their words (PS now 5 mm where it was 4, PM 10 where it was 8).
#
# phase is the fraction of the current step: 0 when its double support begins,
# towards 1 when the next one begins; -1 while the robot stands.
# - Both feet down at the start of a step: the weight is still moving onto the
#   new foot; leave it alone.
# - Just after the swing foot lifts, the body lags behind the new support
#   foot: lean the hip a little forward.
# - Mid single support: the ZMP sits on the support foot; leave it alone.
# - Late in single support the body is about to fall onto the swing foot:
#   hold the hip back a little.
# - Standing: no phase rule (the integral rules, sagittal_integral_expert.yaml,
#   take the standing offset).
# These rules add to the error map's hip shift (rules/sagittal_expert.yaml).
lnhd: 1
name: sagittal-phase
kind: DR
source: expert
description: Gait-phase rules, sagittal plane (expert's draft, untuned).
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
  swing:
    range: [-0.015, 0.015]
    unit: m
    terms: [NB, NM, NS, ZE, PS, PM, PB]   # 5 mm apart over the range
inference:
  defuzzifier: wavg
rules:
  - IF phase is Double THEN swing is ZE
  - IF phase is Early THEN swing is PS
  - IF phase is Mid THEN swing is ZE
  - IF phase is Late THEN swing is NS
  - IF phase is End THEN swing is ZE
