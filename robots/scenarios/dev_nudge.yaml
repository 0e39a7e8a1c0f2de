# Development task (issue 15, second round): written before any measurement on it, used to
# design the learner and the channels; not in the experience logs (data/record_experience.sh),
# so the default start has not seen it: a new task. No evidence of transfer. The held-out
# scenarios are heldout_*.yaml.
# A light payload to the right and a push back and to the right mid-walk.
lnhd: 1
robot: ../urdf/biped.urdf
gait: {steps: 8, step_length: 0.05, step_time: 0.5, double_support: 0.1}
duration: 7.0
payload: {mass: 0.2, offset: [0.01, -0.01, 0.0]}
pushes:
  - {at: 2.6, duration: 0.2, force: [-3.0, -3.5, 0.0], link: trunk}
sensor_noise: {zmp_std: 0.001}
seed: 33
