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
- {if: {phase: Double}, then: ZE, dob: 0.7456183128308624, meta: {sources: {expert: 1.0, demonstration: 0.491236625662}, op: wavg, before: {expert: ZE 1, demonstration: ZE 0.491237}}}
- {if: {phase: Early}, then: PS, dob: 0.5, meta: {sources: {expert: 1.0, demonstration: 0.0}, op: wavg, conflict: [NM], before: {expert: PS 1, demonstration: NM 0.908312}}}
- {if: {phase: Mid}, then: ZE, dob: 0.6365520541227296, meta: {sources: {expert: 1.0, demonstration: 0.273104108245}, op: wavg, conflict: [NS], before: {expert: ZE 1, demonstration: NS 0.546208}}}
- {if: {phase: Late}, then: NS, dob: 0.75, meta: {sources: {expert: 1.0, demonstration: 0.5}, op: wavg, conflict: [ZE], before: {expert: NS 1, demonstration: ZE 1}}}
- {if: {phase: End}, then: ZE, dob: 0.7718519446324204, meta: {sources: {expert: 1.0, demonstration: 0.543703889265}, op: wavg, before: {expert: ZE 1, demonstration: ZE 0.543704}}}
meta:
  fused_from: [expert, demonstration]
  op: wavg
  normalized: true
  conflicts: 3
  gaps: []
  filled: 0
