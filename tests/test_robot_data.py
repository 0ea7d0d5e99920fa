"""Locating example-robot-data's share folder and its URDFs."""

from __future__ import annotations

import importlib.metadata

from robobasis.core.kinematics import robot_data


def test_the_share_folder_is_the_one_the_file_list_names() -> None:
    """The usual place (cmeel.prefix/share) is where the distribution's own file list puts
    the URDFs, and the UR5's is found there."""
    dist = importlib.metadata.distribution("example-robot-data")
    share = robot_data.example_robot_data_share()
    assert share == robot_data._share_from_file_list(dist)
    ur5 = robot_data.example_robot_urdf("ur_description/urdf/ur5_robot.urdf")
    assert ur5.is_file() and share in ur5.parents
