# Validation scenario: written as held out before the learner existed, then walked
# once it did (its first measurement); since then used to check design changes, so
# no evidence of transfer. The held-out scenarios are heldout_*.yaml.
# Another gait: shorter, slower steps (4 cm, 0.6 s, 0.12 s double support), a
# light payload to the right.
lnhd: 1
robot: ../urdf/biped.urdf
gait: {steps: 7, step_length: 0.04, step_time: 0.6, double_support: 0.12}
duration: 7.5
payload: {mass: 0.2, offset: [0.01, -0.01, 0.0]}
seed: 3
