"""Learning from demonstration: DMPs (position and orientation), skills and the motion library,
teaching a skill from a teacher's motion, transferring a Cartesian path to a student.

May import: framework and everything below it.
"""
