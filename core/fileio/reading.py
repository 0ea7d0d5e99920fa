"""Reading input files within the file-size bound, so that a wrong path to a huge file is
refused with its size instead of filling the memory."""

from __future__ import annotations

import zipfile
from pathlib import Path

from robobasis.core.bounds import MAX_FILE_BYTES
from robobasis.core.errors import ConfigError


def check_file_size(path: Path) -> None:
    """BoundExceeded if the file is larger than MAX_FILE_BYTES, or (an .npz) holds more than
    that once unpacked; OSError if it is missing."""
    MAX_FILE_BYTES.check(path.stat().st_size, str(path))
    if path.suffix == ".npz" and zipfile.is_zipfile(path):
        with zipfile.ZipFile(path) as archive:
            unpacked = sum(member.file_size for member in archive.infolist())
        MAX_FILE_BYTES.check(unpacked, f"{path} (unpacked)")


def read_text(path: Path) -> str:
    """The file's text (UTF-8), after checking its size; ConfigError in one line for a file
    that is missing, a folder, unreadable or not UTF-8."""
    try:
        check_file_size(path)
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise ConfigError(f"{path}: a folder, not a file") from None
    except PermissionError:
        raise ConfigError(f"{path}: not readable (permission denied)") from None
    except UnicodeDecodeError as exc:
        raise ConfigError(
            f"{path}: not UTF-8 text (byte 0x{exc.object[exc.start]:02x} at offset "
            f"{exc.start}); save it as UTF-8"
        ) from None
