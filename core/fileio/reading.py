"""Reading input files within the file-size bound, so that a wrong path to a huge file is
refused with its size instead of filling the memory."""

from __future__ import annotations

import zipfile
from pathlib import Path

from robobasis.core.bounds import MAX_FILE_BYTES


def check_file_size(path: Path) -> None:
    """BoundExceeded if the file is larger than MAX_FILE_BYTES, or (an .npz) holds more than
    that once unpacked; OSError if it is missing."""
    MAX_FILE_BYTES.check(path.stat().st_size, str(path))
    if path.suffix == ".npz" and zipfile.is_zipfile(path):
        with zipfile.ZipFile(path) as archive:
            unpacked = sum(member.file_size for member in archive.infolist())
        MAX_FILE_BYTES.check(unpacked, f"{path} (unpacked)")


def read_text(path: Path) -> str:
    """The file's text, after checking its size."""
    check_file_size(path)
    return path.read_text()
