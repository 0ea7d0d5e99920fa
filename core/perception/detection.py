"""Finding a colored object: one pipeline for RGB-D frames and for colored point clouds.

The steps are the thesis's (chapter 3): an HSV threshold (OpenCV's cvtColor + inRange, 0.75 ms
per 640 x 480 frame against 40-55 ms in numpy), blobs of matching points, outlier rejection by
median absolute deviation, the centroid, and, given the object's shape, a fit of its centre.
A frame is an organized cloud, so its blobs are connected pixel regions; an unorganized cloud's
blobs are Euclidean clusters (points within `cluster_distance` of each other).
"""

from __future__ import annotations

import functools
import math
import threading
from typing import Literal, NamedTuple

import numpy as np
from numpy.typing import ArrayLike
from robobasis.core.kinematics.frames import FloatArray
from robobasis.core.perception._linkage import single_linkage_labels
from robobasis.core.perception.camera import RGBDFrame
from robobasis.core.perception.shape_fit import _centroid, _median, fit_sphere, fit_upright_cube

Shape = Literal["cube", "sphere"]
MAX_FIT_POINTS = 150
"""Points used by a shape fit (a fixed random subset of the blob). All of a bench frame's
600-1100 points fitted the cube better over 200 bench frames (centre error mean 1.65 ->
1.57 mm, largest 3.37 -> 2.22 mm) but the demo's largest errors rose (UR5 2.29 -> 2.44 mm,
Baxter 2.31 -> 2.42 mm), and the sphere fit's calibrations moved both ways: kept at 150."""
SATURATION = (0.4, 1.0)
"""Default saturation range of a named color."""
VALUE = (0.2, 1.0)
"""Default value (brightness) range of a named color."""


def hsv_mask(
    rgb: ArrayLike,
    hue: tuple[float, float],
    saturation: tuple[float, float] = SATURATION,
    value: tuple[float, float] = VALUE,
) -> np.ndarray:
    """Boolean mask of the colors inside the range, for an image (H x W x 3) or a list of
    colors (N x 3), channels in 0..255; hue in degrees (low > high wraps through 0), S and V
    in [0, 1]."""
    colors = np.asarray(rgb)
    shape = colors.shape[:-1]
    if colors.size == 0:
        return np.zeros(shape, dtype=bool)
    image = _as_u8(colors.reshape(-1, 1, 3) if colors.ndim != 3 else colors)
    return np.asarray(_hsv_mask_u8(image, hue, saturation, value) > 0).reshape(shape)


def _as_u8(colors: np.ndarray) -> np.ndarray:
    """The colors as the contiguous uint8 array OpenCV reads (rounded and clipped into
    0..255 if they are not uint8 already; no copy when they are)."""
    if colors.dtype != np.uint8:
        colors = np.clip(np.rint(colors), 0, 255).astype(np.uint8)
    return np.ascontiguousarray(colors)


_SCRATCH = threading.local()
SCRATCH_BYTES = 1 << 22
"""The largest HSV image kept for reuse (a 1280 x 1024 frame's)."""


def _scratch(shape: tuple[int, ...]) -> np.ndarray:
    """This thread's HSV image of that shape, reused from call to call: a fresh 640 x 480 x 3
    array costs its pages anew each frame (0.1 ms of the conversion's 0.5 here). An image
    beyond SCRATCH_BYTES (the colors of a cloud of over 1.4 million points) gets its own,
    not kept."""
    if math.prod(shape) > SCRATCH_BYTES:
        return np.empty(shape, dtype=np.uint8)
    buffer: np.ndarray | None = getattr(_SCRATCH, "hsv", None)
    if buffer is None or buffer.shape != shape:
        buffer = _SCRATCH.hsv = np.empty(shape, dtype=np.uint8)
    return buffer


def _hsv_mask_u8(
    image: np.ndarray,
    hue: tuple[float, float],
    saturation: tuple[float, float],
    value: tuple[float, float],
    *,
    reuse: bool = True,
) -> np.ndarray:
    """OpenCV's mask (255 inside the range, else 0, as uint8) of an H x W x 3 uint8 image;
    reuse: convert into this thread's kept HSV image (for images of the same shape call
    after call; a window whose shape changes every frame gets a fresh one)."""
    import cv2  # here: OpenCV costs 0.3 s to import, which commands without a camera skip

    s_lo, s_hi = round(saturation[0] * 255), round(saturation[1] * 255)
    v_lo, v_hi = round(value[0] * 255), round(value[1] * 255)
    h_lo, h_hi = hue[0], hue[1]
    conversion = cv2.COLOR_RGB2HSV  # H in [0, 180), S and V in [0, 255]
    if h_lo > h_hi and h_lo >= 240 and h_hi <= 240:
        # A band through 0 (red) is one band of the mirrored hue 240 - h, which is what
        # OpenCV computes when it reads the channels as BGR: one inRange, not two and an or
        # (0.3 ms of 0.9 per frame). S and V are the same; the hue's rounding may differ by
        # one quantum (2 degrees) at a band's edge.
        conversion = cv2.COLOR_BGR2HSV
        h_lo, h_hi = 240 - h_hi, 600 - h_lo
    hsv = cv2.cvtColor(image, conversion, dst=_scratch(image.shape) if reuse else None)

    def band(a: float, b: float) -> np.ndarray:
        return cv2.inRange(
            hsv, np.array([math.floor(a / 2), s_lo, v_lo]), np.array([math.ceil(b / 2), s_hi, v_hi])
        )

    if h_lo <= h_hi:
        return np.asarray(band(h_lo, h_hi))
    # in place: a third 640 x 480 array costs more in fresh pages (~0.8 ms here) than the or
    upper = band(h_lo, 358)
    return np.asarray(cv2.bitwise_or(upper, band(0, h_hi), dst=upper))


_SUBSET_DRAW = np.random.default_rng(0)
_SUBSET_START = _SUBSET_DRAW.bit_generator.state
_SUBSET_LOCK = threading.Lock()


@functools.lru_cache(maxsize=4096)
def _fit_subset(n: int) -> np.ndarray:
    """The indices of the shape fit's fixed random subset of n points: default_rng(0)'s
    choice, made once per n. One generator is reset to its seed-0 state for each n (a new
    generator's seeding cost a frame 0.1-0.2 ms of its 2, where blob sizes seldom repeat)."""
    with _SUBSET_LOCK:
        _SUBSET_DRAW.bit_generator.state = _SUBSET_START
        indices = _SUBSET_DRAW.choice(n, MAX_FIT_POINTS, replace=False)
    indices.flags.writeable = False
    return indices


COARSE_STRIDE = 2
"""A frame's color is looked for first on every second row and column (a quarter of the
pixels: the mask of a 640 x 480 frame took 0.74 ms, a quarter's 0.2 ms), then in full around
what was found. A blob is found when one of its pixels lies on that grid, as every blob
holding a 2 x 2 square of pixels does; a blob with none there (a line one pixel thin along
an odd row or column) is found only when it lies in the window of blobs that have one."""


def _grid(rgb: np.ndarray, step: int) -> np.ndarray:
    """rgb[::step, ::step] as contiguous uint8: by OpenCV's nearest-pixel shrink (0.17 ms for
    a 640 x 480 frame against numpy's 0.6-0.9 ms copy of the strided view) when both sides
    are multiples of the step, which is when its sampling is exactly that view's."""
    import cv2

    rows, cols = rgb.shape[:2]
    if rows % step or cols % step or rgb.dtype != np.uint8 or not rgb.flags.c_contiguous:
        return _as_u8(rgb[::step, ::step])
    shrink = 1 / step
    return np.asarray(cv2.resize(rgb, None, fx=shrink, fy=shrink, interpolation=cv2.INTER_NEAREST))


def _color_window(
    rgb: np.ndarray,
    hue: tuple[float, float],
    saturation: tuple[float, float],
    value: tuple[float, float],
) -> tuple[np.ndarray, int, int] | None:
    """The full mask (uint8) of a window of the image holding every blob of the color with a
    pixel on the coarse grid, and the window's first row and column; None when no pixel of
    the grid has the color.

    The window starts as the grid's matches' bounding box, a stride wider on each side, and
    grows on every side where a pixel of its outermost row or column has the color (short of
    the image's edge): once none has, no blob with a pixel inside reaches out of it, since
    an inner pixel's 8 neighbours all lie in the window."""
    import cv2

    step = COARSE_STRIDE
    coarse = _hsv_mask_u8(_grid(rgb, step), hue, saturation, value)
    c0, r0, width, height = cv2.boundingRect(coarse)
    if width == 0:
        return None
    rows, cols = rgb.shape[:2]
    top, left = max((r0 - 1) * step, 0), max((c0 - 1) * step, 0)
    bottom = min((r0 + height) * step + 1, rows)
    right = min((c0 + width) * step + 1, cols)
    while True:
        mask = _hsv_mask_u8(
            _as_u8(rgb[top:bottom, left:right]), hue, saturation, value, reuse=False
        )
        grow = max(16, (bottom - top) // 2, (right - left) // 2)  # geometric: few rounds
        # a side's outermost row or column holds the color where the mask's bounding box
        # reaches it (one OpenCV call, not four numpy reductions)
        x, y, width, height = cv2.boundingRect(mask)
        edges = (
            top > 0 and height > 0 and y == 0,
            bottom < rows and height > 0 and y + height == bottom - top,
            left > 0 and width > 0 and x == 0,
            right < cols and width > 0 and x + width == right - left,
        )
        if not any(edges):
            return mask, top, left
        top = max(top - grow, 0) if edges[0] else top
        bottom = min(bottom + grow, rows) if edges[1] else bottom
        left = max(left - grow, 0) if edges[2] else left
        right = min(right + grow, cols) if edges[3] else right


class Detection(NamedTuple):
    """Result of locating colored points."""

    blobs: list[FloatArray]
    """Matching points grouped into blobs, largest first (each M x 3)."""
    centroid: FloatArray | None
    """Centroid of the largest blob after outlier rejection."""
    kept: int
    """Points of the largest blob kept after outlier rejection."""
    spread: float | None
    """RMS distance of the kept points from the centroid (m)."""


def cluster(points: FloatArray, distance: float, min_size: int = 1) -> list[FloatArray]:
    """Euclidean clusters (single linkage at `distance`) of at least min_size points,
    largest first."""
    if points.shape[0] == 0:
        return []
    labels = single_linkage_labels(points, distance)
    # one pass over the labels, not a mask per cluster: a sparse cloud has about as many
    # clusters as points, and only those of min_size are built
    sizes = np.bincount(labels)
    kept = np.flatnonzero(sizes >= min_size)
    kept = kept[np.argsort(-sizes[kept], kind="stable")]  # largest first
    rank = np.full(sizes.shape, -1)
    rank[kept] = np.arange(kept.size)
    member = rank[labels]
    order = np.argsort(member[member >= 0], kind="stable")
    chosen = points[member >= 0][order]
    return np.split(chosen, np.cumsum(sizes[kept])[:-1]) if kept.size else []


def reject_outliers(points: FloatArray, mad_factor: float) -> FloatArray:
    """Points within mad_factor median absolute deviations of the median distance."""
    if points.shape[0] < 4:
        return points
    offset = points - _median(points)
    dist = np.sqrt(np.einsum("ij,ij->i", offset, offset))
    deviation = dist - _median(dist)
    np.abs(deviation, out=deviation)
    mad = _median(deviation)
    if mad == 0:
        return points
    # compress, not a boolean index: a third of its time on the rows of a blob
    return np.compress(deviation <= mad_factor * 1.4826 * mad, points, axis=0)


def detect(
    cloud: FloatArray,
    hue: tuple[float, float],
    saturation: tuple[float, float],
    value: tuple[float, float],
    *,
    cluster_distance: float,
    outlier_mad: float,
    min_points: int,
) -> Detection:
    """Blobs of matching points with at least min_points each, and the largest's centroid
    (an unorganized cloud: N x 6 rows of x, y, z, r, g, b)."""
    # per column: numpy's row-wise all() over N x 3 takes three times as long
    finite = np.isfinite(cloud[:, 0])
    for k in (1, 2):
        finite &= np.isfinite(cloud[:, k])
    if not finite.all():  # no copy of a cloud that is finite throughout
        cloud = cloud[finite]
    mask = hsv_mask(cloud[:, 3:], hue, saturation, value)
    blobs = cluster(cloud[mask, :3], cluster_distance, min_points)
    if not blobs:
        return Detection([], None, 0, None)
    kept = reject_outliers(blobs[0], outlier_mad)
    centroid = kept.mean(axis=0)
    spread = float(np.sqrt(np.mean(np.sum((kept - centroid) ** 2, axis=1))))
    return Detection(blobs, centroid, int(kept.shape[0]), spread)


class FrameDetection(NamedTuple):
    """Result of looking for one color in a frame."""

    blobs: list[tuple[int, FloatArray]]
    """(pixel count, surface centroid in the camera frame) per blob, largest first."""
    centre: FloatArray | None
    """The object's centre in the camera frame (shape-fitted when a shape was given)."""
    surface_centroid: FloatArray | None
    n_points: int
    residual: float | None
    """RMS distance of the points from the fitted shape's surface (m)."""


def detect_in_frame(
    frame: RGBDFrame,
    hue: tuple[float, float],
    saturation: tuple[float, float] = SATURATION,
    value: tuple[float, float] = VALUE,
    *,
    shape: Shape | None = None,
    size: float | None = None,
    min_pixels: int = 30,
    outlier_mad: float = 3.0,
) -> FrameDetection:
    """The largest blob of the color, its 3-D points and centre (camera frame)."""
    import cv2

    found = _color_window(frame.rgb, hue, saturation, value)
    if found is None:
        return FrameDetection([], None, None, 0, None)
    # the rest looks only at the window that holds the color: most of a frame is not
    color, r0, c0 = found
    window = np.s_[r0 : r0 + color.shape[0], c0 : c0 + color.shape[1]]
    crop = (color > 0) & np.isfinite(frame.depth[window])
    count, labels, stats, _ = cv2.connectedComponentsWithStats(crop.view(np.uint8), connectivity=8)
    order = sorted(
        (k for k in range(1, count) if stats[k, cv2.CC_STAT_AREA] >= min_pixels),
        key=lambda k: -stats[k, cv2.CC_STAT_AREA],
    )
    if not order:
        return FrameDetection([], None, None, 0, None)
    v, u = np.nonzero(crop)
    all_points = frame.pixel_points(v + r0, u + c0)
    if count == 2:  # one blob (and the background): every pixel of the crop is the blob's
        grouped = {k: all_points for k in order}
    else:
        pixel_labels = labels[v, u]
        grouped = {k: all_points[pixel_labels == k] for k in order}
    blobs = [(int(stats[k, cv2.CC_STAT_AREA]), _centroid(grouped[k])) for k in order]
    points = reject_outliers(grouped[order[0]], outlier_mad)
    surface = _centroid(points)
    if shape is None or size is None:
        return FrameDetection(blobs, surface, surface, len(points), None)
    subset = points if len(points) <= MAX_FIT_POINTS else points[_fit_subset(len(points))]
    if shape == "sphere":
        centre, residual = fit_sphere(subset, size)
    else:
        up = frame.camera_pose[2, :3].copy()  # world up in the camera frame: R^T e_z
        centre, residual = fit_upright_cube(subset, size, up)
    return FrameDetection(blobs, centre, surface, len(points), residual)
