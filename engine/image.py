"""PNG output that never leaves a half-written file or destroys the old one on failure."""
from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np
from PIL import Image

from engine.errors import InputError


def check_writable(path: Path) -> Path:
    """Resolve `path` and make sure its folder exists and takes files; InputError otherwise."""
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    if path.exists() and path.is_dir():
        raise InputError(f"{path}: is a folder, expected an image file name")
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(dir=folder, prefix=".xframe-probe-")
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise InputError(f"{path}: output folder {folder} cannot be written ({exc.strerror})") from None
    return path


def write_png(path: Path, pixels: np.ndarray) -> None:
    """Write RGBA/RGB uint8 pixels; the file appears (or is replaced) only once complete."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent if str(path.parent) else ".", prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            Image.fromarray(np.ascontiguousarray(pixels)).save(f, format="PNG")
        os.chmod(tmp, _file_mode(path))  # mkstemp makes 0600; a PNG should be like any new file
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _file_mode(path: Path) -> int:
    try:
        return path.stat().st_mode & 0o777  # replacing: keep the old file's permissions
    except FileNotFoundError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


def read_png(path: Path) -> np.ndarray:
    with Image.open(path) as im:
        return np.asarray(im.convert("RGBA"))
