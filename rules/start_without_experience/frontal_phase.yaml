lnhd: 1
name: frontal-phase+frontal-phase-nfrb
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
  sway:
    range: [-0.015, 0.015]
    unit: m
    mirror: foot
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
- {if: {phase: Double}, then: ZE, dob: 0.555310178586852, meta: {sources: {expert: 1.0, demonstration: 0.110620357174}, op: wavg, conflict: [PS], before: {expert: ZE 1, demonstration: PS 0.221241}}}
- {if: {phase: Early}, then: PM, dob: 0.5, meta: {sources: {expert: 1.0, demonstration: 0.0}, op: wavg, conflict: [NM], before: {expert: PM 1, demonstration: NM 0.519762}}}
- {if: {phase: Mid}, then: PM, dob: 0.5, meta: {sources: {expert: 1.0, demonstration: 0.0}, op: wavg, conflict: [NM], before: {expert: PM 1, demonstration: NM 1}}}
- {if: {phase: Late}, then: PS, dob: 0.5, meta: {sources: {expert: 1.0, demonstration: 0.0}, op: wavg, conflict: [NM], before: {expert: PS 1, demonstration: NM 0.891081}}}
- {if: {phase: End}, then: ZE, dob: 0.6104747979503474, meta: {sources: {expert: 1.0, demonstration: 0.220949595901}, op: wavg, conflict: [NS], before: {expert: ZE 1, demonstration: NS 0.441899}}}
meta:
  fused_from: [expert, demonstration]
  op: wavg
  normalized: true
  conflicts: 5
  gaps: []
  filled: 0
