lnhd: 1
name: bad
kind: DR
inputs:
  X: {range: [-1, 1], terms: [N, Z, P]}
  Y: {range: [-1, 1], terms: [N, Z, P]}
outputs:
  u: {range: [-1, 1], terms: [N, Z, P]}
table:
  rows: X
  cols: Y
  cells:
    - [N, N, Z]
    - [N, Z, P]
    - [Z, P, Q]
