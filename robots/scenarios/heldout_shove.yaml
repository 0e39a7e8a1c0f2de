# Held out: never used in training or tuning. A push-type scenario: two shoves
# (forward-right early, sideways late) with a 0.35 kg payload ahead and to the
# left, and sensor noise.
lnhd: 1
robot: ../urdf/biped.urdf
gait: {steps: 8, step_length: 0.05, step_time: 0.5, double_support: 0.1}
duration: 7.0
payload: {mass: 0.35, offset: [0.015, 0.01, 0.0]}
pushes:
  - {at: 1.55, duration: 0.15, force: [4.0, -3.0, 0.0], link: trunk}
  - {at: 3.6, duration: 0.2, force: [0.0, 4.5, 0.0], link: trunk}
sensor_noise: {zmp_std: 0.0012}
seed: 13
