"""Shape fits: the box distance against a dense sampling of the box and finite differences,
batched fits equal to single ones, and the known centre recovered from a visible surface."""

from __future__ import annotations

import math

import numpy as np
import pytest
from robobasis.core.perception import shape_fit
from robobasis.core.perception.shape_fit import (
    _box_distances,
    _centroid,
    _cross,
    _CubeFits,
    _damped_steps,
    _median,
    fit_sphere,
    fit_upright_cube,
)

HALF = 0.025


def _frame(up: np.ndarray) -> np.ndarray:
    x0 = np.cross(up, [0.3, -0.5, 0.8])
    x0 /= np.linalg.norm(x0)
    return np.column_stack([x0, np.cross(up, x0), up])


def _box_axes(frame: np.ndarray, yaw: float) -> np.ndarray:
    """The box's axes built the plain way: frame's x and y turned by yaw about up."""
    x0, y0, up = frame.T
    return np.column_stack(
        [math.cos(yaw) * x0 + math.sin(yaw) * y0, -math.sin(yaw) * x0 + math.cos(yaw) * y0, up]
    )


def _surface_samples(axes: np.ndarray, centre: np.ndarray, per_side: int = 201) -> np.ndarray:
    """A dense grid on the box's six faces (0.25 mm apart), in frame coordinates."""
    g = np.linspace(-HALF, HALF, per_side)
    a, b = (m.ravel() for m in np.meshgrid(g, g))
    faces = []
    for axis in range(3):
        for side in (-HALF, HALF):
            local = np.empty((a.size, 3))
            local[:, axis] = side
            local[:, [i for i in range(3) if i != axis]] = np.column_stack([a, b])
            faces.append(local)
    return np.asarray(np.vstack(faces) @ axes.T + centre)


@pytest.fixture
def up() -> np.ndarray:
    v = np.array([0.1, -0.8, 0.55])
    return np.asarray(v / np.linalg.norm(v))


def test_the_box_distance_is_the_distance_to_a_dense_sampling_of_its_surface(
    rng: np.random.Generator, up: np.ndarray
) -> None:
    """|distance| is the distance to the nearest of ~240k surface samples (within their
    spacing), negative exactly for the points inside."""
    from scipy.spatial import cKDTree

    frame, centre, yaw = _frame(up), np.array([0.02, -0.01, 0.6]), 0.7
    axes = _box_axes(frame, yaw)
    points = centre + rng.uniform(-2 * HALF, 2 * HALF, (400, 3))
    distance, _ = _box_distances(np.array([[*frame.T @ centre, yaw]]), frame.T @ points.T, HALF)
    nearest, _ = cKDTree(_surface_samples(axes, centre)).query(points)
    assert np.allclose(np.abs(distance[0]), nearest, atol=2e-4)
    inside = (np.abs((points - centre) @ axes) < HALF).all(axis=1)
    assert inside.any() and np.array_equal(distance[0] < 0, inside)


def test_the_box_jacobian_matches_central_differences(
    rng: np.random.Generator, up: np.ndarray
) -> None:
    """The Jacobian over (centre, yaw) agrees with central differences of the distance, for
    points inside and outside the box."""
    params = np.array([[0.01, 0.02, 0.5, 0.4]])
    columns = (params[0, :3] + rng.uniform(-2 * HALF, 2 * HALF, (300, 3))).T
    _, jac = _box_distances(params, columns, HALF)
    step = 1e-7
    for i in range(4):
        dp = np.zeros((1, 4))
        dp[0, i] = step
        plus, _ = _box_distances(params + dp, columns, HALF)
        minus, _ = _box_distances(params - dp, columns, HALF)
        numeric = (plus[0] - minus[0]) / (2 * step)
        # a few points sit where the nearest face changes: the distance has a kink there
        agree = np.isclose(jac[0, i], numeric, atol=1e-5)
        assert agree.mean() > 0.97, i


def test_fits_stepped_together_equal_fits_stepped_alone(
    rng: np.random.Generator, up: np.ndarray
) -> None:
    """Two fits batched give each one's result alone, to rounding."""
    frame = _frame(up)
    centre = np.array([0.0, 0.0, 0.6])
    points = _surface_samples(_box_axes(frame, 0.3), centre, per_side=9)
    points = points + rng.normal(0, 1e-3, points.shape)
    columns = frame.T @ points.T
    starts = np.array([[*(frame.T @ centre - 0.01), 0.2], [*(frame.T @ centre + 0.01), 0.9]])
    together = _CubeFits(starts, columns, HALF)
    together.iterate(10)
    for i in range(2):
        alone = _CubeFits(starts[i : i + 1], columns, HALF)
        alone.iterate(10)
        assert np.allclose(together.params[i], alone.params[0], atol=1e-12)


def test_a_single_fit_s_step_solves_its_damped_normal_equations(
    rng: np.random.Generator,
) -> None:
    """One fit's step (LAPACK's Cholesky solve) is numpy's solution of (H + mu diag(H)) x =
    -J r, and a singular system raises numpy's LinAlgError as numpy's solve does."""
    for mu in (1e-6, 1e-2, 10.0):
        J, r = rng.normal(size=(4, 150)), rng.normal(size=150)
        H = J @ J.T
        expected = np.linalg.solve(H + mu * np.diag(np.diag(H) + 1e-12), -J @ r)
        assert np.allclose(_damped_steps(J[None], r[None], [mu])[0], expected, rtol=1e-10)
    with pytest.raises(np.linalg.LinAlgError):
        _damped_steps(np.zeros((1, 4, 150)), np.ones((1, 150)), [0.0])


def _visible_faces(
    centre: np.ndarray, yaw: float, up: np.ndarray, rng: np.random.Generator
) -> np.ndarray:
    """Points on the faces of an upright cube that a camera at the origin sees."""
    frame = _frame(up)
    axes = _box_axes(frame, yaw)
    samples = _surface_samples(axes, centre, per_side=15)
    local = (samples - centre) @ axes
    normal = np.where(np.isclose(np.abs(local), HALF), np.sign(local), 0.0) @ axes.T
    facing = np.einsum("ij,ij->i", normal, -samples) > 0  # the face looks at the camera
    return np.asarray(samples[facing] + rng.normal(0, 1e-3, (int(facing.sum()), 3)))


@pytest.mark.parametrize("yaw", [0.1, 0.5, 0.9, 1.3])
def test_an_upright_cube_s_centre_comes_back_from_its_visible_faces(
    rng: np.random.Generator, up: np.ndarray, yaw: float
) -> None:
    """From its visible faces with 1 mm noise, the fit finds a cube's centre within 1 mm,
    with a residual at the noise level."""
    centre = np.array([0.05, -0.02, 0.7])
    points = _visible_faces(centre, yaw, up, rng)
    found, residual = fit_upright_cube(points, 2 * HALF, up)
    assert np.linalg.norm(found - centre) < 1e-3
    assert residual < 1.5e-3


@pytest.mark.parametrize("yaw", [0.1, 0.5, 0.9, 1.3])
def test_the_footprint_start_ends_where_the_two_yaw_start_does(
    rng: np.random.Generator, up: np.ndarray, yaw: float, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A cube seen whole is fitted from its footprint's rectangle, one start; the fit ends in
    the same minimum (within 0.02 mm) as from the two yaws 45 degrees apart that a footprint
    too far from the square falls back to."""
    starts: list[int] = []

    class Recorded(_CubeFits):
        def __init__(self, params: np.ndarray, columns: np.ndarray, half: float) -> None:
            starts.append(len(params))
            super().__init__(params, columns, half)

    monkeypatch.setattr(shape_fit, "_CubeFits", Recorded)
    points = _visible_faces(np.array([0.05, -0.02, 0.7]), yaw, up, rng)
    from_footprint, _ = fit_upright_cube(points, 2 * HALF, up)
    monkeypatch.setattr(shape_fit, "FOOTPRINT_TOLERANCE", -1.0)  # no footprint is square
    from_two_yaws, _ = fit_upright_cube(points, 2 * HALF, up)
    assert starts == [1, 2]
    assert np.linalg.norm(from_footprint - from_two_yaws) < 2e-5


@pytest.mark.parametrize("yaw", [0.1, 0.5, 0.9, 1.3])
def test_a_step_under_the_settled_size_is_taken_untried(
    rng: np.random.Generator, up: np.ndarray, yaw: float, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The distances are evaluated at the start and after each step of at least
    SETTLED_STEP, not after the last, smaller one, which is taken from the last point that
    lowered the cost; the centre is then within 0.02 mm of the fit run on to its end (no
    step size ends it, 60 iterations)."""
    steps: list[np.ndarray] = []
    evaluated: list[tuple[np.ndarray, float]] = []  # (params, cost) at every evaluation
    damped, distances = shape_fit._damped_steps, shape_fit._box_distances

    def recorded_steps(J: np.ndarray, r: np.ndarray, mu: list[float]) -> np.ndarray:
        steps.append(damped(J, r, mu)[0])
        return steps[-1][None]

    def recorded(
        params: np.ndarray, columns: np.ndarray, half: float
    ) -> tuple[np.ndarray, np.ndarray]:
        distance, jac = distances(params, columns, half)
        evaluated.append((params[0].copy(), float(np.einsum("kn,kn->k", distance, distance)[0])))
        return distance, jac

    monkeypatch.setattr(shape_fit, "_damped_steps", recorded_steps)
    monkeypatch.setattr(shape_fit, "_box_distances", recorded)
    frame, centre = _frame(up), np.array([0.05, -0.02, 0.7])
    points = _visible_faces(centre, yaw, up, rng)
    fits = _CubeFits(
        np.array([[*(frame.T @ centre + 0.003), yaw + 0.05]]), frame.T @ points.T, HALF
    )
    fits.iterate(shape_fit.ITERATIONS)
    sizes = [float(np.linalg.norm(step[:3])) for step in steps]
    assert sizes[-1] < shape_fit.SETTLED_STEP
    assert all(size >= shape_fit.SETTLED_STEP for size in sizes[:-1])
    assert len(evaluated) == len(steps)  # the start, and every step but the last
    kept = [params for params, cost in evaluated if cost == fits.cost[0]][-1]
    assert np.allclose(fits.params[0], kept + steps[-1], rtol=0, atol=1e-15)
    found, _ = fit_upright_cube(points, 2 * HALF, up)
    monkeypatch.setattr(shape_fit, "SETTLED_STEP", 0.0)
    monkeypatch.setattr(shape_fit, "ITERATIONS", 60)
    converged, _ = fit_upright_cube(points, 2 * HALF, up)
    assert np.linalg.norm(found - converged) < 2e-5


def test_a_sphere_s_centre_comes_back_from_its_near_side(rng: np.random.Generator) -> None:
    """Points of a sphere's camera-facing half (1 mm noise) give its centre within 1 mm."""
    centre, radius = np.array([0.1, 0.0, 0.8]), 0.03
    directions = rng.normal(size=(500, 3))
    directions /= np.linalg.norm(directions, axis=1)[:, None]
    directions = directions[directions @ centre < 0]  # the half facing the camera
    points = centre + radius * directions + rng.normal(0, 1e-3, directions.shape)
    found, _ = fit_sphere(points, radius)
    assert np.linalg.norm(found - centre) < 1e-3


def test_the_small_cross_product_is_numpy_s(rng: np.random.Generator) -> None:
    """_cross agrees with np.cross."""
    for _ in range(20):
        a, b = rng.normal(size=3), rng.normal(size=3)
        assert np.allclose(_cross(a, b), np.cross(a, b), atol=1e-15)


@pytest.mark.parametrize("n", [1, 2, 3, 4, 101, 800, 801])
def test_the_partition_median_is_numpy_s(rng: np.random.Generator, n: int) -> None:
    """The median of the cube fit's start and of the outlier test equals np.median exactly,
    for odd and even counts and per column of a blob."""
    blob, values = rng.normal(size=(n, 3)), rng.normal(size=n)
    assert np.array_equal(_median(blob), np.median(blob, axis=0))
    assert _median(values) == np.median(values)


@pytest.mark.parametrize("n", [1, 2, 150, 1001])
def test_the_centroid_is_numpy_s_mean(rng: np.random.Generator, n: int) -> None:
    """_centroid is np.mean of the rows to rounding, and NaN for no points (as np.mean,
    without its warning)."""
    points = rng.normal(size=(n, 3)) + np.array([0.3, -0.1, 0.9])
    assert np.allclose(_centroid(points), points.mean(axis=0), rtol=0, atol=1e-15)
    assert np.isnan(_centroid(np.zeros((0, 3)))).all() and _centroid(np.zeros((0, 3))).shape == (3,)
