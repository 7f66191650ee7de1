"""CPU data -> GPU objects, done at load time (never per frame)."""
from __future__ import annotations

import numpy as np
import wgpu
from xframe.drawlist import MeshData, Texture
from xframe.errors import warn
from xframe.texels import downscale, fit_size, mip_count, mip_levels, srgb8_to_half


class GpuMesh:
    __slots__ = ("index_buffer", "index_count", "vertex_buffer")

    def __init__(self, device, mesh: MeshData):
        self.vertex_buffer = device.create_buffer_with_data(
            label=f"{mesh.name}-vb", data=mesh.interleaved().tobytes(), usage=wgpu.BufferUsage.VERTEX)
        idx = mesh.indices if mesh.indices.size else np.zeros(3, np.uint32)
        self.index_buffer = device.create_buffer_with_data(
            label=f"{mesh.name}-ib", data=idx.tobytes(), usage=wgpu.BufferUsage.INDEX)
        self.index_count = int(mesh.indices.size)


# A colour texture is stored already decoded (rgba16float, linear light) instead of as
# rgba8unorm-srgb where the adapter decodes sRGB texels in software (a CPU adapter: llvmpipe
# decodes all eight texels of every trilinear lookup), up to this size: twice the memory, the
# same values to within a 16-bit float (frames within 1 of 255), the demo 4 % faster
# (docs/performance.md). A GPU decodes sRGB for free and keeps the 8-bit texture.
STORE_DECODED_MAX_TEXELS = 2048 * 2048


def create_texture(device, tex: Texture, decoded: bool | None = None, store_decoded: bool = False):
    """A sampled, mipmapped texture: rgba8unorm-srgb (decoded to linear light on read) for a
    colour texture, rgba8unorm (the bytes as they are) for data, or when `decoded` is False
    (D3DSAMP_SRGBTEXTURE=FALSE: wgpu 0.32 makes no texture with two view formats, so the raw
    twin of a colour texture is a texture of its own, with the same bytes and mip levels).
    `store_decoded` (a CPU adapter): a colour texture of at most STORE_DECODED_MAX_TEXELS is
    rgba16float holding those decoded values instead. The mip chain averages in linear light
    unless the texture is data or asks for gamma mips.

    Larger than the device allows: downscaled to fit, with one warning naming the texture."""
    decoded = tex.srgb if decoded is None else decoded and tex.srgb
    pixels = tex.pixels
    h, w = pixels.shape[:2]
    limit = int(device.limits.get("max-texture-dimension-2d", 8192))
    fw, fh = fit_size(w, h, limit)
    if (fw, fh) != (w, h):
        if decoded or not tex.srgb:  # the raw twin of a colour texture: warned about already
            warn(f"{tex.source or tex.name}: texture is {w}x{h}, larger than this device's {limit} texels a side; "
                 f"downscaled to {fw}x{fh}")
        pixels, w, h = downscale(pixels, fw, fh), fw, fh
    linear = decoded and store_decoded and w * h <= STORE_DECODED_MAX_TEXELS
    if linear:
        fmt = wgpu.TextureFormat.rgba16float
    else:
        fmt = wgpu.TextureFormat.rgba8unorm_srgb if decoded else wgpu.TextureFormat.rgba8unorm
    gpu = device.create_texture(
        label=tex.name, size=(w, h, 1), format=fmt, mip_level_count=mip_count(w, h),
        usage=wgpu.TextureUsage.TEXTURE_BINDING | wgpu.TextureUsage.COPY_DST)
    # each level is written and dropped before the next is made
    for level, px in enumerate(mip_levels(pixels, srgb=tex.srgb and tex.mips == "linear")):
        lh, lw = px.shape[:2]
        px = srgb8_to_half(px) if linear else np.ascontiguousarray(px)
        device.queue.write_texture({"texture": gpu, "mip_level": level}, px,
                                   {"bytes_per_row": lw * 4 * px.itemsize, "rows_per_image": lh}, (lw, lh, 1))
    return gpu


WHITE = Texture("white", np.full((1, 1, 4), 255, np.uint8))


def create_cube_texture(device, sky, store_decoded: bool = False):
    """A Sky's six faces (xframe.sky: FACES order, sRGB) as a cube texture; `store_decoded` as
    create_texture's (the sky is a third of a frame's pixels)."""
    n = sky.faces.shape[1]
    linear = store_decoded and 6 * n * n <= STORE_DECODED_MAX_TEXELS
    faces = srgb8_to_half(sky.faces) if linear else np.ascontiguousarray(sky.faces)
    fmt = wgpu.TextureFormat.rgba16float if linear else wgpu.TextureFormat.rgba8unorm_srgb
    tex = device.create_texture(label=sky.name, size=(n, n, 6), format=fmt,
                                usage=wgpu.TextureUsage.TEXTURE_BINDING | wgpu.TextureUsage.COPY_DST)
    device.queue.write_texture({"texture": tex}, faces,
                               {"bytes_per_row": n * 4 * faces.itemsize, "rows_per_image": n}, (n, n, 6))
    return tex
