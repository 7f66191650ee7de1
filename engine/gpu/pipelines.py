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
