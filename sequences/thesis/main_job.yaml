# yaml-language-server: $schema=../../schemas/json/sequence.schema.json
# The thesis's main job (Li 2016, chapters 3 and 5) in pybullet, as `make demo` runs it:
#   robobasis demo                       (this file, with a report in runs/DATE/)
#   robobasis run sequences/thesis/main_job.yaml
# The HP3JC calibrates the Kinect from the marker on its tool (the thesis's Table 3.2
# sweep), finds the yellow cube in the camera's image and demonstrates reaching it; the
# motion is learned as a skill. The UR5 and Baxter, each in a simulation of its own at its
# place in the world, calibrate the camera themselves, and for each of nine new places of
# the cube find it and reach it with the skill, the tool 5 cm above its top face. The robots
# share the world (other_robots: true): each checks its motions against the others where
# they stand, so each parks clear of the table when its part is done (a robot not connected
# yet, before its first step, is taken to rest parked).
#
# The report (`robobasis demo`) reads the steps by their ids: calibration_ROBOT, and per
# test K of a student place_ROBOT_K (the truth), found_ROBOT_K (what the camera saw) and
# test_ROBOT_K (the reach); the demonstration and its skill are `demonstration` and `skill`.
# The cube is yellow: Baxter's own meshes are red, the thesis's object's color.
robots:
  hp3jc: {executor: pybullet, other_robots: true}
  ur5: {executor: pybullet, other_robots: true}
  baxter: {executor: pybullet, other_robots: true}
world:
  skill_library: skills
simulation:
  objects:
    table: {pose: {position: [0.35, 0.0, -0.01]}, shape: box, size: [0.9, 1.0, 0.02], color: white}
    cube: {pose: {position: [0.36, 0.0, 0.025]}, shape: box, size: [0.05, 0.05, 0.05], color: yellow}
  # 1.3 m out and 1.1 m up, looking at the shared workspace, with the Kinect's depth noise
  camera: {eye: [0.35, -1.15, 1.05], target: [0.33, 0.0, 0.12]}

# what the steps share
x-calibration: &calibration
  marker_offset: [0.0, 0.0, 0.04]   # the marker's centre in the tool frame: past the flange
  sweep:
    marker_color: green
    marker_radius: 0.02
    # two heights, a 3 x 5 grid each (x rows, y columns), with the tool pointing down
    stations: [
      [0.25, -0.16, 0.12], [0.25, -0.08, 0.12], [0.25, 0.00, 0.12], [0.25, 0.08, 0.12], [0.25, 0.16, 0.12],
      [0.32, -0.16, 0.12], [0.32, -0.08, 0.12], [0.32, 0.00, 0.12], [0.32, 0.08, 0.12], [0.32, 0.16, 0.12],
      [0.40, -0.16, 0.12], [0.40, -0.08, 0.12], [0.40, 0.00, 0.12], [0.40, 0.08, 0.12], [0.40, 0.16, 0.12],
      [0.25, -0.16, 0.28], [0.25, -0.08, 0.28], [0.25, 0.00, 0.28], [0.25, 0.08, 0.28], [0.25, 0.16, 0.28],
      [0.32, -0.16, 0.28], [0.32, -0.08, 0.28], [0.32, 0.00, 0.28], [0.32, 0.08, 0.28], [0.32, 0.16, 0.28],
      [0.40, -0.16, 0.28], [0.40, -0.08, 0.28], [0.40, 0.00, 0.28], [0.40, 0.08, 0.28], [0.40, 0.16, 0.28]]
x-clear-view: &clear_view           # the tool beyond the cube as the camera sees it
  target_position: [0.25, 0.30, 0.25]
  orientation: [1.0, 0.0, 0.0, 0.0]
  path: joint
x-find-cube: &find_cube
  capture: true
  color: yellow
  shape: cube
  size: 0.05
x-above-the-cube: &above_the_cube   # 5 cm above the top face of a cube found at its centre
  target_offset: [0.0, 0.0, 0.075]
  orientation: [1.0, 0.0, 0.0, 0.0]

steps:
  # the teacher: calibrate, find, demonstrate, learn
  - {robot: hp3jc, behavior: home}
  - {id: calibration_hp3jc, robot: hp3jc, behavior: calibrate, input: *calibration}
  - {robot: hp3jc, behavior: reach, input: *clear_view}
  - id: found_hp3jc
    robot: hp3jc
    behavior: find_colored_object
    input: {<<: *find_cube, camera_pose: "${calibration_hp3jc.camera_pose}"}
  - id: demonstration
    robot: hp3jc
    behavior: reach
    input:
      <<: *above_the_cube
      target_position: "${found_hp3jc.position_world}"
      path: joint
      record_trajectory: true
  - id: skill
    robot: hp3jc
    behavior: learn_skill
    input: {trajectory: "${demonstration.trajectory}", name: reach_colored_object, replace: true}
  # the robots share the table: each parks clear of it when its part is done
  - {robot: hp3jc, behavior: home, input: {configuration: park}}

  # ur5: calibrate, then find the cube at each new place and reach it with the skill
  # (a test that fails is reported, and the next one runs)
  - {robot: ur5, behavior: home}
  - {id: calibration_ur5, robot: ur5, behavior: calibrate, input: *calibration}
  - {robot: ur5, behavior: reach, input: *clear_view}
  - {id: place_ur5_1, robot: ur5, behavior: place_object, input: {object_id: cube, position: [0.30, -0.08, 0.025]}}
  - id: found_ur5_1
    robot: ur5
    behavior: find_colored_object
    input: {<<: *find_cube, camera_pose: "${calibration_ur5.camera_pose}"}
    on_failure: continue
  - id: test_ur5_1
    robot: ur5
    behavior: reach
    input:
      <<: *above_the_cube
      target_position: "${found_ur5_1.position_world}"
      skill: "${skill.skill}"
      record_trajectory: true
    on_failure: continue
  - {robot: ur5, behavior: reach, input: *clear_view}
  - {id: place_ur5_2, robot: ur5, behavior: place_object, input: {object_id: cube, position: [0.30, 0.00, 0.025]}}
  - id: found_ur5_2
    robot: ur5
    behavior: find_colored_object
    input: {<<: *find_cube, camera_pose: "${calibration_ur5.camera_pose}"}
    on_failure: continue
  - id: test_ur5_2
    robot: ur5
    behavior: reach
    input:
      <<: *above_the_cube
      target_position: "${found_ur5_2.position_world}"
      skill: "${skill.skill}"
      record_trajectory: true
    on_failure: continue
  - {robot: ur5, behavior: reach, input: *clear_view}
  - {id: place_ur5_3, robot: ur5, behavior: place_object, input: {object_id: cube, position: [0.30, 0.08, 0.025]}}
  - id: found_ur5_3
    robot: ur5
    behavior: find_colored_object
    input: {<<: *find_cube, camera_pose: "${calibration_ur5.camera_pose}"}
    on_failure: continue
  - id: test_ur5_3
    robot: ur5
    behavior: reach
    input:
      <<: *above_the_cube
      target_position: "${found_ur5_3.position_world}"
      skill: "${skill.skill}"
      record_trajectory: true
    on_failure: continue
  - {robot: ur5, behavior: reach, input: *clear_view}
  - {id: place_ur5_4, robot: ur5, behavior: place_object, input: {object_id: cube, position: [0.36, -0.08, 0.025]}}
  - id: found_ur5_4
    robot: ur5
    behavior: find_colored_object
    input: {<<: *find_cube, camera_pose: "${calibration_ur5.camera_pose}"}
    on_failure: continue
  - id: test_ur5_4
    robot: ur5
    behavior: reach
    input:
      <<: *above_the_cube
      target_position: "${found_ur5_4.position_world}"
      skill: "${skill.skill}"
      record_trajectory: true
    on_failure: continue
  - {robot: ur5, behavior: reach, input: *clear_view}
  - {id: place_ur5_5, robot: ur5, behavior: place_object, input: {object_id: cube, position: [0.36, 0.00, 0.025]}}
  - id: found_ur5_5
    robot: ur5
    behavior: find_colored_object
    input: {<<: *find_cube, camera_pose: "${calibration_ur5.camera_pose}"}
    on_failure: continue
  - id: test_ur5_5
    robot: ur5
    behavior: reach
    input:
      <<: *above_the_cube
      target_position: "${found_ur5_5.position_world}"
      skill: "${skill.skill}"
      record_trajectory: true
    on_failure: continue
  - {robot: ur5, behavior: reach, input: *clear_view}
  - {id: place_ur5_6, robot: ur5, behavior: place_object, input: {object_id: cube, position: [0.36, 0.08, 0.025]}}
  - id: found_ur5_6
    robot: ur5
    behavior: find_colored_object
    input: {<<: *find_cube, camera_pose: "${calibration_ur5.camera_pose}"}
    on_failure: continue
  - id: test_ur5_6
    robot: ur5
    behavior: reach
    input:
      <<: *above_the_cube
      target_position: "${found_ur5_6.position_world}"
      skill: "${skill.skill}"
      record_trajectory: true
    on_failure: continue
  - {robot: ur5, behavior: reach, input: *clear_view}
  - {id: place_ur5_7, robot: ur5, behavior: place_object, input: {object_id: cube, position: [0.42, -0.08, 0.025]}}
  - id: found_ur5_7
    robot: ur5
    behavior: find_colored_object
    input: {<<: *find_cube, camera_pose: "${calibration_ur5.camera_pose}"}
    on_failure: continue
  - id: test_ur5_7
    robot: ur5
    behavior: reach
    input:
      <<: *above_the_cube
      target_position: "${found_ur5_7.position_world}"
      skill: "${skill.skill}"
      record_trajectory: true
    on_failure: continue
  - {robot: ur5, behavior: reach, input: *clear_view}
  - {id: place_ur5_8, robot: ur5, behavior: place_object, input: {object_id: cube, position: [0.42, 0.00, 0.025]}}
  - id: found_ur5_8
    robot: ur5
    behavior: find_colored_object
    input: {<<: *find_cube, camera_pose: "${calibration_ur5.camera_pose}"}
    on_failure: continue
  - id: test_ur5_8
    robot: ur5
    behavior: reach
    input:
      <<: *above_the_cube
      target_position: "${found_ur5_8.position_world}"
      skill: "${skill.skill}"
      record_trajectory: true
    on_failure: continue
  - {robot: ur5, behavior: reach, input: *clear_view}
  - {id: place_ur5_9, robot: ur5, behavior: place_object, input: {object_id: cube, position: [0.42, 0.08, 0.025]}}
  - id: found_ur5_9
    robot: ur5
    behavior: find_colored_object
    input: {<<: *find_cube, camera_pose: "${calibration_ur5.camera_pose}"}
    on_failure: continue
  - id: test_ur5_9
    robot: ur5
    behavior: reach
    input:
      <<: *above_the_cube
      target_position: "${found_ur5_9.position_world}"
      skill: "${skill.skill}"
      record_trajectory: true
    on_failure: continue
  - {robot: ur5, behavior: home, input: {configuration: park}}

  # baxter: calibrate, then find the cube at each new place and reach it with the skill
  # (a test that fails is reported, and the next one runs)
  - {robot: baxter, behavior: home}
  # Baxter's home reaches behind the parked HP3JC: the way out to the table goes around it
  - {robot: baxter, behavior: reach, input: {<<: *clear_view, avoid: plan}}
  - {id: calibration_baxter, robot: baxter, behavior: calibrate, input: *calibration}
  - {robot: baxter, behavior: reach, input: *clear_view}
  - {id: place_baxter_1, robot: baxter, behavior: place_object, input: {object_id: cube, position: [0.30, -0.08, 0.025]}}
  - id: found_baxter_1
    robot: baxter
    behavior: find_colored_object
    input: {<<: *find_cube, camera_pose: "${calibration_baxter.camera_pose}"}
    on_failure: continue
  - id: test_baxter_1
    robot: baxter
    behavior: reach
    input:
      <<: *above_the_cube
      target_position: "${found_baxter_1.position_world}"
      skill: "${skill.skill}"
      record_trajectory: true
    on_failure: continue
  - {robot: baxter, behavior: reach, input: *clear_view}
  - {id: place_baxter_2, robot: baxter, behavior: place_object, input: {object_id: cube, position: [0.30, 0.00, 0.025]}}
  - id: found_baxter_2
    robot: baxter
    behavior: find_colored_object
    input: {<<: *find_cube, camera_pose: "${calibration_baxter.camera_pose}"}
    on_failure: continue
  - id: test_baxter_2
    robot: baxter
    behavior: reach
    input:
      <<: *above_the_cube
      target_position: "${found_baxter_2.position_world}"
      skill: "${skill.skill}"
      record_trajectory: true
    on_failure: continue
  - {robot: baxter, behavior: reach, input: *clear_view}
  - {id: place_baxter_3, robot: baxter, behavior: place_object, input: {object_id: cube, position: [0.30, 0.08, 0.025]}}
  - id: found_baxter_3
    robot: baxter
    behavior: find_colored_object
    input: {<<: *find_cube, camera_pose: "${calibration_baxter.camera_pose}"}
    on_failure: continue
  - id: test_baxter_3
    robot: baxter
    behavior: reach
    input:
      <<: *above_the_cube
      target_position: "${found_baxter_3.position_world}"
      skill: "${skill.skill}"
      record_trajectory: true
    on_failure: continue
  - {robot: baxter, behavior: reach, input: *clear_view}
  - {id: place_baxter_4, robot: baxter, behavior: place_object, input: {object_id: cube, position: [0.36, -0.08, 0.025]}}
  - id: found_baxter_4
    robot: baxter
    behavior: find_colored_object
    input: {<<: *find_cube, camera_pose: "${calibration_baxter.camera_pose}"}
    on_failure: continue
  - id: test_baxter_4
    robot: baxter
    behavior: reach
    input:
      <<: *above_the_cube
      target_position: "${found_baxter_4.position_world}"
      skill: "${skill.skill}"
      record_trajectory: true
    on_failure: continue
  - {robot: baxter, behavior: reach, input: *clear_view}
  - {id: place_baxter_5, robot: baxter, behavior: place_object, input: {object_id: cube, position: [0.36, 0.00, 0.025]}}
  - id: found_baxter_5
    robot: baxter
    behavior: find_colored_object
    input: {<<: *find_cube, camera_pose: "${calibration_baxter.camera_pose}"}
    on_failure: continue
  - id: test_baxter_5
    robot: baxter
    behavior: reach
    input:
      <<: *above_the_cube
      target_position: "${found_baxter_5.position_world}"
      skill: "${skill.skill}"
      record_trajectory: true
    on_failure: continue
  - {robot: baxter, behavior: reach, input: *clear_view}
  - {id: place_baxter_6, robot: baxter, behavior: place_object, input: {object_id: cube, position: [0.36, 0.08, 0.025]}}
  - id: found_baxter_6
    robot: baxter
    behavior: find_colored_object
    input: {<<: *find_cube, camera_pose: "${calibration_baxter.camera_pose}"}
    on_failure: continue
  - id: test_baxter_6
    robot: baxter
    behavior: reach
    input:
      <<: *above_the_cube
      target_position: "${found_baxter_6.position_world}"
      skill: "${skill.skill}"
      record_trajectory: true
    on_failure: continue
  - {robot: baxter, behavior: reach, input: *clear_view}
  - {id: place_baxter_7, robot: baxter, behavior: place_object, input: {object_id: cube, position: [0.42, -0.08, 0.025]}}
  - id: found_baxter_7
    robot: baxter
    behavior: find_colored_object
    input: {<<: *find_cube, camera_pose: "${calibration_baxter.camera_pose}"}
    on_failure: continue
  - id: test_baxter_7
    robot: baxter
    behavior: reach
    input:
      <<: *above_the_cube
      target_position: "${found_baxter_7.position_world}"
      skill: "${skill.skill}"
      record_trajectory: true
    on_failure: continue
  - {robot: baxter, behavior: reach, input: *clear_view}
  - {id: place_baxter_8, robot: baxter, behavior: place_object, input: {object_id: cube, position: [0.42, 0.00, 0.025]}}
  - id: found_baxter_8
    robot: baxter
    behavior: find_colored_object
    input: {<<: *find_cube, camera_pose: "${calibration_baxter.camera_pose}"}
    on_failure: continue
  - id: test_baxter_8
    robot: baxter
    behavior: reach
    input:
      <<: *above_the_cube
      target_position: "${found_baxter_8.position_world}"
      skill: "${skill.skill}"
      record_trajectory: true
    on_failure: continue
  - {robot: baxter, behavior: reach, input: *clear_view}
  - {id: place_baxter_9, robot: baxter, behavior: place_object, input: {object_id: cube, position: [0.42, 0.08, 0.025]}}
  - id: found_baxter_9
    robot: baxter
    behavior: find_colored_object
    input: {<<: *find_cube, camera_pose: "${calibration_baxter.camera_pose}"}
    on_failure: continue
  - id: test_baxter_9
    robot: baxter
    behavior: reach
    input:
      <<: *above_the_cube
      target_position: "${found_baxter_9.position_world}"
      skill: "${skill.skill}"
      record_trajectory: true
    on_failure: continue
