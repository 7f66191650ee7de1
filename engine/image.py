"""PNG output that never leaves a half-written file or destroys the old one on failure."""
from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np
from PIL import Image

from engine.errors import InputError
from engine.fileio import atomic_write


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
    image = Image.fromarray(np.ascontiguousarray(pixels))
    atomic_write(path, lambda f: image.save(f, format="PNG"))


def read_png(path: Path) -> np.ndarray:
    with Image.open(path) as im:
        return np.asarray(im.convert("RGBA"))
