"""A run's recording: every step and motion on one clock, targets, refusals with their pair."""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pytest
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.replay.recording import STEP_PAUSE, Recording
from robobasis.core.tasks.runner import RunResult

from robobasis.testing.collision_oracle import link_distance

from ._replays import record_run

SHARED_CELL = """
robots:
  hp3jc: {other_robots: true}
  ur5: {other_robots: true}
  baxter: {other_robots: true}
steps:
  - {robot: hp3jc, behavior: home}
  - {robot: hp3jc, behavior: reach, input: {target_position: [0.36, 0.0, 0.1],
     orientation: [1, 0, 0, 0], path: joint}}
  - {robot: hp3jc, behavior: home, input: {configuration: park}}
  - {robot: ur5, behavior: home}
  - {robot: ur5, behavior: home, input: {configuration: park}}
  - {robot: baxter, behavior: home}
  - {robot: baxter, behavior: reach, input: {target_position: [0.36, 0.1, 0.15],
     orientation: [1, 0, 0, 0], path: joint}}
"""
"""The HP3JC and the UR5 park, then Baxter's joint path to the table sweeps its wrist through
the parked HP3JC: refused for a collision at run time (validation checks each reach's target
against the others where they stand, not the path from where the robot will be)."""


@pytest.fixture(scope="module")
def ur5_run(registry: RobotRegistry) -> tuple[Recording, RunResult]:
    return record_run(registry, "ur5")


def test_every_step_run_is_recorded_on_one_clock(ur5_run: tuple[Recording, RunResult]) -> None:
    """Each step's record appears once, in order, with its status; the clock is the motions'
    durations end to end plus a pause after each step."""
    recording, result = ur5_run
    assert [(s.number, s.status, s.reason) for s in recording.steps] == [
        (r.index, r.status, r.reason) for r in result.steps
    ]
    durations = [float(m.motion.times[-1]) for m in recording.motions]
    assert recording.duration == pytest.approx(sum(durations) + STEP_PAUSE * len(result.steps))
    for step in recording.steps:
        inside = [m for m in recording.motions if step.start <= m.start < step.end]
        moved = sum(float(m.motion.times[-1]) for m in inside)
        assert step.end - step.start == pytest.approx(moved)
    starts = [m.start for m in recording.motions]
    assert starts == sorted(starts)


def test_targets_are_the_steps_inputs(ur5_run: tuple[Recording, RunResult]) -> None:
    """A reach's target is its resolved target_position (each for_each item); align's is its
    object's place."""
    recording, _ = ur5_run
    poses = [s.target for s in recording.steps if s.label == "poses"]
    expected = [[0.30, -0.10, 0.25], [0.40, -0.05, 0.20], [0.40, 0.10, 0.15], [0.28, 0.08, 0.22]]
    assert np.allclose(np.array(poses), expected)
    align = recording.step_at("align")
    assert align is not None and align.target is not None
    assert np.allclose(align.target, [0.36, 0.05, 0.025])
    assert recording.step_at("#1 (home)") is not None
    assert recording.step_at("#1 (home)").target is None  # type: ignore[union-attr]


def test_a_motion_ends_where_the_next_one_starts(ur5_run: tuple[Recording, RunResult]) -> None:
    """The recorded motions of a robot join up: each starts where the previous one ended
    (the kinematic executor follows its commands exactly)."""
    recording, _ = ur5_run
    motions = [m.motion for m in recording.motions]
    for before, after in itertools.pairwise(motions):
        assert np.allclose(before.positions[-1], after.positions[0], atol=1e-6)


def test_a_collision_refused_at_run_time_keeps_its_pair_and_joints(
    registry: RobotRegistry, tmp_path: Path
) -> None:
    """A reach refused for a collision with another robot records the two links and the
    joints where they touch; Bullet finds the same links within the padding there."""
    task = tmp_path / "shared.yaml"
    task.write_text(SHARED_CELL)
    recording, _ = record_run(registry, None, task)
    refused = recording.steps[-1]
    assert (refused.status, refused.reason) == ("refused", "collision")
    assert refused.collision is not None
    link, other = refused.collision.link, refused.collision.other
    assert other.startswith("hp3jc.") and link in refused.message and other in refused.message
    baxter, hp3jc = (recording.robots[n].robot for n in ("baxter", "hp3jc"))
    distance = link_distance(
        baxter,
        refused.collision.joints,
        link,
        hp3jc,
        hp3jc.standing(),
        other.removeprefix("hp3jc."),
    )
    assert distance < baxter.config.collision.padding + 1e-3
    assert not [m for m in recording.motions if m.start >= refused.start]  # nothing moved


def test_a_recording_lets_go_of_the_robots_when_the_run_ends(registry: RobotRegistry) -> None:
    """After the run (the registry's own robot, no robots: section) the executor has no
    listener left: a later run is not recorded into this recording."""
    robot = registry.robot("ur5")
    before = list(robot.executor.motion_listeners)
    recording, _ = record_run(registry, "ur5")
    assert recording.robots["ur5"].robot is robot  # the run moved the registry's robot
    assert recording.motions and robot.executor.motion_listeners == before
