"""The skybox pass (engine.sky): a cube map behind everything, in any view (a mirror's too).

One draw of one triangle; its depth and stencil come from a RenderState like every other pass
(SKY_STATE, or a mirror's version of it), so the sky takes part in the stencil tricks without a
vocabulary of its own. Made at load time: the cube texture, its bind group, pipelines cached by
state key.
"""
from __future__ import annotations

import numpy as np
import wgpu

from engine import renderstate
from engine.gpu import layouts
from engine.passes.forward import DEPTH_FORMAT, SceneGpu, ViewUniforms
from engine.renderstate import RenderState
from engine.sky import Sky

SHADER = "passes/sky.wgsl"
# at the far plane behind everything drawn: test but do not write depth; no culling, no fog
SKY_STATE = RenderState(ZWRITEENABLE=False, ZFUNC="LESSEQUAL", CULLMODE="NONE")
SKY_ENTRIES = [
    {"binding": 0, "visibility": wgpu.ShaderStage.FRAGMENT, "texture": {"view_dimension": "cube"}},
    {"binding": 1, "visibility": wgpu.ShaderStage.FRAGMENT, "sampler": {}},
]


def sky_state(_base: RenderState) -> RenderState:
    """The sky ignores the scene's states (fog, alpha test, clip planes are for geometry)."""
    return SKY_STATE


def create_cube_texture(device, sky: Sky):
    n = sky.faces.shape[1]
    tex = device.create_texture(label=sky.name, size=(n, n, 6), format=wgpu.TextureFormat.rgba8unorm_srgb,
                                usage=wgpu.TextureUsage.TEXTURE_BINDING | wgpu.TextureUsage.COPY_DST)
    device.queue.write_texture({"texture": tex}, np.ascontiguousarray(sky.faces).tobytes(),
                               {"bytes_per_row": n * 4, "rows_per_image": n}, (n, n, 6))
    return tex


class SkyPass:
    def __init__(self, scene_gpu: SceneGpu, sky: Sky, color_format: str, depth_format: str = DEPTH_FORMAT,
                 sample_count: int = 1, state: RenderState = SKY_STATE):
        self.sg, self.sky = scene_gpu, sky
        self.color_format, self.depth_format, self.sample_count = color_format, depth_format, sample_count
        self.features = tuple(scene_gpu.ctx.adapter.features)
        self._build(scene_gpu.ctx)
        self.set_state(state)
        scene_gpu.ctx.on_rebuild(self)

    def rebuild(self, ctx) -> None:
        self._build(ctx)
        self.set_state(self.state)

    def _build(self, ctx) -> None:
        device = ctx.device
        self.layout = ctx.pipelines.bind_group_layout("sky", SKY_ENTRIES)
        view = create_cube_texture(device, self.sky).create_view(dimension="cube")
        sampler = device.create_sampler(label="sky", mag_filter="linear", min_filter="linear")
        self.group = device.create_bind_group(label="sky", layout=self.layout, entries=[
            {"binding": 0, "resource": view}, {"binding": 1, "resource": sampler}])

    def set_state(self, state: RenderState) -> None:
        renderstate.validate(state, self.color_format, self.depth_format, self.sample_count, features=self.features)
        self.state = state
        self._dynamic = renderstate.dynamic_state(state)

    def pipeline(self):
        args = (self.state, self.color_format, self.depth_format, self.sample_count)
        key = ("sky", renderstate.pipeline_key(*args, features=self.features))
        ctx = self.sg.ctx

        def make(device):
            parts = renderstate.pipeline_descriptor_parts(*args, features=self.features)
            module = ctx.shaders.get(SHADER)
            layout = device.create_pipeline_layout(label="sky", bind_group_layouts=[self.sg.frame_layout, self.layout])
            return device.create_render_pipeline(
                label="sky", layout=layout, vertex={"module": module, "entry_point": "vs_main"},
                primitive=parts["primitive"], depth_stencil=parts["depth_stencil"], multisample=parts["multisample"],
                fragment={"module": module, "entry_point": "fs_main", "targets": [parts["color_target"]]})

        return ctx.pipelines.render_pipeline(key, make)

    def draw(self, rpass, view: ViewUniforms) -> None:
        self._dynamic.apply(rpass)
        rpass.set_pipeline(self.pipeline())
        rpass.set_bind_group(layouts.GROUP_FRAME, view.group)
        rpass.set_bind_group(layouts.GROUP_MATERIAL, self.group)
        rpass.draw(3)
