# Peach tree of Zhang (2014), Ch. 5 "Test Case One: Peach Tree" (Figure 5-8, University of Florida
# orchard, summer 2013): the five peaches the Fruit Picking Arm Designer needs, (x, y, z) in m in
# the tree frame of Figure 5-5 (origin at the trunk on the ground, x towards the robot base, z up).
# The thesis reports the designed arm a = 1.651 m, b = 1.184 m, d = 1.770 m (data/thesis/results.csv).
name: peach
highest: [0.374, -0.104, 2.012]
lowest: [0.589, 0.018, 0.356]
left: [0.298, -1.672, 1.123]
right: [0.461, 1.720, 1.505]
front: [0.603, -0.419, 1.812]
