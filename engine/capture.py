"""Headless rendering: a scene at given times into arrays (the capture path tests use too)."""
from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from engine import scenes
from engine.errors import InputError


@dataclass(frozen=True)
class CaptureSpec:
    scene: str
    width: int
    height: int
    color_space: str = "srgb"


def load_scene(name: str):
    """(drawlist, animate) for a built-in scene name; InputError naming the choices otherwise."""
    try:
        mod = scenes.get(name)
    except KeyError:
        if name.lower().endswith(".x"):
            raise InputError(f"{name}: rendering .x files is not available yet (loader and scene "
                             "graph land with issues 3 and 5); built-in scenes: "
                             f"{', '.join(scenes.BUILTIN)}") from None
        raise InputError(f"{name}: unknown scene; built-in scenes: {', '.join(scenes.BUILTIN)}") from None
    return mod.build(), mod.animate


class Capturer:
    """Keeps target and renderer between frames so a sequence allocates nothing per frame."""

    def __init__(self, ctx, spec: CaptureSpec):
        from engine.render import SceneRenderer
        from engine.targets.offscreen import OffscreenTarget

        self.ctx = ctx
        self.spec = spec
        self.scene, self._animate = load_scene(spec.scene)
        self.target = OffscreenTarget(ctx, spec.width, spec.height, spec.color_space)
        self.renderer = SceneRenderer(ctx, self.scene, self.target.format)

    def frame(self, t: float) -> np.ndarray:
        self._animate(self.scene, t)
        tg = self.target
        self.renderer.render(tg.output, tg.width, tg.height)
        return tg.read()

    def frames(self, times: Iterable[float]):
        for t in times:
            yield self.frame(t)


def render_scene(name: str, width: int, height: int, t: float = 0.0, ctx=None) -> np.ndarray:
    from engine.gpu.context import get_context

    return Capturer(ctx or get_context(), CaptureSpec(name, width, height)).frame(t)
