csgc: 1
robot: hrp2box
objects:
