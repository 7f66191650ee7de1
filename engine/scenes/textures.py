"""Procedural textures made by the project (sRGB-encoded RGBA8)."""
from __future__ import annotations

import numpy as np

from engine.drawlist import Texture


def checker(name: str = "checker", size: int = 64, cells: int = 8,
            a=(230, 230, 230), b=(60, 60, 70)) -> Texture:
    y, x = np.mgrid[0:size, 0:size]
    odd = ((x * cells // size) + (y * cells // size)) % 2 == 1
    px = np.where(odd[..., None], np.array(b, np.uint8), np.array(a, np.uint8))
    alpha = np.full((size, size, 1), 255, np.uint8)
    return Texture(name, np.concatenate([px.astype(np.uint8), alpha], axis=2))


def bricks(name: str = "bricks", size: int = 64, rows: int = 8) -> Texture:
    """Running-bond bricks with mortar lines: shows orientation (rows are horizontal)."""
    y, x = np.mgrid[0:size, 0:size]
    h = size // rows
    row = y // h
    shift = (row % 2) * (h)
    mortar = (y % h < 2) | (((x + shift) % (2 * h)) < 2)
    brick = np.array([170, 70, 50], np.uint8)
    grey = np.array([200, 195, 185], np.uint8)
    px = np.where(mortar[..., None], grey, brick)
    alpha = np.full((size, size, 1), 255, np.uint8)
    return Texture(name, np.concatenate([px, alpha], axis=2))
