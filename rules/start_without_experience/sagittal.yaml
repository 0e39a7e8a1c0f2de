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
- {if: {X: NM, DX: NM}, then: NM, dob: 0.5553475707553637, meta: {sources: {expert: 1.0, demonstration: 0.110695141511}, op: wavg, before: {expert: NM 1, demonstration: NM 0.110695}}}
- {if: {X: NM, DX: NS}, then: NM, dob: 0.5107433793780805, meta: {sources: {expert: 1.0, demonstration: 0.021486758756}, op: wavg, before: {expert: NM 1, demonstration: NM 0.0214868}}}
- {if: {X: NM, DX: ZE}, then: NM, dob: 0.5391099604658448, meta: {sources: {expert: 1.0, demonstration: 0.078219920932}, op: wavg, before: {expert: NM 1, demonstration: NM 0.0782199}}}
- {if: {X: NM, DX: PS}, then: NM, dob: 0.529081434599931, meta: {sources: {expert: 1.0, demonstration: 0.0581628692}, op: wavg, conflict: [NS], before: {expert: NM 1, demonstration: NS 0.116326 (completed)}}}
- {if: {X: NM, DX: PM}, then: NM, dob: 0.5049178688025573, meta: {sources: {expert: 1.0, demonstration: 0.009835737605}, op: wavg, before: {expert: NM 1, demonstration: NM 0.00983574}}}
- {if: {X: NS, DX: NM}, then: NS, dob: 0.5273259129072715, meta: {sources: {expert: 1.0, demonstration: 0.054651825815}, op: wavg, before: {expert: NS 1, demonstration: NS 0.0546518}}}
- {if: {X: NS, DX: NS}, then: NS, dob: 0.5443195743640484, meta: {sources: {expert: 1.0, demonstration: 0.088639148728}, op: wavg, before: {expert: NS 1, demonstration: NS 0.0886391}}}
- {if: {X: NS, DX: ZE}, then: NS, dob: 1.0, meta: {sources: {expert: 1.0, demonstration: 1.0}, op: wavg, before: {expert: NS 1, demonstration: NS 1}}}
- {if: {X: NS, DX: PS}, then: NS, dob: 0.5172449133170277, meta: {sources: {expert: 1.0, demonstration: 0.034489826634}, op: wavg, before: {expert: NS 1, demonstration: NS 0.0344898}}}
- {if: {X: NS, DX: PM}, then: NS, dob: 0.5203559494131892, meta: {sources: {expert: 1.0, demonstration: 0.040711898826}, op: wavg, before: {expert: NS 1, demonstration: NS 0.0407119}}}
- {if: {X: ZE, DX: NM}, then: ZE, dob: 0.5181629224622742, meta: {sources: {expert: 1.0, demonstration: 0.036325844925}, op: wavg, before: {expert: ZE 1, demonstration: ZE 0.0363258}}}
- {if: {X: ZE, DX: NS}, then: ZE, dob: 0.5024415738825145, meta: {sources: {expert: 1.0, demonstration: 0.004883147765}, op: wavg, before: {expert: ZE 1, demonstration: ZE 0.00488315}}}
- {if: {X: ZE, DX: ZE}, then: ZE, dob: 0.8121046106434611, meta: {sources: {expert: 1.0, demonstration: 0.624209221287}, op: wavg, before: {expert: ZE 1, demonstration: ZE 0.624209}}}
- {if: {X: ZE, DX: PS}, then: ZE, dob: 0.5073002022775301, meta: {sources: {expert: 1.0, demonstration: 0.014600404555}, op: wavg, before: {expert: ZE 1, demonstration: ZE 0.0146004}}}
- {if: {X: ZE, DX: PM}, then: ZE, dob: 0.51346869931939, meta: {sources: {expert: 1.0, demonstration: 0.026937398639}, op: wavg, before: {expert: ZE 1, demonstration: ZE 0.0269374}}}
- {if: {X: PS, DX: NM}, then: PS, dob: 0.5018236829462202, meta: {sources: {expert: 1.0, demonstration: 0.003647365892}, op: wavg, conflict: [ZE], before: {expert: PS 1, demonstration: ZE 0.00729473 (completed)}}}
- {if: {X: PS, DX: NS}, then: PS, dob: 0.5012796990098531, meta: {sources: {expert: 1.0, demonstration: 0.00255939802}, op: wavg, before: {expert: PS 1, demonstration: PS 0.0025594}}}
- {if: {X: PS, DX: ZE}, then: PS, dob: 0.5038213659305939, meta: {sources: {expert: 1.0, demonstration: 0.007642731861}, op: wavg, before: {expert: PS 1, demonstration: PS 0.00764273}}}
- {if: {X: PS, DX: PS}, then: PS, dob: 0.5151923867049032, meta: {sources: {expert: 1.0, demonstration: 0.03038477341}, op: wavg, conflict: [ZE], before: {expert: PS 1, demonstration: ZE 0.0607695 (completed)}}}
- {if: {X: PS, DX: PM}, then: PS, dob: 0.5112783421885443, meta: {sources: {expert: 1.0, demonstration: 0.022556684377}, op: wavg, before: {expert: PS 1, demonstration: PS 0.0225567}}}
- {if: {X: PM, DX: NM}, then: PM, dob: 0.5003199247524633, meta: {sources: {expert: 1.0, demonstration: 0.000639849505}, op: wavg, conflict: [PS], before: {expert: PM 1, demonstration: PS 0.0012797 (completed)}}}
- {if: {X: PM, DX: NS}, then: PM, dob: 0.5006376331175559, meta: {sources: {expert: 1.0, demonstration: 0.001275266235}, op: wavg, conflict: [PS], before: {expert: PM 1, demonstration: PS 0.00255053 (completed)}}}
- {if: {X: PM, DX: ZE}, then: PM, dob: 0.5006376331175559, meta: {sources: {expert: 1.0, demonstration: 0.001275266235}, op: wavg, conflict: [PS], before: {expert: PM 1, demonstration: PS 0.00255053 (completed)}}}
- {if: {X: PM, DX: PS}, then: PM, dob: 0.5052906281128824, meta: {sources: {expert: 1.0, demonstration: 0.010581256226}, op: wavg, before: {expert: PM 1, demonstration: PM 0.0105813 (completed)}}}
- {if: {X: PM, DX: PM}, then: PM, dob: 0.5166440605581564, meta: {sources: {expert: 1.0, demonstration: 0.033288121116}, op: wavg, before: {expert: PM 1, demonstration: PM 0.0332881}}}
meta:
  fused_from: [expert, demonstration]
  op: wavg
  normalized: true
  conflicts: 6
  gaps: []
  filled: 0
