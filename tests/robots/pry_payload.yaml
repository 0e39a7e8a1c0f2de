# The default walk with 0.29 kg 3 cm ahead of the trunk centre on the pry test robot (robots/make_test_robots.py)
lnhd: 1
robot: pry.urdf
gait: {steps: 8, step_length: 0.05, step_time: 0.5, double_support: 0.1}
duration: 7.0
payload: {mass: 0.29, offset: [0.03, 0.0, 0.0]}
seed: 0
