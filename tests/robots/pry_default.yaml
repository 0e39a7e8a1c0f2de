# The default walk on the pry test robot (robots/make_test_robots.py)
lnhd: 1
robot: pry.urdf
gait: {steps: 8, step_length: 0.05, step_time: 0.5, double_support: 0.1}
duration: 7.0
seed: 0
