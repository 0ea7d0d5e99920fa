"""The task files robobasis ships: examples, and in `thesis/` the thesis's experiments and
main job (`robobasis demo` runs `thesis/main_job.yaml`). Data, not code: this package only
lets an installed robobasis find them."""
