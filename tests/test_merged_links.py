"""Which URDF links a merged pybullet link carries (the contact naming's candidates)."""

from __future__ import annotations

from robobasis.core.execution._merged_links import carried_links

BOX = '<collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>'
ARM = f"""<robot name="arm">
  <link name="base">{BOX}</link>
  <link name="stand">{BOX}</link>
  <link name="upper">{BOX}</link>
  <link name="hand">{BOX}</link>
  <link name="finger">{BOX}</link>
  <link name="tool"/>
  <joint name="stand_joint" type="fixed"><parent link="base"/><child link="stand"/></joint>
  <joint name="shoulder" type="revolute"><parent link="stand"/><child link="upper"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="hand_joint" type="fixed"><parent link="upper"/><child link="hand"/></joint>
  <joint name="finger_joint" type="fixed"><parent link="hand"/><child link="finger"/></joint>
  <joint name="tool_joint" type="fixed"><parent link="finger"/><child link="tool"/></joint>
</robot>"""


def test_a_merged_link_carries_the_links_fixed_below_it_with_shapes() -> None:
    """The moving link carries its own shape and those of the links fixed below it (not a
    shapeless tool frame); the base carries what is fixed to it; a link that carries
    nothing but itself is left out."""
    assert carried_links(ARM, {"upper": 0}) == {
        -1: ["base", "stand"],
        0: ["upper", "hand", "finger"],
    }
    lone = ARM.replace(
        'type="fixed"><parent link="upper"/>', 'type="revolute"><parent link="upper"/>'
    )
    lone = lone.replace(
        '<joint name="finger_joint" type="fixed">', '<joint name="finger_joint" type="revolute">'
    )
    assert carried_links(lone, {"upper": 0, "hand": 1, "finger": 2}) == {-1: ["base", "stand"]}
