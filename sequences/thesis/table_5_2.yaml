# yaml-language-server: $schema=../../schemas/json/sequence.schema.json
# The thesis's section 5.2, Find Colored Object, on the UR5 (Table 5.2), as
# `robobasis experiments` runs it. Written by robobasis.thesis.task_files from
# li2016_tables.json: do not edit. The HP3JC demonstrates one reach facing forward;
# the UR5 goes home and replays the skill to each of the thesis's 27 goals;
# the UR5 stands where the HP3JC stands; the goals are Table 5.2's (dm), in m.
robots:
  ur5: {base_pose: {position: [0.0, 0.0, 0.0], quaternion_xyzw: [0.0, 0.0, 0.0, 1.0]}, floor: false}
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
  # the UR5: home, then the skill to the goal, facing forward
  # Test1: (3.8622, -0.1122, 1.0254) dm
  - {robot: ur5, behavior: home}
  - id: test_1
    robot: ur5
    behavior: reach
    input:
      target_position: [0.38622, -0.01122, 0.10254]
      orientation: [0.010267760054208, 0.707032229182991, -0.010267760054208, 0.707032229182991]
      skill: "${skill.skill}"
    on_failure: continue
  # Test2: (3.8622, -0.1122, 1.709) dm
  - {robot: ur5, behavior: home}
  - id: test_2
    robot: ur5
    behavior: reach
    input:
      target_position: [0.38622, -0.01122, 0.1709]
      orientation: [0.010267760054208, 0.707032229182991, -0.010267760054208, 0.707032229182991]
      skill: "${skill.skill}"
    on_failure: continue
  # Test3: (3.8622, -0.1122, 2.3926) dm
  - {robot: ur5, behavior: home}
  - id: test_3
    robot: ur5
    behavior: reach
    input:
      target_position: [0.38622, -0.01122, 0.23926]
      orientation: [0.010267760054208, 0.707032229182991, -0.010267760054208, 0.707032229182991]
      skill: "${skill.skill}"
    on_failure: continue
  # Test4: (3.8622, -0.187, 1.0254) dm
  - {robot: ur5, behavior: home}
  - id: test_4
    robot: ur5
    behavior: reach
    input:
      target_position: [0.38622, -0.0187, 0.10254]
      orientation: [0.017103321875392, 0.706899905489332, -0.017103321875392, 0.706899905489332]
      skill: "${skill.skill}"
    on_failure: continue
  # Test5: (3.8622, -0.187, 1.709) dm
  - {robot: ur5, behavior: home}
  - id: test_5
    robot: ur5
    behavior: reach
    input:
      target_position: [0.38622, -0.0187, 0.1709]
      orientation: [0.017103321875392, 0.706899905489332, -0.017103321875392, 0.706899905489332]
      skill: "${skill.skill}"
    on_failure: continue
  # Test6: (3.8622, -0.187, 2.3926) dm
  - {robot: ur5, behavior: home}
  - id: test_6
    robot: ur5
    behavior: reach
    input:
      target_position: [0.38622, -0.0187, 0.23926]
      orientation: [0.017103321875392, 0.706899905489332, -0.017103321875392, 0.706899905489332]
      skill: "${skill.skill}"
    on_failure: continue
  # Test7: (3.8622, -0.2618, 1.0254) dm
  - {robot: ur5, behavior: home}
  - id: test_7
    robot: ur5
    behavior: reach
    input:
      target_position: [0.38622, -0.02618, 0.10254]
      orientation: [0.023924515083869, 0.706701929796432, -0.023924515083869, 0.706701929796432]
      skill: "${skill.skill}"
    on_failure: continue
  # Test8: (3.8622, -0.2618, 1.709) dm
  - {robot: ur5, behavior: home}
  - id: test_8
    robot: ur5
    behavior: reach
    input:
      target_position: [0.38622, -0.02618, 0.1709]
      orientation: [0.023924515083869, 0.706701929796432, -0.023924515083869, 0.706701929796432]
      skill: "${skill.skill}"
    on_failure: continue
  # Test9: (3.8622, -0.2618, 2.3926) dm
  - {robot: ur5, behavior: home}
  - id: test_9
    robot: ur5
    behavior: reach
    input:
      target_position: [0.38622, -0.02618, 0.23926]
      orientation: [0.023924515083869, 0.706701929796432, -0.023924515083869, 0.706701929796432]
      skill: "${skill.skill}"
    on_failure: continue
  # Test10: (6.437, -0.1122, 1.0254) dm
  - {robot: ur5, behavior: home}
  - id: test_10
    robot: ur5
    behavior: reach
    input:
      target_position: [0.6437, -0.01122, 0.10254]
      orientation: [0.006161903329781, 0.707079932502227, -0.006161903329781, 0.707079932502227]
      skill: "${skill.skill}"
    on_failure: continue
  # Test11: (6.437, -0.1122, 1.709) dm
  - {robot: ur5, behavior: home}
  - id: test_11
    robot: ur5
    behavior: reach
    input:
      target_position: [0.6437, -0.01122, 0.1709]
      orientation: [0.006161903329781, 0.707079932502227, -0.006161903329781, 0.707079932502227]
      skill: "${skill.skill}"
    on_failure: continue
  # Test12: (6.437, -0.1122, 2.3926) dm
  - {robot: ur5, behavior: home}
  - id: test_12
    robot: ur5
    behavior: reach
    input:
      target_position: [0.6437, -0.01122, 0.23926]
      orientation: [0.006161903329781, 0.707079932502227, -0.006161903329781, 0.707079932502227]
      skill: "${skill.skill}"
    on_failure: continue
  # Test13: (6.437, -0.187, 1.0254) dm
  - {robot: ur5, behavior: home}
  - id: test_13
    robot: ur5
    behavior: reach
    input:
      target_position: [0.6437, -0.0187, 0.10254]
      orientation: [0.010267760054208, 0.707032229182991, -0.010267760054208, 0.707032229182991]
      skill: "${skill.skill}"
    on_failure: continue
  # Test14: (6.437, -0.187, 1.709) dm
  - {robot: ur5, behavior: home}
  - id: test_14
    robot: ur5
    behavior: reach
    input:
      target_position: [0.6437, -0.0187, 0.1709]
      orientation: [0.010267760054208, 0.707032229182991, -0.010267760054208, 0.707032229182991]
      skill: "${skill.skill}"
    on_failure: continue
  # Test15: (6.437, -0.187, 2.3926) dm
  - {robot: ur5, behavior: home}
  - id: test_15
    robot: ur5
    behavior: reach
    input:
      target_position: [0.6437, -0.0187, 0.23926]
      orientation: [0.010267760054208, 0.707032229182991, -0.010267760054208, 0.707032229182991]
      skill: "${skill.skill}"
    on_failure: continue
  # Test16: (6.437, -0.2618, 1.0254) dm
  - {robot: ur5, behavior: home}
  - id: test_16
    robot: ur5
    behavior: reach
    input:
      target_position: [0.6437, -0.02618, 0.10254]
      orientation: [0.014370502337384, 0.706960740538378, -0.014370502337384, 0.706960740538378]
      skill: "${skill.skill}"
    on_failure: continue
  # Test17: (6.437, -0.2618, 1.709) dm
  - {robot: ur5, behavior: home}
  - id: test_17
    robot: ur5
    behavior: reach
    input:
      target_position: [0.6437, -0.02618, 0.1709]
      orientation: [0.014370502337384, 0.706960740538378, -0.014370502337384, 0.706960740538378]
      skill: "${skill.skill}"
    on_failure: continue
  # Test18: (6.437, -0.2618, 2.3926) dm
  - {robot: ur5, behavior: home}
  - id: test_18
    robot: ur5
    behavior: reach
    input:
      target_position: [0.6437, -0.02618, 0.23926]
      orientation: [0.014370502337384, 0.706960740538378, -0.014370502337384, 0.706960740538378]
      skill: "${skill.skill}"
    on_failure: continue
  # Test19: (9.0118, -0.1122, 1.0254) dm
  - {robot: ur5, behavior: home}
  - id: test_19
    robot: ur5
    behavior: reach
    input:
      target_position: [0.90118, -0.01122, 0.10254]
      orientation: [0.004401605089833, 0.707093081476996, -0.004401605089833, 0.707093081476996]
      skill: "${skill.skill}"
    on_failure: continue
  # Test20: (9.0118, -0.1122, 1.709) dm
  - {robot: ur5, behavior: home}
  - id: test_20
    robot: ur5
    behavior: reach
    input:
      target_position: [0.90118, -0.01122, 0.1709]
      orientation: [0.004401605089833, 0.707093081476996, -0.004401605089833, 0.707093081476996]
      skill: "${skill.skill}"
    on_failure: continue
  # Test21: (9.0118, -0.1122, 2.3926) dm
  - {robot: ur5, behavior: home}
  - id: test_21
    robot: ur5
    behavior: reach
    input:
      target_position: [0.90118, -0.01122, 0.23926]
      orientation: [0.004401605089833, 0.707093081476996, -0.004401605089833, 0.707093081476996]
      skill: "${skill.skill}"
    on_failure: continue
  # Test22: (9.0118, -0.187, 1.0254) dm
  - {robot: ur5, behavior: home}
  - id: test_22
    robot: ur5
    behavior: reach
    input:
      target_position: [0.90118, -0.0187, 0.10254]
      orientation: [0.007335250617426, 0.707068733645025, -0.007335250617426, 0.707068733645025]
      skill: "${skill.skill}"
    on_failure: continue
  # Test23: (9.0118, -0.187, 1.709) dm
  - {robot: ur5, behavior: home}
  - id: test_23
    robot: ur5
    behavior: reach
    input:
      target_position: [0.90118, -0.0187, 0.1709]
      orientation: [0.007335250617426, 0.707068733645025, -0.007335250617426, 0.707068733645025]
      skill: "${skill.skill}"
    on_failure: continue
  # Test24: (9.0118, -0.187, 2.3926) dm
  - {robot: ur5, behavior: home}
  - id: test_24
    robot: ur5
    behavior: reach
    input:
      target_position: [0.90118, -0.0187, 0.23926]
      orientation: [0.007335250617426, 0.707068733645025, -0.007335250617426, 0.707068733645025]
      skill: "${skill.skill}"
    on_failure: continue
  # Test25: (9.0118, -0.2618, 1.0254) dm
  - {robot: ur5, behavior: home}
  - id: test_25
    robot: ur5
    behavior: reach
    input:
      target_position: [0.90118, -0.02618, 0.10254]
      orientation: [0.010267760054208, 0.707032229182991, -0.010267760054208, 0.707032229182991]
      skill: "${skill.skill}"
    on_failure: continue
  # Test26: (9.0118, -0.2618, 1.709) dm
  - {robot: ur5, behavior: home}
  - id: test_26
    robot: ur5
    behavior: reach
    input:
      target_position: [0.90118, -0.02618, 0.1709]
      orientation: [0.010267760054208, 0.707032229182991, -0.010267760054208, 0.707032229182991]
      skill: "${skill.skill}"
    on_failure: continue
  # Test27: (9.0118, -0.2618, 2.3926) dm
  - {robot: ur5, behavior: home}
  - id: test_27
    robot: ur5
    behavior: reach
    input:
      target_position: [0.90118, -0.02618, 0.23926]
      orientation: [0.010267760054208, 0.707032229182991, -0.010267760054208, 0.707032229182991]
      skill: "${skill.skill}"
    on_failure: continue
