"""Texel data on the CPU: the sRGB transfer functions, mip chains, fitting a device's limit.

NumPy only (no wgpu). Mip chains average in linear light (a checker must not darken with
distance) with 16-bit integers: sRGB bytes -> linear uint16 through a 256-entry table, 2x2 sums
in uint32, back to sRGB bytes through a 65536-entry table. The source level is converted a strip
of rows at a time, so a chain costs a few bytes a texel beyond the texture, not a float64 copy.
"""
from __future__ import annotations

from collections.abc import Iterator

import numpy as np

STRIP_ROWS = 64  # rows of a level converted at a time: bounds the transient memory


def srgb_to_linear(c: np.ndarray) -> np.ndarray:
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(c: np.ndarray) -> np.ndarray:
    return np.where(c <= 0.0031308, c * 12.92, 1.055 * np.power(c, 1 / 2.4) - 0.055)


# 16-bit linear keeps the darkest sRGB steps apart: byte 1 is 0.0003 linear, 19.9 in 1/65535
_SRGB_TO_LIN16 = np.round(srgb_to_linear(np.arange(256) / 255.0) * 65535).astype(np.uint16)
_BYTE_TO_16 = (np.arange(256) * 257).astype(np.uint16)  # alpha and linear data: exact
_LIN16_TO_SRGB = np.clip(np.floor(linear_to_srgb(np.arange(65536) / 65535.0) * 255 + 0.5), 0, 255).astype(np.uint8)
_16_TO_BYTE = ((np.arange(65536, dtype=np.uint32) + 128) // 257).astype(np.uint8)


_SRGB_TO_HALF = srgb_to_linear(np.arange(256) / 255.0).astype(np.float16)
_BYTE_TO_HALF = (np.arange(256) / 255.0).astype(np.float16)  # alpha: not encoded


def srgb8_to_half(pixels: np.ndarray) -> np.ndarray:
    """(..., 4) sRGB colour bytes -> the same texels in linear light as float16 (what a GPU's
    rgba8unorm-srgb decode reads, to within a half float); alpha is taken as it is."""
    out = _SRGB_TO_HALF[pixels]
    out[..., 3] = _BYTE_TO_HALF[pixels[..., 3]]
    return out


def linear16_to_srgb8(linear: np.ndarray) -> np.ndarray:
    """Linear values (clipped to [0, 1]) to sRGB bytes through the 65536-entry table: exact to the
    table's step (1/65535), several times faster than the power function on large arrays."""
    q = (np.clip(linear, 0.0, 1.0) * 65535 + 0.5).astype(np.uint16)
    return _LIN16_TO_SRGB[q]


def mip_count(width: int, height: int) -> int:
    """Levels down to 1x1, as WebGPU sizes them (each level floor(size / 2), at least 1)."""
    return int(max(width, height)).bit_length()


def _to16(px: np.ndarray, srgb: bool) -> np.ndarray:
    out = np.empty(px.shape, np.uint16)
    out[..., :3] = (_SRGB_TO_LIN16 if srgb else _BYTE_TO_16)[px[..., :3]]
    out[..., 3] = _BYTE_TO_16[px[..., 3]]
    return out


def _to8(lin: np.ndarray, srgb: bool) -> np.ndarray:
    out = np.empty(lin.shape, np.uint8)
    out[..., :3] = (_LIN16_TO_SRGB if srgb else _16_TO_BYTE)[lin[..., :3]]
    out[..., 3] = _16_TO_BYTE[lin[..., 3]]
    return out


def _halve(block: np.ndarray, tall: bool, wide: bool, width: int) -> np.ndarray:
    """Box-filter a (rows, w, 4) uint16 block to half size along the axes that still halve."""
    s = block[:, : 2 * width] if wide else block
    s = s.astype(np.uint32)
    if tall:
        s = s[0::2] + s[1::2]
    if wide:
        s = s[:, 0::2] + s[:, 1::2]
    n = (2 if tall else 1) * (2 if wide else 1)
    return ((s + n // 2) // n).astype(np.uint16)


def mip_levels(pixels: np.ndarray, srgb: bool = True) -> Iterator[np.ndarray]:
    """Yield level 0 (`pixels` itself), then every smaller level down to 1x1, RGBA uint8.

    `srgb`: the bytes are sRGB-encoded colour (averaged in linear light) rather than data.
    Odd sizes drop their last row or column, as WebGPU's floor(size / 2) levels do.
    """
    yield pixels
    h, w = pixels.shape[:2]
    previous = None  # the last level in 16-bit linear light
    while h > 1 or w > 1:
        nh, nw = max(h // 2, 1), max(w // 2, 1)
        tall, wide = h > 1, w > 1
        level = np.empty((nh, nw, 4), np.uint16)
        for r0 in range(0, nh, STRIP_ROWS):
            r1 = min(r0 + STRIP_ROWS, nh)
            rows = slice(2 * r0, 2 * r1) if tall else slice(0, 1)
            block = _to16(pixels[rows], srgb) if previous is None else previous[rows]
            level[r0:r1] = _halve(block, tall, wide, nw)
        previous, h, w = level, nh, nw
        yield _to8(level, srgb)


def fit_size(width: int, height: int, limit: int) -> tuple[int, int]:
    """(width, height) scaled down, aspect kept, so that neither side exceeds `limit`."""
    if max(width, height) <= limit:
        return width, height
    scale = limit / max(width, height)
    return max(1, min(limit, round(width * scale))), max(1, min(limit, round(height * scale)))


def downscale(pixels: np.ndarray, width: int, height: int) -> np.ndarray:
    """RGBA uint8 resized to (width, height) with Pillow's box filter (area average)."""
    from PIL import Image

    image = Image.fromarray(np.ascontiguousarray(pixels), "RGBA")
    return np.asarray(image.resize((width, height), Image.Resampling.BOX)).copy()
