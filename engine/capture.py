"""Headless rendering: a scene at given times into arrays (the capture path tests use too)."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from engine import scenes
from engine.errors import InputError


@dataclass(frozen=True)
class CaptureSpec:
    scene: str
    width: int
    height: int
    color_space: str = "srgb"
    set_name: str | None = None
    skinning: str = "vertex-shader"
    msaa: int = 1  # samples of the main view (1 or 4)


def load_scene(name: str, set_name: str | None = None, skinning: str = "vertex-shader"):
    """(drawlist, animate) for a built-in scene name or a .x file; InputError otherwise."""
    if name.lower().endswith(".x") or Path(name).is_file():
        from engine import xfile
        from engine.scenes.xscene import XScene

        if not Path(name).is_file():
            raise InputError(f"{name}: no such file")
        xs = XScene(xfile.load(name), set_name, skin_method=skinning)
        return xs.draw_list(0.0), xs.animate
    if set_name is not None:
        raise InputError(f"--set {set_name}: only .x files have animation sets")
    try:
        mod = scenes.get(name)
    except KeyError:
        raise InputError(f"{name}: unknown scene; built-in scenes: {', '.join(scenes.BUILTIN)}") from None
    return mod.build(), mod.animate


class Capturer:
    """Keeps target and renderer between frames so a sequence allocates nothing per frame."""

    def __init__(self, ctx, spec: CaptureSpec, overlay_factory=None):
        """overlay_factory(ctx, color_format, scene) -> overlay callable (SceneRenderer's)."""
        from engine.render import SceneRenderer
        from engine.targets.offscreen import OffscreenTarget

        self.ctx = ctx
        self.spec = spec
        self.scene, self._animate = load_scene(spec.scene, spec.set_name, spec.skinning)
        self.target = OffscreenTarget(ctx, spec.width, spec.height, spec.color_space)
        overlay = overlay_factory(ctx, self.target.format, self.scene) if overlay_factory else None
        self.renderer = SceneRenderer(ctx, self.scene, self.target.format, overlay=overlay, samples=spec.msaa)

    def frame(self, t: float) -> np.ndarray:
        self._animate(self.scene, t)
        tg = self.target
        self.renderer.render(tg.output, tg.width, tg.height)
        return tg.read()


def render_scene(name: str, width: int, height: int, t: float = 0.0, ctx=None, **spec) -> np.ndarray:
    from engine.gpu.context import get_context

    return Capturer(ctx or get_context(), CaptureSpec(name, width, height, **spec)).frame(t)
