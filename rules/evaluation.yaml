# Evaluation rules for fuzzy reinforcement feedback: how good was the last step?
# E is the magnitude of the ZMP error (m); r is the evaluative signal in [-1, 1],
# defuzzified as the weighted average of term centres (Bad -1 <= Good <= Excellent 1).
lnhd: 1
name: zmp-evaluation
kind: DR
source: expert
description: The ZMP error is Small, so the step was Excellent.
inputs:
  E:
    range: [0.0, 0.05]
    unit: m
    terms:
      Small: tri(0, 0, 0.01)
      Medium: tri(0, 0.01, 0.025)
      Big: trap(0.01, 0.025, 0.05, 0.05)
outputs:
  r:
    range: [-1.0, 1.0]
    terms:
      Bad: tri(-1, -1, 0)
      Good: tri(-0.5, 0.25, 1)
      Excellent: tri(0.5, 1, 1)
inference:
  defuzzifier: wavg
rules:
  - IF E is Small THEN r is Excellent
  - IF E is Medium THEN r is Good
  - IF E is Big THEN r is Bad
