"""Replays and live views: what a run did, in 3-D, in a browser (MeshCat's viewer).

A `Recording` watches a run (the runner's observer, every executor's motion listener): the
robots at their places, each executed and commanded motion, the steps with their targets and
refusals, the objects as they move. `write_replay` turns it into one self-contained HTML file
(MeshCat's three.js viewer, the scene, an animation with play/pause, time and speed); the
live view (`LiveView`) serves the same scene on localhost while a task runs.

May import: tasks, framework and everything below; only the CLI and the thesis use it.
"""
