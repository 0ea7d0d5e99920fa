# yaml-language-server: $schema=../schemas/json/sequence.schema.json
# The thesis's section 5.1, Reach and Align, as a task file for any robot: the tool visits a
# sequence of poses, then aligns with a cube's approach axis above its grasp point, and
# goes home. Targets are in the shared world frame (m), orientations as xyzw quaternions.
#   robobasis run sequences/reach_and_align.yaml --robot baxter
robot: ur5
world:
  objects:
    cube:
      pose: { position: [0.36, 0.05, 0.025] }
      shape: box
      size: [0.05, 0.05, 0.05]
      color: red
steps:
  - behavior: home
  - id: poses
    behavior: reach
    for_each:
      values:
        - [0.30, -0.10, 0.25]
        - [0.40, -0.05, 0.20]
        - [0.40, 0.10, 0.15]
        - [0.28, 0.08, 0.22]
    input:
      target_position: ${item}
      orientation: [1.0, 0.0, 0.0, 0.0]   # tool pointing down
  - id: align
    behavior: align
    input:
      object_id: cube
      grasp_point: [0.0, 0.0, 0.025]       # the top face's centre, object frame
      approach_direction: [0.0, 0.0, -1.0] # from above
      standoff: 0.03
  - behavior: home
