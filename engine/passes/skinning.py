"""Skinned characters (the DirectX SDK SkinnedMesh sample's methods): their GPU crowds, a layer
that draws them, a compute pass that pre-skins them (COMPUTE), and each frame's palette or
vertex uploads.

Characters of one mesh and skin form one crowd (xframe.gpu.skinning): shared vertex, influence
and index buffers, one palette write a frame and one dispatch per palette binding's run of
characters. SkinnedMeshPass is MeshPass's sibling for them: VERTEX_SHADER draws through
forward.wgsl's SKINNED variant; COMPUTE and SOFTWARE draw each character's skinned output buffer
through the plain forward pipeline. Other techniques draw the characters again (planar shadows,
a mirror) through `pass_for`.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import wgpu
from xframe import layouts
from xframe.gpu.context import IMMEDIATE_BYTES
from xframe.gpu.pipelines import state_pipeline
from xframe.gpu.scene import DEPTH_FORMAT, RENDER_ENTRIES, SceneGpu, ViewUniforms
from xframe.gpu.skinning import (
    PALETTE_ENTRIES,
    SkinnedCrowdGpu,
    SkinnedMeshGpu,
    dispatch_all,
    padded_layouts,
)
from xframe.graph import BufferDesc
from xframe.passes.base import ORDER_SKINNED, Layer, Setup, Technique
from xframe.passes.meshes import SHADER, MeshPass, forward_defines
from xframe.renderstate import RenderState
from xframe.skin.methods import SkinMethod, require_gpu_palette

SKINNED_VERTICES = "skinned-vertices"  # the graph's name for the crowds' output buffers


@dataclass(frozen=True)
class SkinnedDraw:
    """A character in a SceneGpu: its material, and the object slot holding its world matrix."""

    mesh: SkinnedMeshGpu
    material: int  # its DrawList material (picks the texture group; the slot's table row has it)
    object: int  # first_instance: index into the scene's per-object storage (its DrawList instance)


class SkinnedMeshPass(MeshPass):
    """MeshPass (same render states, uniforms, bundles) over skinned characters.

    Each character's world matrix and material are a DrawList instance (`SkinnedDraw.object`).
    VERTEX_SHADER draws through forward.wgsl's SKINNED variant; COMPUTE and SOFTWARE draw each
    character's output_buffer through the unchanged forward pipeline, after the crowds'
    dispatch (COMPUTE: once per frame for every view) or upload_software() (SOFTWARE). Setting
    `method` re-records the bundles on the next draw (the pipeline changes), nothing else.
    """

    def __init__(self, scene_gpu: SceneGpu, draws: Sequence[SkinnedDraw], color_format: str,
                 depth_format: str = DEPTH_FORMAT, sample_count: int = 1, state: RenderState | None = None,
                 method: SkinMethod = SkinMethod.VERTEX_SHADER):
        self.method = SkinMethod(method)
        self.characters = list(draws)
        self.crowds = list({id(d.mesh.crowd): d.mesh.crowd for d in self.characters}.values())
        self._order, self._order_version = [], None
        super().__init__(scene_gpu, color_format, depth_format, sample_count, state=state, draws=())

    def pipeline(self, plain: bool = False, immediate: bool = False):
        if self.method is not SkinMethod.VERTEX_SHADER:
            return super().pipeline(plain, immediate)
        pipe = self._pipelines.get(("skinned", plain, immediate))
        if pipe is not None:
            return pipe
        ctx, sg = self.sg.ctx, self.sg
        groups = {layouts.GROUP_FRAME: sg.frame_layout, layouts.GROUP_TEXTURE: sg.texture_layout,
                  layouts.GROUP_RENDER: ctx.pipelines.bind_group_layout("render-params", RENDER_ENTRIES),
                  layouts.GROUP_SKIN: ctx.pipelines.bind_group_layout("skin-palette", PALETTE_ENTRIES)}
        defines = forward_defines(self.state, self.features, immediate,
                                  ("SKINNED", "STAGE_PLAIN") if plain else ("SKINNED",))
        pipe = self._pipelines[("skinned", plain, immediate)] = state_pipeline(
            ctx, ("forward-skinned", *sorted(defines.items())), lambda: ctx.shaders.get(SHADER, defines), self.state,
            self.color_format, self.depth_format, self.sample_count, padded_layouts(ctx, groups),
            [layouts.VERTEX_LAYOUT, layouts.SKIN_VERTEX_LAYOUT], label="forward-skinned",
            immediate_size=IMMEDIATE_BYTES if immediate else 0)
        return pipe

    def dispatch(self, cpass) -> None:
        """COMPUTE: skin every character once for this frame (nothing for the other methods)."""
        if self.method is SkinMethod.COMPUTE:
            dispatch_all(cpass, self.crowds)

    def _ordered(self) -> list[tuple]:
        """(draw, its pipeline variant) per character, sorted like MeshPass.commands -- a plain
        texture stage first, then the draws passing their slot as immediate data, then texture
        group; worked out again only when a material's texture group or variant changes (the
        stencil layers encode every frame)."""
        sg = self.sg
        if self._order_version != sg.bindings_version:
            variants = [(d, sg.draw_variant(d.object, d.mesh.geometry.index_count)) for d in self.characters]
            self._order = sorted(variants, key=lambda dv: (tuple(not v for v in dv[1]), sg.texture_of[dv[0].material]))
            self._order_version = sg.bindings_version
        return self._order

    def encode(self, rpass, view: ViewUniforms) -> None:
        """The draw loop (into a render pass or a bundle encoder), one draw per character, in
        `_ordered`'s order."""
        skin_in_vs = self.method is SkinMethod.VERTEX_SHADER
        sg, bound, kind = self.sg, None, None
        if not self.characters:
            rpass.set_pipeline(self.pipeline())
        rpass.set_bind_group(layouts.GROUP_FRAME, view.group)
        rpass.set_bind_group(layouts.GROUP_RENDER, self._params_group)
        for d, variant in self._ordered():
            if variant != kind:
                rpass.set_pipeline(self.pipeline(*variant))
                kind = variant
            group = sg.groups(self.state.SRGBTEXTURE)[sg.texture_of[d.material]]
            if group is None:  # a render target not made yet
                continue
            if group is not bound:
                rpass.set_bind_group(layouts.GROUP_TEXTURE, group)
                bound = group
            g = d.mesh.geometry
            if skin_in_vs:
                rpass.set_bind_group(layouts.GROUP_SKIN, d.mesh.palette_group)
                rpass.set_vertex_buffer(0, g.vertex_buffer)
                rpass.set_vertex_buffer(1, g.influence_buffer)
            else:
                rpass.set_vertex_buffer(0, d.mesh.output_buffer, d.mesh.output_offset, d.mesh.output_size)
            rpass.set_index_buffer(g.index_buffer, wgpu.IndexFormat.uint32)
            if g.index_count:
                sg.slots.draw_indexed(rpass, g.index_count, 0, 0, d.object, kind[1])


class Skinning(Technique):
    name = "skinning"

    def __init__(self, s: Setup):
        scene = s.scene
        self.scene, self.method = scene, SkinMethod(scene.skin_method)
        if self.method is not SkinMethod.SOFTWARE:
            for b in scene.skins:
                require_gpu_palette(scene.meshes[b.mesh].name, len(b.palette))
        # characters of one mesh and skin form one crowd: shared vertex, influence and index
        # buffers, one palette write a frame and a dispatch per palette binding's run
        groups: dict[tuple, list[int]] = {}
        for k, b in enumerate(scene.skins):
            groups.setdefault((b.mesh, id(b.indices), id(b.weights)), []).append(k)
        self.meshes: list[SkinnedMeshGpu] = [None] * len(scene.skins)
        self.crowds: list[tuple[SkinnedCrowdGpu, list[int]]] = []
        for members in groups.values():
            b = scene.skins[members[0]]
            crowd = SkinnedCrowdGpu(s.ctx, scene.meshes[b.mesh], b.indices, b.weights, len(b.palette),
                                    count=len(members))
            self.crowds.append((crowd, members))
            for k, ch in zip(members, crowd.characters):
                self.meshes[k] = ch
        skinned = {b.instance for b in scene.skins}
        s.apart |= skinned
        s.special |= skinned
        s.skinned = self

    def of_instance(self, instance: int) -> SkinnedMeshGpu | None:
        """The character drawn as DrawList instance `instance` (None: not skinned)."""
        return next((self.meshes[k] for k, b in enumerate(self.scene.skins) if b.instance == instance), None)

    def pass_for(self, s: Setup, draws: Sequence[SkinnedDraw], state: RenderState) -> SkinnedMeshPass:
        """A pass over some characters (theirs or others' object slots: a shadow's)."""
        return SkinnedMeshPass(s.scene_gpu, draws, *s.formats(), state=state, method=self.method)

    def layers(self, s: Setup, wrap) -> list[Layer]:
        draws = [SkinnedDraw(m, self.scene.instances[b.instance].material, b.instance)
                 for m, b in zip(self.meshes, self.scene.skins)]
        return [Layer("skinned", ORDER_SKINNED, self.pass_for(s, draws, wrap(s.base)), wrap)]

    def before(self, g) -> None:
        if self.method is SkinMethod.COMPUTE:
            # the skinned vertex buffers live outside the graph; declaring them orders the passes
            g.import_buffer(SKINNED_VERTICES, BufferDesc(sum(c.output_buffer.size for c, _ in self.crowds),
                                                         usage=frozenset({"STORAGE", "VERTEX"})))
            with g.add_pass("skin", kind="compute") as p:
                p.write_storage(SKINNED_VERTICES)
                p.set_execute(lambda pc: dispatch_all(pc.cpass, [c for c, _ in self.crowds]))

    def main_inputs(self, p) -> None:
        if self.method is SkinMethod.COMPUTE:
            p.read_storage(SKINNED_VERTICES)

    def upload(self) -> None:
        skins = self.scene.skins
        for crowd, members in self.crowds:
            if self.method is SkinMethod.SOFTWARE:
                for slot, k in enumerate(members):
                    crowd.upload_software(slot, *skins[k].software)
            else:
                crowd.upload_palettes([skins[k].palette for k in members])


def setup(s: Setup) -> Skinning | None:
    return Skinning(s) if s.scene.skins else None
