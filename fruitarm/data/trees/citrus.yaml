# Citrus tree of Zhang (2014), Ch. 5 "Test Case Two: Citrus Tree" (Figure 5-10, University of
# Florida orchard, summer 2013; the thesis's list still calls them "peach"): the five fruits,
# (x, y, z) in m in the tree frame of Figure 5-5.
# The thesis reports the designed arm a = 0.869 m, b = 1.737 m, d = 1.298 m (data/thesis/results.csv).
name: citrus
highest: [0.187, 0.475, 2.642]
lowest: [0.305, -0.268, 0.832]
left: [0.267, -0.758, 1.583]
right: [0.393, 0.697, 1.881]
front: [0.684, -0.099, 2.077]
