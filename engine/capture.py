"""Headless rendering: a scene at given times into arrays (the capture path tests use too)."""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from xframe import scenes
from xframe.errors import InputError, SetupError
from xframe.fileio import file_kind
from xframe.skin.methods import SkinMethod


@dataclass(frozen=True)
class CaptureSpec:
    scene: str
    width: int
    height: int
    color_space: str = "srgb"
    set_name: str | None = None
    skinning: SkinMethod | str | None = None  # None: the scene's own (a .x file: the vertex shader)
    msaa: int = 1  # samples of the main view (1 or 4)
    texture_dirs: tuple = ()  # folders a .x file's textures may also come from (--textures)
    depth: str = "z"  # how the depth buffer is kept: z, w or reversed-z (xframe.depth)
    ticks_per_second: float | None = None  # --tps: a .x file's animation tick rate instead of its own
    up: str = "y"  # --up: the axis a .x file was modelled with up (z: turned, xframe.viewpoint)


def load_scene(name: str, set_name: str | None = None, skinning: SkinMethod | str | None = None,
               texture_dirs=(), ticks_per_second: float | None = None, up: str = "y"):
    """(drawlist, animate) for a built-in scene name or a .x file; InputError otherwise.

    A built-in name wins over a folder of that name; any other existing path must be a regular
    file (a folder, a device or a FIFO is named as such). `skinning` applies to every skinned
    mesh of the scene; a scene without one refuses it. `ticks_per_second` (--tps) replaces a
    .x file's AnimTicksPerSecond (or the 4800 default); other scenes and files without
    animation sets refuse it. `up` "z" turns a .x file modelled Z-up to stand upright
    (xframe.viewpoint); built-in scenes, modelled Y-up, refuse it."""
    method = None if skinning is None else SkinMethod.parse(skinning)
    path = Path(name)
    is_file = path.is_file()
    if name in scenes.BUILTIN and not is_file:
        if set_name is not None:
            raise InputError(f"--set {set_name}: only .x files have animation sets")
        if ticks_per_second is not None:
            raise InputError(f"--tps {ticks_per_second:g}: only .x files have animation ticks")
        if up != "y":
            raise InputError(f"--up {up}: built-in scenes are modelled Y-up; --up applies to .x files")
        mod = scenes.get(name)
        scene = mod.build()
        if method is not None:
            if not scene.skins:
                raise InputError(f"--skinning {method}: scene {name!r} has no skinned meshes")
            scene.skin_method = method
        return scene, mod.animate
    if os.path.lexists(name) and not is_file:
        try:
            kind = file_kind(os.stat(name).st_mode)
        except OSError as exc:
            kind = f"unreadable ({exc.strerror})"
        raise InputError(f"{name}: is {kind}, not a .x file or a built-in scene "
                         f"({', '.join(scenes.BUILTIN)})")
    if is_file or name.lower().endswith(".x"):
        from xframe import xfile
        from xframe.scenes.xscene import XScene

        if not is_file:
            raise InputError(f"{name}: no such file")
        xs = XScene(xfile.load(name, texture_dirs=check_texture_dirs(texture_dirs)), set_name,
                    skin_method=method,
                    ticks_per_second=ticks_per_second)
        if ticks_per_second is not None and not xs.sets:
            raise InputError(f"--tps {ticks_per_second:g}: {name} has no animation sets")
        scene = xs.draw_list(0.0)
        if method is not None and not scene.skins:
            raise InputError(f"--skinning {method}: {name} has no skinned meshes")
        if up == "z":
            from xframe.viewpoint import turn_z_up

            return scene, turn_z_up(scene, xs.animate)
        return scene, xs.animate
    if set_name is not None:
        raise InputError(f"--set {set_name}: only .x files have animation sets")
    raise InputError(f"{name}: unknown scene; built-in scenes: {', '.join(scenes.BUILTIN)}")


def check_texture_dirs(dirs) -> list[Path]:
    """--textures folders: each must be a folder."""
    out = []
    for d in dirs or ():
        if not Path(d).is_dir():
            raise InputError(f"--textures {d}: not a folder")
        out.append(Path(d))
    return out


class Capturer:
    """Keeps target and renderer between frames so a sequence allocates nothing per frame."""

    def __init__(self, ctx, spec: CaptureSpec, overlay_factory=None, loaded=None):
        """overlay_factory(ctx, color_format, scene) -> overlay callable (SceneRenderer's);
        loaded: load_scene's (drawlist, animate) when the caller has it already."""
        from xframe.render import SceneRenderer
        from xframe.targets.offscreen import OffscreenTarget

        self.ctx = ctx
        self.spec = spec
        self.scene, self._animate = loaded or load_scene(spec.scene, spec.set_name, spec.skinning,
                                                         spec.texture_dirs, spec.ticks_per_second, spec.up)
        self.target = OffscreenTarget(ctx, spec.width, spec.height, spec.color_space)
        overlay = overlay_factory(ctx, self.target.format, self.scene) if overlay_factory else None
        self.renderer = SceneRenderer(ctx, self.scene, self.target.format, overlay=overlay, samples=spec.msaa,
                                      depth=spec.depth)

    def frame(self, t: float) -> np.ndarray:
        """The scene at time t. A device lost before or during the frame is re-created (every
        GPU object rebuilt from the CPU-side scene) and the frame drawn again: a sequence goes on
        as if nothing had happened."""
        self._animate(self.scene, t)
        tg = self.target
        for _ in range(2):
            self.ctx.recover()
            with self.ctx.tolerate_loss():
                self.renderer.render(tg.output, tg.width, tg.height)
                return tg.read(self.renderer.attachment_format)
        raise SetupError(f"the GPU device was lost again right after being re-created ({self.ctx.lost_reason})")


def render_scene(name: str, width: int, height: int, t: float = 0.0, ctx=None, **spec) -> np.ndarray:
    from xframe.gpu.context import get_context

    return Capturer(ctx or get_context(), CaptureSpec(name, width, height, **spec)).frame(t)
