"""Render pipelines cached by a frozen state key: a frame after warm-up creates none.

Bind group layouts are cached the same way, so two passes that describe the same layout share it.
"""
from __future__ import annotations

from collections.abc import Callable, Hashable


class PipelineCache:
    def __init__(self, ctx):
        self.ctx = ctx
        self._pipelines: dict[Hashable, object] = {}
        self._layouts: dict[Hashable, object] = {}
        self.pipelines_created = 0
        ctx.on_rebuild(self)

    def rebuild(self, ctx) -> None:
        self._pipelines.clear()
        self._layouts.clear()

    def bind_group_layout(self, key: Hashable, entries: list[dict], label: str = ""):
        layout = self._layouts.get(key)
        if layout is None:
            layout = self.ctx.device.create_bind_group_layout(label=label or str(key), entries=entries)
            self._layouts[key] = layout
        return layout

    def render_pipeline(self, key: Hashable, make: Callable[[object], object]):
        """The pipeline for `key`, made by `make(device)` the first time it is asked for."""
        pipe = self._pipelines.get(key)
        if pipe is None:
            pipe = make(self.ctx.device)
            self._pipelines[key] = pipe
            self.pipelines_created += 1
        return pipe


def state_pipeline(ctx, key: Hashable, module: Callable[[], object], state, color_format: str,
                   depth_format: str, sample_count: int, bind_group_layouts: list,
                   vertex_buffers: list | tuple = (), label: str = "", immediate_size: int = 0) -> object:
    """The render pipeline of `module`'s vs_main/fs_main under a D3D9 RenderState (the one way
    every pass turns a state into a pipeline), cached by `key` and the state's pipeline key.

    `module()` is called only when the pipeline is made. The state is checked against the
    features the device was requested with (ctx.features)."""
    from xframe import renderstate

    args = (state, color_format, depth_format, sample_count)
    features = ctx.features

    def make(device):
        parts = renderstate.pipeline_descriptor_parts(*args, features=features)
        shader = module()
        return device.create_render_pipeline(
            label=label or str(key),
            layout=device.create_pipeline_layout(label=label or str(key), bind_group_layouts=bind_group_layouts,
                                                 immediate_size=immediate_size),
            vertex={"module": shader, "entry_point": "vs_main", "buffers": list(vertex_buffers)},
            primitive=parts["primitive"], depth_stencil=parts["depth_stencil"], multisample=parts["multisample"],
            fragment={"module": shader, "entry_point": "fs_main", "targets": [parts["color_target"]]})

    return ctx.pipelines.render_pipeline((key, immediate_size, renderstate.pipeline_key(*args, features=features)), make)
