lnhd: 1
name: bad
kind: DR
inputs:
  X:
    range: [-1, 1]
    terms: [N, Z, P]
outputs:
  u:
    range: [-1, 1]
    terms: [N, Z, P]
rules:
  - IF X is N THEN u is P
  - IF X is P THEN u is N WITH 1.5
