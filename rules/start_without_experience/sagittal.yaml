lnhd: 1
name: sagittal-balance+sagittal-balance-nfrb
kind: DR
source: fused
description: Uniform rule base fused from expert, demonstration with wavg.
inputs:
  X:
    range: [-0.025, 0.025]
    unit: m
    terms:
      NM: tri(-0.025, -0.025, -0.0125)
      NS: tri(-0.025, -0.0125, 0)
      ZE: tri(-0.0125, 0, 0.0125)
      PS: tri(0, 0.0125, 0.025)
      PM: tri(0.0125, 0.025, 0.025)
  DX:
    range: [-0.01, 0.01]
    unit: m
    terms:
      NM: tri(-0.01, -0.01, -0.005)
      NS: tri(-0.01, -0.005, 0)
      ZE: tri(-0.005, 0, 0.005)
      PS: tri(0, 0.005, 0.01)
      PM: tri(0.005, 0.01, 0.01)
outputs:
  swing:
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
- {if: {X: NM, DX: NM}, then: NM, dob: 0.5740540510341727, meta: {sources: {expert: 1.0, demonstration: 0.148108102068}, op: wavg, before: {expert: NM 1, demonstration: NM 0.148108}}}
- {if: {X: NM, DX: NS}, then: NM, dob: 0.5131033585136662, meta: {sources: {expert: 1.0, demonstration: 0.026206717027}, op: wavg, before: {expert: NM 1, demonstration: NM 0.0262067}}}
- {if: {X: NM, DX: ZE}, then: NM, dob: 0.5422926286154609, meta: {sources: {expert: 1.0, demonstration: 0.084585257231}, op: wavg, before: {expert: NM 1, demonstration: NM 0.0845853}}}
- {if: {X: NM, DX: PS}, then: NM, dob: 0.5260736980874245, meta: {sources: {expert: 1.0, demonstration: 0.052147396175}, op: wavg, before: {expert: NM 1, demonstration: NM 0.0521474}}}
- {if: {X: NM, DX: PM}, then: NM, dob: 0.5054068955188651, meta: {sources: {expert: 1.0, demonstration: 0.010813791038}, op: wavg, conflict: [NS], before: {expert: NM 1, demonstration: NS 0.0216276 (completed)}}}
- {if: {X: NS, DX: NM}, then: NS, dob: 0.5207148003251881, meta: {sources: {expert: 1.0, demonstration: 0.04142960065}, op: wavg, before: {expert: NS 1, demonstration: NS 0.0414296}}}
- {if: {X: NS, DX: NS}, then: NS, dob: 0.5571961805818118, meta: {sources: {expert: 1.0, demonstration: 0.114392361164}, op: wavg, before: {expert: NS 1, demonstration: NS 0.114392}}}
- {if: {X: NS, DX: ZE}, then: NS, dob: 1.0, meta: {sources: {expert: 1.0, demonstration: 1.0}, op: wavg, before: {expert: NS 1, demonstration: NS 1}}}
- {if: {X: NS, DX: PS}, then: NS, dob: 0.5138999175248484, meta: {sources: {expert: 1.0, demonstration: 0.02779983505}, op: wavg, before: {expert: NS 1, demonstration: NS 0.0277998}}}
- {if: {X: NS, DX: PM}, then: NS, dob: 0.524909130614108, meta: {sources: {expert: 1.0, demonstration: 0.049818261228}, op: wavg, before: {expert: NS 1, demonstration: NS 0.0498183}}}
- {if: {X: ZE, DX: NM}, then: ZE, dob: 0.5212132623105454, meta: {sources: {expert: 1.0, demonstration: 0.042426524621}, op: wavg, before: {expert: ZE 1, demonstration: ZE 0.0424265}}}
- {if: {X: ZE, DX: NS}, then: ZE, dob: 0.5277046679664696, meta: {sources: {expert: 1.0, demonstration: 0.055409335933}, op: wavg, before: {expert: ZE 1, demonstration: ZE 0.0554093}}}
- {if: {X: ZE, DX: ZE}, then: ZE, dob: 0.8334801225412554, meta: {sources: {expert: 1.0, demonstration: 0.666960245083}, op: wavg, before: {expert: ZE 1, demonstration: ZE 0.66696}}}
- {if: {X: ZE, DX: PS}, then: ZE, dob: 0.560229746857377, meta: {sources: {expert: 1.0, demonstration: 0.120459493715}, op: wavg, before: {expert: ZE 1, demonstration: ZE 0.120459 (completed)}}}
- {if: {X: ZE, DX: PM}, then: ZE, dob: 0.5261148255910619, meta: {sources: {expert: 1.0, demonstration: 0.052229651182}, op: wavg, before: {expert: ZE 1, demonstration: ZE 0.0522297}}}
- {if: {X: PS, DX: NM}, then: PS, dob: 0.5053420375106998, meta: {sources: {expert: 1.0, demonstration: 0.010684075021}, op: wavg, conflict: [ZE], before: {expert: PS 1, demonstration: ZE 0.0213682 (completed)}}}
- {if: {X: PS, DX: NS}, then: PS, dob: 0.5151865198513828, meta: {sources: {expert: 1.0, demonstration: 0.030373039703}, op: wavg, before: {expert: PS 1, demonstration: PS 0.030373}}}
- {if: {X: PS, DX: ZE}, then: PS, dob: 0.5137401710839561, meta: {sources: {expert: 1.0, demonstration: 0.027480342168}, op: wavg, before: {expert: PS 1, demonstration: PS 0.0274803}}}
- {if: {X: PS, DX: PS}, then: PS, dob: 0.5128465489737826, meta: {sources: {expert: 1.0, demonstration: 0.025693097948}, op: wavg, before: {expert: PS 1, demonstration: PS 0.0256931}}}
- {if: {X: PS, DX: PM}, then: PS, dob: 0.5386852333890204, meta: {sources: {expert: 1.0, demonstration: 0.077370466778}, op: wavg, before: {expert: PS 1, demonstration: PS 0.0773705}}}
- {if: {X: PM, DX: NM}, then: PM, dob: 0.5037966299628457, meta: {sources: {expert: 1.0, demonstration: 0.007593259926}, op: wavg, conflict: [PS], before: {expert: PM 1, demonstration: PS 0.0151865 (completed)}}}
- {if: {X: PM, DX: NS}, then: PM, dob: 0.5036158363669173, meta: {sources: {expert: 1.0, demonstration: 0.007231672734}, op: wavg, conflict: [PS], before: {expert: PM 1, demonstration: PS 0.0144633 (completed)}}}
- {if: {X: PM, DX: ZE}, then: PM, dob: 0.5027074899745411, meta: {sources: {expert: 1.0, demonstration: 0.005414979949}, op: wavg, conflict: [PS], before: {expert: PM 1, demonstration: PS 0.01083 (completed)}}}
- {if: {X: PM, DX: PS}, then: PM, dob: 0.5015465996835349, meta: {sources: {expert: 1.0, demonstration: 0.003093199367}, op: wavg, before: {expert: PM 1, demonstration: PM 0.0030932}}}
- {if: {X: PM, DX: PM}, then: PM, dob: 0.515311073644119, meta: {sources: {expert: 1.0, demonstration: 0.030622147288}, op: wavg, before: {expert: PM 1, demonstration: PM 0.0306221}}}
meta:
  fused_from: [expert, demonstration]
  op: wavg
  normalized: true
  conflicts: 5
  gaps: []
  filled: 0
