"""CPU data -> GPU objects, done at load time (never per frame)."""
from __future__ import annotations

import numpy as np
import wgpu

from engine.drawlist import MeshData, Texture


class GpuMesh:
    __slots__ = ("index_buffer", "index_count", "vertex_buffer")

    def __init__(self, device, mesh: MeshData):
        self.vertex_buffer = device.create_buffer_with_data(
            label=f"{mesh.name}-vb", data=mesh.interleaved().tobytes(), usage=wgpu.BufferUsage.VERTEX)
        idx = mesh.indices if mesh.indices.size else np.zeros(3, np.uint32)
        self.index_buffer = device.create_buffer_with_data(
            label=f"{mesh.name}-ib", data=idx.tobytes(), usage=wgpu.BufferUsage.INDEX)
        self.index_count = int(mesh.indices.size)


def srgb_to_linear(c: np.ndarray) -> np.ndarray:
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(c: np.ndarray) -> np.ndarray:
    return np.where(c <= 0.0031308, c * 12.92, 1.055 * np.power(c, 1 / 2.4) - 0.055)


def mip_chain(pixels: np.ndarray) -> list[np.ndarray]:
    """Box-filtered mips, averaged in linear light so that checkers do not darken with distance."""
    levels = [pixels]
    lin = np.concatenate([srgb_to_linear(pixels[..., :3] / 255.0), pixels[..., 3:] / 255.0], axis=2)
    while min(lin.shape[:2]) > 1:
        h, w = (lin.shape[0] // 2) * 2, (lin.shape[1] // 2) * 2
        lin = lin[:h, :w].reshape(h // 2, 2, w // 2, 2, 4).mean(axis=(1, 3))
        rgb = linear_to_srgb(lin[..., :3])
        levels.append(np.clip(np.concatenate([rgb, lin[..., 3:]], axis=2) * 255 + 0.5, 0, 255).astype(np.uint8))
    return levels


def create_texture(device, tex: Texture, srgb: bool = True):
    """A sampled, mipmapped RGBA8 texture; colour maps are sRGB so sampling returns linear."""
    levels = mip_chain(tex.pixels)
    h, w = tex.pixels.shape[:2]
    fmt = wgpu.TextureFormat.rgba8unorm_srgb if srgb else wgpu.TextureFormat.rgba8unorm
    gpu = device.create_texture(
        label=tex.name, size=(w, h, 1), format=fmt, mip_level_count=len(levels),
        usage=wgpu.TextureUsage.TEXTURE_BINDING | wgpu.TextureUsage.COPY_DST)
    for level, px in enumerate(levels):
        lh, lw = px.shape[:2]
        device.queue.write_texture({"texture": gpu, "mip_level": level}, px.tobytes(),
                                   {"bytes_per_row": lw * 4, "rows_per_image": lh}, (lw, lh, 1))
    return gpu


WHITE = Texture("white", np.full((1, 1, 4), 255, np.uint8))
