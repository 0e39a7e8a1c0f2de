# The default walk with a 0.3 kg payload 3 cm ahead of the trunk centre,
# which the gait planner does not know of.
lnhd: 1
robot: ../urdf/biped.urdf
gait: {steps: 8, step_length: 0.05, step_time: 0.5, double_support: 0.1}
duration: 7.0
payload: {mass: 0.3, offset: [0.03, 0.0, 0.0]}
seed: 0
