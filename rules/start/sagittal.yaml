lnhd: 1
name: sagittal-balance+sagittal-balance-nfrb
kind: DR
source: fused
description: Uniform rule base fused from expert, data with wavg.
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
- {if: {X: NM, DX: NM}, then: NM, dob: 1.0, meta: {sources: {expert: 1.0, data: 1.0}, op: wavg}}
- {if: {X: NM, DX: NS}, then: NM, dob: 0.8371363567883461, meta: {sources: {expert: 1.0, data: 0.674272713577}, op: wavg}}
- {if: {X: NM, DX: ZE}, then: NM, dob: 0.8526724518912276, meta: {sources: {expert: 1.0, data: 0.705344903782}, op: wavg}}
- {if: {X: NM, DX: PS}, then: NM, dob: 1.0, meta: {sources: {expert: 1.0, data: null}, op: kept}}
- {if: {X: NM, DX: PM}, then: NM, dob: 1.0, meta: {sources: {expert: 1.0, data: 1.0}, op: wavg}}
- {if: {X: NS, DX: NM}, then: NS, dob: 0.9883869184973271, meta: {sources: {expert: 1.0, data: 0.976773836995}, op: wavg}}
- {if: {X: NS, DX: NS}, then: NS, dob: 0.9214867595489427, meta: {sources: {expert: 1.0, data: 0.842973519098}, op: wavg}}
- {if: {X: NS, DX: ZE}, then: NS, dob: 0.9481632128805522, meta: {sources: {expert: 1.0, data: 0.896326425761}, op: wavg}}
- {if: {X: NS, DX: PS}, then: NS, dob: 0.8363459259175949, meta: {sources: {expert: 1.0, data: 0.672691851835}, op: wavg}}
- {if: {X: NS, DX: PM}, then: NS, dob: 0.9813771845423992, meta: {sources: {expert: 1.0, data: 0.962754369085}, op: wavg}}
- {if: {X: ZE, DX: NM}, then: ZE, dob: 0.9094401191456915, meta: {sources: {expert: 1.0, data: 0.818880238291}, op: wavg}}
- {if: {X: ZE, DX: NS}, then: ZE, dob: 0.6640794721178789, meta: {sources: {expert: 1.0, data: 0.328158944236}, op: wavg}}
- {if: {X: ZE, DX: ZE}, then: ZE, dob: 0.9384799424630932, meta: {sources: {expert: 1.0, data: 0.876959884926}, op: wavg}}
- {if: {X: ZE, DX: PS}, then: ZE, dob: 0.8756243945657088, meta: {sources: {expert: 1.0, data: 0.751248789131}, op: wavg}}
- {if: {X: ZE, DX: PM}, then: ZE, dob: 0.8757304952464511, meta: {sources: {expert: 1.0, data: 0.751460990493}, op: wavg}}
- {if: {X: PS, DX: NM}, then: PS, dob: 1.0, meta: {sources: {expert: 1.0, data: null}, op: kept}}
- {if: {X: PS, DX: NS}, then: PS, dob: 1.0, meta: {sources: {expert: 1.0, data: null}, op: kept}}
- {if: {X: PS, DX: ZE}, then: PS, dob: 0.8893040885077257, meta: {sources: {expert: 1.0, data: 0.778608177015}, op: wavg}}
- {if: {X: PS, DX: PS}, then: PS, dob: 0.6234010596461231, meta: {sources: {expert: 1.0, data: 0.246802119292}, op: wavg}}
- {if: {X: PS, DX: PM}, then: PS, dob: 0.9160294726282033, meta: {sources: {expert: 1.0, data: 0.832058945256}, op: wavg}}
- {if: {X: PM, DX: NM}, then: PM, dob: 1.0, meta: {sources: {expert: 1.0, data: 1.0}, op: wavg}}
- {if: {X: PM, DX: NS}, then: PM, dob: 1.0, meta: {sources: {expert: 1.0, data: null}, op: kept}}
- {if: {X: PM, DX: ZE}, then: PM, dob: 1.0, meta: {sources: {expert: 1.0, data: null}, op: kept}}
- {if: {X: PM, DX: PS}, then: PM, dob: 1.0, meta: {sources: {expert: 1.0, data: null}, op: kept}}
- {if: {X: PM, DX: PM}, then: PM, dob: 1.0, meta: {sources: {expert: 1.0, data: 1.0}, op: wavg}}
meta:
  fused_from: [expert, data]
  op: wavg
  conflicts: 0
  gaps: []
  filled: 0
