# Development task (issue 15, second round): written before any measurement on it, used to
# design the learner and the channels; not in the experience logs (data/record_experience.sh),
# so the default start has not seen it: a new task. No evidence of transfer. The held-out
# scenarios are heldout_*.yaml.
# A gentle slope down the walk with a payload to the left.
lnhd: 1
robot: ../urdf/biped.urdf
gait: {steps: 8, step_length: 0.05, step_time: 0.5, double_support: 0.1}
duration: 7.0
physics: {slope_deg: -1.2, friction: 0.95}
payload: {mass: 0.3, offset: [0.0, 0.01, 0.0]}
sensor_noise: {zmp_std: 0.001}
seed: 34
