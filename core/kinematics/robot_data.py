"""Locating robot descriptions: example-robot-data's URDFs and `package://` mesh paths.

example-robot-data ships data only (no Python module); its files live under the
distribution's `cmeel.prefix/share/`. A URDF refers to meshes as
`package://example-robot-data/robots/...`, so that share folder is the package directory.
"""

from __future__ import annotations

import functools
import importlib.metadata
import re
from pathlib import Path

from robobasis.core.kinematics.errors import ModelError

_PACKAGE_URI = re.compile(r'filename="package://([^/"]+)/([^"]*)"')


@functools.cache
def example_robot_data_share() -> Path:
    """The `share` folder holding `example-robot-data/robots/...`."""
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError as exc:
        raise ModelError(
            "example-robot-data is not installed; install it with "
            "`pip install example-robot-data` (it ships the UR5 and Baxter URDFs)"
        ) from exc
    usual = Path(str(dist.locate_file("cmeel.prefix/share")))  # where its wheels put it
    if (usual / "example-robot-data" / "robots").is_dir():
        return usual
    return _share_from_file_list(dist)


def _share_from_file_list(dist: importlib.metadata.Distribution) -> Path:
    """The share folder, from the distribution's file list (1000 entries: 20 ms)."""
    for file in dist.files or ():
        parts = Path(str(file)).parts
        if "example-robot-data" in parts and parts[-1].endswith(".urdf"):
            path = Path(str(dist.locate_file(file)))
            return path.parents[len(parts) - parts.index("example-robot-data") - 1]
    raise ModelError("example-robot-data is installed but contains no URDF files")


def example_robot_urdf(relative: str) -> Path:
    """Path of a URDF inside example-robot-data, e.g. 'ur_description/urdf/ur5_robot.urdf'."""
    path = example_robot_data_share() / "example-robot-data" / "robots" / relative
    if not path.is_file():
        raise ModelError(f"example-robot-data has no file robots/{relative} (looked in {path})")
    return path


def package_dirs_for(urdf_path: Path) -> list[Path]:
    """Folders that `package://NAME/...` URIs resolve against, for a URDF at urdf_path.

    A package folder is found by walking up from the URDF to a folder whose name is the
    package (the ROS layout), or in example-robot-data's share folder.
    """
    dirs: list[Path] = []
    text = urdf_path.read_text()
    for package in sorted({m.group(1) for m in _PACKAGE_URI.finditer(text)}):
        for parent in urdf_path.resolve().parents:
            if parent.name == package:
                dirs.append(parent.parent)
                break
        else:
            if package == "example-robot-data":
                dirs.append(example_robot_data_share())
    return dirs


def resolve_package_uris(urdf_text: str, package_dirs: list[Path]) -> str:
    """URDF text with every `package://` URI replaced by an absolute file path.

    pybullet does not resolve `package://` at all, and a URDF copied elsewhere breaks
    relative paths; absolute paths load from anywhere. Raises if a mesh cannot be found.
    """

    def replace(match: re.Match[str]) -> str:
        package, rest = match.group(1), match.group(2)
        for folder in package_dirs:
            candidate = folder / package / rest
            if candidate.is_file():
                return f'filename="{candidate}"'
        searched = ", ".join(str(d) for d in package_dirs) or "(no package folders)"
        raise ModelError(
            f"cannot resolve package://{package}/{rest}; searched {searched}: pass "
            f"package_dirs, the folders that hold {package}/ (a URDF given as text, or a "
            "file outside its ROS package, has no place to search from)"
        )

    return _PACKAGE_URI.sub(replace, urdf_text)
