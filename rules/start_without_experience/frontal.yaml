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
- {if: {Y: NM, DY: NM}, then: NM, dob: 0.5463568338720923, meta: {sources: {expert: 1.0, demonstration: 0.092713667744}, op: wavg, before: {expert: NM 1, demonstration: NM 0.0927137}}}
- {if: {Y: NM, DY: NS}, then: NM, dob: 0.5184461340714823, meta: {sources: {expert: 1.0, demonstration: 0.036892268143}, op: wavg, before: {expert: NM 1, demonstration: NM 0.0368923}}}
- {if: {Y: NM, DY: ZE}, then: NM, dob: 0.6663057965290502, meta: {sources: {expert: 1.0, demonstration: 0.332611593058}, op: wavg, before: {expert: NM 1, demonstration: NM 0.332612}}}
- {if: {Y: NM, DY: PS}, then: NM, dob: 0.524864577885539, meta: {sources: {expert: 1.0, demonstration: 0.049729155771}, op: wavg, before: {expert: NM 1, demonstration: NM 0.0497292 (completed)}}}
- {if: {Y: NM, DY: PM}, then: NM, dob: 0.5011234451092015, meta: {sources: {expert: 1.0, demonstration: 0.002246890218}, op: wavg, conflict: [NS], before: {expert: NM 1, demonstration: NS 0.00449378}}}
- {if: {Y: NS, DY: NM}, then: NS, dob: 0.526057752317281, meta: {sources: {expert: 1.0, demonstration: 0.052115504635}, op: wavg, before: {expert: NS 1, demonstration: NS 0.0521155}}}
- {if: {Y: NS, DY: NS}, then: NS, dob: 0.5185221892941062, meta: {sources: {expert: 1.0, demonstration: 0.037044378588}, op: wavg, before: {expert: NS 1, demonstration: NS 0.0370444}}}
- {if: {Y: NS, DY: ZE}, then: NS, dob: 0.5660634786286297, meta: {sources: {expert: 1.0, demonstration: 0.132126957257}, op: wavg, before: {expert: NS 1, demonstration: NS 0.132127}}}
- {if: {Y: NS, DY: PS}, then: NS, dob: 0.5077772487572547, meta: {sources: {expert: 1.0, demonstration: 0.015554497515}, op: wavg, before: {expert: NS 1, demonstration: NS 0.0155545}}}
- {if: {Y: NS, DY: PM}, then: NS, dob: 0.5062523647220524, meta: {sources: {expert: 1.0, demonstration: 0.012504729444}, op: wavg, before: {expert: NS 1, demonstration: NS 0.0125047}}}
- {if: {Y: ZE, DY: NM}, then: ZE, dob: 0.5320703916545965, meta: {sources: {expert: 1.0, demonstration: 0.064140783309}, op: wavg, before: {expert: ZE 1, demonstration: ZE 0.0641408}}}
- {if: {Y: ZE, DY: NS}, then: ZE, dob: 0.5143359534981153, meta: {sources: {expert: 1.0, demonstration: 0.028671906996}, op: wavg, before: {expert: ZE 1, demonstration: ZE 0.0286719}}}
- {if: {Y: ZE, DY: ZE}, then: ZE, dob: 1.0, meta: {sources: {expert: 1.0, demonstration: 1.0}, op: wavg, before: {expert: ZE 1, demonstration: ZE 1}}}
- {if: {Y: ZE, DY: PS}, then: ZE, dob: 0.5090655705275146, meta: {sources: {expert: 1.0, demonstration: 0.018131141055}, op: wavg, before: {expert: ZE 1, demonstration: ZE 0.0181311}}}
- {if: {Y: ZE, DY: PM}, then: ZE, dob: 0.5169943617012668, meta: {sources: {expert: 1.0, demonstration: 0.033988723403}, op: wavg, before: {expert: ZE 1, demonstration: ZE 0.0339887}}}
- {if: {Y: PS, DY: NM}, then: PS, dob: 0.5072407064379391, meta: {sources: {expert: 1.0, demonstration: 0.014481412876}, op: wavg, before: {expert: PS 1, demonstration: PS 0.0144814}}}
- {if: {Y: PS, DY: NS}, then: PS, dob: 0.5021735604381012, meta: {sources: {expert: 1.0, demonstration: 0.004347120876}, op: wavg, before: {expert: PS 1, demonstration: PS 0.00434712}}}
- {if: {Y: PS, DY: ZE}, then: PS, dob: 0.5598317657871398, meta: {sources: {expert: 1.0, demonstration: 0.119663531574}, op: wavg, before: {expert: PS 1, demonstration: PS 0.119664}}}
- {if: {Y: PS, DY: PS}, then: PS, dob: 0.5142146296814084, meta: {sources: {expert: 1.0, demonstration: 0.028429259363}, op: wavg, before: {expert: PS 1, demonstration: PS 0.0284293}}}
- {if: {Y: PS, DY: PM}, then: PS, dob: 0.5217411618137651, meta: {sources: {expert: 1.0, demonstration: 0.043482323628}, op: wavg, before: {expert: PS 1, demonstration: PS 0.0434823}}}
- {if: {Y: PM, DY: NM}, then: PM, dob: 0.501176783359505, meta: {sources: {expert: 1.0, demonstration: 0.002353566719}, op: wavg, conflict: [PS], before: {expert: PM 1, demonstration: PS 0.00470713 (completed)}}}
- {if: {Y: PM, DY: NS}, then: PM, dob: 0.5317471411518699, meta: {sources: {expert: 1.0, demonstration: 0.063494282304}, op: wavg, before: {expert: PM 1, demonstration: PM 0.0634943 (completed)}}}
- {if: {Y: PM, DY: ZE}, then: PM, dob: 0.6847310965517794, meta: {sources: {expert: 1.0, demonstration: 0.369462193104}, op: wavg, before: {expert: PM 1, demonstration: PM 0.369462}}}
- {if: {Y: PM, DY: PS}, then: PM, dob: 0.5183713954259876, meta: {sources: {expert: 1.0, demonstration: 0.036742790852}, op: wavg, before: {expert: PM 1, demonstration: PM 0.0367428}}}
- {if: {Y: PM, DY: PM}, then: PM, dob: 0.5710567945488635, meta: {sources: {expert: 1.0, demonstration: 0.142113589098}, op: wavg, before: {expert: PM 1, demonstration: PM 0.142114}}}
meta:
  fused_from: [expert, demonstration]
  op: wavg
  normalized: true
  conflicts: 2
  gaps: []
  filled: 0
