"""What the procedural passes (sky, particles) share: formats, a D3D9 RenderState with its
validation and dynamic state, and a pipeline of the shader's vs_main/fs_main over the frame
group and one group of the pass's own, cached by state key. No vertex buffers: the vertex
stage makes its geometry from vertex and instance indices.
"""
from __future__ import annotations

from xframe import renderstate
from xframe.gpu.pipelines import state_pipeline
from xframe.gpu.scene import SceneGpu
from xframe.renderstate import RenderState


class ProceduralPass:
    name = "state-pass"  # label and pipeline cache key
    shader = ""  # under shaders/

    def __init__(self, scene_gpu: SceneGpu, color_format: str, depth_format: str, sample_count: int,
                 state: RenderState):
        self.sg = scene_gpu
        self.color_format, self.depth_format, self.sample_count = color_format, depth_format, sample_count
        self.features = scene_gpu.ctx.features
        self.set_state(state)

    def set_state(self, state: RenderState) -> None:
        renderstate.validate(state, self.color_format, self.depth_format, self.sample_count, features=self.features)
        self.state = state
        self._dynamic = renderstate.dynamic_state(state)
        self._pipeline = None  # (device generation, pipeline): looked up once per state, not per frame

    def own_layout(self):
        """The bind group layout of group 1 (the pass's own resources)."""
        raise NotImplementedError

    def pipeline(self):
        ctx = self.sg.ctx
        if self._pipeline is not None and self._pipeline[0] == ctx.generation:
            return self._pipeline[1]
        defines = renderstate.shader_defines(self.state)
        pipe = state_pipeline(ctx, (self.name,), lambda: ctx.shaders.get(self.shader, defines), self.state,
                              self.color_format, self.depth_format, self.sample_count,
                              [self.sg.frame_layout, self.own_layout()], label=self.name)
        self._pipeline = (ctx.generation, pipe)
        return pipe
