# Development task (issue 15): written before any measurement on it, used to design
# the knowledge sources and the learner; no evidence of transfer. The held-out
# scenarios are heldout_*.yaml. A push-type task: a 0.3 kg payload behind and to
# the left, a backward shove in double support and a sideways one late, with noise.
lnhd: 1
robot: ../urdf/biped.urdf
gait: {steps: 8, step_length: 0.05, step_time: 0.5, double_support: 0.1}
duration: 7.0
payload: {mass: 0.3, offset: [-0.02, 0.015, 0.0]}
pushes:
  - {at: 2.0, duration: 0.15, force: [-4.0, 0.0, 0.0], link: trunk}
  - {at: 4.1, duration: 0.2, force: [1.0, -4.0, 0.0], link: trunk}
sensor_noise: {zmp_std: 0.001}
seed: 22
