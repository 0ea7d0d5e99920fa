"""Perception: the Kinect-like RGB-D camera, color detection in frames and point clouds, scene
objects in a simulation.

May import: robobasis.core.kinematics (and below); not execution. A new sensor goes here.
"""
