# yaml-language-server: $schema=../schemas/json/sequence.schema.json
# The thesis's section 5.2, Find Colored Object: find the red cube in a recorded Kinect point
# cloud (data/red_cube_cloud.npy, camera frame), then reach a 3 x 3 x 3 grid of goals around
# and above it, the thesis's 27 tests, and go home.
#   robobasis run sequences/find_colored_object_grid.yaml --robot hp3jc --json results.json
robot: ur5
world:
  camera_pose: { position: [0.350000, -1.150000, 1.050000], quaternion_xyzw: [-0.902393629, -0.007846308, 0.003746021, 0.430824954] }
steps:
  - id: find
    behavior: find_colored_object
    input:
      cloud_file: data/red_cube_cloud.npy
      color: red
  - id: grid
    behavior: reach
    for_each:
      grid:
        x: [-0.04, 0.0, 0.04]
        y: [-0.05, 0.0, 0.05]
        z: [0.05, 0.10, 0.15]
    input:
      target_position: ${find.position_world}
      target_offset: ${item}
      orientation: [1.0, 0.0, 0.0, 0.0]
      path: joint
    on_failure: continue
  - behavior: home
