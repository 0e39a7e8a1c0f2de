# Development task (issue 15): written before any measurement on it, used to design
# the knowledge sources and the learner; no evidence of transfer. The held-out
# scenarios are heldout_*.yaml. A 0.4 kg payload behind, to the right and a
# little high, with sensor noise.
lnhd: 1
robot: ../urdf/biped.urdf
gait: {steps: 8, step_length: 0.05, step_time: 0.5, double_support: 0.1}
duration: 7.0
payload: {mass: 0.4, offset: [-0.01, -0.02, 0.01]}
sensor_noise: {zmp_std: 0.001}
seed: 21
