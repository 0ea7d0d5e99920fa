"""A Kinect-like RGB-D camera rendered by pybullet's TinyRenderer (headless), and RGB-D frames.

The camera frame follows the vision convention: x right, y down, z forward (optical axis).
pybullet's view and projection matrices are OpenGL ones (column-major, camera looking along
-z with y up); `view_matrix` converts. The depth buffer is non-linear in [0, 1]; `render`
turns it into metric depth along the optical axis, with an optional Kinect noise model
(Nguyen et al. 2012: axial sigma = 1.2 mm + 1.9 mm/m^2 (z - 0.4 m)^2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pinocchio as pin
from robobasis.core._pybullet import p
from robobasis.core.errors import InvalidValue
from robobasis.core.fileio.reading import check_file_size
from robobasis.core.kinematics.frames import FloatArray


class Intrinsics(NamedTuple):
    """Pinhole intrinsics in pixels; pixel (u, v) has its centre at (u + 0.5, v + 0.5)."""

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float

    @classmethod
    def from_vertical_fov(cls, width: int, height: int, fov_deg: float) -> Intrinsics:
        f = (height / 2) / math.tan(math.radians(fov_deg) / 2)
        return cls(width, height, f, f, width / 2, height / 2)

    @property
    def vertical_fov_deg(self) -> float:
        return math.degrees(2 * math.atan((self.height / 2) / self.fy))


KINECT = Intrinsics.from_vertical_fov(640, 480, 43.0)
"""640 x 480 with the Kinect v1's 43 degree vertical (57 horizontal) field of view."""
NEAR, FAR = 0.4, 4.5
"""The Kinect v1's depth range (m); nothing closer or further gives a reading."""


@dataclass(frozen=True)
class DepthNoise:
    """Axial depth noise, sigma(z) = sigma0 + sigma2 (z - z0)^2 (m)."""

    sigma0: float = 0.0012
    sigma2: float = 0.0019
    z0: float = 0.4
    seed: int = 0


@dataclass(frozen=True)
class RGBDFrame:
    """One RGB-D image with what it takes to turn it into 3-D points."""

    rgb: np.ndarray
    """H x W x 3, uint8."""
    depth: np.ndarray
    """H x W, float32 metres along the optical axis; NaN where there is no reading."""
    intrinsics: Intrinsics
    camera_pose: FloatArray
    """4 x 4 pose of the camera frame in the world frame."""

    def save(self, path: Path) -> Path:
        """Write the frame as .npz."""
        np.savez_compressed(
            path,
            rgb=self.rgb,
            depth=self.depth,
            intrinsics=np.array(self.intrinsics, dtype=float),
            camera_pose=self.camera_pose,
        )
        return path

    @classmethod
    def load(cls, path: Path) -> RGBDFrame:
        """Read a frame written by save; ValueError names what is missing or malformed."""
        check_file_size(path)
        with np.load(path) as data:
            missing = {"rgb", "depth", "intrinsics", "camera_pose"} - set(data.files)
            if missing:
                raise InvalidValue(
                    f"{path}: not an RGB-D frame, missing {', '.join(sorted(missing))}"
                )
            rgb, depth = data["rgb"], data["depth"].astype(np.float32)
            w, h, fx, fy, cx, cy = data["intrinsics"].tolist()
            pose = data["camera_pose"]
        if (
            rgb.shape != (int(h), int(w), 3)
            or depth.shape != (int(h), int(w))
            or pose.shape != (4, 4)
        ):
            raise InvalidValue(f"{path}: image sizes do not match the intrinsics")
        return cls(rgb.astype(np.uint8), depth, Intrinsics(int(w), int(h), fx, fy, cx, cy), pose)

    def points(self, mask: np.ndarray | None = None, *, world: bool = False) -> FloatArray:
        """N x 3 points (camera frame, or world) of the pixels in mask that have depth."""
        valid = np.isfinite(self.depth)
        if mask is not None:
            valid &= mask
        v, u = np.nonzero(valid)
        return self.pixel_points(v, u, world=world)

    def pixel_points(self, v: np.ndarray, u: np.ndarray, *, world: bool = False) -> FloatArray:
        """N x 3 points (camera frame, or world) of the pixels at rows v, columns u, which
        must have depth."""
        k = self.intrinsics
        z = self.depth[v, u].astype(float)
        pts = np.empty((len(z), 3))
        pts[:, 0] = (u + 0.5 - k.cx) / k.fx * z
        pts[:, 1] = (v + 0.5 - k.cy) / k.fy * z
        pts[:, 2] = z
        if world:
            pts = pts @ self.camera_pose[:3, :3].T + self.camera_pose[:3, 3]
        return pts

    def cloud(self, *, world: bool = False) -> FloatArray:
        """The colored point cloud, N x 6: x, y, z (m), r, g, b (0-255)."""
        valid = np.isfinite(self.depth)
        colors = self.rgb[valid].astype(float)
        return np.hstack([self.points(valid, world=world), colors])


_WORLD_UP = np.array([0.0, 0.0, 1.0])


def look_at(eye: FloatArray, target: FloatArray, up: FloatArray = _WORLD_UP) -> pin.SE3:
    """Camera pose (vision convention) at eye looking at target, image 'up' toward up."""
    z = np.asarray(target, dtype=float) - np.asarray(eye, dtype=float)
    z /= np.linalg.norm(z)
    x = np.cross(z, up)
    if np.linalg.norm(x) < 1e-9:
        x = np.cross(z, np.array([1.0, 0.0, 0.0]))
    x /= np.linalg.norm(x)
    return pin.SE3(np.column_stack([x, np.cross(z, x), z]), np.asarray(eye, dtype=float))


def view_matrix(camera_pose: pin.SE3) -> list[float]:
    """pybullet's (OpenGL, column-major) view matrix for a vision-convention camera pose."""
    R, t = camera_pose.rotation, camera_pose.translation
    return list(
        p.computeViewMatrix(
            cameraEyePosition=t.tolist(),
            cameraTargetPosition=(t + R[:, 2]).tolist(),
            cameraUpVector=(-R[:, 1]).tolist(),
        )
    )


def render(
    client: int,
    camera_pose: pin.SE3,
    intrinsics: Intrinsics = KINECT,
    *,
    noise: DepthNoise | None = None,
) -> RGBDFrame:
    """Render an RGB-D frame of the simulation from camera_pose (world frame)."""
    k = intrinsics
    projection = p.computeProjectionMatrixFOV(
        fov=k.vertical_fov_deg, aspect=k.width / k.height, nearVal=NEAR, farVal=FAR
    )
    _, _, rgba, depth_buffer, _ = p.getCameraImage(
        k.width,
        k.height,
        viewMatrix=view_matrix(camera_pose),
        projectionMatrix=projection,
        renderer=p.ER_TINY_RENDERER,
        # no segmentation mask (nothing reads it): 107 ms a 640 x 480 frame instead of 144
        flags=p.ER_NO_SEGMENTATION_MASK,
        physicsClientId=client,
    )
    rgb = np.asarray(rgba, dtype=np.uint8).reshape(k.height, k.width, 4)[:, :, :3]
    d = np.asarray(depth_buffer, dtype=float).reshape(k.height, k.width)
    depth = FAR * NEAR / (FAR - (FAR - NEAR) * d)
    depth[d >= 1.0 - 1e-7] = np.nan  # background: beyond the far plane
    if noise is not None:
        rng = np.random.default_rng(noise.seed)
        sigma = noise.sigma0 + noise.sigma2 * (depth - noise.z0) ** 2
        depth = depth + rng.normal(size=depth.shape) * np.nan_to_num(sigma)
    depth[(depth < NEAR) | (depth > FAR)] = np.nan
    return RGBDFrame(
        np.ascontiguousarray(rgb), depth.astype(np.float32), k, camera_pose.homogeneous.copy()
    )
