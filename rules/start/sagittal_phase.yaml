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
- {if: {phase: Double}, then: PB, dob: 0.6453201169405128, meta: {sources: {expert: 0.0, experience: 0.860426822587}, op: wavg, conflict: [ZE], before: {expert: ZE 1, experience: PB 0.860427}}}
- {if: {phase: Early}, then: PS, dob: 1.0, meta: {sources: {expert: 1.0, experience: 1.0}, op: wavg, before: {expert: PS 1, experience: PS 1}}}
- {if: {phase: Mid}, then: PS, dob: 0.8645615338060259, meta: {sources: {expert: 0.5, experience: 0.986082045075}, op: wavg, conflict: [ZE], before: {expert: ZE 1, experience: PS 0.986082}}}
- {if: {phase: Late}, then: PM, dob: 0.7400002334556854, meta: {sources: {expert: 0.0, experience: 0.986666977941}, op: wavg, conflict: [NS], before: {expert: NS 1, experience: PM 0.986667}}}
- {if: {phase: End}, then: PB, dob: 0.5201201615805433, meta: {sources: {expert: 0.0, experience: 0.693493548774}, op: wavg, conflict: [ZE], before: {expert: ZE 1, experience: PB 0.693494}}}
meta:
  fused_from: [expert, experience]
  op: wavg
  normalized: true
  conflicts: 4
  gaps: []
  filled: 0
