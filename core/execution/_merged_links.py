"""Which URDF link of a merged pybullet link a contact is on.

With URDF_MERGE_FIXED_LINKS pybullet keeps one link per moving joint, carrying the shapes
of every link fixed to it (Baxter's right_wrist carries the hand, its camera and range
sensor, the gripper and both fingers), and a contact names only the carrier. To name the
link itself, the robot is loaded once more beside the world's, with every link, no
visuals and the same joints, and Bullet's own closest-points query says which of the
carried links is nearest the other body; the copy is removed at once. That costs a load of
the collision shapes (about 90 ms for Baxter) and is done only to word a fault.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path

from robobasis.core._pybullet import p, silenced

REACH = 0.05
"""How far (m) from the other body a carried link is looked for."""


def carried_links(urdf: str, indices: dict[str, int]) -> dict[int, list[str]]:
    """Per merged link's index (-1: the base), the links with collision shapes it carries,
    itself included, where that is more than its own: the links whose joints up to it are
    fixed. indices: the merged body's link indices by name."""
    root = ET.fromstring(urdf)
    parent: dict[str, tuple[str, str]] = {}  # child link -> (parent link, joint type)
    for joint in root.findall("joint"):
        child, above = joint.find("child"), joint.find("parent")
        if child is not None and above is not None:
            parent[str(child.get("link"))] = (str(above.get("link")), str(joint.get("type")))
    carried: dict[int, list[str]] = {}
    for link in root.findall("link"):
        name = str(link.get("name"))
        if link.find("collision") is None:
            continue
        carrier = name
        while carrier in parent and parent[carrier][1] == "fixed":
            carrier = parent[carrier][0]
        carried.setdefault(indices.get(carrier, -1), []).append(name)
    own = {index: name for name, index in indices.items()}
    own[-1] = next(
        str(link.get("name")) for link in root.findall("link") if link.get("name") not in parent
    )
    return {k: names for k, names in carried.items() if names != [own.get(k)]}


def touching_link(
    client: int,
    urdf: str,
    folder: Path,
    base: tuple[list[float], list[float]],
    joints: dict[str, float],
    candidates: Sequence[str],
    other: int,
) -> str | None:
    """Of the candidate links, the one nearest the other body (within REACH), on a copy of
    the robot with every link at base (position, quaternion xyzw) and the joints by name;
    None when none is within REACH."""
    root = ET.fromstring(urdf)
    for link in root.findall("link"):
        for visual in link.findall("visual"):
            link.remove(visual)
    path = folder / "every-link.urdf"
    path.write_text(ET.tostring(root, encoding="unicode"))
    with silenced():
        copy = p.loadURDF(
            str(path), *base, useFixedBase=True, flags=p.URDF_USE_INERTIA_FROM_FILE,
            physicsClientId=client,
        )  # fmt: skip
    try:
        index = {}
        for i in range(p.getNumJoints(copy, physicsClientId=client)):
            info = p.getJointInfo(copy, i, physicsClientId=client)
            index[info[12].decode()] = i
            if info[1].decode() in joints:
                p.resetJointState(copy, i, joints[info[1].decode()], physicsClientId=client)
        nearest, best = None, REACH
        for name in candidates:
            points = p.getClosestPoints(
                copy, other, REACH, linkIndexA=index.get(name, -1), physicsClientId=client
            )
            distance = min((point[8] for point in points), default=REACH)
            if distance < best:
                nearest, best = name, distance
        return nearest
    finally:
        p.removeBody(copy, physicsClientId=client)
