# Held out: never used in training or tuning. Walking 1.5 degrees downhill with
# slightly slower steps and a 0.2 kg payload to the right.
lnhd: 1
robot: ../urdf/biped.urdf
gait: {steps: 8, step_length: 0.045, step_time: 0.55, double_support: 0.11}
duration: 7.5
physics: {friction: 0.8, slope_deg: -1.5}
payload: {mass: 0.2, offset: [0.0, -0.015, 0.0]}
seed: 14
