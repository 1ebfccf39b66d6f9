# Hedge of Zhang (2014), Ch. 5 "Result and Conclusion" (Figure 5-14, Table 5-2, Figure 5-15),
# constructed here from the text, which gives no fruit coordinates: "a 3m high hedge has mature
# fruit with different heights from ground to top ... The length of the arm is 1.44 m with its base
# 2.018 m away from the hedge and 1.5 m lifted from the ground".
# - highest / lowest: the top (z = 3 m) and the foot (z = 0) of the hedge plane x = 0, on the
#   robot's axis y = 0 (Table 5-2 reports no joint-1 torque: the fruits are straight ahead);
# - left / right: half the height to either side, y = -/+1.5 m, so that the arm is that of the
#   1.5 m typical tree, row 5 of Table 5-1 (the same a = 1.44 m and d = 2.018 m; Table 5-2's
#   3 m and 0 m rows repeat that row's highest- and lowest-fruit torques);
# - front: x = 1.0 m, the depth that the reported d = 2.018 m implies through the sizing rule
#   d = x_front + a / sqrt(2) (2.018 - 1.44 / sqrt(2) = 1.000 m).
# The reported a, b, d are in data/thesis/results.csv (ch5.hedge.*).
name: hedge
highest: [0.0, 0.0, 3.0]
lowest: [0.0, 0.0, 0.0]
left: [0.0, -1.5, 1.5]
right: [0.0, 1.5, 1.5]
front: [1.0, 0.0, 1.5]
