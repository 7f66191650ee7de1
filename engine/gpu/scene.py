"""What every pass and view of a scene shares on the GPU: its geometry, the object and material
tables, the texture bind groups, and one camera's frame uniforms (ViewUniforms).

Per-draw data is indexed, never bound: a draw's first_instance is its object slot, and the
vertex stage reads the slot's world matrix and material index from storage buffers; the
material's colours, texture transform and flipbook come from one storage table. So a bind group
changes only where the texture changes (group 1 holds a texture and its sampler, shared by
every material with that texture), and every rigid mesh lives in one vertex and one index
buffer, drawn by first index and base vertex: consecutive draws of different meshes and
materials bind nothing. Material parameters are read from storage, not uniforms: besides one
fewer binding a material, Mesa 22.3's lavapipe recompiled (and leaked) a shader variant on each
draw after a uniform buffer was bound, by inlining uniform values into it (docs/gpu.md).

Object slots: the DrawList's instances, then one slot per planar-shadow caster (its flattened
world, xframe.shadows). Everything is made at load time; a frame writes the worlds, the shadow
worlds and the materials that animate, and nothing else.
"""
from __future__ import annotations

import numpy as np
import wgpu
from xframe import d3dx, layouts, texgen
from xframe.depth import reverse_projection
from xframe.drawlist import Camera, DrawList, Material
from xframe.gpu.upload import WHITE, create_cube_texture, create_texture
from xframe.renderstate import D3DZB
from xframe.shadows import shadow_worlds

DEPTH_FORMAT = wgpu.TextureFormat.depth24plus_stencil8

_VS, _FS = wgpu.ShaderStage.VERTEX, wgpu.ShaderStage.FRAGMENT
_STORAGE = {"type": "read-only-storage"}
FRAME_ENTRIES = [
    {"binding": layouts.BINDING_FRAME, "visibility": _VS | _FS, "buffer": {"type": "uniform"}},
    {"binding": layouts.BINDING_OBJECTS, "visibility": _VS, "buffer": _STORAGE},
    {"binding": layouts.BINDING_OBJECT_MATERIALS, "visibility": _VS, "buffer": _STORAGE},
    {"binding": layouts.BINDING_MATERIALS, "visibility": _VS, "buffer": _STORAGE},
]
TEXTURE_ENTRIES = [
    {"binding": layouts.BINDING_TEXTURE, "visibility": _FS, "texture": {}},
    {"binding": layouts.BINDING_SAMPLER, "visibility": _FS, "sampler": {}},
    {"binding": layouts.BINDING_CUBE, "visibility": _FS, "texture": {"view_dimension": "cube"}},
]
RENDER_ENTRIES = [  # the vertex stage reads them too: vertex fog
    {"binding": layouts.BINDING_RENDER_PARAMS, "visibility": _VS | _FS, "buffer": {"type": "uniform"}},
]


_IDENTITY4 = np.eye(4)


def material_record(mat: Material, out: np.ndarray | None = None) -> np.ndarray:
    """The MATERIAL row of `mat` (written into `out` when given)."""
    data = np.zeros((), layouts.MATERIAL) if out is None else out
    data["diffuse"] = mat.diffuse
    data["specular"] = (*mat.specular, mat.power)
    data["emissive"] = (*mat.emissive, 1.0 if mat.lit else 0.0)
    count, projected = texgen.parse_flags(mat.texture_transform_flags)
    matrix = texgen.matrix4(mat.uv_transform)
    data["tex_matrix"] = matrix  # row vectors, uploaded unchanged
    if not projected and np.array_equal(matrix, _IDENTITY4):
        # an identity transform leaves the stage's output its input, to the bit (each element
        # 1 x itself plus zeros): written as DISABLE, the vertex stage skips the product. Every
        # material's default (COUNT2, identity) would otherwise pay it on every vertex.
        count = 0
    data["tex_gen"] = (texgen.TEXCOORD_SOURCES[mat.texcoord_index], count, float(projected),
                       (mat.texture_space == "world") + 2 * (mat.cube is not None))
    data["flipbook"] = (mat.flipbook_frames, mat.flipbook_frame, 0.0, 0.0)
    return data


def plain_stage(mat: Material) -> bool:
    """Texture stage 0 samples the 2D texture at the stage's output as it is (not projected, no
    cube map, no flipbook): MeshPass draws it with forward.wgsl's STAGE_PLAIN variant."""
    return (not texgen.parse_flags(mat.texture_transform_flags)[1] and mat.cube is None
            and mat.flipbook_frames <= 1)


class Geometry:
    """The scene's rigid meshes in one vertex buffer and one index buffer; `ranges[mesh]` is
    (first_index, index_count, base_vertex), or None for a mesh drawn only skinned."""

    def __init__(self, device, meshes, used: set[int]):
        chunks, indices, self.ranges = [], [], []
        vertices = first = 0
        for k, mesh in enumerate(meshes):
            if k not in used:
                self.ranges.append(None)
                continue
            self.ranges.append((first, int(mesh.indices.size), vertices))
            chunks.append(mesh.interleaved())
            indices.append(mesh.indices)
            vertices += len(mesh.positions)
            first += int(mesh.indices.size)
        vb = np.concatenate(chunks) if vertices else np.zeros((1, 8), np.float32)
        ib = np.concatenate(indices) if first else np.zeros(3, np.uint32)
        self.vertex_buffer = device.create_buffer_with_data(label="scene-vertices", data=vb,
                                                            usage=wgpu.BufferUsage.VERTEX)
        self.index_buffer = device.create_buffer_with_data(label="scene-indices", data=ib.astype(np.uint32),
                                                           usage=wgpu.BufferUsage.INDEX)


class DrawSlots:
    """How a draw tells forward.wgsl its object slot. Always as the draw's first_instance, which
    the shader reads as instance_index: llvmpipe then looks the object's and material's rows up
    per vertex, as it cannot know the index is the same for the whole draw. A draw of at least
    IMMEDIATE_MIN_INDICES indices, where the device has `immediates`, also passes it as immediate
    data, read once per batch of vertices (the demo's frame 6-7 % faster): worth it only for
    large draws, since each change of immediate data costs llvmpipe a state update (static.x,
    202 small draws, 25-29 % slower with every draw passing it)."""

    IMMEDIATE_MIN_INDICES = 1024

    def __init__(self, features, count: int):
        self.immediates = "immediates" in features
        self._ids = np.arange(max(1, count), dtype=np.uint32)  # set_immediates reads slot k here

    def immediate_for(self, index_count: int) -> bool:
        """Whether a draw of `index_count` indices passes its slot as immediate data."""
        return self.immediates and index_count >= self.IMMEDIATE_MIN_INDICES

    def draw_indexed(self, rpass, count: int, first: int, base: int, slot: int, immediate: bool) -> None:
        """One draw of object `slot`; `immediate`: the pipeline set is an IMMEDIATE_SLOT one."""
        if immediate:
            rpass.set_immediates(0, self._ids, 4 * slot, 4)
        rpass.draw_indexed(count, 1, first, base, slot)


class SceneGpu:
    """GPU copies of a DrawList's geometry, materials, textures and per-object data."""

    def __init__(self, ctx, scene: DrawList):
        self.ctx = ctx
        self.scene = scene
        assert layouts.OBJECT.itemsize == 64  # DrawList.worlds is uploaded as it is
        n = len(scene.instances)
        self.shadow_slots = []
        for sh in scene.shadows:
            self.shadow_slots.append(n)
            n += len(sh.casters)
        self.object_count = n
        self.slots = DrawSlots(ctx.features, n)
        self.object_materials = np.zeros(max(1, n), np.uint32)
        self.object_materials[:len(scene.instances)] = [i.material for i in scene.instances]
        for sh, start in zip(scene.shadows, self.shadow_slots):
            self.object_materials[start:start + len(sh.casters)] = sh.material
        self._shadow_worlds = np.zeros((n - len(scene.instances), 4, 4), np.float32)
        n0 = len(scene.instances)  # per shadow: its casters' indices and its rows of _shadow_worlds
        self._shadow_jobs = [(sh.plane, np.asarray(sh.casters, np.intp),
                              self._shadow_worlds[start - n0:start - n0 + len(sh.casters)])
                             for sh, start in zip(scene.shadows, self.shadow_slots)]
        self.materials = np.zeros(max(1, len(scene.materials)), layouts.MATERIAL)
        for k, mat in enumerate(scene.materials):
            material_record(mat, self.materials[k])
        self.plain = [plain_stage(mat) for mat in scene.materials]  # per material
        self.bindings_version = 0  # +1 whenever a material's texture group or plain_stage changes
        # how the frame keeps depth (D3DRS_ZENABLE, xframe.depth): every view of it projects so
        self.zbuffer = D3DZB.TRUE
        self._build(ctx)
        ctx.on_rebuild(self)

    def rebuild(self, ctx) -> None:
        self._build(ctx)
        self.bindings_version += 1

    def _build(self, ctx) -> None:
        device, scene = ctx.device, self.scene
        # the worlds object_buffer holds; NaN (equal to nothing) until the fresh buffer is written
        self._uploaded = np.full((len(scene.instances), 4, 4), np.nan, np.float32)
        self.frame_layout = ctx.pipelines.bind_group_layout("frame", FRAME_ENTRIES)
        self.texture_layout = ctx.pipelines.bind_group_layout("texture", TEXTURE_ENTRIES)
        # meshes drawn only skinned live in xframe.gpu.skinning's buffers, not here
        skinned = {b.instance for b in scene.skins}
        rigid = {inst.mesh for i, inst in enumerate(scene.instances) if i not in skinned}
        self.geometry = Geometry(device, scene.meshes, rigid)
        storage = wgpu.BufferUsage.STORAGE | wgpu.BufferUsage.COPY_DST
        self.object_buffer = device.create_buffer(
            label="objects", size=max(1, self.object_count) * layouts.OBJECT.itemsize, usage=storage)
        self.object_material_buffer = device.create_buffer_with_data(
            label="object-materials", data=self.object_materials, usage=storage)
        self.material_buffer = device.create_buffer_with_data(label="materials", data=self.materials,
                                                              usage=storage)
        self.sampler = device.create_sampler(
            label="linear-repeat", address_mode_u="repeat", address_mode_v="repeat",
            mag_filter="linear", min_filter="linear", mipmap_filter="linear")
        self.rt_sampler = device.create_sampler(label="linear-clamp", mag_filter="linear", min_filter="linear")
        # one bind group per distinct texture and per way of reading it (D3DSAMP_SRGBTEXTURE:
        # decoded, raw); materials index them (texture_of[material])
        self._cubes: dict = {}  # id(Sky) -> its cube view, shared by the sky pass and materials
        self.blank_cube = self.cube_view(None)
        self.texture_groups: list = []  # decoded to linear light on read
        self.raw_groups: list = []  # the bytes as they are (made when a state first asks for them)
        raw_before, self._raw_made = getattr(self, "_raw_made", False), False
        self._texture_at: list = []  # the Texture of each group (None: a render target)
        self._cube_at: list = []  # the cube view of each group
        self._group_of: dict = {}  # texture key -> index in both lists
        self.texture_of: list[int] = []
        self._rt_bound: dict[str, object] = {}  # render-target name -> the view its group uses
        for mat in scene.materials:
            self.texture_of.append(self._texture_group(mat))
        if raw_before:  # rebuilt after a device loss: the raw twins were in use
            self.prepare_raw_reads()

    def cube_view(self, sky):
        """The cube view of a Sky (xframe.sky), uploaded the first time it is asked for; None: a
        black 1-texel cube for the groups of materials without one."""
        key = id(sky) if sky is not None else None
        view = self._cubes.get(key)
        if view is None:
            if sky is None:
                from xframe.sky import Sky

                sky = Sky("blank-cube", np.zeros((6, 1, 1, 4), np.uint8))
            view = self._cubes[key] = create_cube_texture(self.ctx.device, sky, store_decoded=self.ctx.cpu_adapter).create_view(
                dimension="cube")
        return view

    def _texture_key(self, mat: Material):
        cube = id(mat.cube) if mat.cube is not None else None
        if mat.render_target:
            return ("render-target", mat.render_target, cube)
        return ("texture", id(mat.texture), cube) if mat.texture is not None else ("white", cube)

    def _texture_group(self, mat: Material) -> int:
        """The index of `mat`'s texture group, made the first time its texture is seen (a render
        target's stays None until bind_render_targets sees the graph's texture)."""
        key = self._texture_key(mat)
        k = self._group_of.get(key)
        if k is None:
            k = self._group_of[key] = len(self.texture_groups)
            group = None
            cube = self.cube_view(mat.cube) if mat.cube is not None else self.blank_cube
            self._cube_at.append(cube)
            if not mat.render_target:
                tex = mat.texture or WHITE
                group = self._group(create_texture(self.ctx.device, tex, store_decoded=self.ctx.cpu_adapter).create_view(),
                                    self.sampler, cube)
            self.texture_groups.append(group)
            self._texture_at.append(None if mat.render_target else (mat.texture or WHITE))
            self.raw_groups.append(self._raw_group(k, group) if self._raw_made else None)
        return k

    def _raw_group(self, k: int, decoded):
        tex = self._texture_at[k]
        if tex is None or not tex.srgb:  # a render target, or data: read as it is already
            return decoded
        return self._group(create_texture(self.ctx.device, tex, decoded=False).create_view(), self.sampler,
                           self._cube_at[k])

    def prepare_raw_reads(self) -> None:
        """Make the raw twins of the colour textures (an edit of SRGBTEXTURE, not a frame's work)."""
        if not self._raw_made:
            self._raw_made = True
            self.raw_groups = [self._raw_group(k, g) for k, g in enumerate(self.texture_groups)]
            self.bindings_version += 1

    def groups(self, srgb_texture: bool) -> list:
        """The texture groups a pass samples through under D3DSAMP_SRGBTEXTURE `srgb_texture`."""
        if srgb_texture:
            return self.texture_groups
        self.prepare_raw_reads()
        return self.raw_groups

    def _group(self, view, sampler, cube):
        return self.ctx.device.create_bind_group(layout=self.texture_layout, entries=[
            {"binding": layouts.BINDING_TEXTURE, "resource": view},
            {"binding": layouts.BINDING_SAMPLER, "resource": sampler},
            {"binding": layouts.BINDING_CUBE, "resource": cube},
        ])

    def bind_render_targets(self, lookup) -> None:
        """(Re)make the groups of render-graph textures whose view changed (a resize)."""
        for key, k in self._group_of.items():
            if key[0] == "render-target":
                view = lookup(key[1]).view
                if self._rt_bound.get(key[1]) is not view:
                    # a render target is read as it was written, whatever SRGBTEXTURE says
                    self.texture_groups[k] = self._group(view, self.rt_sampler, self._cube_at[k])
                    if self._raw_made:
                        self.raw_groups[k] = self.texture_groups[k]
                    self._rt_bound[key[1]] = view
                    self.bindings_version += 1

    def update_material(self, index: int) -> None:
        """Push an edited material's colours (the run-time editor, animated materials):
        one row written into the table."""
        mat = self.scene.materials[index]
        row = material_record(mat, self.materials[index])
        self.ctx.queue.write_buffer(self.material_buffer, index * layouts.MATERIAL.itemsize, row)
        plain = plain_stage(mat)
        if plain != self.plain[index]:  # the draws change pipeline variant
            self.plain[index] = plain
            self.bindings_version += 1

    def set_material(self, index: int, material: Material) -> None:
        """Replace a material (an edit, or one loaded from a material file). Colours are a table
        write; a new texture is uploaded once and its group shared (an edit, not per frame)."""
        self.scene.materials[index] = material
        self.update_material(index)
        k = self._texture_group(material)
        if k != self.texture_of[index]:
            self.texture_of[index] = k
            self.bindings_version += 1

    def slot_plain(self, slot: int) -> bool:
        """Whether object `slot` draws with a plain texture stage (its material's plain_stage)."""
        return self.plain[self.object_materials[slot]]

    def draw_variant(self, slot: int, index_count: int) -> tuple[bool, bool]:
        """(plain texture stage, slot as immediate data): the forward pipeline twin a draw of
        `index_count` indices of object `slot` runs with (MeshPass.pipeline's arguments)."""
        return self.slot_plain(slot), self.slots.immediate_for(index_count)

    def set_object_material(self, slot: int, material: int) -> None:
        """Draw object `slot` with another row of the material table (the viewer's highlight):
        one u32 written, kept on the CPU side for a device rebuild."""
        if self.plain[self.object_materials[slot]] != self.plain[material]:
            self.bindings_version += 1  # the slot's draw changes pipeline variant
        self.object_materials[slot] = material
        self.ctx.queue.write_buffer(self.object_material_buffer, slot * 4, self.object_materials[slot:slot + 1])

    def upload_objects(self) -> None:
        """The objects' worlds (and their planar shadows') into the table, when they changed
        since the last upload: a write costs wgpu-native a staging copy (~30-100 us a frame),
        a comparison a few microseconds, and most frames of a still scene change nothing; the
        planar shadows, which follow the light too, are written every frame."""
        scene = self.scene
        if scene.instances:
            # no copy when worlds is already contiguous float32 (DrawList keeps it so)
            worlds = np.ascontiguousarray(scene.worlds, np.float32)
            if not np.array_equal(worlds, self._uploaded):
                self.ctx.queue.write_buffer(self.object_buffer, 0, worlds)
                np.copyto(self._uploaded, worlds)
        if self._shadow_jobs:
            for plane, casters, out in self._shadow_jobs:
                shadow_worlds(scene.worlds, casters, plane, scene.light.direction, out)
            self.ctx.queue.write_buffer(self.object_buffer, len(scene.instances) * layouts.OBJECT.itemsize,
                                        self._shadow_worlds)


class ViewUniforms:
    """One camera's frame uniforms and the group-0 bind group that pairs them with the tables."""

    def __init__(self, scene_gpu: SceneGpu, label: str = "main"):
        self.scene_gpu = scene_gpu
        self.label = label
        self._frame = np.zeros((), layouts.FRAME)
        self._build(scene_gpu.ctx)
        scene_gpu.ctx.on_rebuild(self)

    def rebuild(self, ctx) -> None:
        self._build(ctx)

    def _build(self, ctx) -> None:
        sg = self.scene_gpu
        self._written = None  # what the buffer holds (update's inputs); None: nothing yet
        self.buffer = ctx.device.create_buffer(label=f"frame-{self.label}", size=layouts.FRAME.itemsize,
                                               usage=wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST)
        self.group = ctx.device.create_bind_group(layout=sg.frame_layout, entries=[
            {"binding": layouts.BINDING_FRAME, "resource": {"buffer": self.buffer}},
            {"binding": layouts.BINDING_OBJECTS, "resource": {"buffer": sg.object_buffer}},
            {"binding": layouts.BINDING_OBJECT_MATERIALS, "resource": {"buffer": sg.object_material_buffer}},
            {"binding": layouts.BINDING_MATERIALS, "resource": {"buffer": sg.material_buffer}},
        ])

    @property
    def view_proj(self) -> np.ndarray:
        """The last update's view x projection (row vectors)."""
        return self._frame["view_proj"]

    def update(self, camera: Camera, aspect: float, reflect: np.ndarray | None = None) -> None:
        """reflect: a D3DXMatrixReflect applied before the view (a mirror's view of the world);
        the eye used for specular light is reflected with it. Inputs equal to the last call's
        write nothing: a still camera costs no matrix work (~0.5 ms a view on the CI machine)."""
        light = self.scene_gpu.scene.light
        inputs = (tuple(camera.eye), tuple(camera.at), tuple(camera.up), camera.fovy, camera.znear, camera.zfar,
                  aspect, None if reflect is None else np.asarray(reflect, np.float64).tobytes(),
                  self.scene_gpu.zbuffer, tuple(light.direction), tuple(light.color), tuple(light.ambient))
        if inputs == self._written:
            return
        view = camera.view()
        eye = np.asarray(camera.eye, np.float64)
        if reflect is not None:
            view = d3dx.multiply(reflect, view)
            eye = d3dx.transform_coord(eye, reflect)
        f = self._frame
        proj = camera.projection(aspect)
        reversed_z = self.scene_gpu.zbuffer is D3DZB.REVERSED
        f["view_proj"] = d3dx.multiply(view, reverse_projection(proj) if reversed_z else proj)
        f["view"] = view
        f["camera_pos"] = (*eye, 1.0)
        rot = np.array(view, np.float64)
        rot[3, :3] = 0.0  # the sky is seen from wherever the eye is: rotation only
        f["sky_ray"] = np.linalg.inv(rot @ np.asarray(proj, np.float64))
        d = np.asarray(light.direction, np.float32)
        f["light_dir"] = (*(d / np.linalg.norm(d)), 0.0)
        f["light_color"] = (*light.color, 1.0)
        f["ambient"] = (*light.ambient, 1.0)
        f["depth_range"] = (camera.znear, camera.zfar, 1.0 / (camera.zfar - camera.znear), 0.0)
        self.scene_gpu.ctx.queue.write_buffer(self.buffer, 0, f.tobytes())
        self._written = inputs
