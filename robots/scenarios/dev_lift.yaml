# Development task (issue 15, second round): written before any measurement on it, used to
# design the learner and the channels; not in the experience logs (data/record_experience.sh),
# so the default start has not seen it: a new task. No evidence of transfer. The held-out
# scenarios are heldout_*.yaml.
# A 0.5 kg payload ahead, to the left and high.
lnhd: 1
robot: ../urdf/biped.urdf
gait: {steps: 8, step_length: 0.05, step_time: 0.5, double_support: 0.1}
duration: 7.0
payload: {mass: 0.5, offset: [0.025, 0.015, 0.01]}
sensor_noise: {zmp_std: 0.001}
seed: 32
