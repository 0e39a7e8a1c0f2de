lnhd: 1
name: sagittal-integral+sagittal-integral-nfrb
kind: DR
source: fused
description: Uniform rule base fused from expert, experience with wavg.
inputs:
  phase:
    range: [-1.0, 1.0]
    terms:
      Standing: tri(-1.5, -1, -0.5)
  IX:
    range: [-0.015, 0.015]
    unit: m s
    terms:
      NM: tri(-0.015, -0.015, -0.0075)
      NS: tri(-0.015, -0.0075, 0)
      ZE: tri(-0.0075, 0, 0.0075)
      PS: tri(0, 0.0075, 0.015)
      PM: tri(0.0075, 0.015, 0.015)
outputs:
  swing:
    range: [-0.015, 0.015]
    unit: m
    terms:
      NM: tri(-0.015, -0.015, -0.0075)
      NS: tri(-0.015, -0.0075, 0)
      ZE: tri(-0.0075, 0, 0.0075)
      PS: tri(0, 0.0075, 0.015)
      PM: tri(0.0075, 0.015, 0.015)
inference:
  and: min
  implication: min
  aggregation: max
  defuzzifier: wavg
  resolution: 201
  weights: multiply
rules:
- {if: {phase: Standing, IX: NM}, then: PM, dob: 0.26747651067912226, meta: {sources: {expert: 1.0, experience: 0.023302014239}, op: wavg, conflict: [PS], before: {expert: PM 1, experience: PS 0.046604 (completed)}}}
- {if: {phase: Standing, IX: NS}, then: PS, dob: 0.31990604271648915, meta: {sources: {expert: 1.0, experience: 0.093208056955}, op: wavg, before: {expert: PS 1, experience: PS 0.0932081}}}
- {if: {phase: Standing, IX: ZE}, then: PS, dob: 0.875, meta: {sources: {expert: 0.5, experience: 1.0}, op: wavg, conflict: [ZE], before: {expert: ZE 1, experience: PS 1}}}
- {if: {phase: Standing, IX: PS}, then: PS, dob: 0.375, meta: {sources: {expert: 0.0, experience: 0.5}, op: wavg, conflict: [NS], before: {expert: NS 1, experience: PS 0.5 (completed)}}}
- {if: {phase: Standing, IX: PM}, then: NM, dob: 0.25, meta: {sources: {expert: 1.0, experience: 0.0}, op: wavg, conflict: [PS], before: {expert: NM 1, experience: PS 0.25 (completed)}}}
meta:
  fused_from: [expert, experience]
  op: wavg
  normalized: true
  conflicts: 4
  gaps: []
  filled: 0
