lnhd: 1
name: bad
kind: DR
inputs:
  X:
    range: [-1, 1]
    terms:
      N: gauss(-1, 0.4)
      P: gauss(1, 0)
outputs:
  u: {range: [-1, 1], terms: [N, P]}
rules:
  - IF X is N THEN u is P
