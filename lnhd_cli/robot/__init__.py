"""The PyBullet biped: scenario, URDF model and IK, ZMP gait, ZMP measurement,
balance controllers, the walking simulation, and its gymnasium environment.

pybullet, scipy and matplotlib are imported inside these modules only.
"""
