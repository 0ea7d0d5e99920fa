"""DMP formulation properties (Hoffmann/Pastor default, Ijspeert option, SO(3) orientation)."""

from __future__ import annotations

import itertools
import subprocess
import sys

import numpy as np
import pinocchio as pin
import pytest
from robobasis.benchmarks.dmp import demonstration
from robobasis.core.learning.dmp import DMPParameters, OrientationDMP, PositionDMP

T, X = demonstration()
DT = float(T[1] - T[0])


@pytest.fixture(scope="module", params=["hoffmann", "ijspeert"])
def dmp(request: pytest.FixtureRequest) -> PositionDMP:
    return PositionDMP.fit(T, X, DMPParameters(formulation=request.param))


def test_reproduces_the_demonstration(dmp: PositionDMP) -> None:
    """Rolled out to the demonstration's own goal, RMS error <= 0.2 mm (one fit, all dims)."""
    assert dmp.weights.shape == (50, 3)
    r = dmp.rollout(dt=DT)
    rms = np.sqrt(np.mean(np.sum((r.positions[: len(T)] - X) ** 2, axis=1)))
    assert rms < 2e-4


def test_new_goals_converge_with_bounded_acceleration() -> None:
    """27 goals +-20 % of the reach length: <= 0.5 mm at convergence, peak acceleration
    <= 2x the demonstration's (default formulation)."""
    dmp = PositionDMP.fit(T, X)
    demo_acc = np.abs(np.gradient(np.gradient(X, T, axis=0), T, axis=0)).max()
    reach = np.linalg.norm(X[-1] - X[0])
    for offset in itertools.product((-0.2, 0.0, 0.2), repeat=3):
        goal = X[-1] + np.array(offset) * reach
        r = dmp.rollout(goal=goal, dt=DT)
        assert r.converged and np.linalg.norm(r.positions[-1] - goal) < 5e-4
        assert np.abs(r.accelerations).max() <= 2 * demo_acc


def test_runs_until_converged_not_just_the_duration() -> None:
    """A rollout continues past the demonstration's duration until the goal threshold."""
    dmp = PositionDMP.fit(T, X)
    r = dmp.rollout(goal=X[-1] + 0.1, dt=DT, goal_threshold=1e-7)
    assert r.converged and r.times[-1] > T[-1]
    assert np.linalg.norm(r.positions[-1] - (X[-1] + 0.1)) < 1e-7


def test_goal_equal_to_start_keeps_the_shape(dmp: PositionDMP) -> None:
    """g == x0 in the bump dimension: no NaN, and the 10 cm bump stays 10 cm +- 2 mm."""
    goal = np.array([X[-1, 0], X[0, 1], X[-1, 2]])
    r = dmp.rollout(goal=goal, dt=DT)
    assert not np.isnan(r.positions).any()
    assert abs(r.positions[:, 1].max() - 0.1) < 2e-3


def _bump_after_flip(formulation: str) -> float:
    """The 5 cm bump reproduced when g - x0 is reversed: the difference between DMPs fitted
    to the demonstration with and without the bump, rolled out to the mirrored goal."""
    s = T / 2
    mj = 10 * s**3 - 15 * s**4 + 6 * s**5
    with_bump = np.column_stack([0.2 * mj + 0.05 * np.sin(np.pi * mj)])
    without = np.column_stack([0.2 * mj])
    params = DMPParameters(formulation=formulation)
    a = PositionDMP.fit(T, with_bump, params).rollout(goal=[-0.2], dt=DT)
    b = PositionDMP.fit(T, without, params).rollout(goal=[-0.2], dt=DT)
    n = min(len(a.times), len(b.times))
    difference = a.positions[:n, 0] - b.positions[:n, 0]
    return float(difference[np.argmax(np.abs(difference))])


def test_sign_flip_does_not_mirror_the_shape() -> None:
    """Reversing g - x0 keeps the demonstration's 5 cm bump pointing the same way (+-2 mm)."""
    assert abs(_bump_after_flip("hoffmann") - 0.05) < 2e-3


def test_ijspeert_form_mirrors_with_the_sign_flip() -> None:
    """The thesis's (g - x0)-scaled form mirrors the bump: the reason it is not the default."""
    assert abs(_bump_after_flip("ijspeert") + 0.05) < 2e-3


def test_temporal_scaling(dmp: PositionDMP) -> None:
    """tau = 2: RMS <= 0.5 mm against the demonstration stretched to twice its duration."""
    r = dmp.rollout(tau=2.0, dt=DT)
    n = 2 * len(T) - 1
    t = np.arange(n) * DT
    reference = np.column_stack([np.interp(t / 2, T, X[:, k]) for k in range(3)])
    assert np.sqrt(np.mean(np.sum((r.positions[:n] - reference) ** 2, axis=1))) < 5e-4


def test_invalid_parameters_are_rejected() -> None:
    """Too few kernels, non-positive stiffness, unknown formulation: ValueError naming it."""
    with pytest.raises(ValueError, match="n_kernels"):
        DMPParameters(n_kernels=1)
    with pytest.raises(ValueError, match="stiffness"):
        DMPParameters(stiffness=-1.0)
    with pytest.raises(ValueError, match="formulation"):
        DMPParameters(formulation="mine")


def test_orientation_dmp_reproduces_and_generalises() -> None:
    """On SO(3): the demonstration within 1e-3 rad, a new goal rotation within 1e-4 rad."""
    s = T / 2
    mj = 10 * s**3 - 15 * s**4 + 6 * s**5
    R0 = pin.exp3(np.array([0.1, 0.2, 0.3]))
    Rs = np.array(
        [pin.exp3(np.array([0.6 * m, -0.4 * np.sin(np.pi * m), 0.3 * m])) @ R0 for m in mj]
    )
    dmp = OrientationDMP.fit(T, Rs)
    r = dmp.rollout(dt=DT)
    errors = [np.linalg.norm(pin.log3(r.rotations[k] @ Rs[k].T)) for k in range(len(T))]
    assert max(errors) < 1e-3
    goal = pin.exp3(np.array([0.0, 0.5, 0.0])) @ Rs[-1]
    r = dmp.rollout(goal=goal, dt=DT)
    assert r.converged and np.linalg.norm(pin.log3(r.rotations[-1] @ goal.T)) < 1e-4
    assert all(abs(np.linalg.det(R) - 1) < 1e-9 for R in r.rotations[::50])


def _loop(scale: float) -> np.ndarray:
    """A closed loop (ends where it starts) in the x-y plane, 5 cm across, in metres times
    scale; z moves 20 cm."""
    s = T / 2
    mj = 10 * s**3 - 15 * s**4 + 6 * s**5
    loop = np.column_stack(
        [0.05 * np.sin(2 * np.pi * mj), 0.025 * (1 - np.cos(2 * np.pi * mj)), 0.2 * mj]
    )
    return np.asarray(scale * loop, dtype=float)


def test_ijspeert_goal_at_the_start_makes_no_motion() -> None:
    """Thesis form: a new goal equal to the start in a displacement dimension moves nothing
    there (it was a 216 mm excursion), and the motion changes continuously with the goal:
    goals 0.9 and 1.1 um away give paths within a micrometre of each other."""
    params = DMPParameters(formulation="ijspeert")
    dmp = PositionDMP.fit(T, _loop(1.0), params)
    start = dmp.start
    still = dmp.rollout(goal=start, dt=DT)
    assert np.max(np.abs(still.positions[:, 2] - start[2])) < 1e-12
    near = [dmp.rollout(goal=start + np.array([0.0, 0.0, d]), dt=DT) for d in (0.9e-6, 1.1e-6)]
    n = min(len(r.times) for r in near)
    assert np.max(np.abs(near[0].positions[:n, 2] - near[1].positions[:n, 2])) < 1e-6


def test_ijspeert_loop_fits_the_same_in_metres_and_millimetres() -> None:
    """A loop (goal = start in x and y) fitted in mm generalises to the mm image of what it
    does fitted in m (it was 54 mm against 5049 mm): the fit does not depend on the unit."""
    params = DMPParameters(formulation="ijspeert")
    metres = PositionDMP.fit(T, _loop(1.0), params)
    millimetres = PositionDMP.fit(T, _loop(1000.0), params)
    goal = metres.goal + np.array([0.02, 0.0, 0.1])  # the loop's end moved too
    a = metres.rollout(goal=goal, dt=DT)
    b = millimetres.rollout(goal=goal * 1000.0, dt=DT)
    n = min(len(a.times), len(b.times))
    assert np.max(np.abs(a.positions[:n] * 1000.0 - b.positions[:n])) < 1e-6
    assert np.ptp(a.positions[:, 1]) == pytest.approx(0.05, abs=5e-3)  # the loop keeps its size


@pytest.mark.parametrize("formulation", ["hoffmann", "ijspeert"])
def test_a_converged_rollout_has_come_to_rest(formulation: str) -> None:
    """converged means at the goal and at rest: the last sample's speed would not cover the
    goal threshold in another duration."""
    dmp = PositionDMP.fit(T, X, DMPParameters(formulation=formulation))
    r = dmp.rollout(goal=dmp.goal + 0.05, dt=DT, goal_threshold=1e-5)
    assert r.converged
    assert np.linalg.norm(r.positions[-1] - (dmp.goal + 0.05)) < 1e-5
    assert np.linalg.norm(r.velocities[-1]) * dmp.duration < 1e-5


def test_the_basis_in_blocks_is_the_one_piece_formula(dmp: PositionDMP) -> None:
    """basis() (computed a block of phases at a time) and forcing() are the kernels'
    formula over every phase at once, to the bit, for a count that leaves a partial block."""
    from robobasis.core.learning.dmp import _BLOCK_ROWS, _centers, _widths, basis, forcing

    params = dmp.parameters
    s = np.exp(-params.alpha * np.linspace(0.0, 3.0, 5 * _BLOCK_ROWS + 17))
    psi = np.exp(-_widths(params) * (s[:, None] - _centers(params)) ** 2)
    expected = psi * (s / np.maximum(psi.sum(axis=1), 1e-300))[:, None]
    assert np.array_equal(basis(params, s), expected)
    np.testing.assert_allclose(
        forcing(params, s, dmp.weights), expected @ dmp.weights, rtol=0, atol=1e-15
    )


def test_kernels_are_made_once_per_parameter_set_and_cannot_be_changed() -> None:
    """The kernels' centres and widths are the documented formula for each parameter set
    (a different width or count gives its own), shared between calls and read-only, so no
    caller can change another rollout's kernels."""
    from robobasis.core.learning.dmp import _centers, _widths

    for params in (DMPParameters(), DMPParameters(width=0.5, n_kernels=20, alpha=3.0)):
        centers = np.exp(-params.alpha * np.linspace(0.0, 1.0, params.n_kernels))
        gaps = -np.diff(centers)
        np.testing.assert_array_equal(_centers(params), centers)
        np.testing.assert_array_equal(
            _widths(params), params.width / np.append(gaps, gaps[-1]) ** 2
        )
        assert _centers(params) is _centers(params.model_copy())
        with pytest.raises(ValueError, match="read-only"):
            _widths(params)[0] = 1.0


def test_an_extended_rollout_is_one_filter_run() -> None:
    """A rollout that runs on past twice the demonstration's duration (its filter continued
    from its state for each extension) is one run of the exact discrete filter over all of
    its steps: scipy.signal.lfilter's, to its rounding (tests/test_filter.py)."""
    import math

    from robobasis.core.learning._filter import coefficients
    from scipy.signal import lfilter

    dmp = PositionDMP.fit(T, X)
    goal = X[-1] + 0.1
    r = dmp.rollout(goal=goal, dt=DT, goal_threshold=1e-7)
    assert len(r.times) > 2 * len(T)
    b_x, b_v, a = coefficients(math.sqrt(dmp.parameters.stiffness) / dmp.duration, DT)
    reference = dmp._reference(r.times + DT / 2, dmp.duration, dmp.start, goal) - dmp.start
    np.testing.assert_allclose(
        r.positions, lfilter(b_x, a, reference, axis=0) + dmp.start, rtol=0, atol=1e-13
    )
    np.testing.assert_allclose(r.velocities, lfilter(b_v, a, reference, axis=0), rtol=0, atol=1e-13)


def test_accelerations_are_the_derivative_of_the_velocities() -> None:
    """The accelerations (made when asked for) match a central difference of the rollout's
    velocities to 0.5 % of their peak, on a new goal and a slower tau."""
    dmp = PositionDMP.fit(T, X)
    r = dmp.rollout(goal=X[-1] + 0.05, tau=1.5, dt=DT)
    numeric = np.gradient(r.velocities, r.times, axis=0)[1:-1]
    peak = np.abs(r.accelerations).max()
    assert peak > 0.1
    assert np.abs(r.accelerations[1:-1] - numeric).max() < 5e-3 * peak


def test_rollouts_at_one_speed_reuse_their_forcing_terms(monkeypatch: pytest.MonkeyPatch) -> None:
    """A second rollout at the same speed, to another start and goal, evaluates no kernels
    and gives bit for bit what a primitive that never rolled out gives; another tau
    evaluates its own."""
    import robobasis.core.learning.dmp as dmp_module

    calls: list[int] = []
    evaluate = dmp_module.forcing

    def counted(params: DMPParameters, s: np.ndarray, weights: np.ndarray) -> np.ndarray:
        calls.append(len(s))
        return evaluate(params, s, weights)

    used = PositionDMP.fit(T, X)
    used.rollout(goal=X[-1] + 0.05, dt=DT)
    monkeypatch.setattr(dmp_module, "forcing", counted)
    start, goal = X[0] - 0.02, X[-1] + np.array([0.03, -0.04, 0.02])
    again = used.rollout(start, goal, dt=DT)
    assert calls == []
    fresh = PositionDMP.fit(T, X).rollout(start, goal, dt=DT)
    assert calls  # the fresh primitive evaluated its kernels
    np.testing.assert_array_equal(again.positions, fresh.positions)
    np.testing.assert_array_equal(again.velocities, fresh.velocities)
    calls.clear()
    used.rollout(start, goal, tau=1.5, dt=DT * 1.5)
    assert calls


def test_weights_are_read_only_and_new_weights_or_parameters_give_new_forcing_terms() -> None:
    """The weights cannot be changed in place (forcing terms made from them are kept); a
    primitive given new weights, then new parameters, rolls out as one made with them."""
    dmp = PositionDMP.fit(T, X)
    with pytest.raises(ValueError, match="read-only"):
        dmp.weights[0, 0] = 1.0
    goal = X[-1] + 0.05
    dmp.rollout(goal=goal, dt=DT)
    other = PositionDMP.fit(T, X[::-1].copy())
    dmp.weights = other.weights
    made_with_them = PositionDMP(
        dmp.parameters, other.weights, dmp.start, dmp.goal, dmp.duration, dmp.amplitude
    )
    np.testing.assert_array_equal(
        dmp.rollout(goal=goal, dt=DT).positions, made_with_them.rollout(goal=goal, dt=DT).positions
    )
    dmp.parameters = dmp.parameters.model_copy(update={"width": 0.5})
    made_with_them = PositionDMP(
        dmp.parameters, other.weights, dmp.start, dmp.goal, dmp.duration, dmp.amplitude
    )
    np.testing.assert_array_equal(
        dmp.rollout(goal=goal, dt=DT).positions, made_with_them.rollout(goal=goal, dt=DT).positions
    )


def test_a_rollout_does_not_import_scipy_signal() -> None:
    """Fitting and rolling out a DMP, in a fresh process, leaves scipy.signal (0.75 s of
    imports, with scipy.stats behind it) unloaded."""
    probe = (
        "import sys\n"
        "from robobasis.benchmarks.dmp import demonstration\n"
        "from robobasis.core.learning.dmp import PositionDMP\n"
        "t, x = demonstration()\n"
        "rollout = PositionDMP.fit(t, x).rollout(goal=x[-1] + 0.05)\n"
        "assert rollout.converged and len(rollout.times) > 1000\n"
        "print(sorted(m for m in ('scipy.signal', 'scipy.stats') if m in sys.modules))\n"
    )
    run = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert run.stdout.split() == ["[]"]
