# yaml-language-server: $schema=../../schemas/json/sequence.schema.json
# The thesis's section 5.2, Find Colored Object, on the Baxter (Table 5.3), as
# `robobasis experiments` runs it. Written by robobasis.thesis.task_files from
# li2016_tables.json: do not edit. The HP3JC demonstrates one reach facing forward;
# the Baxter goes home and replays the skill to each of the thesis's 27 goals;
# Baxter stands so that the demonstrated goal lies at (10.243, 0, 6.326) dm in its
# base frame; the goals are Table 5.3's, given there in that frame (dm), here in
# the world (m).
robots:
  baxter: {base_pose: {position: [-0.3806, -0.0187, -0.4617], quaternion_xyzw: [0.0, 0.0, 0.0, 1.0]}, floor: false}
steps:
  - {robot: hp3jc, behavior: home}
  - id: demo_start
    robot: hp3jc
    behavior: reach
    input: {target_position: [0.4, 0.0, 0.3], orientation: [0.0, 0.707106781186547, 0.0, 0.707106781186548], path: joint}
  - id: demonstration
    robot: hp3jc
    behavior: reach
    input: {target_position: [0.6437, -0.0187, 0.1709], orientation: [0.010267760054208, 0.707032229182991, -0.010267760054208, 0.707032229182991], path: joint, record_trajectory: true}
  - id: skill
    robot: hp3jc
    behavior: learn_skill
    input: {trajectory: "${demonstration.trajectory}", name: reach_colored_object, replace: true}
  # the Baxter: home, then the skill to the goal, facing forward
  # Test1: (9.743, -0.5, 5.826) dm
  - {robot: baxter, behavior: home}
  - id: test_1
    robot: baxter
    behavior: reach
    input:
      target_position: [0.5937, -0.0687, 0.1209]
      orientation: [0.040707766021735, 0.705934046342518, -0.040707766021735, 0.705934046342518]
      skill: "${skill.skill}"
    on_failure: continue
  # Test2: (9.743, -0.5, 6.326) dm
  - {robot: baxter, behavior: home}
  - id: test_2
    robot: baxter
    behavior: reach
    input:
      target_position: [0.5937, -0.0687, 0.1709]
      orientation: [0.040707766021735, 0.705934046342518, -0.040707766021735, 0.705934046342518]
      skill: "${skill.skill}"
    on_failure: continue
  # Test3: (9.743, -0.5, 6.826) dm
  - {robot: baxter, behavior: home}
  - id: test_3
    robot: baxter
    behavior: reach
    input:
      target_position: [0.5937, -0.0687, 0.2209]
      orientation: [0.040707766021735, 0.705934046342518, -0.040707766021735, 0.705934046342518]
      skill: "${skill.skill}"
    on_failure: continue
  # Test4: (9.743, 0, 5.826) dm
  - {robot: baxter, behavior: home}
  - id: test_4
    robot: baxter
    behavior: reach
    input:
      target_position: [0.5937, -0.0187, 0.1209]
      orientation: [0.011131868465591, 0.707019152148274, -0.011131868465591, 0.707019152148274]
      skill: "${skill.skill}"
    on_failure: continue
  # Test5: (9.743, 0, 6.326) dm
  - {robot: baxter, behavior: home}
  - id: test_5
    robot: baxter
    behavior: reach
    input:
      target_position: [0.5937, -0.0187, 0.1709]
      orientation: [0.011131868465591, 0.707019152148274, -0.011131868465591, 0.707019152148274]
      skill: "${skill.skill}"
    on_failure: continue
  # Test6: (9.743, 0, 6.826) dm
  - {robot: baxter, behavior: home}
  - id: test_6
    robot: baxter
    behavior: reach
    input:
      target_position: [0.5937, -0.0187, 0.2209]
      orientation: [0.011131868465591, 0.707019152148274, -0.011131868465591, 0.707019152148274]
      skill: "${skill.skill}"
    on_failure: continue
  # Test7: (9.743, 0.5, 5.826) dm
  - {robot: baxter, behavior: home}
  - id: test_7
    robot: baxter
    behavior: reach
    input:
      target_position: [0.5937, 0.0313, 0.1209]
      orientation: [-0.018620022986935, 0.706861581035471, 0.018620022986935, 0.706861581035471]
      skill: "${skill.skill}"
    on_failure: continue
  # Test8: (9.743, 0.5, 6.326) dm
  - {robot: baxter, behavior: home}
  - id: test_8
    robot: baxter
    behavior: reach
    input:
      target_position: [0.5937, 0.0313, 0.1709]
      orientation: [-0.018620022986935, 0.706861581035471, 0.018620022986935, 0.706861581035471]
      skill: "${skill.skill}"
    on_failure: continue
  # Test9: (9.743, 0.5, 6.826) dm
  - {robot: baxter, behavior: home}
  - id: test_9
    robot: baxter
    behavior: reach
    input:
      target_position: [0.5937, 0.0313, 0.2209]
      orientation: [-0.018620022986935, 0.706861581035471, 0.018620022986935, 0.706861581035471]
      skill: "${skill.skill}"
    on_failure: continue
  # Test10: (10.243, -0.5, 5.826) dm
  - {robot: baxter, behavior: home}
  - id: test_10
    robot: baxter
    behavior: reach
    input:
      target_position: [0.6437, -0.0687, 0.1209]
      orientation: [0.037573596931571, 0.706107799711647, -0.037573596931571, 0.706107799711647]
      skill: "${skill.skill}"
    on_failure: continue
  # Test11: (10.243, -0.5, 6.326) dm
  - {robot: baxter, behavior: home}
  - id: test_11
    robot: baxter
    behavior: reach
    input:
      target_position: [0.6437, -0.0687, 0.1709]
      orientation: [0.037573596931571, 0.706107799711647, -0.037573596931571, 0.706107799711647]
      skill: "${skill.skill}"
    on_failure: continue
  # Test12: (10.243, -0.5, 6.826) dm
  - {robot: baxter, behavior: home}
  - id: test_12
    robot: baxter
    behavior: reach
    input:
      target_position: [0.6437, -0.0687, 0.2209]
      orientation: [0.037573596931571, 0.706107799711647, -0.037573596931571, 0.706107799711647]
      skill: "${skill.skill}"
    on_failure: continue
  # Test13: (10.243, 0, 5.826) dm
  - {robot: baxter, behavior: home}
  - id: test_13
    robot: baxter
    behavior: reach
    input:
      target_position: [0.6437, -0.0187, 0.1209]
      orientation: [0.010267760054208, 0.707032229182991, -0.010267760054208, 0.707032229182991]
      skill: "${skill.skill}"
    on_failure: continue
  # Test14: (10.243, 0, 6.326) dm
  - {robot: baxter, behavior: home}
  - id: test_14
    robot: baxter
    behavior: reach
    input:
      target_position: [0.6437, -0.0187, 0.1709]
      orientation: [0.010267760054208, 0.707032229182991, -0.010267760054208, 0.707032229182991]
      skill: "${skill.skill}"
    on_failure: continue
  # Test15: (10.243, 0, 6.826) dm
  - {robot: baxter, behavior: home}
  - id: test_15
    robot: baxter
    behavior: reach
    input:
      target_position: [0.6437, -0.0187, 0.2209]
      orientation: [0.010267760054208, 0.707032229182991, -0.010267760054208, 0.707032229182991]
      skill: "${skill.skill}"
    on_failure: continue
  # Test16: (10.243, 0.5, 5.826) dm
  - {robot: baxter, behavior: home}
  - id: test_16
    robot: baxter
    behavior: reach
    input:
      target_position: [0.6437, 0.0313, 0.1209]
      orientation: [-0.01717636197117, 0.706898134521117, 0.01717636197117, 0.706898134521117]
      skill: "${skill.skill}"
    on_failure: continue
  # Test17: (10.243, 0.5, 6.326) dm
  - {robot: baxter, behavior: home}
  - id: test_17
    robot: baxter
    behavior: reach
    input:
      target_position: [0.6437, 0.0313, 0.1709]
      orientation: [-0.01717636197117, 0.706898134521117, 0.01717636197117, 0.706898134521117]
      skill: "${skill.skill}"
    on_failure: continue
  # Test18: (10.243, 0.5, 6.826) dm
  - {robot: baxter, behavior: home}
  - id: test_18
    robot: baxter
    behavior: reach
    input:
      target_position: [0.6437, 0.0313, 0.2209]
      orientation: [-0.01717636197117, 0.706898134521117, 0.01717636197117, 0.706898134521117]
      skill: "${skill.skill}"
    on_failure: continue
  # Test19: (10.743, -0.5, 5.826) dm
  - {robot: baxter, behavior: home}
  - id: test_19
    robot: baxter
    behavior: reach
    input:
      target_position: [0.6937, -0.0687, 0.1209]
      orientation: [0.034885896486818, 0.706245689704589, -0.034885896486818, 0.706245689704589]
      skill: "${skill.skill}"
    on_failure: continue
  # Test20: (10.743, -0.5, 6.326) dm
  - {robot: baxter, behavior: home}
  - id: test_20
    robot: baxter
    behavior: reach
    input:
      target_position: [0.6937, -0.0687, 0.1709]
      orientation: [0.034885896486818, 0.706245689704589, -0.034885896486818, 0.706245689704589]
      skill: "${skill.skill}"
    on_failure: continue
  # Test21: (10.743, -0.5, 6.826) dm
  - {robot: baxter, behavior: home}
  - id: test_21
    robot: baxter
    behavior: reach
    input:
      target_position: [0.6937, -0.0687, 0.2209]
      orientation: [0.034885896486818, 0.706245689704589, -0.034885896486818, 0.706245689704589]
      skill: "${skill.skill}"
    on_failure: continue
  # Test22: (10.743, 0, 5.826) dm
  - {robot: baxter, behavior: home}
  - id: test_22
    robot: baxter
    behavior: reach
    input:
      target_position: [0.6937, -0.0187, 0.1209]
      orientation: [0.009528106689416, 0.707042583712548, -0.009528106689416, 0.707042583712548]
      skill: "${skill.skill}"
    on_failure: continue
  # Test23: (10.743, 0, 6.326) dm
  - {robot: baxter, behavior: home}
  - id: test_23
    robot: baxter
    behavior: reach
    input:
      target_position: [0.6937, -0.0187, 0.1709]
      orientation: [0.009528106689416, 0.707042583712548, -0.009528106689416, 0.707042583712548]
      skill: "${skill.skill}"
    on_failure: continue
  # Test24: (10.743, 0, 6.826) dm
  - {robot: baxter, behavior: home}
  - id: test_24
    robot: baxter
    behavior: reach
    input:
      target_position: [0.6937, -0.0187, 0.2209]
      orientation: [0.009528106689416, 0.707042583712548, -0.009528106689416, 0.707042583712548]
      skill: "${skill.skill}"
    on_failure: continue
  # Test25: (10.743, 0.5, 5.826) dm
  - {robot: baxter, behavior: home}
  - id: test_25
    robot: baxter
    behavior: reach
    input:
      target_position: [0.6937, 0.0313, 0.1209]
      orientation: [-0.015940296653994, 0.706927087430226, 0.015940296653994, 0.706927087430226]
      skill: "${skill.skill}"
    on_failure: continue
  # Test26: (10.743, 0.5, 6.326) dm
  - {robot: baxter, behavior: home}
  - id: test_26
    robot: baxter
    behavior: reach
    input:
      target_position: [0.6937, 0.0313, 0.1709]
      orientation: [-0.015940296653994, 0.706927087430226, 0.015940296653994, 0.706927087430226]
      skill: "${skill.skill}"
    on_failure: continue
  # Test27: (10.743, 0.5, 6.826) dm
  - {robot: baxter, behavior: home}
  - id: test_27
    robot: baxter
    behavior: reach
    input:
      target_position: [0.6937, 0.0313, 0.2209]
      orientation: [-0.015940296653994, 0.706927087430226, 0.015940296653994, 0.706927087430226]
      skill: "${skill.skill}"
    on_failure: continue
