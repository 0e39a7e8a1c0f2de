# Fresh held-out task (issue 15, second round): written by the lead before the second
# round of learner design, never walked while it was designed. Slow, short steps
# (4 cm, 0.62 s) carrying a 0.4 kg payload ahead and high.
lnhd: 1
robot: ../../robots/urdf/biped.urdf
gait: {steps: 7, step_length: 0.04, step_time: 0.62, double_support: 0.12}
duration: 7.5
payload: {mass: 0.4, offset: [0.015, 0.0, 0.03]}
sensor_noise: {zmp_std: 0.0008}
seed: 43
