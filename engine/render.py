"""One frame of a DrawList through the render graph: the path every front-end shares.

Graph per frame: a compute pass that pre-skins the characters (COMPUTE skinning only), one pass
per RenderView (a second camera into its own texture: a monitor), then the main forward pass
into the imported output, sampling those textures (with the planar shadows of engine.shadows
drawn at its end), and an optional overlay pass over it.
"""
from __future__ import annotations

from engine.drawlist import DrawList
from engine.gpu.executor import GpuTexture, GraphRunner
from engine.graph import BufferDesc, RenderGraph, Size, TextureDesc
from engine.passes.forward import DEPTH_FORMAT, ForwardPass, SceneGpu, ViewUniforms
from engine.renderstate import RenderState

RT_FORMAT = "rgba8unorm-srgb"


class SceneRenderer:
    """overlay: optional callable(rpass, width, height) drawn over the finished frame in a last
    pass that loads the output (the viewer's imgui panel)."""

    def __init__(self, ctx, scene: DrawList, color_format: str, depth_format: str = DEPTH_FORMAT,
                 overlay=None):
        self.ctx = ctx
        self.scene = scene
        self.overlay = overlay
        self.color_format = color_format
        self.scene_gpu = SceneGpu(ctx, scene)
        skinned = {b.instance for b in scene.skins}
        receivers = {i for sh in scene.shadows for i in sh.receivers}
        self.main_view = ViewUniforms(self.scene_gpu, "main")
        self.main_pass = ForwardPass(self.scene_gpu, color_format, depth_format, skip_instances=skinned | receivers)
        self.skinned_pass = self._skinned_pass(depth_format) if scene.skins else None
        self.receiver_pass = self.shadow_pass = self.skinned_shadow_pass = None
        if scene.shadows:
            self._shadow_passes(depth_format, skinned, receivers)
        self.rt_views = [(v, ViewUniforms(self.scene_gpu, v.name),
                          ForwardPass(self.scene_gpu, RT_FORMAT, depth_format, skip_render_target=v.name,
                                      skip_instances=skinned))
                         for v in scene.views]
        self.graph = self._build_graph(depth_format)
        self.runner = GraphRunner(ctx, self.graph)

    def _skinned_pass(self, depth_format: str):
        from engine.gpu.skinning import SkinMethod, SkinnedCrowdGpu, SkinnedDraw, SkinnedForwardPass

        scene = self.scene
        # characters of one mesh and skin form one crowd: shared vertex, influence and index
        # buffers, one palette write and one dispatch a frame
        groups: dict[tuple, list[int]] = {}
        for k, b in enumerate(scene.skins):
            groups.setdefault((b.mesh, id(b.indices), id(b.weights)), []).append(k)
        self.skinned_meshes = [None] * len(scene.skins)
        self.crowds = []
        for members in groups.values():
            b = scene.skins[members[0]]
            crowd = SkinnedCrowdGpu(self.ctx, scene.meshes[b.mesh], b.indices, b.weights, len(b.palette),
                                    count=len(members))
            self.crowds.append((crowd, members))
            for k, ch in zip(members, crowd.characters):
                self.skinned_meshes[k] = ch
        draws = [SkinnedDraw(m, scene.instances[b.instance].material, b.instance)
                 for m, b in zip(self.skinned_meshes, scene.skins)]
        return SkinnedForwardPass(self.scene_gpu, draws, self.color_format, depth_format,
                                  method=SkinMethod(scene.skin_method))

    def _shadow_passes(self, depth_format: str, skinned: set, receivers: set) -> None:
        """Planar shadows (engine.shadows) in the main view: receivers mark the stencil, then the
        flattened casters blend once over marked pixels. A skinned caster's shadow draws the same
        skinned vertices as the character (COMPUTE skins it once for both)."""
        from engine.shadows import receiver_state, shadow_state

        scene, sg = self.scene, self.scene_gpu
        plain = RenderState()
        if skinned & receivers:
            raise ValueError(f"planar shadow: skinned instances {sorted(skinned & receivers)} cannot be receivers")
        self.receiver_pass = ForwardPass(sg, self.color_format, depth_format, state=receiver_state(plain),
                                         draws=[(scene.instances[i].material, scene.instances[i].mesh, i)
                                                for i in sorted(receivers)])
        rigid, skinned_draws = [], []
        by_instance = {b.instance: k for k, b in enumerate(scene.skins)}
        for sh, start in zip(scene.shadows, sg.shadow_slots):
            for k, c in enumerate(sh.casters):
                if c in skinned:
                    skinned_draws.append((by_instance[c], sh.material, start + k))
                else:
                    rigid.append((sh.material, scene.instances[c].mesh, start + k))
        self.shadow_pass = ForwardPass(sg, self.color_format, depth_format, state=shadow_state(plain), draws=rigid)
        if skinned_draws:
            from engine.gpu.skinning import SkinnedDraw, SkinnedForwardPass

            draws = [SkinnedDraw(self.skinned_meshes[j], mat, slot) for j, mat, slot in skinned_draws]
            self.skinned_shadow_pass = SkinnedForwardPass(sg, draws, self.color_format, depth_format,
                                                          state=shadow_state(plain),
                                                          method=self.skinned_pass.method)

    def _build_graph(self, depth_format: str) -> RenderGraph:
        g = RenderGraph()
        g.import_texture("output", TextureDesc(self.color_format, Size.relative(1.0),
                                               usage=frozenset({"RENDER_ATTACHMENT"})))
        computes = self.skinned_pass is not None and self.skinned_pass.method.value == "compute"
        if computes:
            # the skinned vertex buffers live outside the graph; declaring them orders the passes
            g.import_buffer("skinned-vertices", BufferDesc(sum(c.output_buffer.size for c, _ in self.crowds),
                                                           usage=frozenset({"STORAGE", "VERTEX"})))
            with g.add_pass("skin", kind="compute") as p:
                p.write_storage("skinned-vertices")
                p.set_execute(lambda pc: self.skinned_pass.dispatch(pc.cpass))
        for view, uniforms, fpass in self.rt_views:
            size = Size.relative(*view.size) if view.relative else Size.absolute(*view.size)
            with g.add_pass(f"view:{view.name}") as p:
                p.write_color(view.name, TextureDesc(RT_FORMAT, size), clear=view.clear_color)
                p.write_depth(f"{view.name}-depth", TextureDesc(depth_format, size), clear=1.0, stencil_clear=0)
                p.set_execute(self._view_pass(view, uniforms, fpass))
        with g.add_pass("forward") as p:
            for view, _, _ in self.rt_views:
                p.sample(view.name)
            if computes:
                p.read_storage("skinned-vertices")
            p.write_color("output", clear=self.scene.clear_color)
            p.write_depth("depth", TextureDesc(depth_format), clear=1.0, stencil_clear=0)
            p.set_execute(self._main_pass)
        if self.overlay is not None:
            with g.add_pass("overlay") as p:
                p.write_color("output")  # no clear: loads the frame and draws over it
                p.set_execute(lambda pc: self.overlay(pc.rpass, *pc.extent))
        return g

    def _view_pass(self, view, uniforms, fpass):
        def execute(pc):
            w, h = pc.extent
            uniforms.update(view.camera, w / h)
            fpass.draw(pc.rpass, uniforms)
        return execute

    def _main_pass(self, pc) -> None:
        w, h = pc.extent
        if self.rt_views:
            self.scene_gpu.bind_render_targets(pc.texture)
        self.main_view.update(self.scene.camera, w / h)
        for fpass in (self.main_pass, self.skinned_pass, self.receiver_pass, self.shadow_pass,
                      self.skinned_shadow_pass):  # receivers mark the stencil, shadows use it
            if fpass is not None:
                fpass.draw(pc.rpass, self.main_view)

    def set_state(self, state) -> None:
        """D3D9 render states for every forward pass of the frame (scene, characters, views); the
        planar-shadow passes add their stencil, blend and depth states to it."""
        for fpass in [self.main_pass, self.skinned_pass, *(f for _, _, f in self.rt_views)]:
            if fpass is not None:
                fpass.set_state(state)
        if self.receiver_pass is not None:
            from engine.shadows import receiver_state, shadow_state

            self.receiver_pass.set_state(receiver_state(state))
            for fpass in (self.shadow_pass, self.skinned_shadow_pass):
                if fpass is not None:
                    fpass.set_state(shadow_state(state))

    @property
    def timer(self):
        return self.runner.timer

    def _upload_skins(self) -> None:
        skins = self.scene.skins
        software = self.skinned_pass.method.value == "software"
        for crowd, members in self.crowds:
            if software:
                for slot, k in enumerate(members):
                    crowd.upload_software(slot, *skins[k].software)
            else:
                crowd.upload_palettes([skins[k].palette for k in members])

    def render(self, output: GpuTexture, width: int, height: int) -> bool:
        """Draw one frame into `output`; False (and nothing drawn) for a 0x0 output."""
        if width <= 0 or height <= 0:
            return False
        self.scene_gpu.upload_objects()
        if self.skinned_pass is not None:
            self._upload_skins()
        return self.runner.run((width, height), {"output": output})
