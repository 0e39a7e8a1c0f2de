# Fresh held-out task (issue 15, second round): written by the lead before the second
# round of learner design, never walked while it was designed. A push-type task: a
# backward shove early and a sideways one to the right late, with a 0.3 kg payload
# ahead and to the right, and sensor noise.
lnhd: 1
robot: ../../robots/urdf/biped.urdf
gait: {steps: 8, step_length: 0.05, step_time: 0.5, double_support: 0.1}
duration: 7.0
payload: {mass: 0.3, offset: [0.012, -0.01, 0.0]}
pushes:
  - {at: 1.9, duration: 0.15, force: [-4.0, 0.0, 0.0], link: trunk}
  - {at: 4.1, duration: 0.15, force: [0.0, -4.0, 0.0], link: trunk}
sensor_noise: {zmp_std: 0.001}
seed: 37
