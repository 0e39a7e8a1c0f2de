# Validation scenario: written as held out before the learner existed, then walked
# once it did (its first measurement); since then used to check design changes, so
# no evidence of transfer. The held-out scenarios are heldout_*.yaml.
# A push-type scenario: a 0.4 kg payload behind and to the right, a backwards-
# left shove in single support, more sensor noise.
lnhd: 1
robot: ../urdf/biped.urdf
gait: {steps: 8, step_length: 0.05, step_time: 0.5, double_support: 0.1}
duration: 7.0
payload: {mass: 0.4, offset: [-0.015, -0.01, 0.0]}
pushes:
  - {at: 3.05, duration: 0.2, force: [-3.0, 4.0, 0.0], link: trunk}
sensor_noise: {zmp_std: 0.0015}
seed: 5
