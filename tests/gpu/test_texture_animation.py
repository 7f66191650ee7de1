"""Animated textures: D3D9's texture transform (Material.uv_transform) and flipbooks
(Material.flipbook_frames / flipbook_frame), as the terrain's lake uses them."""
from __future__ import annotations

import numpy as np
import pytest
from xframe.drawlist import Camera, DrawList, Light, Material, Texture
from xframe.scenes import primitives
from xframe.texels import srgb_to_linear

W = H = 64
QUADS = {(0, 0): (255, 0, 0), (0, 1): (0, 255, 0), (1, 0): (0, 0, 255), (1, 1): (255, 255, 0)}
FRAMES = [(255, 0, 0), (0, 255, 0), (0, 0, 255), (255, 255, 255)]


def quadrants() -> Texture:
    px = np.full((16, 16, 4), 255, np.uint8)
    for (r, c), rgb in QUADS.items():
        px[r * 8:(r + 1) * 8, c * 8:(c + 1) * 8, :3] = rgb
    return Texture("quadrants", px)


def flipbook() -> Texture:
    px = np.full((4 * 8, 8, 4), 255, np.uint8)
    for k, rgb in enumerate(FRAMES):
        px[k * 8:(k + 1) * 8, :, :3] = rgb
    return Texture("frames", px)


def render(ctx, material: Material) -> np.ndarray:
    from xframe.render import SceneRenderer
    from xframe.targets.offscreen import OffscreenTarget

    material.lit = False
    s = DrawList.place([primitives.quad("q", size=2.0)], [material], [(0, 0, None)],
                       Camera(eye=(0.0, 0.0, -1.0), at=(0.0, 0.0, 0.0), fovy=np.pi / 2), light=Light())
    target = OffscreenTarget(ctx, W, H, "linear")
    SceneRenderer(ctx, s, target.format).render(target.output, W, H)
    return target.read()[..., :3].astype(int)


def stored(rgb) -> np.ndarray:
    return np.round(srgb_to_linear(np.asarray(rgb) / 255.0) * 255).astype(int)


def quadrant_colours(img) -> dict:
    q = W // 4
    return {(r, c): img[q + r * 2 * q, q + c * 2 * q] for r in (0, 1) for c in (0, 1)}


def test_identity_transform_shows_the_texture_as_it_is(gpu):
    got = quadrant_colours(render(gpu, Material("m", texture=quadrants())))
    for rc, rgb in QUADS.items():
        assert np.abs(got[rc] - stored(rgb)).max() <= 1, rc


def test_texture_transform_scrolls_the_uvs(gpu):
    # (u, v, 1) x M with the translation row (0.5, 0): every texel lookup moves half a tile in u
    shift = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.5, 0.0, 1.0))
    got = quadrant_colours(render(gpu, Material("m", texture=quadrants(), uv_transform=shift)))
    for (r, c), rgb in QUADS.items():
        assert np.abs(got[(r, 1 - c)] - stored(rgb)).max() <= 1, (r, c)


@pytest.mark.parametrize("frame", [0, 1, 2, 3, 5.7])
def test_flipbook_shows_the_frame_asked_for(gpu, frame):
    img = render(gpu, Material("m", texture=flipbook(), flipbook_frames=4, flipbook_frame=frame))
    want = stored(FRAMES[int(frame) % 4])
    assert np.all(np.abs(img[4:-4, 4:-4] - want).max(axis=-1) <= 1)  # one frame, no neighbour bleeding


def test_the_lake_moves_and_the_land_does_not(gpu):
    from xframe.capture import render_scene

    a = render_scene("terrain", 160, 90, t=0.0, ctx=gpu)[..., :3].astype(int)
    b = render_scene("terrain", 160, 90, t=0.35, ctx=gpu)[..., :3].astype(int)
    below_sky = np.arange(90)[:, None] > 30
    # bluish, not grass or sand (the specular highlight, interpolated from the lake's vertices,
    # lifts its red above 90 in places)
    water = (a[..., 2] > a[..., 0] + 40) & (a[..., 2] > a[..., 1] - 10) & below_sky
    changed = np.abs(a - b).max(axis=-1) > 4  # far away the ripples are mip-averaged: small changes
    assert water.sum() > 50 and changed[water].mean() > 0.25
    assert not changed[~water & below_sky].any()  # the ground and trees stay
