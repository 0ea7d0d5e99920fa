"""Kinematics: frames and poses, the robot model on Pinocchio, IK, DH tables -> URDF, robot data.

May import: robobasis.core.errors, robobasis.core.fileio, robobasis.schemas.
A new kinematic tool (another IK solver, a new model source) goes here.
"""
