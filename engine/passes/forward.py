"""Forward pass: draws a DrawList lit and textured, with depth test, from one camera.

SceneGpu holds what every view of the scene shares (meshes, material bind groups, the per-object
storage buffer written once per frame and indexed by first_instance); ViewUniforms is one
camera's frame data. Everything is created at load time; a material that samples a render-graph
texture gets its bind group the first time that texture exists, then keeps it.
"""
from __future__ import annotations

import numpy as np
import wgpu

from engine import d3dx, renderstate
from engine.drawlist import Camera, DrawList, Material
from engine.gpu import layouts
from engine.gpu.upload import WHITE, GpuMesh, create_texture
from engine.renderstate import RenderState
from engine.shadows import shadow_worlds

DEPTH_FORMAT = wgpu.TextureFormat.depth24plus_stencil8


def forward_defines(state: RenderState) -> dict[str, object]:
    """forward.wgsl's variant defines for `state` (FOG is set only when a fog mode is on)."""
    defines = renderstate.shader_defines(state)
    if defines.get("FOG_MODE", "none") != "none":
        defines["FOG"] = 1
    return defines


def material_record(mat: Material) -> np.ndarray:
    data = np.zeros((), layouts.MATERIAL)
    data["diffuse"] = mat.diffuse
    data["specular"] = (*mat.specular, mat.power)
    data["emissive"] = (*mat.emissive, 1.0 if mat.lit else 0.0)
    m = np.asarray(mat.uv_transform, np.float32).reshape(3, 3)  # row vectors: (u, v, 1) x M
    data["uv_u"], data["uv_v"] = (*m[:, 0], 0.0), (*m[:, 1], 0.0)
    data["flipbook"] = (mat.flipbook_frames, mat.flipbook_frame, 0.0, 0.0)
    return data


FRAME_ENTRIES = [
    {"binding": layouts.BINDING_FRAME, "visibility": wgpu.ShaderStage.VERTEX | wgpu.ShaderStage.FRAGMENT,
     "buffer": {"type": "uniform"}},
    {"binding": layouts.BINDING_OBJECTS, "visibility": wgpu.ShaderStage.VERTEX,
     "buffer": {"type": "read-only-storage"}},
]
RENDER_ENTRIES = [
    {"binding": layouts.BINDING_RENDER_PARAMS, "visibility": wgpu.ShaderStage.FRAGMENT,
     "buffer": {"type": "uniform"}},
]
MATERIAL_ENTRIES = [
    {"binding": layouts.BINDING_MATERIAL, "visibility": wgpu.ShaderStage.FRAGMENT, "buffer": {"type": "uniform"}},
    {"binding": layouts.BINDING_TEXTURE, "visibility": wgpu.ShaderStage.FRAGMENT, "texture": {}},
    {"binding": layouts.BINDING_SAMPLER, "visibility": wgpu.ShaderStage.FRAGMENT, "sampler": {}},
]


class SceneGpu:
    """GPU copies of a DrawList's meshes, materials and per-object data."""

    def __init__(self, ctx, scene: DrawList):
        self.ctx = ctx
        self.scene = scene
        # layouts.OBJECT is just the world matrix: DrawList.worlds is uploaded as it is
        assert layouts.OBJECT.itemsize == 64
        # after the instances' slots, one slot per planar-shadow caster (its flattened world)
        n = len(scene.instances)
        self.shadow_slots = []
        for sh in scene.shadows:
            self.shadow_slots.append(n)
            n += len(sh.casters)
        self.object_count = n
        self._shadow_worlds = np.zeros((n - len(scene.instances), 4, 4), np.float32)
        n0 = len(scene.instances)  # per shadow: its casters' indices and its rows of _shadow_worlds
        self._shadow_jobs = [(sh.plane, np.asarray(sh.casters, np.intp),
                              self._shadow_worlds[start - n0:start - n0 + len(sh.casters)])
                             for sh, start in zip(scene.shadows, self.shadow_slots)]
        self._build(ctx)
        ctx.on_rebuild(self)

    def rebuild(self, ctx) -> None:
        self._build(ctx)

    def _build(self, ctx) -> None:
        device, scene = ctx.device, self.scene
        self.frame_layout = ctx.pipelines.bind_group_layout("frame", FRAME_ENTRIES)
        self.material_layout = ctx.pipelines.bind_group_layout("material", MATERIAL_ENTRIES)
        # meshes drawn only skinned live in engine.gpu.skinning's buffers, not here
        skinned = {b.instance for b in scene.skins}
        rigid = {inst.mesh for i, inst in enumerate(scene.instances) if i not in skinned}
        self.meshes = [GpuMesh(device, m) if i in rigid else None for i, m in enumerate(scene.meshes)]
        self.object_buffer = device.create_buffer(
            label="objects", size=max(1, self.object_count) * layouts.OBJECT.itemsize,
            usage=wgpu.BufferUsage.STORAGE | wgpu.BufferUsage.COPY_DST)
        self.sampler = device.create_sampler(
            label="linear-repeat", address_mode_u="repeat", address_mode_v="repeat",
            mag_filter="linear", min_filter="linear", mipmap_filter="linear")
        self.rt_sampler = device.create_sampler(label="linear-clamp", mag_filter="linear", min_filter="linear")
        white = create_texture(device, WHITE).create_view()
        views: dict[int, object] = {}
        self.material_buffers, self.material_groups = [], []
        self._rt_bound: dict[int, object] = {}  # material -> render-target view its group uses
        for mat in scene.materials:
            buf = device.create_buffer_with_data(label=f"material-{mat.name}", data=material_record(mat).tobytes(),
                                                 usage=wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST)
            self.material_buffers.append(buf)
            if mat.texture is not None and id(mat.texture) not in views:
                views[id(mat.texture)] = create_texture(device, mat.texture).create_view()
            view = views[id(mat.texture)] if mat.texture is not None else white
            self.material_groups.append(None if mat.render_target else self._material_group(buf, view, self.sampler))

    def _material_group(self, buf, view, sampler):
        return self.ctx.device.create_bind_group(layout=self.material_layout, entries=[
            {"binding": layouts.BINDING_MATERIAL, "resource": {"buffer": buf}},
            {"binding": layouts.BINDING_TEXTURE, "resource": view},
            {"binding": layouts.BINDING_SAMPLER, "resource": sampler},
        ])

    def bind_render_targets(self, lookup) -> None:
        """(Re)make bind groups of materials that sample graph textures whose view changed."""
        for i, mat in enumerate(self.scene.materials):
            if mat.render_target:
                view = lookup(mat.render_target).view
                if self._rt_bound.get(i) is not view:
                    self.material_groups[i] = self._material_group(self.material_buffers[i], view, self.rt_sampler)
                    self._rt_bound[i] = view

    def update_material(self, index: int) -> None:
        """Push an edited material's colours (the run-time material editor)."""
        self.ctx.queue.write_buffer(self.material_buffers[index], 0,
                                    material_record(self.scene.materials[index]).tobytes())

    def set_material(self, index: int, material: Material) -> None:
        """Replace a material (an edit, or one loaded from a material file). Colours are a buffer
        write; a new texture makes that material's bind group again (an edit, not per frame)."""
        old = self.scene.materials[index]
        self.scene.materials[index] = material
        self.update_material(index)
        if material.texture is not old.texture and not material.render_target:
            view = create_texture(self.ctx.device, material.texture if material.texture else WHITE).create_view()
            self.material_groups[index] = self._material_group(self.material_buffers[index], view, self.sampler)

    def upload_objects(self) -> None:
        scene = self.scene
        if scene.instances:
            # no copy when worlds is already contiguous float32 (DrawList keeps it so)
            self.ctx.queue.write_buffer(self.object_buffer, 0, np.ascontiguousarray(scene.worlds, np.float32))
        if self._shadow_jobs:
            for plane, casters, out in self._shadow_jobs:
                shadow_worlds(scene.worlds, casters, plane, scene.light.direction, out)
            self.ctx.queue.write_buffer(self.object_buffer, len(scene.instances) * layouts.OBJECT.itemsize,
                                        self._shadow_worlds)


class ViewUniforms:
    """One camera's frame uniforms and the group-0 bind group that pairs them with the objects."""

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
        self.buffer = ctx.device.create_buffer(label=f"frame-{self.label}", size=layouts.FRAME.itemsize,
                                               usage=wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST)
        self.group = ctx.device.create_bind_group(layout=sg.frame_layout, entries=[
            {"binding": layouts.BINDING_FRAME, "resource": {"buffer": self.buffer}},
            {"binding": layouts.BINDING_OBJECTS, "resource": {"buffer": sg.object_buffer}},
        ])

    def update(self, camera: Camera, aspect: float, reflect: np.ndarray | None = None) -> None:
        """reflect: a D3DXMatrixReflect applied before the view (a mirror's view of the world);
        the eye used for specular light is reflected with it."""
        light = self.scene_gpu.scene.light
        view = camera.view()
        eye = np.asarray(camera.eye, np.float64)
        if reflect is not None:
            view = d3dx.multiply(reflect, view)
            eye = d3dx.transform_coord(eye, reflect)
        f = self._frame
        proj = camera.projection(aspect)
        f["view_proj"] = d3dx.multiply(view, proj)
        f["view"] = view
        f["camera_pos"] = (*eye, 1.0)
        rot = np.array(view, np.float64)
        rot[3, :3] = 0.0  # the sky is seen from wherever the eye is: rotation only
        f["sky_ray"] = np.linalg.inv(rot @ np.asarray(proj, np.float64))
        d = np.asarray(light.direction, np.float32)
        f["light_dir"] = (*(d / np.linalg.norm(d)), 0.0)
        f["light_color"] = (*light.color, 1.0)
        f["ambient"] = (*light.ambient, 1.0)
        self.scene_gpu.ctx.queue.write_buffer(self.buffer, 0, f.tobytes())


class ForwardPass:
    """Pipeline + draw loop under one D3D9 RenderState; draws sorted by material then mesh at
    load time and kept in a render bundle."""

    def __init__(self, scene_gpu: SceneGpu, color_format: str, depth_format: str = DEPTH_FORMAT,
                 sample_count: int = 1, skip_render_target: str | None = None,
                 state: RenderState | None = None, skip_instances=(), draws=None, variant: str | None = None):
        """draws: (material, mesh, object slot) triples to draw instead of the scene's instances
        (a planar shadow's flattened casters, say); skip_* filter the scene's instances.
        variant: a forward.wgsl define for the whole pass ("BILLBOARD")."""
        self.variant = variant
        self.sg = scene_gpu
        self.color_format, self.depth_format, self.sample_count = color_format, depth_format, sample_count
        self.features = tuple(scene_gpu.ctx.adapter.features)
        self.state = RenderState()
        self._params = None
        self.set_state(state or RenderState())
        scene = scene_gpu.scene
        if draws is None:
            # a view rendered into `skip_render_target` must not draw what samples it (feedback)
            # skinned instances are drawn by engine.gpu.skinning's pass instead
            skip = set(skip_instances)
            draws = [(inst.material, inst.mesh, i) for i, inst in enumerate(scene.instances) if i not in skip and (
                     skip_render_target is None or scene.materials[inst.material].render_target != skip_render_target)]
        self.order = sorted(draws)
        # the draw loop as flat commands: (material to bind or -1, mesh to bind or -1, first_instance)
        cmds, mat, mesh = [], None, None
        for m, me, i in self.order:
            cmds.append((m if m != mat else -1, me if me != mesh else -1, i))
            mat, mesh = m, me
        self._cmds = cmds
        # per view: (material group ids, frame group, bundle); the draws of a static draw list
        # are recorded once, so a frame's encoding cost does not grow with the object count
        self._bundles: dict[int, tuple] = {}
        self.bundles_recorded = 0
        scene_gpu.ctx.on_rebuild(self)

    def rebuild(self, ctx) -> None:
        self._bundles.clear()
        self._params = None
        self.set_state(self.state)

    def set_state(self, state: RenderState) -> None:
        """Change render states (SetRenderState): validated now; uniforms rewritten in place."""
        renderstate.validate(state, self.color_format, self.depth_format, self.sample_count,
                             features=self.features)
        ctx = self.sg.ctx
        if self._params is None:
            self._params = ctx.device.create_buffer(
                label="render-params", size=layouts.RENDER_PARAMS.itemsize,
                usage=wgpu.BufferUsage.UNIFORM | wgpu.BufferUsage.COPY_DST)
            layout = ctx.pipelines.bind_group_layout("render-params", RENDER_ENTRIES)
            self._params_group = ctx.device.create_bind_group(layout=layout, entries=[
                {"binding": layouts.BINDING_RENDER_PARAMS, "resource": {"buffer": self._params}}])
        ctx.queue.write_buffer(self._params, 0, renderstate.uniform_values(state).tobytes())
        self.state = state
        self._dynamic = renderstate.dynamic_state(state)

    def pipeline(self):
        args = (self.state, self.color_format, self.depth_format, self.sample_count)
        key = ("forward", self.variant, renderstate.pipeline_key(*args, features=self.features))
        ctx = self.sg.ctx

        def make(device):
            parts = renderstate.pipeline_descriptor_parts(*args, features=self.features)
            defines = forward_defines(self.state) | ({self.variant: 1} if self.variant else {})
            module = ctx.shaders.get("passes/forward.wgsl", defines)
            render_layout = ctx.pipelines.bind_group_layout("render-params", RENDER_ENTRIES)
            return device.create_render_pipeline(
                label="forward",
                layout=device.create_pipeline_layout(
                    bind_group_layouts=[self.sg.frame_layout, self.sg.material_layout, render_layout]),
                vertex={"module": module, "entry_point": "vs_main", "buffers": [layouts.VERTEX_LAYOUT]},
                primitive=parts["primitive"], depth_stencil=parts["depth_stencil"],
                multisample=parts["multisample"],
                fragment={"module": module, "entry_point": "fs_main", "targets": [parts["color_target"]]},
            )

        return ctx.pipelines.render_pipeline(key, make)

    def draw(self, rpass, view: ViewUniforms) -> None:
        """Replay this view's render bundle (recorded once; again only if a bind group changed).

        With the stencil on, the draws go into the pass itself: wgpu-native 0.32 on lavapipe runs
        a bundle's draws with stencil reference 0 whatever the pass set (tests/gpu/test_shadows.py
        checks the shadow stencil), while a pipeline set in the pass gets the reference applied."""
        if self.state.STENCILENABLE:
            self._dynamic.apply(rpass)
            self.encode(rpass, view)
            return
        groups = tuple(id(g) for g in self.sg.material_groups)
        pipe = self.pipeline()
        cached = self._bundles.get(id(view))
        if cached is None or cached[0] != groups or cached[1] is not view.group or cached[2] is not pipe:
            cached = (groups, view.group, pipe, self._record(view))
            self._bundles[id(view)] = cached
            self.bundles_recorded += 1
        self._dynamic.apply(rpass)  # stencil reference and blend constant: bundles cannot set them
        rpass.execute_bundles([cached[3]])

    def _record(self, view: ViewUniforms):
        enc = self.sg.ctx.device.create_render_bundle_encoder(
            label="forward", color_formats=[self.color_format], depth_stencil_format=self.depth_format,
            sample_count=self.sample_count)
        self.encode(enc, view)
        return enc.finish()

    def encode(self, rpass, view: ViewUniforms) -> None:
        """The draw loop (into a render pass or a bundle encoder): sorted flat commands."""
        sg = self.sg
        rpass.set_pipeline(self.pipeline())
        rpass.set_bind_group(0, view.group)
        rpass.set_bind_group(layouts.GROUP_RENDER, self._params_group)
        groups, meshes = sg.material_groups, sg.meshes
        count = 0
        for mat, mesh, first in self._cmds:
            if mat >= 0:
                rpass.set_bind_group(1, groups[mat])
            if mesh >= 0:
                m = meshes[mesh]
                rpass.set_vertex_buffer(0, m.vertex_buffer)
                rpass.set_index_buffer(m.index_buffer, wgpu.IndexFormat.uint32)
                count = m.index_count
            if count:
                rpass.draw_indexed(count, 1, 0, 0, first)
