"""Colored-object detection: one HSV mask for frames and clouds, blobs, outliers, and the
cube's centre in RGB-D frames (not its visible surface)."""

from __future__ import annotations

import colorsys
import functools

import numpy as np
import pybullet as p
import pytest
from robobasis.core.perception.camera import KINECT, DepthNoise, RGBDFrame, render
from robobasis.core.perception.detection import (
    COARSE_STRIDE,
    MAX_FIT_POINTS,
    SATURATION,
    SCRATCH_BYTES,
    VALUE,
    _fit_subset,
    _grid,
    cluster,
    detect,
    detect_in_frame,
    hsv_mask,
    reject_outliers,
)
from robobasis.core.perception.scene import add_object, move_object
from robobasis.schemas.colors import hue_range
from robobasis.schemas.pose import Pose
from robobasis.schemas.world import WorldObject

from ._tabletop import CAMERA, TABLE


def _cube(x: float, y: float, yaw: float, color: str = "red") -> WorldObject:
    return WorldObject(
        pose=Pose(position=(x, y, 0.025), quaternion_xyzw=(0, 0, np.sin(yaw / 2), np.cos(yaw / 2))),
        shape="box",
        size=(0.05,) * 3,
        color=color,
    )


@pytest.fixture(scope="module")
def scene():  # type: ignore[no-untyped-def]
    client = p.connect(p.DIRECT)
    add_object(client, TABLE)
    cube = add_object(client, _cube(0.5, 0.1, 0.0))
    sphere = add_object(
        client,
        WorldObject(
            pose=Pose(position=(0.3, -0.2, 0.03)), shape="sphere", size=(0.03,), color="green"
        ),
    )
    yield client, cube, sphere
    p.disconnect(client)


def _world(frame: RGBDFrame, point: np.ndarray | None) -> np.ndarray:
    assert point is not None
    return np.asarray(frame.camera_pose[:3, :3] @ point + frame.camera_pose[:3, 3])


def test_cube_centre_within_3_mm_over_random_placements(scene) -> None:  # type: ignore[no-untyped-def]
    """20 random placements and yaws, Kinect depth noise: the fitted centre is within 3 mm of
    the truth, while the visible surface's centroid sits about 16 mm off."""
    client, cube, _ = scene
    rng = np.random.default_rng(7)
    errors, surface = [], []
    for i in range(20):
        x, y, yaw = rng.uniform(0.25, 0.7), rng.uniform(-0.3, 0.3), rng.uniform(0, np.pi)
        move_object(client, cube, _cube(x, y, yaw))
        frame = render(client, CAMERA, noise=DepthNoise(seed=i))
        found = detect_in_frame(frame, hue_range("red"), shape="cube", size=0.05)
        truth = np.array([x, y, 0.025])
        errors.append(np.linalg.norm(_world(frame, found.centre) - truth))
        surface.append(np.linalg.norm(_world(frame, found.surface_centroid) - truth))
    assert max(errors) < 3e-3
    assert 0.010 < np.mean(surface) < 0.025


def test_sphere_centre_from_its_known_radius(scene) -> None:  # type: ignore[no-untyped-def]
    """A 3 cm sphere's centre within 3 mm."""
    client, _, _ = scene
    frame = render(client, CAMERA, noise=DepthNoise(seed=3))
    found = detect_in_frame(frame, hue_range("green"), shape="sphere", size=0.03)
    assert np.linalg.norm(_world(frame, found.centre) - [0.3, -0.2, 0.03]) < 3e-3


def test_no_match_and_several_blobs(scene) -> None:  # type: ignore[no-untyped-def]
    """No blue in the scene gives no centre; two red cubes give two blobs."""
    client, cube, _ = scene
    move_object(client, cube, _cube(0.5, 0.1, 0.0))
    frame = render(client, CAMERA)
    assert detect_in_frame(frame, hue_range("blue")).centre is None
    second = add_object(client, _cube(0.35, -0.25, 0.3))
    try:
        assert len(detect_in_frame(render(client, CAMERA), hue_range("red")).blobs) == 2
    finally:
        p.removeBody(second, physicsClientId=client)


def test_a_frame_of_float_or_strided_colors_is_read_as_its_uint8_twin(scene) -> None:  # type: ignore[no-untyped-def]
    """The same frame with its colors as floats, or in a Fortran-ordered array, gives the
    same detection, bit for bit."""
    client, cube, _ = scene
    move_object(client, cube, _cube(0.5, 0.1, 0.3))
    frame = render(client, CAMERA, noise=DepthNoise(seed=2))
    found = detect_in_frame(frame, hue_range("red"), shape="cube", size=0.05)
    assert found.centre is not None
    for rgb in (frame.rgb.astype(float), np.asfortranarray(frame.rgb)):
        twin = RGBDFrame(rgb, frame.depth, frame.intrinsics, frame.camera_pose)
        again = detect_in_frame(twin, hue_range("red"), shape="cube", size=0.05)
        assert again.centre is not None and np.array_equal(again.centre, found.centre)


RED, WHITE = (220, 20, 30), (255, 255, 255)


def _drawn_frame(strokes: list[tuple[slice, slice]]) -> RGBDFrame:
    """A 640 x 480 white frame, red where the strokes (row and column slices) paint, a metre
    of depth everywhere but a strip of no reading along the bottom."""
    rgb = np.full((KINECT.height, KINECT.width, 3), WHITE, dtype=np.uint8)
    for rows, cols in strokes:
        rgb[rows, cols] = RED
    depth = np.ones((KINECT.height, KINECT.width), dtype=np.float32)
    depth[-6:] = np.nan
    return RGBDFrame(rgb, depth, KINECT, np.eye(4))


def _whole_frame_blob_sizes(frame: RGBDFrame) -> list[int]:
    """The oracle: the pixel counts of the painted blobs with a reading, by OpenCV's
    connected components over the whole frame (no HSV, no window), largest first."""
    import cv2

    red = (frame.rgb == RED).all(axis=-1)
    crop = (red & np.isfinite(frame.depth)).view(np.uint8)
    count, _, stats, _ = cv2.connectedComponentsWithStats(crop, connectivity=8)
    return sorted((int(stats[k, cv2.CC_STAT_AREA]) for k in range(1, count)), reverse=True)


@pytest.mark.parametrize("shape", [(480, 640), (481, 641), (7, 5)])
def test_the_coarse_grid_is_the_strided_view(
    rng: np.random.Generator, shape: tuple[int, int]
) -> None:
    """The coarse grid of a frame is rgb[::2, ::2] exactly, whether OpenCV shrinks it (even
    sides, uint8, C order) or numpy copies it (odd sides, floats, Fortran order)."""
    rgb = rng.integers(0, 256, size=(*shape, 3)).astype(np.uint8)
    for image in (rgb, rgb.astype(float), np.asfortranarray(rgb)):
        grid = _grid(image, COARSE_STRIDE)
        assert grid.dtype == np.uint8 and grid.flags.c_contiguous
        assert np.array_equal(grid, rgb[::COARSE_STRIDE, ::COARSE_STRIDE])


def test_a_blob_reaching_far_off_the_grid_is_found_whole() -> None:
    """A small square with a tail one pixel thin along odd rows and columns, winding across
    the frame to its edges (through the strip without depth too), and a second square: the
    blobs found are the whole frame's, pixel for pixel, though only the squares touch the
    coarse grid."""
    frame = _drawn_frame(
        [
            (np.s_[200:204], np.s_[300:304]),  # the square the grid sees
            (np.s_[201:202], np.s_[303:602]),  # east along row 201
            (np.s_[21:202], np.s_[601:602]),  # north along column 601
            (np.s_[21:22], np.s_[0:602]),  # west along row 21 to the frame's edge
            (np.s_[21:480], np.s_[3:4]),  # south along column 3 to the bottom
            (np.s_[100:110], np.s_[100:120]),  # a second blob
        ]
    )
    found = detect_in_frame(frame, hue_range("red"), min_pixels=1)
    assert [count for count, _ in found.blobs] == _whole_frame_blob_sizes(frame)
    assert found.blobs[0][0] > 1500


@pytest.mark.parametrize(
    "tail",
    [
        (np.s_[61:202], np.s_[301:302]),  # north along column 301
        (np.s_[201:402], np.s_[301:302]),  # south
        (np.s_[201:202], np.s_[301:502]),  # east along row 201
        (np.s_[201:202], np.s_[101:302]),  # west
    ],
    ids=["north", "south", "east", "west"],
)
def test_a_tail_off_the_grid_is_followed_toward_each_side(
    tail: tuple[slice, slice],
) -> None:
    """A square in mid-frame with a tail one pixel thin along an odd row or column, two
    hundred pixels toward one side and short of the frame's edge: the window grows that way
    until the whole tail is in, whichever side it is."""
    frame = _drawn_frame([(np.s_[200:204], np.s_[300:304]), tail])
    found = detect_in_frame(frame, hue_range("red"), min_pixels=1)
    assert [count for count, _ in found.blobs] == _whole_frame_blob_sizes(frame)


def test_a_thin_blob_off_the_grid_alone_is_not_looked_for() -> None:
    """A line one pixel thin is a blob when it lies on a grid row (row 100), and is not
    looked for when it lies between (row 101) with nothing else of the color in the frame,
    as COARSE_STRIDE says."""
    on_grid = detect_in_frame(_drawn_frame([(np.s_[100:101], np.s_[50:150])]), hue_range("red"))
    assert [count for count, _ in on_grid.blobs] == [100]
    off_grid = detect_in_frame(_drawn_frame([(np.s_[101:102], np.s_[50:150])]), hue_range("red"))
    assert off_grid.blobs == [] and off_grid.centre is None


@pytest.mark.parametrize("n", [MAX_FIT_POINTS + 1, 708, 1100])
def test_the_fit_subset_is_default_rng_0_s_choice_every_time(n: int) -> None:
    """The shape fit's subset of n points is default_rng(0)'s choice of MAX_FIT_POINTS
    without replacement (as when it was drawn per frame), the same on every call, and the
    cached indices cannot be changed by a caller."""
    expected = np.random.default_rng(0).choice(n, MAX_FIT_POINTS, replace=False)
    assert np.array_equal(_fit_subset(n), expected)
    assert _fit_subset(n) is _fit_subset(n)
    with pytest.raises(ValueError, match="read-only"):
        _fit_subset(n)[0] = 0


def test_the_fit_subset_of_n_does_not_depend_on_the_sizes_drawn_before() -> None:
    """Each size's subset is drawn from the seed-0 state, whichever sizes were drawn
    before it (the one generator is reset, never carried on)."""
    sizes = [900, MAX_FIT_POINTS + 3, 4000, 900 + 1]
    expected = {n: np.random.default_rng(0).choice(n, MAX_FIT_POINTS, replace=False) for n in sizes}
    for order in (sizes, sizes[::-1]):
        _fit_subset.cache_clear()
        for n in order:
            assert np.array_equal(_fit_subset(n), expected[n])


def test_the_reused_hsv_image_never_leaks_into_a_returned_mask(
    rng: np.random.Generator,
) -> None:
    """Masks of two frames in a row (the HSV image reused between them) are each the mask of
    its own frame, and the first is not changed by the second; an image beyond SCRATCH_BYTES
    is masked as well (its HSV image not kept)."""
    first = rng.integers(0, 256, size=(48, 64, 3)).astype(np.uint8)
    second = rng.integers(0, 256, size=(48, 64, 3)).astype(np.uint8)
    mask_first = hsv_mask(first, (340, 15))
    kept = mask_first.copy()
    mask_second = hsv_mask(second, (340, 15))
    assert np.array_equal(mask_first, kept)
    as_list = hsv_mask(second.reshape(-1, 3).astype(float), (340, 15)).reshape(48, 64)
    assert np.array_equal(mask_second, as_list)
    wide = SCRATCH_BYTES // 3 + 1  # pixels: one more than a kept HSV image holds
    large = np.tile(second.reshape(-1, 3), (wide // second[..., 0].size + 1, 1))[:wide]
    assert np.array_equal(hsv_mask(large, (340, 15))[:1000], as_list.reshape(-1)[:1000])


def test_red_hue_wraps_around_zero() -> None:
    """OpenCV's hue scale (0-180) and the wrap through 0 degrees are handled."""
    rgb = np.array([[[230, 10, 40], [230, 40, 10], [10, 230, 10]]], dtype=np.uint8)
    assert hsv_mask(rgb, (340, 15), (0.4, 1), (0.2, 1)).tolist() == [[True, True, False]]


@pytest.mark.parametrize("hue", [(85.0, 150.0), (340.0, 15.0), (200.0, 100.0)])
def test_the_mask_of_a_color_list_agrees_with_colorsys(
    rng: np.random.Generator, hue: tuple[float, float]
) -> None:
    """On random colors (N x 3, as a cloud holds them) the mask agrees with the standard
    library's HSV wherever the hue is not within OpenCV's 2-degree quantum of a bound: a
    plain band, a band through 0 (read as one band of the mirrored hue) and one through 0
    too wide to mirror (two bands)."""
    rgb = rng.integers(0, 256, size=(4000, 3))
    saturation, value = (0.4, 1.0), (0.2, 1.0)
    mask = hsv_mask(rgb, hue, saturation, value)
    assert mask.shape == (4000,)
    checked = 0
    for (r, g, b), got in zip(rgb, mask, strict=True):
        h, s, v = colorsys.rgb_to_hsv(r / 255, g / 255, b / 255)
        h *= 360
        gap = min(min(abs(h - bound), 360 - abs(h - bound)) for bound in hue)
        if gap < 2.5 or abs(s - 0.4) < 0.01 or abs(v - 0.2) < 0.01:
            continue
        checked += 1
        inside = hue[0] <= h <= hue[1] if hue[0] <= hue[1] else (h >= hue[0] or h <= hue[1])
        assert got == (inside and s >= 0.4 and v >= 0.2), (r, g, b)
    assert checked > 3000


def test_an_image_and_its_pixels_as_a_list_give_the_same_mask(rng: np.random.Generator) -> None:
    """A frame (H x W x 3) and the same colors as a cloud's rows (N x 3) mask alike."""
    image = rng.integers(0, 256, size=(24, 32, 3)).astype(np.uint8)
    flat = hsv_mask(image.reshape(-1, 3).astype(float), (340, 15))
    assert flat.tolist() == hsv_mask(image, (340, 15)).reshape(-1).tolist()


def test_clusters_are_separated_by_distance(rng: np.random.Generator) -> None:
    """Two groups 20 cm apart are two clusters at 2 cm linkage, largest first."""
    a = rng.normal(scale=0.005, size=(50, 3))
    b = rng.normal(scale=0.005, size=(30, 3)) + np.array([0.2, 0.0, 0.0])
    groups = cluster(np.vstack([b, a]), 0.02)
    assert [len(g) for g in groups] == [50, 30]


@pytest.mark.parametrize("seed", range(5))
def test_clusters_are_scipys_single_linkage(seed: int) -> None:
    """On random clouds of 400 points with clusters of every size, the clusters of at least
    3 points are those of scipy's hierarchical single linkage cut at the same distance (an
    independent implementation), point for point, largest first."""
    from scipy.cluster.hierarchy import fcluster, linkage

    rng = np.random.default_rng(seed)
    points = rng.uniform(0.0, 0.2, size=(400, 3))  # 37-50 clusters of 3 to 26 points
    groups = cluster(points, 0.02, min_size=3)
    labels = fcluster(linkage(points, method="single"), t=0.02, criterion="distance")
    expected = [points[labels == k] for k in np.unique(labels) if np.sum(labels == k) >= 3]
    assert sorted(len(g) for g in groups) == sorted(len(e) for e in expected)
    assert [len(g) for g in groups] == sorted((len(g) for g in groups), reverse=True)
    as_sets = sorted(sorted(map(tuple, g.tolist())) for g in groups)
    assert as_sets == sorted(sorted(map(tuple, e.tolist())) for e in expected)


def test_points_without_a_finite_position_are_left_out_of_a_cloud(
    rng: np.random.Generator,
) -> None:
    """An unorganized cloud's points with a NaN or infinite coordinate (any of x, y, z) are
    not matched or clustered: the blob and centroid are those of the finite points alone."""
    red = np.tile([220.0, 30.0, 30.0], (60, 1))
    body = np.hstack([rng.normal(scale=0.005, size=(60, 3)) + 0.3, red])
    broken = np.hstack([rng.normal(size=(6, 3)), red[:6]])
    for k in range(6):
        broken[k, k % 3] = (np.nan, np.inf, -np.inf)[k // 2]
    found = functools.partial(
        detect, hue=hue_range("red"), saturation=SATURATION, value=VALUE, min_points=5
    )
    alone = found(body, cluster_distance=0.02, outlier_mad=3.0)
    mixed = found(np.vstack([broken[:3], body, broken[3:]]), cluster_distance=0.02, outlier_mad=3.0)
    assert [len(b) for b in mixed.blobs] == [len(b) for b in alone.blobs] == [60]
    assert mixed.centroid is not None and alone.centroid is not None
    np.testing.assert_array_equal(mixed.centroid, alone.centroid)


def test_outliers_far_from_the_median_are_dropped(rng: np.random.Generator) -> None:
    """Stray points far from the body are rejected; the body is kept."""
    body = rng.normal(scale=0.01, size=(100, 3))
    stray = np.array([[0.5, 0, 0], [0, 0.4, 0]])
    kept = reject_outliers(np.vstack([body, stray]), 3.0)
    assert kept.shape[0] >= 95 and np.abs(kept).max() < 0.1


def test_the_kept_points_are_those_within_the_mad_bound_in_order(
    rng: np.random.Generator,
) -> None:
    """reject_outliers keeps exactly, in their order, the points whose distance from the
    median point lies within mad_factor scaled MADs of the median distance (np.median's
    figures), on a body whose distances spread evenly, so that many lie near the bound."""
    directions = rng.normal(size=(2000, 3))
    directions /= np.linalg.norm(directions, axis=1)[:, None]
    body = directions * rng.uniform(0, 0.05, (2000, 1))
    points = np.vstack([body, rng.uniform(0.3, 1.0, (40, 3))])
    rng.shuffle(points)
    dist = np.linalg.norm(points - np.median(points, axis=0), axis=1)
    deviation = np.abs(dist - np.median(dist))
    for factor in (1.0, 3.0):
        wanted = points[deviation <= factor * 1.4826 * np.median(deviation)]
        kept = reject_outliers(points, factor)
        assert len(kept) < len(points)
        np.testing.assert_array_equal(kept, wanted)
