lnhd: 1
name: frontal-phase+frontal-phase-nfrb
kind: DR
source: fused
description: Uniform rule base fused from expert, data with wavg.
inputs:
  phase:
    range: [-1.0, 1.0]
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
  and: min
  implication: min
  aggregation: max
  defuzzifier: wavg
  resolution: 201
  weights: multiply
rules:
- {if: {phase: Standing}, then: ZE, dob: 1.0, meta: {sources: {expert: 1.0, data: null}, op: kept, conflict: [PM]}}
- {if: {phase: Double}, then: ZE, dob: 1.0, meta: {sources: {expert: 1.0, data: null}, op: kept, conflict: [PM]}}
- {if: {phase: Early}, then: PM, dob: 0.9666666666666672, meta: {sources: {expert: 1.0, data: 0.933333333333}, op: wavg}}
- {if: {phase: Mid}, then: PM, dob: 1.0, meta: {sources: {expert: 1.0, data: null}, op: kept}}
- {if: {phase: Late}, then: PS, dob: 1.0, meta: {sources: {expert: 1.0, data: null}, op: kept}}
- {if: {phase: End}, then: ZE, dob: 1.0, meta: {sources: {expert: 1.0, data: null}, op: kept}}
meta:
  fused_from: [expert, data]
  op: wavg
  conflicts: 2
  gaps: []
  filled: 0
