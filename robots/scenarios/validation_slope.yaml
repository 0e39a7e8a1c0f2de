# Validation scenario: written as held out before the learner existed, then walked
# once it did (its first measurement); since then used to check design changes, so
# no evidence of transfer. The held-out scenarios are heldout_*.yaml.
# Walking 2 degrees uphill on a less grippy floor, with a 0.25 kg payload
# ahead.
lnhd: 1
robot: ../urdf/biped.urdf
gait: {steps: 8, step_length: 0.045, step_time: 0.5, double_support: 0.1}
duration: 7.0
physics: {friction: 0.7, slope_deg: 2.0}
payload: {mass: 0.25, offset: [0.02, 0.0, 0.0]}
seed: 6
