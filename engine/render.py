"""One frame of a DrawList through the render graph: the path every front-end shares.

Graph per frame: one pass per RenderView (a second camera into its own texture: a monitor),
then the main forward pass into the imported output, sampling those textures.
"""
from __future__ import annotations

from engine.drawlist import DrawList
from engine.gpu.executor import GpuTexture, GraphRunner
from engine.graph import RenderGraph, Size, TextureDesc
from engine.passes.forward import DEPTH_FORMAT, ForwardPass, SceneGpu, ViewUniforms

RT_FORMAT = "rgba8unorm-srgb"


class SceneRenderer:
    def __init__(self, ctx, scene: DrawList, color_format: str, depth_format: str = DEPTH_FORMAT):
        self.ctx = ctx
        self.scene = scene
        self.color_format = color_format
        self.scene_gpu = SceneGpu(ctx, scene)
        self.main_view = ViewUniforms(self.scene_gpu, "main")
        self.main_pass = ForwardPass(self.scene_gpu, color_format, depth_format)
        self.rt_views = [(v, ViewUniforms(self.scene_gpu, v.name),
                          ForwardPass(self.scene_gpu, RT_FORMAT, depth_format, skip_render_target=v.name))
                         for v in scene.views]
        self.graph = self._build_graph(depth_format)
        self.runner = GraphRunner(ctx, self.graph)

    def _build_graph(self, depth_format: str) -> RenderGraph:
        g = RenderGraph()
        g.import_texture("output", TextureDesc(self.color_format, Size.relative(1.0),
                                               usage=frozenset({"RENDER_ATTACHMENT"})))
        for view, uniforms, fpass in self.rt_views:
            size = Size.relative(*view.size) if view.relative else Size.absolute(*view.size)
            with g.add_pass(f"view:{view.name}") as p:
                p.write_color(view.name, TextureDesc(RT_FORMAT, size), clear=view.clear_color)
                p.write_depth(f"{view.name}-depth", TextureDesc(depth_format, size), clear=1.0, stencil_clear=0)
                p.set_execute(self._view_pass(view, uniforms, fpass))
        with g.add_pass("forward") as p:
            for view, _, _ in self.rt_views:
                p.sample(view.name)
            p.write_color("output", clear=self.scene.clear_color)
            p.write_depth("depth", TextureDesc(depth_format), clear=1.0, stencil_clear=0)
            p.set_execute(self._main_pass)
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
        self.main_pass.draw(pc.rpass, self.main_view)

    @property
    def timer(self):
        return self.runner.timer

    def render(self, output: GpuTexture, width: int, height: int) -> bool:
        """Draw one frame into `output`; False (and nothing drawn) for a 0x0 output."""
        if width <= 0 or height <= 0:
            return False
        self.scene_gpu.upload_objects()
        self.scene_gpu.upload_meshes()
        return self.runner.run((width, height), {"output": output})
