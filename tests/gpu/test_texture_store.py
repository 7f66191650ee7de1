"""Colour textures stored decoded on a CPU adapter (xframe.gpu.upload.create_texture): the same
frames, to within one step of 255, as the rgba8unorm-srgb textures a GPU keeps."""
from __future__ import annotations

import numpy as np
from xframe.drawlist import Texture
from xframe.gpu import upload
from xframe.render import SceneRenderer
from xframe.scenes import demo
from xframe.targets.offscreen import OffscreenTarget
from xframe.texels import srgb8_to_half

W, H = 320, 180


def _texture(n: int = 8, srgb: bool = True) -> Texture:
    rng = np.random.default_rng(3)
    return Texture("t", rng.integers(0, 256, (n, n, 4), dtype=np.uint8), srgb=srgb)


def test_formats(gpu, monkeypatch):
    dev = gpu.device
    assert upload.create_texture(dev, _texture(), store_decoded=True).format == "rgba16float"
    assert upload.create_texture(dev, _texture()).format == "rgba8unorm-srgb"
    assert upload.create_texture(dev, _texture(), decoded=False, store_decoded=True).format == "rgba8unorm"
    assert upload.create_texture(dev, _texture(srgb=False), store_decoded=True).format == "rgba8unorm"
    monkeypatch.setattr(upload, "STORE_DECODED_MAX_TEXELS", 63)  # an 8x8 texture is now too large
    assert upload.create_texture(dev, _texture(), store_decoded=True).format == "rgba8unorm-srgb"


def test_decoded_texels_are_the_srgb_curve():
    px = np.arange(256, dtype=np.uint8).repeat(4).reshape(256, 1, 4)
    lin = srgb8_to_half(px).astype(np.float64)[:, 0]
    c = np.arange(256) / 255
    curve = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    np.testing.assert_allclose(lin[:, :3], np.repeat(curve[:, None], 3, 1), rtol=2 ** -10, atol=1e-7)
    np.testing.assert_allclose(lin[:, 3], c, rtol=2 ** -10)  # alpha is not encoded


def _frame(gpu, cpu_adapter: bool) -> np.ndarray:
    was = gpu.cpu_adapter
    gpu.cpu_adapter = cpu_adapter  # what the scene's textures and sky are stored as
    try:
        scene = demo.build()
        tgt = OffscreenTarget(gpu, W, H)
        r = SceneRenderer(gpu, scene, tgt.format)
        demo.animate(scene, 0.4)
        r.render(tgt.output, W, H)
    finally:
        gpu.cpu_adapter = was
    return tgt.read().astype(int)


def test_decoded_textures_draw_the_frame_8_bit_ones_draw(gpu):
    diff = np.abs(_frame(gpu, True) - _frame(gpu, False)).max(axis=2)
    # the sky, the ground, the character: every textured layer within one step, and the two
    # stores really differ (a float16 texel is not the 8-bit decoder's float)
    assert diff.max() == 1
    assert (diff > 0).mean() < 0.5
