# yaml-language-server: $schema=../../schemas/json/sequence.schema.json
# The thesis's section 5.1, Reach and Align (Table 5.1), as `robobasis experiments` runs
# it. Written by robobasis.thesis.task_files from li2016_tables.json: do not edit.
# The HP3JC takes Table 5.1's goals facing forward; each move is learned as a skill and
# the UR5, standing where the HP3JC stands, reproduces the taught pose with it.
robots:
  ur5: {base_pose: {position: [0.0, 0.0, 0.0], quaternion_xyzw: [0.0, 0.0, 0.0, 1.0]}, floor: false}
steps:
  - {robot: hp3jc, behavior: home}
  # step1: (0.568, 5.249, 1.4115) dm
  - id: taught_1
    robot: hp3jc
    behavior: reach
    input: {target_position: [0.0568, 0.5249, 0.14115], orientation: [-0.472339115015658, 0.526208856278783, 0.472339115015658, 0.526208856278783], path: joint, record_trajectory: true}
  - id: learn_1
    robot: hp3jc
    behavior: learn_skill
    input: {trajectory: "${taught_1.trajectory}", name: reach_align_step1, replace: true}
  # step2: (4.301, 4.371, 1.331) dm
  - id: taught_2
    robot: hp3jc
    behavior: reach
    input: {target_position: [0.4301, 0.4371, 0.1331], orientation: [-0.273232411449612, 0.652184060931751, 0.273232411449612, 0.652184060931751], path: joint, record_trajectory: true}
  - id: learn_2
    robot: hp3jc
    behavior: learn_skill
    input: {trajectory: "${taught_2.trajectory}", name: reach_align_step2, replace: true}
  # step3: (6.652, 0.164, 1.304) dm
  - id: taught_3
    robot: hp3jc
    behavior: reach
    input: {target_position: [0.6652, 0.0164, 0.1304], orientation: [-0.008714603854204, 0.707053078403357, 0.008714603854204, 0.707053078403357], path: joint, record_trajectory: true}
  - id: learn_3
    robot: hp3jc
    behavior: learn_skill
    input: {trajectory: "${taught_3.trajectory}", name: reach_align_step3, replace: true}
  # step4: (5.17, -3.739, 1.334) dm
  - id: taught_4
    robot: hp3jc
    behavior: reach
    input: {target_position: [0.517, -0.3739, 0.1334], orientation: [0.217773486692247, 0.672736730448027, -0.217773486692247, 0.672736730448027], path: joint, record_trajectory: true}
  - id: learn_4
    robot: hp3jc
    behavior: learn_skill
    input: {trajectory: "${taught_4.trajectory}", name: reach_align_step4, replace: true}
  # step5: (1.397, -5.264, 1.435) dm
  - id: taught_5
    robot: hp3jc
    behavior: reach
    input: {target_position: [0.1397, -0.5264, 0.1435], orientation: [0.431129848429579, 0.560470386187432, -0.431129848429579, 0.560470386187431], path: joint, record_trajectory: true}
  - id: learn_5
    robot: hp3jc
    behavior: learn_skill
    input: {trajectory: "${taught_5.trajectory}", name: reach_align_step5, replace: true}
  # step6: (1.384, -3.804, 5.216) dm
  - id: taught_6
    robot: hp3jc
    behavior: reach
    input: {target_position: [0.1384, -0.3804, 0.5216], orientation: [0.405616277998322, 0.57920241282542, -0.405616277998322, 0.57920241282542], path: joint, record_trajectory: true}
  - id: learn_6
    robot: hp3jc
    behavior: learn_skill
    input: {trajectory: "${taught_6.trajectory}", name: reach_align_step6, replace: true}
  # step7: (3.773, -2.953, 5.24) dm
  - id: taught_7
    robot: hp3jc
    behavior: reach
    input: {target_position: [0.3773, -0.2953, 0.524], orientation: [0.230497842204295, 0.668483915093822, -0.230497842204295, 0.668483915093822], path: joint, record_trajectory: true}
  - id: learn_7
    robot: hp3jc
    behavior: learn_skill
    input: {trajectory: "${taught_7.trajectory}", name: reach_align_step7, replace: true}
  # step8: (5.19, 0.036, 5.255) dm
  - id: taught_8
    robot: hp3jc
    behavior: reach
    input: {target_position: [0.519, 0.0036, 0.5255], orientation: [-0.002430855323918, 0.700905049007177, 0.002473656348865, 0.713246159641192], path: joint, record_trajectory: true}
  - id: learn_8
    robot: hp3jc
    behavior: learn_skill
    input: {trajectory: "${taught_8.trajectory}", name: reach_align_step8, replace: true}
  # step9: (3.521, 3.183, 5.206) dm
  - id: taught_9
    robot: hp3jc
    behavior: reach
    input: {target_position: [0.3521, 0.3183, 0.5206], orientation: [-0.254059429793843, 0.65988923777618, 0.254059429793843, 0.65988923777618], path: joint, record_trajectory: true}
  - id: learn_9
    robot: hp3jc
    behavior: learn_skill
    input: {trajectory: "${taught_9.trajectory}", name: reach_align_step9, replace: true}
  # step10: (1.519, 3.788, 5.162) dm
  - id: taught_10
    robot: hp3jc
    behavior: reach
    input: {target_position: [0.1519, 0.3788, 0.5162], orientation: [-0.396171299384942, 0.585703253827095, 0.396171299384942, 0.585703253827095], path: joint, record_trajectory: true}
  - id: learn_10
    robot: hp3jc
    behavior: learn_skill
    input: {trajectory: "${taught_10.trajectory}", name: reach_align_step10, replace: true}
  # the UR5 reproduces the taught poses with the skills
  - {robot: ur5, behavior: home}
  - id: step_1
    robot: ur5
    behavior: reach
    input:
      target_position: "${taught_1.final_pose.position}"
      orientation: "${taught_1.final_pose.quaternion_xyzw}"
      skill: "${learn_1.skill}"
    on_failure: continue
  - id: step_2
    robot: ur5
    behavior: reach
    input:
      target_position: "${taught_2.final_pose.position}"
      orientation: "${taught_2.final_pose.quaternion_xyzw}"
      skill: "${learn_2.skill}"
    on_failure: continue
  - id: step_3
    robot: ur5
    behavior: reach
    input:
      target_position: "${taught_3.final_pose.position}"
      orientation: "${taught_3.final_pose.quaternion_xyzw}"
      skill: "${learn_3.skill}"
    on_failure: continue
  - id: step_4
    robot: ur5
    behavior: reach
    input:
      target_position: "${taught_4.final_pose.position}"
      orientation: "${taught_4.final_pose.quaternion_xyzw}"
      skill: "${learn_4.skill}"
    on_failure: continue
  - id: step_5
    robot: ur5
    behavior: reach
    input:
      target_position: "${taught_5.final_pose.position}"
      orientation: "${taught_5.final_pose.quaternion_xyzw}"
      skill: "${learn_5.skill}"
    on_failure: continue
  - id: step_6
    robot: ur5
    behavior: reach
    input:
      target_position: "${taught_6.final_pose.position}"
      orientation: "${taught_6.final_pose.quaternion_xyzw}"
      skill: "${learn_6.skill}"
    on_failure: continue
  - id: step_7
    robot: ur5
    behavior: reach
    input:
      target_position: "${taught_7.final_pose.position}"
      orientation: "${taught_7.final_pose.quaternion_xyzw}"
      skill: "${learn_7.skill}"
    on_failure: continue
  - id: step_8
    robot: ur5
    behavior: reach
    input:
      target_position: "${taught_8.final_pose.position}"
      orientation: "${taught_8.final_pose.quaternion_xyzw}"
      skill: "${learn_8.skill}"
    on_failure: continue
  - id: step_9
    robot: ur5
    behavior: reach
    input:
      target_position: "${taught_9.final_pose.position}"
      orientation: "${taught_9.final_pose.quaternion_xyzw}"
      skill: "${learn_9.skill}"
    on_failure: continue
  - id: step_10
    robot: ur5
    behavior: reach
    input:
      target_position: "${taught_10.final_pose.position}"
      orientation: "${taught_10.final_pose.quaternion_xyzw}"
      skill: "${learn_10.skill}"
    on_failure: continue
