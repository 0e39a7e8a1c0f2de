# Development task (issue 15): written before any measurement on it, used to design
# the knowledge sources and the learner; no evidence of transfer. The held-out
# scenarios are heldout_*.yaml. Slightly longer, quicker steps (5.5 cm, 0.48 s)
# on a less grippy floor, a 0.35 kg payload ahead and to the right.
lnhd: 1
robot: ../urdf/biped.urdf
gait: {steps: 8, step_length: 0.055, step_time: 0.48, double_support: 0.1}
duration: 7.0
physics: {friction: 0.9}
payload: {mass: 0.35, offset: [0.02, -0.01, 0.0]}
seed: 23
