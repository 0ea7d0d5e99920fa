# yaml-language-server: $schema=../schemas/json/sequence.schema.json
# The thesis's workflow as one task file: the HP3JC demonstrates a reach (its motion is
# recorded), the motion is learned as a skill, and the UR5 and Baxter reach a new goal with
# it, each where it stands in the shared world frame.
#   robobasis run sequences/teach_and_transfer.yaml
robot: hp3jc
world: {skill_library: skills}
steps:
  - behavior: home
  - id: demo
    behavior: reach
    input:
      target_position: [0.36, 0.0, 0.10]
      orientation: [1.0, 0.0, 0.0, 0.0]
      path: joint
      record_trajectory: true
  - id: learn
    behavior: learn_skill
    input: {trajectory: "${demo.trajectory}", name: demo_reach, replace: true}
  - robot: ur5
    behavior: reach
    input:
      target_position: [0.32, 0.06, 0.12]
      orientation: [1.0, 0.0, 0.0, 0.0]
      skill: "${learn.skill}"
  - robot: baxter
    behavior: reach
    input:
      target_position: [0.32, -0.06, 0.12]
      orientation: [1.0, 0.0, 0.0, 0.0]
      skill: "${learn.skill}"
