"""Tasks: task files (sequences of behaviors), their validation before motion and their runner,
sweeps over robots and grids (local processes or Ray), and the JSON Schema export.

May import: learning, framework and everything below them.
"""
