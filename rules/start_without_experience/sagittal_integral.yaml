lnhd: 1
name: sagittal-integral+sagittal-integral-nfrb
kind: DR
source: fused
description: Uniform rule base fused from expert, demonstration with wavg.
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
- {if: {phase: Standing, IX: NM}, then: PM, dob: 0.5, meta: {sources: {expert: 1.0, demonstration: 0.0}, op: wavg, conflict: [ZE], before: {expert: PM 1, demonstration: ZE 0.177938}}}
- {if: {phase: Standing, IX: NS}, then: PS, dob: 0.5, meta: {sources: {expert: 1.0, demonstration: 0.0}, op: wavg, conflict: [NS], before: {expert: PS 1, demonstration: NS 0.865476}}}
- {if: {phase: Standing, IX: ZE}, then: ZE, dob: 1.0, meta: {sources: {expert: 1.0, demonstration: 1.0}, op: wavg, before: {expert: ZE 1, demonstration: ZE 1}}}
- {if: {phase: Standing, IX: PS}, then: NS, dob: 0.625, meta: {sources: {expert: 1.0, demonstration: 0.25}, op: wavg, conflict: [ZE], before: {expert: NS 1, demonstration: ZE 0.5 (completed)}}}
- {if: {phase: Standing, IX: PM}, then: NM, dob: 0.5, meta: {sources: {expert: 1.0, demonstration: 0.0}, op: wavg, conflict: [ZE], before: {expert: NM 1, demonstration: ZE 0.25 (completed)}}}
meta:
  fused_from: [expert, demonstration]
  op: wavg
  normalized: true
  conflicts: 4
  gaps: []
  filled: 0
