"""Image outputs that are all or nothing: a frame, or a whole sequence, appears only once
every file of it is written; a failure (a full disk, say) leaves what was there untouched and
creates no folder.

Frames are written into a hidden staging folder beside the output (inside the nearest folder
that exists, so the final moves are renames on one file system), then moved into place
together; files they replace are moved aside first and put back if any move fails.
"""
from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path
from typing import Self

import numpy as np
from PIL import Image
from xframe.errors import OutputError
from xframe.fileio import atomic_write, file_mode


def _existing_ancestor(folder: Path) -> Path:
    here = folder
    while not here.exists():
        if here.parent == here:
            break
        here = here.parent
    return here


def check_output(path: Path) -> Path:
    """OutputError now, before any work, if `path` can never be written: it is a folder, a
    file stands where its folder should be, or the nearest existing folder takes no files.
    Creates nothing."""
    path = Path(path)
    if path.is_dir():
        raise OutputError(f"{path}: is a folder, expected an image file name")
    folder = path.parent if str(path.parent) else Path(".")
    anchor = _existing_ancestor(folder)
    if not anchor.is_dir():
        raise OutputError(f"{path}: output folder {folder} cannot be made: {anchor} is a file")
    if not os.access(anchor, os.W_OK | os.X_OK):
        raise OutputError(f"{path}: output folder {anchor} cannot be written (permission denied)")
    return path


def _os_error(path: Path, exc: OSError) -> OutputError:
    return OutputError(f"{path}: cannot write: {exc.strerror or exc}")


def _save_png(f, pixels: np.ndarray) -> None:
    # zlib level 3: half the time of Pillow's default 6 on a 1280x720 frame, ~12 % larger
    Image.fromarray(np.ascontiguousarray(pixels)).save(f, format="PNG", compress_level=3)


JPEG_QUALITY = 95  # Pillow's scale; 95 is its highest before the sizes grow for nothing


def _save_jpeg(f, pixels: np.ndarray) -> None:
    # JPEG has no alpha: the colour as drawn (the frame's alpha is the clear's, not a matte)
    Image.fromarray(np.ascontiguousarray(pixels[..., :3])).save(f, format="JPEG", quality=JPEG_QUALITY,
                                                            subsampling=0)  # 4:4:4: edges keep their colour


def is_jpeg(path: Path) -> bool:
    return Path(path).suffix.lower() in (".jpg", ".jpeg")


def write_png(path: Path, pixels: np.ndarray, replace: bool = True) -> None:
    """Write RGBA/RGB uint8 pixels; the file appears (or is replaced) only once complete.
    OutputError (one line naming the file) when the system refuses. replace=False never
    replaces a file at `path`: FileExistsError (fileio.atomic_write)."""
    try:
        atomic_write(path, lambda f: _save_png(f, pixels), replace=replace)
    except FileExistsError:
        raise
    except OSError as exc:
        raise _os_error(Path(path), exc) from None


class ImageSet:
    """Writes the images of `paths` all or nothing:

        with ImageSet(paths) as out:
            for i, p in enumerate(paths):
                out.write(i, pixels)
        # all in place here; on an exception nothing was changed
    """

    def __init__(self, paths: list[Path]):
        self.paths = [Path(p) for p in paths]
        for p in self.paths:
            check_output(p)
        self._staging: Path | None = None
        self._written: set[int] = set()

    def __enter__(self) -> Self:
        folder = self.paths[0].parent if str(self.paths[0].parent) else Path(".")
        try:
            self._staging = Path(tempfile.mkdtemp(prefix=".xframe-out-", dir=_existing_ancestor(folder)))
        except OSError as exc:
            raise _os_error(self.paths[0], exc) from None
        return self

    def write(self, index: int, pixels: np.ndarray) -> None:
        """Frame `index` as PNG, or JPEG when its name ends .jpg/.jpeg."""
        save = _save_jpeg if is_jpeg(self.paths[index]) else _save_png
        self._stage(index, lambda f: save(f, pixels))

    def write_bytes(self, index: int, data: bytes) -> None:
        """A file that is not a frame (a .gltf's buffer, say), all or nothing with the rest."""
        self._stage(index, lambda f: f.write(data))

    def staged_path(self, index: int) -> Path:
        """Where file `index` is staged (its own suffix kept, for writers that go by it); a
        writer that makes the file itself writes there, then calls staged_done(index)."""
        return self._staging / f"{index:06d}{self.paths[index].suffix}"

    def staged_done(self, index: int) -> None:
        """File `index` is complete at staged_path(index): synced, given its mode, counted."""
        staged = self.staged_path(index)
        try:
            with open(staged, "rb+") as f:
                os.fsync(f.fileno())  # the renames must not land before the data
            os.chmod(staged, file_mode(self.paths[index]))
        except OSError as exc:
            raise _os_error(self.paths[index], exc) from None
        self._written.add(index)

    def _stage(self, index: int, fill) -> None:
        staged = self.staged_path(index)
        try:
            with open(staged, "wb") as f:
                fill(f)
                f.flush()
                os.fsync(f.fileno())  # the renames must not land before the data
            os.chmod(staged, file_mode(self.paths[index]))
        except OSError as exc:
            raise _os_error(self.paths[index], exc) from None
        self._written.add(index)

    def __exit__(self, kind, exc, tb) -> None:
        try:
            if kind is None:
                missing = sorted(set(range(len(self.paths))) - self._written)
                if missing:
                    raise OutputError(f"{self.paths[missing[0]]}: frame {missing[0]} was never written")
                self._commit()
        finally:
            shutil.rmtree(self._staging, ignore_errors=True)

    def _commit(self) -> None:
        aside = self._staging / "replaced"
        aside.mkdir()
        made: list[Path] = []  # folders created for the outputs
        moved_aside: list[tuple[Path, Path]] = []
        placed: list[Path] = []
        current = self.paths[0]
        try:
            for p in self.paths:
                current = p
                if not p.parent.exists():
                    missing = []
                    here = p.parent
                    while not here.exists():
                        missing.append(here)
                        here = here.parent
                    p.parent.mkdir(parents=True)
                    made += reversed(missing)
            for i, p in enumerate(self.paths):
                current = p
                if p.exists():
                    old = aside / f"{i:06d}"
                    os.replace(p, old)
                    moved_aside.append((old, p))
                os.replace(self.staged_path(i), p)
                placed.append(p)
        except OSError as exc:
            for p in placed:  # back to how it was: new files out, old ones back
                p.unlink(missing_ok=True)
            for old, p in moved_aside:
                os.replace(old, p)
            for folder in reversed(made):
                try:
                    folder.rmdir()
                except OSError:
                    pass
            raise _os_error(current, exc) from None


def read_png(path: Path) -> np.ndarray:
    with Image.open(path) as im:
        return np.asarray(im.convert("RGBA"))
