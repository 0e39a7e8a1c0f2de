lnhd: 1
name: bad
kind: DR
inputs:
  X:
    range: [-1, 1]
    terms:
      N: tri(-1, -1, 0)
      Z: tri(0.5, 0, 0.5)
      P: tri(0, 1, 1)
outputs:
  u:
    range: [-1, 1]
    terms: [N, Z, P]
rules:
  - IF X is N THEN u is P
