# Fresh held-out task (issue 15, second round): written by the lead before the second
# round of learner design, never walked while it was designed. Longer, quicker steps
# (5.5 cm, 0.48 s) with a 0.25 kg payload behind and to the right, and sensor noise.
lnhd: 1
robot: ../../robots/urdf/biped.urdf
gait: {steps: 8, step_length: 0.055, step_time: 0.48, double_support: 0.1}
duration: 7.0
payload: {mass: 0.25, offset: [-0.012, -0.012, 0.01]}
sensor_noise: {zmp_std: 0.001}
seed: 31
