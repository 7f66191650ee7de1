"""Skybox: a cube map drawn behind everything, seen from the eye's position whatever it is.

Faces are in WebGPU's (Vulkan's, D3D's) cube order +X, -X, +Y, -Y, +Z, -Z, each texel addressed
as the API addresses it: for a direction r with major axis m, face coordinates
(sc, tc) / |r_m| in [-1, 1] map to columns and rows (row 0 at the top):
  +X: sc = -z, tc = -y    -X: sc = +z, tc = -y    +Y: sc = +x, tc = +z
  -Y: sc = +x, tc = -z    +Z: sc = +x, tc = -y    -Z: sc = -x, tc = -y
The procedural sky here is made once at load time (vectorised over texels). No wgpu.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

FACES = ("+x", "-x", "+y", "-y", "+z", "-z")


@dataclass
class Sky:
    """(6, N, N, 4) uint8 sRGB faces in FACES order."""

    name: str
    faces: np.ndarray

    def __post_init__(self):
        self.faces = np.ascontiguousarray(self.faces, np.uint8)
        f = self.faces
        if f.ndim != 4 or f.shape[0] != 6 or f.shape[1] != f.shape[2] or f.shape[3] != 4:
            raise ValueError(f"sky {self.name!r}: faces must be (6, N, N, 4) uint8, got {f.shape}")


def face_directions(n: int, dtype=np.float64) -> np.ndarray:
    """(6, n, n, 3) unit directions through every texel centre of every face."""
    c = ((np.arange(n) + 0.5) / n * 2.0 - 1.0).astype(dtype)
    sc, tc = np.meshgrid(c, c)  # sc along columns, tc down the rows
    one = np.ones_like(sc)
    dirs = np.stack([
        np.stack([one, -tc, -sc], -1), np.stack([-one, -tc, sc], -1),
        np.stack([sc, one, tc], -1), np.stack([sc, -one, -tc], -1),
        np.stack([sc, -tc, one], -1), np.stack([-sc, -tc, -one], -1),
    ])
    # every face's texel (i, j) is as far from the centre: one length for all six
    return dirs * (1.0 / np.sqrt(1.0 + sc * sc + tc * tc))[None, :, :, None]


def _to_srgb8(linear: np.ndarray) -> np.ndarray:
    from xframe.texels import linear16_to_srgb8

    return linear16_to_srgb8(linear)


def gradient_sky(name: str = "sky", size: int = 256, zenith=(0.10, 0.25, 0.60), horizon=(0.55, 0.68, 0.85),
                 ground=(0.36, 0.38, 0.40), sun_direction=(0.5, -1.0, 0.35), sun_color=(1.0, 0.92, 0.75)) -> Sky:
    """A clear day: zenith to horizon gradient, a darker ground below the horizon, and a sun with
    a glow where the light comes from (sun_direction is where the light travels). Linear colours."""
    d = face_directions(size, np.float32)  # float32 throughout: made at every load
    up = d[..., 1]
    t = np.clip(up, 0.0, 1.0) ** 0.6
    below = np.clip(-up * 8.0, 0.0, 1.0)  # a short fade under the horizon
    to_sun = -np.asarray(sun_direction, np.float32)
    to_sun /= np.linalg.norm(to_sun)
    cos = np.clip(d @ to_sun, -1.0, 1.0)
    inner, outer = np.cos(np.radians(1.6)), np.cos(np.radians(2.4))
    disc = np.clip((cos - outer) / (inner - outer), 0.0, 1.0)  # a soft edge, not texel steps
    with np.errstate(under="ignore"):  # the glow's tail rounds to 0 in float32, as it should
        glow = 0.35 * np.clip(cos, 0.0, 1.0) ** 24 + disc
    # each texel a blend of four colours: one (texels, 4) x (4, 3) product instead of a pass
    # over (texels, 3) per term (the sky is made at every load of a scene with one)
    weights = np.empty(up.shape + (4,), np.float32)
    weights[..., 0] = (1 - t) * (1 - below)  # horizon
    weights[..., 1] = t * (1 - below)  # zenith
    weights[..., 2] = below  # ground
    weights[..., 3] = glow * (up > -0.02)  # sun
    colors = np.asarray([horizon, zenith, ground, sun_color], np.float32)
    rgb = weights @ colors
    faces = np.empty(up.shape + (4,), np.uint8)
    faces[..., :3] = _to_srgb8(rgb)
    faces[..., 3] = 255
    return Sky(name, faces)


def solid_sky(colors, size: int = 4, name: str = "solid-sky") -> Sky:
    """One sRGB colour per face (FACES order): for tests of the face layout."""
    faces = np.empty((6, size, size, 4), np.uint8)
    for k, c in enumerate(colors):
        faces[k] = (*c, 255) if len(c) == 3 else c
    return Sky(name, faces)
