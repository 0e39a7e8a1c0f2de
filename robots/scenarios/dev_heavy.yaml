# Development task (issue 15): written before any measurement on it, used to design
# the knowledge sources and the learner; no evidence of transfer. The held-out
# scenarios are heldout_*.yaml. A heavy 0.55 kg payload low and a little behind,
# shorter, slower steps (4.5 cm, 0.52 s), 1 degree uphill.
lnhd: 1
robot: ../urdf/biped.urdf
gait: {steps: 8, step_length: 0.045, step_time: 0.52, double_support: 0.1}
duration: 7.0
physics: {slope_deg: 1.0}
payload: {mass: 0.55, offset: [-0.01, 0.0, -0.02]}
sensor_noise: {zmp_std: 0.0008}
seed: 24
