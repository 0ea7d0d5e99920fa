"""Execution: what runs a joint trajectory. The executor interface and its lifecycle, joint
trajectories and their time parameterization, the kinematic executor, the pybullet executor and
its world.

May import: robobasis.core.kinematics (and below). A new executor (a real controller driver)
goes here, registered through the `robobasis_executors` hook.
"""
