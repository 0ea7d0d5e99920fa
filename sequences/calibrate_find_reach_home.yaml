# yaml-language-server: $schema=../schemas/json/sequence.schema.json
# Calibrate the camera from marker observations, find the red cube in the recorded cloud with
# that calibration, stop 5 cm above it, and go home: the thesis's system as one task file.
# The observations' tool positions are world-frame points, so the same file calibrates the
# same camera on every robot (see scripts/make_sequence_data.py).
#   robobasis validate sequences/calibrate_find_reach_home.yaml --robot hp3jc
robot: ur5
steps:
  - id: calibrate
    behavior: calibrate
    input:
      points_in: world
      observations:
        - {camera_position: [-0.08245, 0.10908, 1.37605], tool_position: [0.250, -0.150, 0.100]}
        - {camera_position: [-0.07768, -0.07975, 1.60923], tool_position: [0.250, 0.150, 0.100]}
        - {camera_position: [0.01985, 0.01522, 1.49115], tool_position: [0.350, 0.000, 0.100]}
        - {camera_position: [0.11741, 0.11132, 1.37342], tool_position: [0.450, -0.150, 0.100]}
        - {camera_position: [0.12250, -0.07717, 1.60710], tool_position: [0.450, 0.150, 0.100]}
        - {camera_position: [-0.08226, -0.04742, 1.25018], tool_position: [0.250, -0.150, 0.300]}
        - {camera_position: [-0.07703, -0.23488, 1.48399], tool_position: [0.250, 0.150, 0.300]}
        - {camera_position: [0.02015, -0.14018, 1.36629], tool_position: [0.350, 0.000, 0.300]}
        - {camera_position: [0.11669, -0.04387, 1.24769], tool_position: [0.450, -0.150, 0.300]}
        - {camera_position: [0.12185, -0.23315, 1.48155], tool_position: [0.450, 0.150, 0.300]}
  - id: find
    behavior: find_colored_object
    input:
      cloud_file: data/red_cube_cloud.npy
      color: red
      camera_pose: ${calibrate.camera_pose}
  - id: above
    behavior: reach
    input:
      target_position: ${find.position_world}
      target_offset: [0.0, 0.0, 0.08]
      orientation: [1.0, 0.0, 0.0, 0.0]
    on_failure: { retry: 2 }
  - behavior: home
