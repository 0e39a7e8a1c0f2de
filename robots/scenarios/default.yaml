# The default scenario: 8 steps of 5 cm on flat ground, no payload.
lnhd: 1
robot: ../urdf/biped.urdf
gait: {steps: 8, step_length: 0.05, step_time: 0.5, double_support: 0.1}
duration: 7.0
physics: {timestep: 0.004166667, friction: 1.0, slope_deg: 0.0}
seed: 0
