lnhd: 1
name: sagittal-phase+sagittal-phase-nfrb
kind: DR
source: fused
description: Uniform rule base fused from expert, demonstration with wavg.
inputs:
  phase:
    range: [-1.0, 1.0]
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
    terms:
      NB: tri(-0.015, -0.015, -0.01)
      NM: tri(-0.015, -0.01, -0.005)
      NS: tri(-0.01, -0.005, 0)
      ZE: tri(-0.005, 0, 0.005)
      PS: tri(0, 0.005, 0.01)
      PM: tri(0.005, 0.01, 0.015)
      PB: tri(0.01, 0.015, 0.015)
inference:
  and: min
  implication: min
  aggregation: max
  defuzzifier: wavg
  resolution: 201
  weights: multiply
rules:
- {if: {phase: Double}, then: ZE, dob: 0.7467331476416652, meta: {sources: {expert: 1.0, demonstration: 0.493466295283}, op: wavg, before: {expert: ZE 1, demonstration: ZE 0.493466}}}
- {if: {phase: Early}, then: PS, dob: 0.5, meta: {sources: {expert: 1.0, demonstration: 0.0}, op: wavg, conflict: [NS], before: {expert: PS 1, demonstration: NS 0.731844}}}
- {if: {phase: Mid}, then: ZE, dob: 0.75, meta: {sources: {expert: 1.0, demonstration: 0.5}, op: wavg, conflict: [NS], before: {expert: ZE 1, demonstration: NS 1}}}
- {if: {phase: Late}, then: NS, dob: 0.7390362195902664, meta: {sources: {expert: 1.0, demonstration: 0.478072439181}, op: wavg, conflict: [ZE], before: {expert: NS 1, demonstration: ZE 0.956145}}}
- {if: {phase: End}, then: ZE, dob: 0.7841118283339754, meta: {sources: {expert: 1.0, demonstration: 0.568223656668}, op: wavg, before: {expert: ZE 1, demonstration: ZE 0.568224}}}
meta:
  fused_from: [expert, demonstration]
  op: wavg
  normalized: true
  conflicts: 3
  gaps: []
  filled: 0
