"""Procedural heightmap: writes assets/terrain/heightmap.png (16-bit greyscale, 257 x 257).

    python -m assets.generators.terrain [--out DIR]

Deterministic (seeded): fractal value noise, six octaves, shaped into a valley that holds a
lake in its middle and hills towards the edges. 0 is the lowest point, 65535 the highest; the
scene scales it to metres (engine/scenes/terrain.py).
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from PIL import Image

OUT_DIR = Path(__file__).resolve().parents[1] / "terrain"
NAME, SIZE, SEED = "heightmap.png", 257, 11


def value_noise(size: int, cells: int, rng: np.random.Generator) -> np.ndarray:
    """Smoothly interpolated random values on a cells x cells lattice, sampled size x size."""
    lattice = rng.random((cells + 1, cells + 1))
    t = np.linspace(0.0, cells, size, endpoint=True)
    i = np.minimum(t.astype(int), cells - 1)
    f = t - i
    f = f * f * (3 - 2 * f)  # smoothstep between lattice points
    rows = lattice[i] * (1 - f)[:, None] + lattice[i + 1] * f[:, None]
    return rows[:, i] * (1 - f)[None, :] + rows[:, i + 1] * f[None, :]


def heights(size: int = SIZE, seed: int = SEED) -> np.ndarray:
    """(size, size) float64 in [0, 1]."""
    rng = np.random.default_rng(seed)
    h = sum(value_noise(size, 2 ** (k + 2), rng) * 0.5 ** k for k in range(6))
    y, x = np.mgrid[0:size, 0:size] / (size - 1) * 2 - 1
    r = np.sqrt(x * x + y * y)
    h = h / h.max() * 0.7 + np.clip(r, 0, 1.2) ** 2 * 0.45  # a valley in the middle, hills around
    h -= h.min()
    return h / h.max()


def write(out: Path = OUT_DIR) -> Path:
    out.mkdir(parents=True, exist_ok=True)
    path = out / NAME
    Image.fromarray(np.round(heights() * 65535).astype(np.uint16)).save(path)
    return path


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=OUT_DIR)
    print(write(ap.parse_args(argv).out))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
