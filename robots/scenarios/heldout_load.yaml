# Held out: never used in training or tuning. A 0.45 kg payload to the left and
# ahead, mounted high, with a little sensor noise.
lnhd: 1
robot: ../urdf/biped.urdf
gait: {steps: 8, step_length: 0.05, step_time: 0.5, double_support: 0.1}
duration: 7.0
payload: {mass: 0.45, offset: [0.01, 0.02, 0.03]}
sensor_noise: {zmp_std: 0.0008}
seed: 12
