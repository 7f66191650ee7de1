"""Writing user-visible files: the file appears, or is replaced, only once it is complete.

A temporary file in the same folder is written, flushed to disk, given the permissions the old
file had (or the umask's, for a new one: mkstemp makes 0600) and renamed over the target; on
any failure the temporary is removed and the old file is untouched.
"""
from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import IO


def file_mode(path: Path) -> int:
    try:
        return path.stat().st_mode & 0o777
    except FileNotFoundError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


def atomic_write(path, write: Callable[[IO[bytes]], None]) -> None:
    """Call `write(f)` on a binary temporary file, then rename it to `path`. OSError propagates."""
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())  # the rename must not land before the data
        os.chmod(tmp, file_mode(path))
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
