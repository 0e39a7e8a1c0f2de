lnhd: 1
name: frontal-balance+frontal-balance-nfrb
kind: DR
source: fused
description: Uniform rule base fused from expert, data with wavg.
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
- {if: {Y: NM, DY: NM}, then: NM, dob: 0.800955380556863, meta: {sources: {expert: 1.0, data: 0.601910761114}, op: wavg}}
- {if: {Y: NM, DY: NS}, then: NM, dob: 0.7649101126828933, meta: {sources: {expert: 1.0, data: 0.529820225366}, op: wavg}}
- {if: {Y: NM, DY: ZE}, then: NM, dob: 0.8006032189171093, meta: {sources: {expert: 1.0, data: 0.601206437834}, op: wavg}}
- {if: {Y: NM, DY: PS}, then: NM, dob: 0.7671309179759491, meta: {sources: {expert: 1.0, data: 0.534261835952}, op: wavg}}
- {if: {Y: NM, DY: PM}, then: NM, dob: 1.0, meta: {sources: {expert: 1.0, data: null}, op: kept}}
- {if: {Y: NS, DY: NM}, then: NS, dob: 0.9448020738815778, meta: {sources: {expert: 1.0, data: 0.889604147763}, op: wavg}}
- {if: {Y: NS, DY: NS}, then: NS, dob: 0.7295569702731113, meta: {sources: {expert: 1.0, data: 0.459113940546}, op: wavg}}
- {if: {Y: NS, DY: ZE}, then: NS, dob: 0.8007887784754166, meta: {sources: {expert: 1.0, data: 0.601577556951}, op: wavg}}
- {if: {Y: NS, DY: PS}, then: NS, dob: 0.7612535845889623, meta: {sources: {expert: 1.0, data: 0.522507169178}, op: wavg}}
- {if: {Y: NS, DY: PM}, then: NS, dob: 1.0, meta: {sources: {expert: 1.0, data: null}, op: kept}}
- {if: {Y: ZE, DY: NM}, then: ZE, dob: 0.8264239373660983, meta: {sources: {expert: 1.0, data: 0.652847874732}, op: wavg}}
- {if: {Y: ZE, DY: NS}, then: ZE, dob: 0.8819510371107482, meta: {sources: {expert: 1.0, data: 0.763902074221}, op: wavg}}
- {if: {Y: ZE, DY: ZE}, then: ZE, dob: 1.0, meta: {sources: {expert: 1.0, data: 1.0}, op: wavg}}
- {if: {Y: ZE, DY: PS}, then: ZE, dob: 0.8794750706090244, meta: {sources: {expert: 1.0, data: 0.758950141218}, op: wavg}}
- {if: {Y: ZE, DY: PM}, then: ZE, dob: 0.9205197751535587, meta: {sources: {expert: 1.0, data: 0.841039550307}, op: wavg}}
- {if: {Y: PS, DY: NM}, then: PS, dob: 1.0, meta: {sources: {expert: 1.0, data: null}, op: kept}}
- {if: {Y: PS, DY: NS}, then: PS, dob: 0.7502043093311264, meta: {sources: {expert: 1.0, data: 0.500408618662}, op: wavg}}
- {if: {Y: PS, DY: ZE}, then: PS, dob: 0.8547246476210566, meta: {sources: {expert: 1.0, data: 0.709449295242}, op: wavg}}
- {if: {Y: PS, DY: PS}, then: PS, dob: 1.0, meta: {sources: {expert: 1.0, data: null}, op: kept}}
- {if: {Y: PS, DY: PM}, then: PS, dob: 0.9154989826978377, meta: {sources: {expert: 1.0, data: 0.830997965396}, op: wavg}}
- {if: {Y: PM, DY: NM}, then: PM, dob: 1.0, meta: {sources: {expert: 1.0, data: null}, op: kept}}
- {if: {Y: PM, DY: NS}, then: PM, dob: 0.7272995829157745, meta: {sources: {expert: 1.0, data: 0.454599165832}, op: wavg}}
- {if: {Y: PM, DY: ZE}, then: PM, dob: 0.8007507467175992, meta: {sources: {expert: 1.0, data: 0.601501493435}, op: wavg}}
- {if: {Y: PM, DY: PS}, then: PM, dob: 0.717921406752325, meta: {sources: {expert: 1.0, data: 0.435842813505}, op: wavg}}
- {if: {Y: PM, DY: PM}, then: PM, dob: 0.800955380556863, meta: {sources: {expert: 1.0, data: 0.601910761114}, op: wavg}}
meta:
  fused_from: [expert, data]
  op: wavg
  conflicts: 0
  gaps: []
  filled: 0
