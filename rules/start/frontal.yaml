lnhd: 1
name: frontal-balance+frontal-balance-nfrb
kind: DR
source: fused
description: Uniform rule base fused from expert, demonstration with wavg.
inputs:
  Y:
    range: [-0.015, 0.015]
    unit: m
    terms:
      NM: tri(-0.015, -0.015, -0.0075)
      NS: tri(-0.015, -0.0075, 0)
      ZE: tri(-0.0075, 0, 0.0075)
      PS: tri(0, 0.0075, 0.015)
      PM: tri(0.0075, 0.015, 0.015)
  DY:
    range: [-0.01, 0.01]
    unit: m
    terms:
      NM: tri(-0.01, -0.01, -0.005)
      NS: tri(-0.01, -0.005, 0)
      ZE: tri(-0.005, 0, 0.005)
      PS: tri(0, 0.005, 0.01)
      PM: tri(0.005, 0.01, 0.01)
outputs:
  sway:
    range: [-0.01, 0.01]
    unit: m
    terms:
      NM: tri(-0.01, -0.01, -0.005)
      NS: tri(-0.01, -0.005, 0)
      ZE: tri(-0.005, 0, 0.005)
      PS: tri(0, 0.005, 0.01)
      PM: tri(0.005, 0.01, 0.01)
inference:
  and: min
  implication: min
  aggregation: max
  defuzzifier: centroid
  resolution: 201
  weights: multiply
rules:
- {if: {Y: NM, DY: NM}, then: NM, dob: 0.5368587024880999, meta: {sources: {expert: 1.0, demonstration: 0.073717404976}, op: wavg, before: {expert: NM 1, demonstration: NM 0.0737174}}}
- {if: {Y: NM, DY: NS}, then: NM, dob: 0.5095530213072488, meta: {sources: {expert: 1.0, demonstration: 0.019106042614}, op: wavg, before: {expert: NM 1, demonstration: NM 0.019106}}}
- {if: {Y: NM, DY: ZE}, then: NM, dob: 0.6332689083231606, meta: {sources: {expert: 1.0, demonstration: 0.266537816646}, op: wavg, before: {expert: NM 1, demonstration: NM 0.266538}}}
- {if: {Y: NM, DY: PS}, then: NM, dob: 0.5170464290192414, meta: {sources: {expert: 1.0, demonstration: 0.034092858038}, op: wavg, before: {expert: NM 1, demonstration: NM 0.0340929 (completed)}}}
- {if: {Y: NM, DY: PM}, then: NM, dob: 0.5025711253071489, meta: {sources: {expert: 1.0, demonstration: 0.005142250614}, op: wavg, before: {expert: NM 1, demonstration: NM 0.00514225}}}
- {if: {Y: NS, DY: NM}, then: NS, dob: 0.5171511188364218, meta: {sources: {expert: 1.0, demonstration: 0.034302237673}, op: wavg, before: {expert: NS 1, demonstration: NS 0.0343022}}}
- {if: {Y: NS, DY: NS}, then: NS, dob: 0.5083120304621558, meta: {sources: {expert: 1.0, demonstration: 0.016624060924}, op: wavg, before: {expert: NS 1, demonstration: NS 0.0166241}}}
- {if: {Y: NS, DY: ZE}, then: NS, dob: 0.5305751040352391, meta: {sources: {expert: 1.0, demonstration: 0.06115020807}, op: wavg, before: {expert: NS 1, demonstration: NS 0.0611502}}}
- {if: {Y: NS, DY: PS}, then: NS, dob: 0.5024433762313455, meta: {sources: {expert: 1.0, demonstration: 0.004886752463}, op: wavg, before: {expert: NS 1, demonstration: NS 0.00488675}}}
- {if: {Y: NS, DY: PM}, then: NS, dob: 0.5016057762955193, meta: {sources: {expert: 1.0, demonstration: 0.003211552591}, op: wavg, before: {expert: NS 1, demonstration: NS 0.00321155}}}
- {if: {Y: ZE, DY: NM}, then: ZE, dob: 0.5138411673109285, meta: {sources: {expert: 1.0, demonstration: 0.027682334622}, op: wavg, before: {expert: ZE 1, demonstration: ZE 0.0276823}}}
- {if: {Y: ZE, DY: NS}, then: ZE, dob: 0.5087607326073453, meta: {sources: {expert: 1.0, demonstration: 0.017521465215}, op: wavg, before: {expert: ZE 1, demonstration: ZE 0.0175215}}}
- {if: {Y: ZE, DY: ZE}, then: ZE, dob: 1.0, meta: {sources: {expert: 1.0, demonstration: 1.0}, op: wavg, before: {expert: ZE 1, demonstration: ZE 1}}}
- {if: {Y: ZE, DY: PS}, then: ZE, dob: 0.5173054655003052, meta: {sources: {expert: 1.0, demonstration: 0.034610931001}, op: wavg, before: {expert: ZE 1, demonstration: ZE 0.0346109}}}
- {if: {Y: ZE, DY: PM}, then: ZE, dob: 0.5054833008095722, meta: {sources: {expert: 1.0, demonstration: 0.010966601619}, op: wavg, before: {expert: ZE 1, demonstration: ZE 0.0109666}}}
- {if: {Y: PS, DY: NM}, then: PS, dob: 0.5012923655892569, meta: {sources: {expert: 1.0, demonstration: 0.002584731179}, op: wavg, before: {expert: PS 1, demonstration: PS 0.00258473}}}
- {if: {Y: PS, DY: NS}, then: PS, dob: 0.5026966660057706, meta: {sources: {expert: 1.0, demonstration: 0.005393332012}, op: wavg, before: {expert: PS 1, demonstration: PS 0.00539333}}}
- {if: {Y: PS, DY: ZE}, then: PS, dob: 0.5291262259547073, meta: {sources: {expert: 1.0, demonstration: 0.058252451909}, op: wavg, before: {expert: PS 1, demonstration: PS 0.0582525}}}
- {if: {Y: PS, DY: PS}, then: PS, dob: 0.5023823182635295, meta: {sources: {expert: 1.0, demonstration: 0.004764636527}, op: wavg, before: {expert: PS 1, demonstration: PS 0.00476464}}}
- {if: {Y: PS, DY: PM}, then: PS, dob: 0.5156661767256048, meta: {sources: {expert: 1.0, demonstration: 0.031332353451}, op: wavg, before: {expert: PS 1, demonstration: PS 0.0313324}}}
- {if: {Y: PM, DY: NM}, then: PM, dob: 0.5051422506142977, meta: {sources: {expert: 1.0, demonstration: 0.010284501229}, op: wavg, before: {expert: PM 1, demonstration: PM 0.0102845}}}
- {if: {Y: PM, DY: NS}, then: PM, dob: 0.5171969505822845, meta: {sources: {expert: 1.0, demonstration: 0.034393901165}, op: wavg, before: {expert: PM 1, demonstration: PM 0.0343939 (completed)}}}
- {if: {Y: PM, DY: ZE}, then: PM, dob: 0.6337119976588128, meta: {sources: {expert: 1.0, demonstration: 0.267423995318}, op: wavg, before: {expert: PM 1, demonstration: PM 0.267424}}}
- {if: {Y: PM, DY: PS}, then: PM, dob: 0.5052936033118098, meta: {sources: {expert: 1.0, demonstration: 0.010587206624}, op: wavg, before: {expert: PM 1, demonstration: PM 0.0105872}}}
- {if: {Y: PM, DY: PM}, then: PM, dob: 0.5402090979148682, meta: {sources: {expert: 1.0, demonstration: 0.08041819583}, op: wavg, before: {expert: PM 1, demonstration: PM 0.0804182}}}
meta:
  fused_from: [expert, demonstration]
  op: wavg
  normalized: true
  conflicts: 0
  gaps: []
  filled: 0
