"""Motion planning: the robot's collision geometry and its allowed collision matrix, the world
as obstacles (objects, the floor, the other robots), collision checks of configurations and of
whole paths with a guarantee between samples, and a sampling planner (OMPL) around obstacles.

May import: execution, perception, kinematics (and below); the framework uses it.
A new planner or collision checker goes here.
"""
