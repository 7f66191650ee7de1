"""One frame of a DrawList into colour/depth views: the path every front-end shares.

(The render graph of issue 4 replaces the single pass here; the entry point stays.)
"""
from __future__ import annotations

from engine.drawlist import DrawList
from engine.passes.forward import ForwardPass


class SceneRenderer:
    def __init__(self, ctx, scene: DrawList, color_format: str, depth_format: str):
        self.ctx = ctx
        self.scene = scene
        self.forward = ForwardPass(ctx, scene, color_format, depth_format)

    def render(self, color_view, depth_view, width: int, height: int) -> None:
        if width <= 0 or height <= 0:
            return  # minimised window: nothing to draw, not an error
        self.forward.update(width / height)
        enc = self.ctx.device.create_command_encoder(label="frame")
        rp = enc.begin_render_pass(
            color_attachments=[{"view": color_view, "load_op": "clear", "store_op": "store",
                                "clear_value": self.scene.clear_color}],
            depth_stencil_attachment={"view": depth_view, "depth_load_op": "clear", "depth_store_op": "discard",
                                      "depth_clear_value": 1.0, "stencil_load_op": "clear",
                                      "stencil_store_op": "discard", "stencil_clear_value": 0},
        )
        self.forward.draw(rp)
        rp.end()
        self.ctx.queue.submit([enc.finish()])
