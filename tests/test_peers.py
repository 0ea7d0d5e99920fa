"""The benchmark's peer libraries: they solve the robots' own chains, a peer with another
chain is refused, and a missing peer says how to install it."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from robobasis.benchmarks import ik as ik_bench
from robobasis.benchmarks import peers
from robobasis.benchmarks.errors import PeerMismatch, PeerMissing
from robobasis.core.framework.registry import RobotRegistry
from robobasis.core.kinematics.frames import pose_errors


@pytest.mark.parametrize("robot", ["ur5", "baxter", "hp3jc"])
def test_every_peer_solves_the_robots_own_chain(registry: RobotRegistry, robot: str) -> None:
    """Every solution a peer returns for 10 targets (from random seeds) meets its target on
    a Pinocchio model built separately from the URDF, inside the limits: the closed form
    for the UR5, robotics-toolbox (its sub-chain's joint indices renumbered) and TRAC-IK for
    all."""
    model = registry.robot(robot).model
    check = ik_bench.IndependentFK(model)
    rng = np.random.default_rng(4)
    found = peers.ik_peers(model)
    assert [p.name for p in found][-2:] == ["robotics-toolbox ik_LM", "TRAC-IK (pytracik)"]
    assert ("ur-analytic-ik in limits" in [p.name for p in found]) == (robot == "ur5")
    for peer in found:
        solved = 0
        for _ in range(10):
            target = model.fk(model.random_configuration(rng))
            joints = peer.solve(target, model.random_configuration(rng))
            good = check.solved(joints, target)[0]
            assert good or joints is None, f"{peer.name} returned a miss as a solution"
            solved += good
        # TRAC-IK stops at a wall-clock timeout (5 ms): under a loaded test run it solves
        # fewer; one solution shows the chain is right. The others are deterministic.
        assert solved >= (1 if peer.name.startswith("TRAC-IK") else 8), (
            f"{peer.name} solved {solved} of 10 on {robot}"
        )


def test_the_independent_fk_is_the_robots(registry: RobotRegistry) -> None:
    """Baxter's right arm on the whole-robot model (other joints at their locked values)
    puts the tool where RobotModel.fk does."""
    model = registry.robot("baxter").model
    check = ik_bench.IndependentFK(model)
    for q in (model.random_configuration(np.random.default_rng(k)) for k in range(5)):
        assert max(pose_errors(check.pose(q), model.fk(q))) < 1e-12


def test_a_peer_with_another_chain_is_refused(registry: RobotRegistry) -> None:
    """A peer whose FK differs from the robot's (here: shifted 1 mm) raises PeerMismatch
    naming the gap and the configuration, rather than timing another problem."""
    model = registry.robot("ur5").model
    shifted = pin.SE3(np.eye(3), np.array([1e-3, 0.0, 0.0]))
    with pytest.raises(PeerMismatch, match=r"differs from robobasis's by 0\.001 at q = \["):
        peers._check_fk(model, lambda q: (shifted * model.fk(q)).homogeneous, "shifted")


def test_a_missing_peer_says_how_to_install_it() -> None:
    """require() of an absent module names the distribution and the bench extra."""
    with pytest.raises(
        PeerMissing,
        match=r"peer not-installed is not installed .*: pip install \"robobasis\[bench\]\"",
    ):
        peers.require("robobasis_no_such_peer", "not-installed")


def test_the_ik_report_gives_each_robot_its_ratio_to_the_fastest_peer(
    registry: RobotRegistry,
) -> None:
    """With peers, each robot has its own row and one per peer on the same targets; its row
    names the fastest peer at full success and the ratio of the medians."""
    report = ik_bench.run(registry, ["ur5"], samples=12, rounds=1, peers=True)
    ours, *others = report["results"]
    assert ours["solver"] == "URAnalyticIK" and ours["success_percent"] == 100.0
    assert {r["solver"] for r in others} == {
        p.name for p in peers.ik_peers(registry.robot("ur5").model)
    }
    best = next(r for r in others if r["solver"] == ours["best_peer"])
    assert ours["ratio_to_best_peer"] == pytest.approx(ours["median_us"] / best["median_us"])
    assert "vs peer" in ik_bench.format_table(report)


@pytest.mark.parametrize("formulation", ["hoffmann", "ijspeert"])
def test_the_dmp_peer_learns_the_benchmarks_demonstration(formulation: str) -> None:
    """movement-primitives' DMP, fitted to the benchmark's demonstration, reproduces it
    within a millimetre and ends at a new goal: the peer solves the same problem."""
    from robobasis.benchmarks.dmp import demonstration

    peer = peers.dmp_peer(formulation)
    t, x = demonstration()
    dmp = peer.fit(t, x)
    times, positions = peer.rollout(dmp, x[0], x[-1], 1.0)
    assert times[-1] == pytest.approx(t[-1], abs=0.01)
    n = len(x)
    assert np.sqrt(np.mean(np.sum((positions[:n] - x) ** 2, axis=1))) < 1e-3
    goal = x[-1] + np.array([0.05, -0.03, 0.02])
    _, moved = peer.rollout(dmp, x[0], goal, 1.0)
    assert np.linalg.norm(moved[-1] - goal) < 5e-3
    slower, _ = peer.rollout(dmp, x[0], x[-1], 2.0)
    assert slower[-1] == pytest.approx(2 * t[-1], abs=0.01)  # tau stretches time


def test_the_dmp_report_puts_each_formulations_peer_beside_it(registry: RobotRegistry) -> None:
    """With peers the dmp report adds one row per formulation from movement-primitives,
    with the same figures as robobasis's rows."""
    from robobasis.benchmarks import dmp as dmp_bench

    report = dmp_bench.report("dmp", registry, peers=True)
    ours = [r for r in report["results"] if "peer" not in r]
    theirs = [r for r in report["results"] if "peer" in r]
    assert [r["formulation"] for r in ours] == [r["formulation"] for r in theirs]
    for mine, peer in zip(ours, theirs, strict=True):
        assert set(peer) - {"peer"} == set(mine)
        assert peer["fit_ms"] > 0 and peer["reproduction_rms_mm"] < 1.0
