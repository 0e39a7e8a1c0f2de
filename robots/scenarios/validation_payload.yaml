# Validation scenario: written as held out before the learner existed, then walked
# once it did (its first measurement); since then used to check design changes, so
# no evidence of transfer. The held-out scenarios are heldout_*.yaml.
# A heavier payload than any trained on (0.6 kg), ahead, to the right and
# higher, with sensor noise.
lnhd: 1
robot: ../urdf/biped.urdf
gait: {steps: 8, step_length: 0.05, step_time: 0.5, double_support: 0.1}
duration: 7.0
payload: {mass: 0.6, offset: [0.02, -0.015, 0.02]}
sensor_noise: {zmp_std: 0.001}
seed: 4
