# Evaluation scenario: another payload (0.5 kg, behind and to the left) and a
# sideways push at 2.2 s, with a little sensor noise.
lnhd: 1
robot: ../urdf/biped.urdf
gait: {steps: 8, step_length: 0.05, step_time: 0.5, double_support: 0.1}
duration: 7.0
payload: {mass: 0.5, offset: [-0.02, 0.01, 0.0]}
pushes:
  - {at: 2.2, duration: 0.2, force: [3.0, 4.0, 0.0], link: trunk}
sensor_noise: {zmp_std: 0.001}
seed: 0
