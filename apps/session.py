"""What the viewer shows and its panel drives: the loaded scene (with its XScene for a .x file),
the renderer drawing it, and the edits made at run time.

Edits that change GPU state only (a material, the selected frame's highlight, a track) are table
or buffer writes. Edits that change which passes a frame has (another file, the skinning method,
a technique on or off, MSAA) rebuild the renderer once, at the edit: never per frame. A file that
fails to load leaves the current scene on screen and its one-line error in `error`.
"""
from __future__ import annotations

import copy
import time
from collections import deque
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from xframe.billboards import Billboards
from xframe.errors import InputError
from xframe.skin.methods import SkinMethod

HIGHLIGHT = (0.45, 0.35, 0.0)  # emissive added to the selected frame's meshes
TIMING_FRAMES = 120  # the per-method timings are medians over this many frames

# techniques the panel switches off by drawing a copy of the scene without their records
TOGGLES = {
    "mirror": ("mirrors", list),
    "planar shadows": ("shadows", list),
    "sky": ("sky", lambda: None),
    "particles": ("particles", list),
    "billboards": ("billboards", Billboards),
}


def _has(scene, field: str) -> bool:
    value = getattr(scene, field)
    return bool(value.instances) if isinstance(value, Billboards) else bool(value)


def _texture_resolver(folders):
    """name -> Texture for material files: found in `folders`, InputError otherwise."""
    from xframe.drawlist import Texture
    from xframe.xfile.textures import read_texture, resolve

    def load(name: str):
        path = resolve(name, None, folders)
        if path is None:
            raise InputError(f"no texture file {name!r} in {', '.join(map(str, folders))}")
        return Texture(name, read_texture(path), source=str(path))
    return load


@dataclass
class MethodTiming:
    """Frame time, CPU posing time and GPU time while one skinning method was in use."""

    frame_ms: deque
    pose_ms: deque
    gpu_ms: deque

    @classmethod
    def empty(cls) -> MethodTiming:
        return cls(*(deque(maxlen=TIMING_FRAMES) for _ in range(3)))

    def medians(self) -> tuple[float | None, float | None, float | None]:
        return tuple(float(np.median(d)) if d else None for d in (self.frame_ms, self.pose_ms, self.gpu_ms))


class ViewerSession:
    """Load first (`ViewerSession(name)`: bad input fails before a window opens), then
    `attach(ctx, color_format)` builds the panel and the renderer. The panel asks for what it
    wants through `request(fn, *args)`; the viewer runs those at the start of the next frame
    (`run_requests`), never inside the frame being drawn."""

    def __init__(self, name: str, *, textures=(), tps: float | None = None, samples: int = 1, depth="z"):
        self.textures, self.tps, self.samples, self.depth = list(textures or ()), tps, samples, depth
        self.ctx = self.panel = None
        self.renderers: dict = {}  # key -> SceneRenderer: "main", and any other window's
        self._views: dict = {}  # key -> (color format, camera_of(scene)) of the other windows
        self._requests: list = []
        self.error: str | None = None  # the last failed action's one-line message
        self.message: str | None = None  # the last action's result (a screenshot's file)
        self.shots = Path(".")  # where F12 writes
        self.shot_requested = False
        self.load(name)

    def attach(self, ctx, color_format: str, panel: bool = True) -> None:
        self.ctx, self.color_format = ctx, color_format
        if panel:
            from xframe.apps.panel import make_panel

            self.panel = make_panel(ctx, color_format, self.scene)
            self.panel.session = self
        self._build_renderer()

    def add_view(self, key, color_format: str, camera_of) -> None:
        """Another window on the same scene's GPU data, seen by `camera_of(scene)`."""
        self._views[key] = (color_format, camera_of)
        self._build_renderer()

    @property
    def renderer(self):
        return self.renderers["main"]

    def request(self, fn, *args) -> None:
        self._requests.append((fn, args))

    def run_requests(self) -> None:
        """The panel's requests of the last frame; an InputError becomes `error`."""
        todo, self._requests = self._requests, []
        for fn, args in todo:
            try:
                fn(*args)
            except InputError as exc:
                self.error = str(exc)

    # --- loading ---------------------------------------------------------------------------------
    def load(self, name: str) -> None:
        """Load `name` (built-in scene or .x file) and show it; InputError leaves all as it was."""
        from xframe.capture import load_scene
        from xframe.scenes.xscene import XScene

        scene, animate = load_scene(str(name), texture_dirs=self.textures, ticks_per_second=self.tps)
        xs = getattr(animate, "__self__", None)  # a .x file's scene is posed by its XScene
        self.name, self.scene, self.animate = str(name), scene, animate
        self.xs = xs if isinstance(xs, XScene) else None
        self.time = 0.0
        self.selected: int | None = None
        self.off: set[str] = set()
        self.timings = {m: MethodTiming.empty() for m in SkinMethod}
        self.own_materials = len(scene.materials)
        # each material's highlighted twin, after the scene's own: selecting a frame points its
        # instances' slots at the twins (one write each), so shared materials stay unlit elsewhere
        scene.materials.extend(self._tinted(m) for m in list(scene.materials))
        self.pose_ms = 0.0
        self._pose()

    def open(self, name: str) -> bool:
        """Another scene in place of this one; False (with `error` set) when it fails to load."""
        keep = (self.name, self.scene, self.animate, self.xs, self.time, self.selected, self.off,
                self.timings, self.own_materials)
        try:
            self.load(name)
            if self.ctx is not None:
                self._build_renderer()
        except (InputError, OSError) as exc:
            (self.name, self.scene, self.animate, self.xs, self.time, self.selected, self.off,
             self.timings, self.own_materials) = keep
            self.error = str(exc) if isinstance(exc, InputError) else f"{name}: {exc.strerror or exc}"
            return False
        self.error = None
        if self.panel is not None:
            from xframe.apps.panel import scene_facts

            self.panel.facts = scene_facts(self.ctx, self.scene)
            self.panel.controls.shadow_opacity = (self.scene.materials[self.scene.shadows[0].material].diffuse[3]
                                                  if self.scene.shadows else None)
        return True

    @staticmethod
    def _tinted(m):
        return replace(m, name=f"{m.name} (highlight)",
                       emissive=tuple(min(1.0, e + h) for e, h in zip(m.emissive, HIGHLIGHT)))

    # --- the renderer ----------------------------------------------------------------------------
    def drawn_scene(self):
        """The scene as drawn: a shallow copy without the records of the techniques switched off
        (it shares worlds, materials and skins, so posing the scene poses the copy)."""
        if not self.off:
            return self.scene
        shown = copy.copy(self.scene)
        for name in self.off:
            field, empty = TOGGLES[name]
            setattr(shown, field, empty())
        return shown

    def _build_renderer(self) -> None:
        from xframe.render import SceneRenderer

        shown = self.drawn_scene()
        main = SceneRenderer(self.ctx, shown, self.color_format, overlay=self.panel.draw if self.panel else None,
                             samples=self.samples, depth=self.depth)
        self.renderers = {"main": main, **{
            key: SceneRenderer(self.ctx, shown, fmt, samples=self.samples, depth=self.depth,
                               scene_gpu=main.scene_gpu, camera=camera_of(self.scene))
            for key, (fmt, camera_of) in self._views.items()}}
        if self.panel is not None:
            self.panel.controls.changed = True  # the viewer applies the panel's states again
        self._highlight()

    def techniques(self) -> dict[str, bool]:
        """The switchable techniques this scene has, each with whether it is on."""
        return {name: name not in self.off for name, (field, _) in TOGGLES.items() if _has(self.scene, field)}

    def set_technique(self, name: str, on: bool) -> None:
        if name not in self.techniques():
            raise InputError(f"technique {name!r}: this scene has none")
        if on == (name not in self.off):
            return
        (self.off.discard if on else self.off.add)(name)
        self._build_renderer()

    def set_samples(self, samples: int) -> None:
        if samples != self.samples:
            self.samples = samples
            self._build_renderer()

    @property
    def skin_method(self) -> SkinMethod | None:
        return self.scene.skin_method if self.scene.skins else None

    def set_skin_method(self, method: SkinMethod | str) -> None:
        """Skin every skinned mesh another way (the compute pass comes and goes with COMPUTE)."""
        method = SkinMethod.parse(method, "skinning method")
        if not self.scene.skins:
            raise InputError(f"{self.name}: no skinned meshes to skin")
        if method is self.scene.skin_method:
            return
        before = self.scene.skin_method
        self.scene.skin_method = method
        self._pose()  # SOFTWARE needs this pose's vertices before its first frame
        try:
            self._build_renderer()
        except InputError:  # e.g. a skeleton too big for a GPU palette: the old method stays
            self.scene.skin_method = before
            self._pose()
            raise
        if self.panel is not None:
            from xframe.apps.panel import scene_facts

            self.panel.facts = scene_facts(self.ctx, self.scene)

    # --- per frame -------------------------------------------------------------------------------
    def advance(self, dt: float, paused: bool = False, speed: float = 1.0) -> None:
        """Move the animation on by dt seconds of wall time and pose the scene."""
        step = 0.0 if paused else dt * speed
        if self.xs is not None:
            self.xs.controller.advance_time(step)
        self.time += step
        self._pose()
        m = self.skin_method
        if m is not None:
            t = self.timings[m]
            t.frame_ms.append(dt * 1e3)
            t.pose_ms.append(self.pose_ms)
            timed = self.renderer.timer.timed if self.renderers else None
            if timed:
                t.gpu_ms.append(timed[-1][1])

    def _pose(self) -> None:
        t0 = time.perf_counter()
        if self.xs is not None:
            self.xs.pose(self.scene)  # the controller as the panel left it
        else:
            self.animate(self.scene, self.time)
        self.pose_ms = (time.perf_counter() - t0) * 1e3

    def scrub(self, t: float) -> None:
        """Jump to time t (every track's position becomes t x its speed)."""
        if self.xs is not None:
            self.xs.controller.set_time(t)
        self.time = t
        self._pose()

    def retime(self, tps: float | None) -> None:
        """Play the file's sets at `tps` ticks a second (None: the file's own rate)."""
        if self.xs is None or not self.xs.sets:
            raise InputError(f"{self.name}: no animation sets to retime")
        if tps is not None and not (np.isfinite(tps) and tps > 0):
            raise InputError(f"ticks per second {tps}: must be a positive number")
        self.xs.retime(tps)
        self.tps = tps
        self._pose()
        facts = self.xs.ticks_fact()
        if self.panel is not None and facts:
            self.panel.facts["ticks"] = facts

    # --- the frame tree and materials ------------------------------------------------------------
    def frame_instances(self, frame: int) -> list[int]:
        """The DrawList instances of the meshes hanging on `frame`."""
        if self.xs is None:
            return []
        return [k for k, (xm, _) in enumerate(self.xs._slots) if xm.frame == frame]

    def select_frame(self, frame: int | None) -> None:
        """Highlight `frame`'s meshes (None: nothing selected)."""
        if frame is not None and (self.xs is None or not 0 <= frame < len(self.xs.hierarchy.names)):
            raise InputError(f"frame {frame}: no such frame in {self.name}")
        if self.selected is not None:
            self._point(self.selected, twin=False)
        self.selected = frame
        self._highlight()

    def _highlight(self) -> None:
        if self.selected is not None:
            self._point(self.selected, twin=True)

    def _point(self, frame: int, twin: bool) -> None:
        if not self.renderers:
            return
        sg = self.renderer.scene_gpu
        for k in self.frame_instances(frame):
            mat = self.scene.instances[k].material
            sg.set_object_material(k, mat + self.own_materials if twin else mat)

    def set_material(self, index: int, material) -> None:
        """Replace one of the scene's materials (and its highlighted twin) on the GPU."""
        if not 0 <= index < self.own_materials:
            raise InputError(f"material {index}: the scene has {self.own_materials}")
        sg = self.renderer.scene_gpu
        sg.set_material(index, material)
        sg.set_material(index + self.own_materials, self._tinted(material))

    def material_groups(self) -> list[tuple[str, list[int]]]:
        """(name, material indices) a material file holds: each mesh of a .x file with its
        materials in subset order; a built-in scene's materials under the scene's name."""
        if self.xs is None:
            return [(self.name, list(range(self.own_materials)))]
        return [(xm.name, list(dict.fromkeys(m for m, _ in xm.subsets))) for xm in self.xs.meshes]

    def save_materials(self, group: int, path) -> None:
        from xframe.materials_io import save_materials

        name, idx = self.material_groups()[group]
        save_materials(path, name, [self.scene.materials[i] for i in idx])
        self.message = f"saved {len(idx)} materials to {path}"

    def load_materials(self, group: int, path) -> None:
        """A material file onto one mesh's materials; a bad file changes nothing."""
        from xframe.materials_io import load_materials

        name, idx = self.material_groups()[group]
        folder = Path(path).parent
        loaded = load_materials(path, name, [self.scene.materials[i] for i in idx],
                                resolve_texture=_texture_resolver([folder, *self.textures]))
        for i, mat in zip(idx, loaded):
            self.set_material(i, mat)
        self.message = f"loaded {len(idx)} materials from {path}"

    # --- input -----------------------------------------------------------------------------------
    def handle_input(self, taken) -> None:
        """A frame's WindowInput.take(): F1 help, F12 screenshot, dropped files, the panel's text."""
        chars, keys, wheel, pressed, dropped = taken
        if self.panel is not None:
            self.panel.feed_events(chars, keys, wheel)
            if "F1" in pressed:
                self.panel.show_help = not self.panel.show_help
        if "F12" in pressed:
            self.shot_requested = True
        if dropped:  # several files dropped at once: the last one is shown
            self.open(dropped[-1])

    def take_screenshot(self, pixels: np.ndarray) -> Path | None:
        from xframe.errors import OutputError

        try:
            return self.screenshot(pixels)
        except OutputError as exc:
            self.error = str(exc)
            return None

    # --- screenshots -----------------------------------------------------------------------------
    def screenshot(self, pixels: np.ndarray, now: float | None = None) -> Path:
        """Write `pixels` to xframe-YYYYmmdd-HHMMSS.png in `shots`, never over an existing file
        (-2, -3, ... when the second is taken)."""
        from xframe.errors import OutputError
        from xframe.image import write_png

        stamp = time.strftime("%Y%m%d-%H%M%S", time.localtime(now))
        for n in range(1, 1000):
            path = self.shots / (f"xframe-{stamp}.png" if n == 1 else f"xframe-{stamp}-{n}.png")
            if path.exists():
                continue
            try:
                write_png(path, pixels, replace=False)  # refuses a name taken meanwhile
            except FileExistsError:
                continue
            self.message = f"screenshot {path}"
            return path
        raise OutputError(f"{self.shots}: 999 screenshots taken in {stamp}")
