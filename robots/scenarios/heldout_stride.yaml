# Held out: never used in training or tuning (written before the design changes
# that followed the validation runs). Longer, quicker steps (6 cm, 0.45 s) with
# a light payload behind.
lnhd: 1
robot: ../urdf/biped.urdf
gait: {steps: 9, step_length: 0.06, step_time: 0.45, double_support: 0.09}
duration: 7.0
payload: {mass: 0.25, offset: [-0.015, 0.005, 0.0]}
seed: 11
