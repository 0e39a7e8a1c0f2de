# Evaluation rules for fuzzy reinforcement feedback: how good was the last step?
# E is the magnitude of the ZMP error (m); r is the evaluative signal in [-1, 1],
# defuzzified as the weighted average of term centres (Bad -1 <= Good <= Excellent 1).
# Big starts at 1.5 cm and is full from 4 cm: a first draft full at 2.5 cm was flat
# over the errors the walking biped commonly makes, and taught the learner nothing there.
lnhd: 1
name: zmp-evaluation
kind: DR
source: expert
description: The ZMP error is Small, so the step was Excellent.
inputs:
  E:
    range: [0.0, 0.08]
    unit: m
    terms:
      Small: tri(0, 0, 0.015)
      Medium: tri(0, 0.015, 0.04)
      Big: trap(0.015, 0.04, 0.08, 0.08)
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
