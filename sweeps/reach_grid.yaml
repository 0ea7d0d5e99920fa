# yaml-language-server: $schema=../schemas/json/sweep.schema.json
# A sweep: reach every point of a 5 x 5 x 4 grid in the shared workspace, tool down, on the
# three built-in robots (300 runs).
#   robobasis sweep sweeps/reach_grid.yaml --workers 2
behavior: reach
robots: [hp3jc, ur5, baxter]
input:
  target_position: ${point}
  orientation: [1.0, 0.0, 0.0, 0.0]
  path: joint
before_each: {behavior: home}   # every point starts at home: the order does not matter
grid:
  x: [0.25, 0.29, 0.33, 0.37, 0.41]
  y: [-0.10, -0.05, 0.0, 0.05, 0.10]
  z: [0.05, 0.12, 0.19, 0.26]
