"""GPU skinning's objects: the SDK sample's methods on WebGPU, checked against xframe.skin.software.

VERTEX_SHADER  the forward pass's SKINNED variant skins in the vertex stage from a second vertex
               buffer (4 bone indices + 4 weights) and the palette, a 64 KiB uniform binding in
               group layouts.GROUP_SKIN: up to layouts.MAX_BONES (1365) bones, not the 26
               matrices of the SDK sample's D3D9 constant registers.
COMPUTE        a compute pass pre-skins into an output vertex buffer in the ordinary 32-byte
               layout, which the unchanged forward pipeline (and mirror, shadow, ... passes) then
               draws: a character seen several times is skinned once per frame.
SOFTWARE       the NumPy reference's result written into that same output buffer.

Characters of one mesh form a SkinnedCrowdGpu: one palette buffer, one output buffer, one
dispatch for each run of them that one palette binding holds. Every GPU object is made at load
time; a frame writes the palettes (one queue.write_buffer per crowd into an existing buffer) and
dispatches. A skeleton of more bones than a binding holds is skinned by SOFTWARE only. Both
GPU methods call skin_vertex() from shaders/common/skinning.wgsl, so they draw the same pixels;
read_back_vertex_shader() and read_back_compute() return what each computed, for checks against
the CPU reference. The pass that draws characters is xframe.passes.skinning's SkinnedMeshPass.
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import wgpu
from xframe import layouts
from xframe.drawlist import MeshData
from xframe.skin.methods import require_gpu_palette

COMPUTE_SHADER = "passes/skin_compute.wgsl"
READBACK_SHADER = "passes/skin_readback.wgsl"
READBACK_WIDTH = 256  # readback target width in pixels (one vertex per pixel); 256*16 B rows
MAX_DISPATCH = 65535  # WebGPU's default maxComputeWorkgroupsPerDimension


_STORAGE_RO = {"type": "read-only-storage"}
_UNIFORM = {"type": "uniform"}
PALETTE_BYTES = layouts.PALETTE_BINDING_ROWS * 16  # every palette binding's size (skinning.wgsl)
PALETTE_ENTRIES = [
    {"binding": layouts.BINDING_PALETTE, "visibility": wgpu.ShaderStage.VERTEX, "buffer": _UNIFORM},
]
COMPUTE_ENTRIES = [
    {"binding": layouts.BINDING_PALETTE, "visibility": wgpu.ShaderStage.COMPUTE, "buffer": _UNIFORM},
    {"binding": layouts.BINDING_SKIN_SOURCE, "visibility": wgpu.ShaderStage.COMPUTE, "buffer": _STORAGE_RO},
    {"binding": layouts.BINDING_SKIN_INFLUENCES, "visibility": wgpu.ShaderStage.COMPUTE, "buffer": _STORAGE_RO},
    {"binding": layouts.BINDING_SKIN_OUTPUT, "visibility": wgpu.ShaderStage.COMPUTE,
     "buffer": {"type": "storage"}},
    {"binding": layouts.BINDING_SKIN_PARAMS, "visibility": wgpu.ShaderStage.COMPUTE, "buffer": _UNIFORM},
]


def _layout(ctx, key: str, entries):
    return ctx.pipelines.bind_group_layout(key, entries)


def padded_layouts(ctx, groups: dict[int, object]) -> list:
    """Bind group layouts 0..max with an empty layout in the unused slots (never bound)."""
    empty = _layout(ctx, "empty", [])
    return [groups.get(i, empty) for i in range(max(groups) + 1)]


class _SkinGeometry:
    """What every character of one skinned mesh shares: bind-pose vertices, influences, indices."""

    def __init__(self, ctx, mesh: MeshData, bone_indices, weights, bone_count: int):
        bones = np.ascontiguousarray(bone_indices, np.uint32)
        w = np.ascontiguousarray(weights, np.float32)
        n = len(mesh.positions)
        if bones.shape != (n, 4) or w.shape != (n, 4):
            raise ValueError(f"skinned mesh {mesh.name!r}: bone indices {bones.shape} and weights "
                             f"{w.shape} must both be ({n}, 4)")
        if bone_count < 1:
            raise ValueError(f"skinned mesh {mesh.name!r}: bone_count must be >= 1, got {bone_count}")
        if n > MAX_DISPATCH * layouts.SKIN_WORKGROUP_SIZE:
            raise ValueError(f"skinned mesh {mesh.name!r}: {n} vertices, more than one dispatch skins")
        if n and int(bones.max()) >= bone_count:
            raise ValueError(f"skinned mesh {mesh.name!r}: bone index {int(bones.max())} "
                             f"out of range for {bone_count} bones")
        self.mesh = mesh
        self.bone_count = int(bone_count)
        self.vertex_count = n
        self.influences = np.zeros(max(1, n), layouts.SKIN_INFLUENCE)
        self.influences["bones"][:n] = bones
        self.influences["weights"][:n] = w
        self._build(ctx)
        ctx.on_rebuild(self)

    def rebuild(self, ctx) -> None:
        self._build(ctx)

    def _build(self, ctx) -> None:
        device, mesh = ctx.device, self.mesh
        vertices = mesh.interleaved() if self.vertex_count else np.zeros((1, 8), np.float32)
        # STORAGE too: the compute method reads the bind pose and the influences from these
        usage = wgpu.BufferUsage.VERTEX | wgpu.BufferUsage.STORAGE
        self.vertex_buffer = device.create_buffer_with_data(
            label=f"{mesh.name}-skin-vb", data=vertices.tobytes(), usage=usage)
        self.influence_buffer = device.create_buffer_with_data(
            label=f"{mesh.name}-influences", data=self.influences.tobytes(), usage=usage)
        idx = mesh.indices if mesh.indices.size else np.zeros(3, np.uint32)
        self.index_buffer = device.create_buffer_with_data(
            label=f"{mesh.name}-skin-ib", data=idx.tobytes(), usage=wgpu.BufferUsage.INDEX)
        self.index_count = int(mesh.indices.size)


def _round_up(n: int, m: int) -> int:
    return (n + m - 1) // m * m


class SkinnedCrowdGpu:
    """`count` characters of one skinned mesh: one palette buffer and one output buffer for all.

    Character k's palette is rows [k * palette_stride, ...) of the palette buffer, three vec4
    rows a bone (layouts.PALETTE_ROWS); its skinned vertices are slot k of the output buffer. A
    frame is one palette write and one dispatch for each run of characters whose palettes one
    64 KiB uniform binding holds (`per_binding`; workgroups.y = characters), not one of each per
    character: on lavapipe a dispatch costs about as much as skinning a character.
    `characters[k]` is the per-character handle (SkinnedMeshGpu).
    """

    def __init__(self, ctx, mesh: MeshData, bone_indices, weights, bone_count: int, count: int = 1, *,
                 geometry: _SkinGeometry | None = None):
        if count < 1:
            raise ValueError(f"skinned mesh {mesh.name!r}: a crowd needs at least 1 character, got {count}")
        self.ctx = ctx
        self.geometry = geometry or _SkinGeometry(ctx, mesh, bone_indices, weights, bone_count)
        g = self.geometry
        self.count = int(count)
        self.workgroups = (g.vertex_count + layouts.SKIN_WORKGROUP_SIZE - 1) // layouts.SKIN_WORKGROUP_SIZE
        rows = layouts.PALETTE_ROWS * g.bone_count
        # a character's palette starts where a uniform binding may start (the VS method binds it)
        align = max(16, int(ctx.device.limits["min-uniform-buffer-offset-alignment"]))
        self.palette_stride = _round_up(rows * 16, align) // 16  # in vec4 rows
        # 0: too many bones for a binding; no palette is made, SOFTWARE alone skins the crowd
        self.per_binding = layouts.PALETTE_BINDING_ROWS // self.palette_stride
        # CPU copy of every palette (kept so a device rebuild restores the poses); bind pose first
        kept = self.count if self.per_binding else 0
        self._palettes = np.zeros((kept, self.palette_stride, 4), np.float32)
        self._rows = self._palettes[:, :rows].reshape(kept, g.bone_count, layouts.PALETTE_ROWS, 4)
        self._rows[...] = np.eye(4, dtype=np.float32)[:layouts.PALETTE_ROWS]
        self.slot_bytes = max(1, g.vertex_count) * layouts.VERTEX_STRIDE
        self._software = None  # (V, 8) staging for SOFTWARE uploads, made on first use
        self.characters = [SkinnedMeshGpu._of(self, k) for k in range(self.count)]
        self._build(ctx)
        ctx.on_rebuild(self)

    def rebuild(self, ctx) -> None:
        self._build(ctx)

    def _build(self, ctx) -> None:
        device, g = ctx.device, self.geometry
        name = g.mesh.name
        # COPY_DST for SOFTWARE uploads, COPY_SRC for read-back checks
        self.output_buffer = device.create_buffer(
            label=f"{name}-skinned-vb", size=self.count * self.slot_bytes,
            usage=(wgpu.BufferUsage.STORAGE | wgpu.BufferUsage.VERTEX
                   | wgpu.BufferUsage.COPY_SRC | wgpu.BufferUsage.COPY_DST))
        self.palette_buffer, self.palette_groups, self.runs = None, [], []
        if not self.per_binding:
            return
        # the last character's binding runs PALETTE_BYTES from its start, past the rows written
        stride_bytes = self.palette_stride * 16
        self.palette_buffer = device.create_buffer(
            label=f"{name}-palettes", size=(self.count - 1) * stride_bytes + PALETTE_BYTES,
            usage=wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST)
        ctx.queue.write_buffer(self.palette_buffer, 0, self._palettes)
        self.palette_groups = [device.create_bind_group(
            label=f"{name}-palette-{k}", layout=_layout(ctx, "skin-palette", PALETTE_ENTRIES),
            entries=[{"binding": layouts.BINDING_PALETTE, "resource": {
                "buffer": self.palette_buffer, "offset": k * stride_bytes, "size": PALETTE_BYTES}}])
            for k in range(self.count)]
        # COMPUTE: one (first character, count, bind group) a binding's run of characters
        for first in range(0, self.count, self.per_binding):
            params = np.zeros((), layouts.SKIN_PARAMS)
            params["vertex_count"], params["palette_stride"] = g.vertex_count, self.palette_stride
            params["first_character"] = first
            params_buffer = device.create_buffer_with_data(
                label=f"{name}-skin-params-{first}", data=params.tobytes(), usage=wgpu.BufferUsage.UNIFORM)
            group = device.create_bind_group(
                label=f"{name}-skin-compute-{first}", layout=_layout(ctx, "skin-compute", COMPUTE_ENTRIES), entries=[
                    {"binding": layouts.BINDING_PALETTE, "resource": {
                        "buffer": self.palette_buffer, "offset": first * stride_bytes, "size": PALETTE_BYTES}},
                    {"binding": layouts.BINDING_SKIN_SOURCE, "resource": {"buffer": g.vertex_buffer}},
                    {"binding": layouts.BINDING_SKIN_INFLUENCES, "resource": {"buffer": g.influence_buffer}},
                    {"binding": layouts.BINDING_SKIN_OUTPUT, "resource": {"buffer": self.output_buffer}},
                    {"binding": layouts.BINDING_SKIN_PARAMS, "resource": {"buffer": params_buffer}},
                ])
            self.runs.append((first, min(self.per_binding, self.count - first), group, params_buffer))

    # --- per frame ----------------------------------------------------------------------------
    def require_palette(self) -> None:
        """InputError when the crowd has no palette (too many bones for a GPU method): per_binding
        is 0 exactly then (offset alignments are at most 256 bytes), so the per-frame path tests
        one int and builds the message only when it fails."""
        if not self.per_binding:
            require_gpu_palette(self.geometry.mesh.name, self.geometry.bone_count)

    def _set_palette(self, k: int, palette) -> None:
        self.require_palette()
        pal = np.asarray(palette)
        shape = (self.geometry.bone_count, 4, 4)
        if pal.shape != shape:
            raise ValueError(f"palette shape {pal.shape}, expected {shape}")
        # rows of the column-vector form = the row-vector matrix's first three columns
        np.copyto(self._rows[k], pal.transpose(0, 2, 1)[:, :layouts.PALETTE_ROWS])

    def upload_palettes(self, palettes) -> None:
        """This frame's palettes, one (bone_count, 4, 4) per character: one buffer write in all."""
        if len(palettes) != self.count:
            raise ValueError(f"{len(palettes)} palettes for a crowd of {self.count}")
        for k, pal in enumerate(palettes):
            self._set_palette(k, pal)
        self.ctx.queue.write_buffer(self.palette_buffer, 0, self._palettes)

    def upload_palette(self, k: int, palette) -> None:
        """Character k's palette alone (a write of its rows)."""
        self._set_palette(k, palette)
        self.ctx.queue.write_buffer(self.palette_buffer, k * self._palettes[0].nbytes, self._palettes[k])

    def upload_software(self, k: int, positions, normals) -> None:
        """SOFTWARE: character k's CPU-skinned (V, 3) positions and normals into its output slot."""
        if self._software is None:
            self._software = self.geometry.mesh.interleaved().copy()  # keeps the uvs
        self._software[:, 0:3] = positions
        self._software[:, 3:6] = normals
        self.ctx.queue.write_buffer(self.output_buffer, k * self.slot_bytes, self._software)

    def dispatch(self, cpass) -> None:
        """COMPUTE: skin every character into output_buffer, inside a compute pass."""
        cpass.set_pipeline(skin_compute_pipeline(self.ctx))
        self.dispatch_bound(cpass)

    def dispatch_bound(self, cpass) -> None:
        """dispatch() without setting the pipeline: after skin_compute_pipeline() is set."""
        self.require_palette()
        if self.workgroups:
            for _, count, group, _ in self.runs:
                cpass.set_bind_group(layouts.GROUP_SKIN, group)
                cpass.dispatch_workgroups(self.workgroups, count)


class SkinnedMeshGpu:
    """One skinned character: a slot of a SkinnedCrowdGpu (its own palette rows and output).

    `SkinnedMeshGpu(ctx, mesh, bone_indices, weights, bone_count)` makes a crowd of one.
    bone_indices (V, 4) uint32 and weights (V, 4) float32 as xframe.skin.Skin holds them; the
    palette is (bone_count, 4, 4) float32 D3DX matrices (bone = offset x combined).
    `instance()` makes another character of the same mesh without copying its vertex data.
    """

    def __init__(self, ctx, mesh: MeshData, bone_indices, weights, bone_count: int, *,
                 _geometry: _SkinGeometry | None = None):
        crowd = SkinnedCrowdGpu(ctx, mesh, bone_indices, weights, bone_count, geometry=_geometry)
        self._bind(crowd, 0)
        crowd.characters[0] = self

    @classmethod
    def _of(cls, crowd: SkinnedCrowdGpu, slot: int) -> SkinnedMeshGpu:
        self = cls.__new__(cls)
        self._bind(crowd, slot)
        return self

    def _bind(self, crowd: SkinnedCrowdGpu, slot: int) -> None:
        self.crowd, self.slot, self.ctx, self.geometry = crowd, slot, crowd.ctx, crowd.geometry
        g = self.geometry
        self.vertex_count, self.index_count, self.bone_count = g.vertex_count, g.index_count, g.bone_count
        self.output_offset = slot * crowd.slot_bytes

    @classmethod
    def from_skin(cls, ctx, mesh: MeshData, skin) -> SkinnedMeshGpu:
        """From an xframe.skin.Skin (indices, weights, bone_names)."""
        return cls(ctx, mesh, skin.indices, skin.weights, len(skin.bone_names))

    def instance(self) -> SkinnedMeshGpu:
        """Another character of this mesh (a crowd of its own): shared vertex data, own pose."""
        return SkinnedMeshGpu(self.ctx, self.geometry.mesh, None, None, self.bone_count, _geometry=self.geometry)

    # the crowd's buffers (rebuilt with it after a device loss)
    @property
    def palette_buffer(self):
        return self.crowd.palette_buffer

    @property
    def palette_group(self):
        """The palette binding of this character's rows (the VERTEX_SHADER method)."""
        self.crowd.require_palette()
        return self.crowd.palette_groups[self.slot]

    @property
    def output_buffer(self):
        """The crowd's skinned vertices; this character's are output_offset.. + output_size."""
        return self.crowd.output_buffer

    @property
    def output_size(self) -> int:
        return self.crowd.slot_bytes

    def upload_palette(self, palette) -> None:
        """This frame's (bone_count, 4, 4) palette: one write into the existing buffer."""
        self.crowd.upload_palette(self.slot, palette)

    def upload_software(self, positions, normals) -> None:
        """SOFTWARE: CPU-skinned (V, 3) positions and normals into the output vertex buffer."""
        self.crowd.upload_software(self.slot, positions, normals)

    def dispatch(self, cpass) -> None:
        """COMPUTE: skin this character's crowd (a dispatch per palette binding's run) inside a
        compute pass."""
        self.crowd.dispatch(cpass)


def dispatch_all(cpass, crowds: Sequence[SkinnedCrowdGpu]) -> None:
    """COMPUTE for many crowds in one compute pass: the pipeline is set once, then each crowd's
    runs."""
    if crowds:
        cpass.set_pipeline(skin_compute_pipeline(crowds[0].ctx))
        for c in crowds:
            c.dispatch_bound(cpass)


def skin_compute_pipeline(ctx, copy_only: bool = False):
    """The pre-skinning compute pipeline (cached; the PipelineCache holds any pipeline kind).

    copy_only: the same shader with the skinning left out (bind pose copied through), the floor
    tests/bench/bench_skinning_gpu.py measures the real one against.
    """
    key = ("skin-compute", layouts.SKIN_WORKGROUP_SIZE, copy_only)

    def make(device):
        defines = {"WORKGROUP_SIZE": layouts.SKIN_WORKGROUP_SIZE} | ({"COPY_ONLY": 1} if copy_only else {})
        module = ctx.shaders.get(COMPUTE_SHADER, defines)
        layout = device.create_pipeline_layout(
            label="skin-compute",
            bind_group_layouts=padded_layouts(ctx, {layouts.GROUP_SKIN: _layout(ctx, "skin-compute", COMPUTE_ENTRIES)}))
        return device.create_compute_pipeline(label="skin-compute", layout=layout,
                                              compute={"module": module, "entry_point": "cs_main"})

    return ctx.pipelines.render_pipeline(key, make)


# --- read-back checks (tests, docs): not for the frame loop; each call makes its own objects -----
def _map_read(ctx, src, size: int, offset: int = 0) -> np.ndarray:
    device = ctx.device
    staging = device.create_buffer(size=size, usage=wgpu.BufferUsage.COPY_DST | wgpu.BufferUsage.MAP_READ)
    enc = device.create_command_encoder(label="skin-readback")
    enc.copy_buffer_to_buffer(src, offset, staging, 0, size)
    ctx.queue.submit([enc.finish()])
    staging.map_sync(wgpu.MapMode.READ)
    try:
        return np.frombuffer(staging.read_mapped(copy=False), np.float32).copy()
    finally:
        staging.unmap()
        staging.destroy()


def read_back_output(mesh: SkinnedMeshGpu) -> np.ndarray:
    """(V, 8) float32: the output vertex buffer as it is now (position, normal, uv)."""
    if not mesh.vertex_count:
        return np.zeros((0, 8), np.float32)
    return _map_read(mesh.ctx, mesh.output_buffer, mesh.vertex_count * layouts.VERTEX_STRIDE,
                     mesh.output_offset).reshape(-1, 8)


def read_back_compute(mesh: SkinnedMeshGpu) -> tuple[np.ndarray, np.ndarray]:
    """Run the COMPUTE method once with the current palette; its skinned (positions, normals)."""
    enc = mesh.ctx.device.create_command_encoder(label="skin-compute-check")
    cpass = enc.begin_compute_pass(label="skin-compute-check")
    mesh.dispatch(cpass)
    cpass.end()
    mesh.ctx.queue.submit([enc.finish()])
    out = read_back_output(mesh)
    return out[:, 0:3].copy(), out[:, 3:6].copy()


def read_back_vertex_shader(mesh: SkinnedMeshGpu) -> tuple[np.ndarray, np.ndarray]:
    """The VERTEX_SHADER method's skinned (positions, normals) for the current palette.

    WebGPU has no transform feedback: vertex i is drawn as a point on pixel i of two rgba32float
    targets, from the same vertex buffers and palette group as the SKINNED forward stage, by a
    vertex stage that calls the same skin_vertex().
    """
    ctx, g = mesh.ctx, mesh.geometry
    n = g.vertex_count
    if not n:
        return np.zeros((0, 3), np.float32), np.zeros((0, 3), np.float32)
    device = ctx.device
    w = READBACK_WIDTH
    h = (n + w - 1) // w
    fmt = wgpu.TextureFormat.rgba32float
    key = ("skin-readback", w, h)

    def make(dev):
        module = ctx.shaders.get(READBACK_SHADER, {"WIDTH": w, "HEIGHT": h})
        layout = dev.create_pipeline_layout(label="skin-readback", bind_group_layouts=padded_layouts(
            ctx, {layouts.GROUP_SKIN: _layout(ctx, "skin-palette", PALETTE_ENTRIES)}))
        return dev.create_render_pipeline(
            label="skin-readback", layout=layout,
            vertex={"module": module, "entry_point": "vs_main",
                    "buffers": [layouts.VERTEX_LAYOUT, layouts.SKIN_VERTEX_LAYOUT]},
            primitive={"topology": "point-list"},
            fragment={"module": module, "entry_point": "fs_main", "targets": [{"format": fmt}, {"format": fmt}]})

    pipeline = ctx.pipelines.render_pipeline(key, make)
    usage = wgpu.TextureUsage.RENDER_ATTACHMENT | wgpu.TextureUsage.COPY_SRC
    targets = [device.create_texture(size=(w, h, 1), format=fmt, usage=usage) for _ in range(2)]
    row = w * 16
    staging = device.create_buffer(size=2 * row * h, usage=wgpu.BufferUsage.COPY_DST | wgpu.BufferUsage.MAP_READ)
    enc = device.create_command_encoder(label="skin-vs-check")
    rpass = enc.begin_render_pass(color_attachments=[
        {"view": t.create_view(), "load_op": "clear", "store_op": "store", "clear_value": (0, 0, 0, 0)}
        for t in targets])
    rpass.set_pipeline(pipeline)
    rpass.set_bind_group(layouts.GROUP_SKIN, mesh.palette_group)
    rpass.set_vertex_buffer(0, g.vertex_buffer)
    rpass.set_vertex_buffer(1, g.influence_buffer)
    rpass.draw(n)
    rpass.end()
    for k, t in enumerate(targets):
        enc.copy_texture_to_buffer({"texture": t}, {"buffer": staging, "offset": k * row * h, "bytes_per_row": row,
                                                    "rows_per_image": h}, (w, h, 1))
    ctx.queue.submit([enc.finish()])
    staging.map_sync(wgpu.MapMode.READ)
    try:
        data = np.frombuffer(staging.read_mapped(copy=False), np.float32).reshape(2, w * h, 4)[:, :n, :3].copy()
    finally:
        staging.unmap()
        staging.destroy()
        for t in targets:
            t.destroy()
    return data[0], data[1]
