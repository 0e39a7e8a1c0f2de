lnhd: 1
name: sagittal-phase+sagittal-phase-nfrb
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
  swing:
    range: [-0.015, 0.015]
    unit: m
    terms:
      NS: tri(-0.008, -0.004, 0)
      ZE: tri(-0.004, 0, 0.004)
      PS: tri(0, 0.004, 0.008)
inference:
  and: min
  implication: min
  aggregation: max
  defuzzifier: wavg
  resolution: 201
  weights: multiply
rules:
- {if: {phase: Standing}, then: ZE, dob: 1.0, meta: {sources: {expert: 1.0, data: null}, op: kept, conflict: [NS]}}
- {if: {phase: Double}, then: ZE, dob: 0.9712902913432546, meta: {sources: {expert: 1.0, data: 0.942580582687}, op: wavg}}
- {if: {phase: Early}, then: PS, dob: 1.0, meta: {sources: {expert: 1.0, data: null}, op: kept, conflict: [NS]}}
- {if: {phase: Mid}, then: ZE, dob: 1.0, meta: {sources: {expert: 1.0, data: null}, op: kept, conflict: [NS]}}
- {if: {phase: Late}, then: NS, dob: 1.0, meta: {sources: {expert: 1.0, data: null}, op: kept, conflict: [ZE]}}
- {if: {phase: End}, then: ZE, dob: 0.9328172677608875, meta: {sources: {expert: 1.0, data: 0.865634535522}, op: wavg}}
meta:
  fused_from: [expert, data]
  op: wavg
  conflicts: 4
  gaps: []
  filled: 0
