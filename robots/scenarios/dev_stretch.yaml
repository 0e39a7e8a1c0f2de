# Development task (issue 15, second round): written before any measurement on it, used to
# design the learner and the channels; not in the experience logs (data/record_experience.sh),
# so the default start has not seen it: a new task. No evidence of transfer. The held-out
# scenarios are heldout_*.yaml.
# Longer, slower steps with a light payload to the front left.
lnhd: 1
robot: ../urdf/biped.urdf
gait: {steps: 8, step_length: 0.06, step_time: 0.55, double_support: 0.12}
duration: 7.5
payload: {mass: 0.25, offset: [0.01, 0.01, 0.0]}
sensor_noise: {zmp_std: 0.001}
seed: 31
