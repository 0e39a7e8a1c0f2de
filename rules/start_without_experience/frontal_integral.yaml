lnhd: 1
name: frontal-integral+frontal-integral-nfrb
kind: DR
source: fused
description: Uniform rule base fused from expert, demonstration with wavg.
inputs:
  phase:
    range: [-1.0, 1.0]
    terms:
      Standing: tri(-1.5, -1, -0.5)
  IY:
    range: [-0.015, 0.015]
    unit: m s
    terms:
      NM: tri(-0.015, -0.015, -0.0075)
      NS: tri(-0.015, -0.0075, 0)
      ZE: tri(-0.0075, 0, 0.0075)
      PS: tri(0, 0.0075, 0.015)
      PM: tri(0.0075, 0.015, 0.015)
outputs:
  sway:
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
- {if: {phase: Standing, IY: NM}, then: PM, dob: 0.5, meta: {sources: {expert: 1.0, demonstration: 0.0}, op: wavg, conflict: [ZE], before: {expert: PM 1, demonstration: ZE 0.25 (completed)}}}
- {if: {phase: Standing, IY: NS}, then: PS, dob: 0.625, meta: {sources: {expert: 1.0, demonstration: 0.25}, op: wavg, conflict: [ZE], before: {expert: PS 1, demonstration: ZE 0.5 (completed)}}}
- {if: {phase: Standing, IY: ZE}, then: ZE, dob: 1.0, meta: {sources: {expert: 1.0, demonstration: 1.0}, op: wavg, before: {expert: ZE 1, demonstration: ZE 1}}}
- {if: {phase: Standing, IY: PS}, then: NS, dob: 0.5, meta: {sources: {expert: 1.0, demonstration: 0.0}, op: wavg, conflict: [PS], before: {expert: NS 1, demonstration: PS 0.00407221}}}
- {if: {phase: Standing, IY: PM}, then: NM, dob: 0.5, meta: {sources: {expert: 1.0, demonstration: 0.0}, op: wavg, conflict: [PS], before: {expert: NM 1, demonstration: PS 0.00203611 (completed)}}}
meta:
  fused_from: [expert, demonstration]
  op: wavg
  normalized: true
  conflicts: 4
  gaps: []
  filled: 0
