lnhd: 1
name: sagittal-phase+sagittal-phase-nfrb
kind: DR
source: fused
description: Uniform rule base fused from expert, experience with wavg.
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
- {if: {phase: Double}, then: PB, dob: 0.49809704547289757, meta: {sources: {expert: 0.0, experience: 0.664129393964}, op: wavg, conflict: [ZE], before: {expert: ZE 1, experience: PB 0.664129}}}
- {if: {phase: Early}, then: PS, dob: 0.8626110129431248, meta: {sources: {expert: 1.0, experience: 0.816814683924}, op: wavg, before: {expert: PS 1, experience: PS 0.816815}}}
- {if: {phase: Mid}, then: PS, dob: 0.7671474746531945, meta: {sources: {expert: 0.5, experience: 0.856196632871}, op: wavg, conflict: [ZE], before: {expert: ZE 1, experience: PS 0.856197}}}
- {if: {phase: Late}, then: PM, dob: 0.75, meta: {sources: {expert: 0.0, experience: 1.0}, op: wavg, conflict: [NS], before: {expert: NS 1, experience: PM 1}}}
- {if: {phase: End}, then: PB, dob: 0.5299302879993686, meta: {sources: {expert: 0.0, experience: 0.706573717332}, op: wavg, conflict: [ZE], before: {expert: ZE 1, experience: PB 0.706574}}}
meta:
  fused_from: [expert, experience]
  op: wavg
  normalized: true
  conflicts: 4
  gaps: []
  filled: 0
