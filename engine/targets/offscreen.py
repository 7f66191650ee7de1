"""Offscreen render target with CPU readback (headless capture, tests, docs).

Colour space is explicit: "srgb" targets (rgba8unorm-srgb) take linear shader output and store
sRGB-encoded bytes, which is what a PNG holds; "linear" targets (rgba8unorm) store the shader's
values unchanged (data images, exact-value tests). The colour space is the default: a frame whose
D3DRS_SRGBWRITEENABLE says otherwise writes the target's other texture, and read(fmt) reads it.
"""
from __future__ import annotations

from contextlib import contextmanager

import numpy as np
import wgpu
from xframe.gpu.executor import GpuTexture
from xframe.gpu.mapping import map_read

FORMATS = {"srgb": wgpu.TextureFormat.rgba8unorm_srgb, "linear": wgpu.TextureFormat.rgba8unorm}
ROW_ALIGN = 256  # WebGPU's bytes_per_row alignment for texture-to-buffer copies


def padded_row_bytes(width: int, bytes_per_pixel: int = 4) -> int:
    row = width * bytes_per_pixel
    return (row + ROW_ALIGN - 1) // ROW_ALIGN * ROW_ALIGN


class OffscreenTarget:
    def __init__(self, ctx, width: int, height: int, color_space: str = "srgb"):
        if width <= 0 or height <= 0:
            raise ValueError(f"offscreen target size must be positive, got {width}x{height}")
        if color_space not in FORMATS:
            raise ValueError(f"color_space must be one of {sorted(FORMATS)}, got {color_space!r}")
        self.ctx = ctx
        self.width, self.height = width, height
        self.color_space = color_space
        self.format = FORMATS[color_space]
        self._build(ctx.device)
        ctx.on_rebuild(self)

    def rebuild(self, ctx) -> None:
        self._build(ctx.device)

    def _build(self, device) -> None:
        size = (self.width, self.height, 1)
        usage = (wgpu.TextureUsage.RENDER_ATTACHMENT | wgpu.TextureUsage.COPY_SRC
                 | wgpu.TextureUsage.COPY_DST | wgpu.TextureUsage.TEXTURE_BINDING)
        # one texture per view format: wgpu 0.32 makes no texture with two view formats, so a
        # frame whose SRGBWRITEENABLE picks the other view writes the other texture
        self.textures = {fmt: device.create_texture(label=f"offscreen-{fmt}", size=size, format=fmt, usage=usage)
                         for fmt in FORMATS.values()}
        views = {fmt: tex.create_view() for fmt, tex in self.textures.items()}
        self.color = self.textures[self.format]
        self.color_view = views[self.format]
        self.output = GpuTexture(self.color, self.color_view, views)  # what the render graph imports
        self._row = padded_row_bytes(self.width)
        self._readback = device.create_buffer(
            label="readback", size=self._row * self.height,
            usage=wgpu.BufferUsage.COPY_DST | wgpu.BufferUsage.MAP_READ)

    def _not_mapped(self) -> None:
        if self._readback.map_state != "unmapped":
            raise RuntimeError("the target's frame is mapped (a mapped() block is still open): "
                               "read it there, or after leaving the block")

    def sync(self) -> None:
        """Wait until the GPU has finished everything submitted (reads back one texel)."""
        self._not_mapped()
        enc = self.ctx.device.create_command_encoder(label="sync")
        enc.copy_texture_to_buffer({"texture": self.color},
                                   {"buffer": self._readback, "offset": 0, "bytes_per_row": self._row},
                                   (1, 1, 1))
        self.ctx.queue.submit([enc.finish()])
        map_read(self.ctx.device, self._readback, 0, 4)
        self._readback.unmap()

    @contextmanager
    def mapped(self, fmt: str | None = None):
        """The colour texture (of the view format `fmt`, as read() takes it) copied into the
        staging buffer, viewed in place: a read-only (H, W, 4) uint8 array valid only inside
        the with-block (the buffer is unmapped on leaving it, and the next frame's copy
        overwrites it). One copy of the frame into memory instead of read()'s two; waits for
        the GPU."""
        self._not_mapped()
        device = self.ctx.device
        enc = device.create_command_encoder(label="readback")
        enc.copy_texture_to_buffer(
            {"texture": self.textures[fmt] if fmt else self.color},
            {"buffer": self._readback, "offset": 0, "bytes_per_row": self._row, "rows_per_image": self.height},
            (self.width, self.height, 1))
        self.ctx.queue.submit([enc.finish()])
        map_read(device, self._readback)
        try:
            raw = np.frombuffer(self._readback.read_mapped(copy=False), np.uint8)
            yield raw.reshape(self.height, self._row)[:, : self.width * 4].reshape(self.height, self.width, 4)
        finally:
            self._readback.unmap()

    def read(self, fmt: str | None = None, out: np.ndarray | None = None) -> np.ndarray:
        """(H, W, 4) uint8 copy of the colour texture (of the view format `fmt` a frame wrote
        through: the renderer's attachment_format; default: the target's own), into `out`
        when given (a C-contiguous uint8 array of that shape: nothing allocated); waits for
        the GPU."""
        shape = (self.height, self.width, 4)
        if out is not None and (out.shape != shape or out.dtype != np.uint8 or not out.flags.writeable):
            raise ValueError(f"out must be a writeable uint8 array of shape {shape}, "
                             f"got {out.dtype} {out.shape}")
        with self.mapped(fmt) as pixels:
            if out is None:
                return pixels.copy()
            np.copyto(out, pixels)
            return out
