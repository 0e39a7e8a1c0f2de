# Fresh held-out task (issue 15, second round): written by the lead before the second
# round of learner design, never walked while it was designed. 2 degrees uphill on
# less friction (0.6), 4.5 cm steps of 0.5 s, a 0.2 kg payload to the left.
lnhd: 1
robot: ../../robots/urdf/biped.urdf
gait: {steps: 8, step_length: 0.045, step_time: 0.5, double_support: 0.1}
duration: 7.0
physics: {slope_deg: 2.0, friction: 0.6}
payload: {mass: 0.2, offset: [0.0, 0.015, 0.0]}
sensor_noise: {zmp_std: 0.0006}
seed: 41
