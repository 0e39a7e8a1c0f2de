# the arms reach the ground at the zero pose: name the feet, hold the arms up
lnhd: 1
urdf: reach.urdf
feet: {left: left_foot, right: right_foot}
hold: {left_shoulder: -1.4, right_shoulder: -1.4}
