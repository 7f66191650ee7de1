"""MeshPass, the drawer most techniques use: meshes of the scene, lit and textured by
shaders/passes/forward.wgsl, under one D3D9 RenderState, from any view.

What every view of the scene shares (geometry, object and material tables, texture groups) is
xframe.gpu.scene's SceneGpu; ViewUniforms is one camera's frame data. A pass is a pipeline under
one render state and a list of draws, sorted by texture group, then mesh, and recorded into a
render bundle per view: a draw binds nothing but, where the texture changes, group 1.
"""
from __future__ import annotations

import wgpu
from xframe import layouts, renderstate
from xframe.gpu.context import IMMEDIATE_BYTES
from xframe.gpu.pipelines import state_pipeline
from xframe.gpu.scene import DEPTH_FORMAT, RENDER_ENTRIES, SceneGpu, ViewUniforms
from xframe.renderstate import RenderState

SHADER = "passes/forward.wgsl"


def forward_defines(state: RenderState, features=(), immediate: bool = False, variants=()) -> dict[str, object]:
    """forward.wgsl's defines for `state` and the pipeline's `variants` (STAGE_PLAIN, SKINNED,
    BILLBOARD, the check variants...): FOG only when a fog mode is on; CLIP_DISTANCES where user
    clip planes are on and the device has `clip-distances`; IMMEDIATE_SLOT for a pipeline whose
    draws pass their slot as immediate data. And what lets the shader drop varyings its fragment
    stage would not read (llvmpipe sets each up per triangle): NO_WORLD_POS unless pixel fog,
    clip planes tested per fragment or the world-position check variant read it; LEAN_TC (two
    coordinates, no flat stage values) for the plain stage, unless the stage-output check
    variant writes the whole stage."""
    defines = renderstate.shader_defines(state) | dict.fromkeys(variants, 1)
    if defines.get("FOG_MODE", "none") != "none":
        defines["FOG"] = 1
    if "CLIP_PLANES" in defines and "clip-distances" in features:
        defines["CLIP_DISTANCES"] = 1
    if immediate:
        defines["IMMEDIATE_SLOT"] = 1  # xframe.gpu.scene.DrawSlots
    if not ("WORLD_POSITION_OUT" in defines or ("FOG" in defines and "FOG_VERTEX" not in defines)
            or ("CLIP_PLANES" in defines and "CLIP_DISTANCES" not in defines)):
        defines["NO_WORLD_POS"] = 1
    if "STAGE_PLAIN" in defines and "STAGE_OUT" not in defines:
        defines["LEAN_TC"] = 1
    return defines


class MeshPass:
    """Pipeline + draw loop under one D3D9 RenderState; draws sorted by texture group then mesh
    and kept in a render bundle per view (recorded again only when a texture group changes)."""

    def __init__(self, scene_gpu: SceneGpu, color_format: str, depth_format: str = DEPTH_FORMAT,
                 sample_count: int = 1, skip_render_target: str | None = None,
                 state: RenderState | None = None, skip_instances=(), draws=None,
                 variant: str | tuple[str, ...] | None = None):
        """draws: (material, mesh, object slot) triples to draw instead of the scene's instances
        (a planar shadow's flattened casters, say); skip_* filter the scene's instances.
        variant: forward.wgsl defines for the whole pass ("BILLBOARD", or several)."""
        self.variant = (variant,) if isinstance(variant, str) else tuple(variant or ())
        self.sg = scene_gpu
        self.color_format, self.depth_format, self.sample_count = color_format, depth_format, sample_count
        self.features = scene_gpu.ctx.features  # what the device was requested with
        self.state = RenderState()
        self._params = None
        self.set_state(state or renderstate.base_state(color_format))  # a target's own colour space
        scene = scene_gpu.scene
        if draws is None:
            # a view rendered into `skip_render_target` must not draw what samples it (feedback)
            # skinned instances are drawn by xframe.gpu.skinning's pass instead
            skip = set(skip_instances)
            draws = [(inst.material, inst.mesh, i) for i, inst in enumerate(scene.instances) if i not in skip and (
                     skip_render_target is None or scene.materials[inst.material].render_target != skip_render_target)]
        self.draws = list(draws)  # (material, mesh, object slot)
        self._cmds, self._cmds_version = [], None
        # per view: (bindings version, frame group, pipeline, bundle); the draws of a static draw
        # list are recorded once, so a frame's encoding cost does not grow with the object count
        self._bundles: dict[int, tuple] = {}
        self.bundles_recorded = 0
        scene_gpu.ctx.on_rebuild(self)

    def commands(self) -> list[tuple]:
        """The draw loop as flat commands, (pipeline variant or None for no change, texture
        group or -1 for no change, first index, index count, base vertex, object slot), sorted
        by variant -- (plain stage, slot as immediate data): a plain texture stage first, and
        draws large enough for DrawSlots to pass their slot as immediate data first -- then
        texture group, mesh and slot; made again when a material's texture group or variant
        changes (a render target bound, an edit)."""
        sg = self.sg
        version = (sg.bindings_version, self.state.SRGBTEXTURE)
        if self._cmds_version != version:
            ranges, groups = sg.geometry.ranges, sg.groups(self.state.SRGBTEXTURE)
            # True sorts after False: negated, the plain and immediate variants come first
            keyed = sorted((tuple(not v for v in sg.draw_variant(slot, ranges[mesh][1])), sg.texture_of[mat], mesh, slot)
                           for mat, mesh, slot in self.draws
                           if ranges[mesh] is not None and ranges[mesh][1] and groups[sg.texture_of[mat]] is not None)
            cmds, bound, variant = [], None, None
            for negated, group, mesh, slot in keyed:
                first, count, base = ranges[mesh]
                kind = tuple(not v for v in negated)
                cmds.append((kind if kind != variant else None, group if group != bound else -1,
                             first, count, base, slot))
                bound, variant = group, kind
            self._cmds, self._cmds_version = cmds, version
        return self._cmds

    def rebuild(self, ctx) -> None:
        self._bundles.clear()
        self._params = None
        self.set_state(self.state)  # and forgets the old device's pipelines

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
        self._pipelines = {}  # pipelines under this state, by variant: no key built per frame

    def pipeline(self, plain: bool = False, immediate: bool = False):
        """The pass's pipeline; `plain`: its STAGE_PLAIN twin, for materials whose texture stage
        needs none of the general path (xframe.gpu.scene.plain_stage); `immediate`: the twin
        that reads the draw's object slot from immediate data (xframe.gpu.scene.DrawSlots)."""
        key = (plain, immediate)
        pipe = self._pipelines.get(key)
        if pipe is not None:
            return pipe
        ctx, sg = self.sg.ctx, self.sg
        variant = self.variant + (("STAGE_PLAIN",) if plain else ())
        defines = forward_defines(self.state, self.features, immediate, variant)
        pipe = self._pipelines[key] = state_pipeline(
            ctx, ("forward", *sorted(defines.items())), lambda: ctx.shaders.get(SHADER, defines), self.state,
            self.color_format, self.depth_format, self.sample_count,
            [sg.frame_layout, sg.texture_layout, ctx.pipelines.bind_group_layout("render-params", RENDER_ENTRIES)],
            [layouts.VERTEX_LAYOUT], label="forward", immediate_size=IMMEDIATE_BYTES if immediate else 0)
        return pipe

    def draw(self, rpass, view: ViewUniforms) -> None:
        """Replay this view's render bundle (recorded once; again only if a bind group changed).

        With the stencil on, the draws go into the pass itself: wgpu-native 0.32 on lavapipe runs
        a bundle's draws with stencil reference 0 whatever the pass set (tests/gpu/test_shadows.py
        checks the shadow stencil), while a pipeline set in the pass gets the reference applied."""
        if self.state.STENCILENABLE:
            self._dynamic.apply(rpass)
            self.encode(rpass, view)
            return
        version = (self.sg.bindings_version, self.state.SRGBTEXTURE)
        pipe = self.pipeline()
        cached = self._bundles.get(id(view))
        if cached is None or cached[0] != version or cached[1] is not view.group or cached[2] is not pipe:
            cached = (version, view.group, pipe, self._record(view))
            self._bundles[id(view)] = cached
            self.bundles_recorded += 1
        self._dynamic.apply(rpass)  # stencil reference and blend constant: bundles cannot set them
        rpass.execute_bundles([cached[3]])

    def _record(self, view: ViewUniforms):
        enc = self.sg.ctx.device.create_render_bundle_encoder(
            label="forward", color_formats=[renderstate.target_format(self.state, self.color_format)],
            depth_stencil_format=self.depth_format,
            sample_count=self.sample_count)
        self.encode(enc, view)
        return enc.finish()

    def encode(self, rpass, view: ViewUniforms) -> None:
        """The draw loop (into a render pass or a bundle encoder): one vertex and index buffer
        for every mesh, the pipeline set where the variant changes (bound groups stay: the
        variants share their layout), group 1 where the texture changes, one draw_indexed a
        draw."""
        sg = self.sg
        cmds = self.commands()
        if not cmds:  # the first command sets the pipeline otherwise
            rpass.set_pipeline(self.pipeline())
        rpass.set_bind_group(layouts.GROUP_FRAME, view.group)
        rpass.set_bind_group(layouts.GROUP_RENDER, self._params_group)
        rpass.set_vertex_buffer(0, sg.geometry.vertex_buffer)
        rpass.set_index_buffer(sg.geometry.index_buffer, wgpu.IndexFormat.uint32)
        groups = sg.groups(self.state.SRGBTEXTURE)
        immediate = False
        for kind, group, first, count, base, slot in cmds:
            if kind is not None:
                rpass.set_pipeline(self.pipeline(*kind))
                immediate = kind[1]
            if group >= 0:
                rpass.set_bind_group(layouts.GROUP_TEXTURE, groups[group])
            sg.slots.draw_indexed(rpass, count, first, base, slot, immediate)
