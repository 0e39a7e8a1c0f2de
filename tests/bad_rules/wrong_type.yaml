lnhd: 1
name: bad
kind: DR
inputs:
  X:
    range: wide
    terms: [N, Z, P]
outputs:
  u:
    range: wide
    terms: [N, Z, P]
rules:
  - IF X is N THEN u is P
