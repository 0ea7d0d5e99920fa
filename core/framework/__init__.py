"""The plugin framework: robot adapters and their registration checks, hook specifications,
plugin loading, configured robots and the registry, and the Behavior base class.

May import: execution, perception, kinematics (and below).
"""
