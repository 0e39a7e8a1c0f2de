lnhd: 1
name: frontal-phase+frontal-phase-nfrb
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
- {if: {phase: Double}, then: PS, dob: 0.40135872685012647, meta: {sources: {expert: 0.5, experience: 0.368478302467}, op: wavg, conflict: [ZE], before: {expert: ZE 1, experience: PS 0.368478}}}
- {if: {phase: Early}, then: PS, dob: 0.5545556587010615, meta: {sources: {expert: 0.5, experience: 0.572740878268}, op: wavg, conflict: [PM], before: {expert: PM 1, experience: PS 0.572741}}}
- {if: {phase: Mid}, then: NS, dob: 0.75, meta: {sources: {expert: 0.0, experience: 1.0}, op: wavg, conflict: [PM], before: {expert: PM 1, experience: NS 1}}}
- {if: {phase: Late}, then: NM, dob: 0.6575035401616827, meta: {sources: {expert: 0.0, experience: 0.876671386882}, op: wavg, conflict: [PS], before: {expert: PS 1, experience: NM 0.876671}}}
- {if: {phase: End}, then: NB, dob: 0.5531814647398494, meta: {sources: {expert: 0.0, experience: 0.73757528632}, op: wavg, conflict: [ZE], before: {expert: ZE 1, experience: NB 0.737575}}}
meta:
  fused_from: [expert, experience]
  op: wavg
  normalized: true
  conflicts: 5
  gaps: []
  filled: 0
