"""`xframe bench` scenarios: medians over steady frames, as JSON records.

Each record: {"scenario", "n", "cpu_ms", "gpu_ms", "frame_ms", "width", "height", "adapter",
"driver"}
(the scene scenarios add "file" and "readback"; api-cost is a table of calls instead, its
record described in xframe.api_cost). cpu_ms is scene update + encoding + submit;
gpu_ms the sum of the frame's pass timestamps, over the timed frames (one in
xframe.gpu.timing.EVERY, from the first measured one; None without timestamp queries); frame_ms the
whole frame including waiting for the GPU: a 1-texel read-back fence each frame, like the peers
in ../shared/peers, or with readback the whole frame copied back to memory, like Panda3D's.
"""
from __future__ import annotations

import os
import statistics
import time
from collections.abc import Callable

import numpy as np
from xframe import api_cost, d3dx
from xframe.drawlist import Camera, DrawList, Instance, Light, Material, SkinBinding
from xframe.gpu.context import driver_description
from xframe.scenes import primitives

WARMUP = 10


def resident_bytes() -> int:
    """This process's resident set (Linux /proc; 0 where there is none), native memory included:
    what a driver leak grows, unlike Python's own heap counters."""
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError):
        return 0


def draws_scene(n: int) -> DrawList:
    """n distinct boxes on a square grid, 8 materials, one mesh."""
    side = int(np.ceil(np.sqrt(n)))
    idx = np.arange(n)
    pos = np.stack([(idx % side - side / 2) * 1.5, np.zeros(n), (idx // side) * 1.5], axis=1)
    worlds = np.tile(np.eye(4, dtype=np.float32), (n, 1, 1))
    worlds[:, 3, :3] = pos
    hues = [(0.9, 0.2, 0.2), (0.2, 0.8, 0.3), (0.2, 0.4, 0.9), (0.9, 0.8, 0.2),
            (0.8, 0.3, 0.8), (0.2, 0.8, 0.8), (0.9, 0.5, 0.2), (0.6, 0.6, 0.6)]
    materials = [Material(f"m{k}", diffuse=(*c, 1.0)) for k, c in enumerate(hues)]
    instances = [Instance(0, int(k) % len(materials)) for k in idx]
    far = side * 1.5
    cam = Camera(eye=(0.0, far * 0.6 + 3, -far * 0.3 - 3), at=(0.0, 0.0, far * 0.5),
                 fovy=np.pi / 3, znear=0.1, zfar=far * 3 + 10)
    return DrawList([primitives.box("box", (0.8, 0.8, 0.8))], materials, instances, worlds, cam, Light())


def _spin_all(scene: DrawList, base: np.ndarray, t: float) -> None:
    """Every object turns about y, vectorised over all of them (the 'scene update')."""
    c, s = np.cos(t), np.sin(t)
    rot = np.array([[c, 0, -s, 0], [0, 1, 0, 0], [s, 0, c, 0], [0, 0, 0, 1]], np.float32)
    np.matmul(rot, base, out=scene.worlds)
    scene.worlds[:, 3, :3] = base[:, 3, :3]


def bench_draws(ctx, n: int, width: int, height: int, frames: int) -> dict:
    from xframe.render import SceneRenderer
    from xframe.targets.offscreen import OffscreenTarget

    scene = draws_scene(n)
    base = scene.worlds.copy()
    target = OffscreenTarget(ctx, width, height)
    renderer = SceneRenderer(ctx, scene, target.format)
    cpu, wall = [], []
    first = renderer.timer.sample_from(renderer.timer.frame + WARMUP)
    for f in range(WARMUP + frames):
        t0 = time.perf_counter()
        _spin_all(scene, base, f * 0.01)
        renderer.render(target.output, width, height)
        t1 = time.perf_counter()
        target.sync()
        t2 = time.perf_counter()
        if f >= WARMUP:
            cpu.append((t1 - t0) * 1e3)
            wall.append((t2 - t0) * 1e3)
    renderer.timer.wait_all()
    return record("draws", n, cpu, renderer.timer.totals_from(first), wall, width, height, ctx)


def record(scenario, n, cpu, gpu, wall, width, height, ctx) -> dict:
    return {"scenario": scenario, "n": n, "cpu_ms": round(statistics.median(cpu), 4),
            "gpu_ms": round(statistics.median(gpu), 4) if gpu else None,
            "frame_ms": round(statistics.median(wall), 4), "width": width, "height": height,
            "adapter": ctx.describe(), "driver": driver_description(ctx.adapter)}


def tiny_sized_skin(seed: int = 7):
    """A synthetic mesh the size of tiny.x (4,432 vertices, 35 bones, 1-2 influences)."""
    rng = np.random.default_rng(seed)
    v, b = 4432, 35
    positions = rng.normal(size=(v, 3)).astype(np.float32)
    normals = positions / np.linalg.norm(positions, axis=1, keepdims=True)
    indices = np.zeros((v, 4), np.uint32)
    indices[:, :2] = rng.integers(0, b, (v, 2))
    weights = np.zeros((v, 4), np.float32)
    weights[:, 0] = rng.uniform(0.5, 1.0, v)
    weights[:, 1] = 1.0 - weights[:, 0]
    angles = rng.uniform(-0.5, 0.5, b)
    pal = np.array([d3dx.multiply(d3dx.rotation_y(a), d3dx.translation(a, 0, 0)) for a in angles], np.float32)
    return positions, normals, indices, weights, pal


def bench_skinning_cpu(ctx, n: int, width: int, height: int, frames: int) -> dict:
    from xframe.skin.software import skin_vertices

    positions, normals, indices, weights, pal = tiny_sized_skin()
    times = []
    for f in range(WARMUP + frames):
        t0 = time.perf_counter()
        for _ in range(n):
            skin_vertices(positions, normals, indices, weights, pal)
        if f >= WARMUP:
            times.append((time.perf_counter() - t0) * 1e3)
    return record("skinning-cpu", n, times, [], times, width, height, ctx)


def crowd_scene(n: int, method: str):
    """n copies of the project's character on a grid, each with its own skin binding."""
    from xframe import xfile
    from xframe.resources import asset_path
    from xframe.scenes.xscene import XScene

    xs = XScene(xfile.load(asset_path("character/character.x")), skin_method=method)
    one = xs.draw_list(0.0)
    side = int(np.ceil(np.sqrt(n)))
    k = np.arange(n)
    worlds = np.tile(np.eye(4, dtype=np.float32), (n, 1, 1))
    worlds[:, 3, 0] = (k % side - (side - 1) / 2) * 1.2
    worlds[:, 3, 2] = (k // side) * 1.2
    base = one.skins[0]
    skins = [SkinBinding(0, i, base.indices, base.weights, base.palette.copy()) for i in range(n)]
    far = side * 1.2
    cam = Camera(eye=(0.0, 1.5 + far * 0.4, -2.5 - far * 0.4), at=(0.0, 0.9, far * 0.4),
                 fovy=np.pi / 3, znear=0.1, zfar=far * 3 + 10)
    scene = DrawList(one.meshes[:1], one.materials, [Instance(0, one.instances[0].material)] * n, worlds, cam,
                     Light(), skins=skins, skin_method=method)
    return xs, scene


def bench_skinning_gpu(method: str):
    def run(ctx, n: int, width: int, height: int, frames: int) -> dict:
        from xframe.anim.controller import AnimationController
        from xframe.pose.palette import palette
        from xframe.render import SceneRenderer
        from xframe.targets.offscreen import OffscreenTarget

        xs, scene = crowd_scene(n, method)
        xm = next(m for m in xs.meshes if m.skin is not None)
        # one batched controller animates the whole crowd, each character at its own phase
        ctl = AnimationController(xs.hierarchy, xs.sets, tracks=1, instances=n)
        ctl.set_track_position(0, np.linspace(0.0, 1.0, n, endpoint=False))
        target = OffscreenTarget(ctx, width, height)
        renderer = SceneRenderer(ctx, scene, target.format)
        cpu, wall = [], []
        first = renderer.timer.sample_from(renderer.timer.frame + WARMUP)
        for f in range(WARMUP + frames):
            t0 = time.perf_counter()
            ctl.advance_time(1 / 60)
            pals = palette(ctl.world_matrices(), xm.skin.bone_frames, xm.skin.offsets)
            for b, p in zip(scene.skins, pals):
                b.palette = p
            renderer.render(target.output, width, height)
            t1 = time.perf_counter()
            target.sync()
            if f >= WARMUP:
                cpu.append((t1 - t0) * 1e3)
                wall.append((time.perf_counter() - t0) * 1e3)
        renderer.timer.wait_all()
        gpu = renderer.timer.totals_from(first)
        return record(f"skinning-{'vs' if method == 'vertex-shader' else method}", n, cpu, gpu, wall,
                      width, height, ctx)
    return run


def share_materials(scene: DrawList, k: int) -> None:
    """At most k distinct materials: instance i takes the material of instance i mod k (the
    material-count study of docs/performance.md; k=1 gives every instance one material)."""
    scene.instances = [Instance(inst.mesh, scene.instances[i % k].material) for i, inst in enumerate(scene.instances)]


def bench_scene(ctx, n: int, width: int, height: int, frames: int, file: str = "demo",
                camera: str | None = None, readback: bool = False, scenario: str = "scene",
                materials: int | None = None) -> dict:
    """Any .x file or built-in scene, animated (a .x file's first animation set, a built-in
    scene's own animation) 1/60 s a frame; n is unused (1)."""
    from xframe.capture import load_scene
    from xframe.render import SceneRenderer
    from xframe.targets.offscreen import OffscreenTarget

    scene, animate = load_scene(file)
    if camera is not None:
        from xframe.viewpoint import fit_camera, parse_camera

        scene.camera = fit_camera(parse_camera(camera), scene)
    if materials is not None:
        share_materials(scene, materials)
    target = OffscreenTarget(ctx, width, height)
    renderer = SceneRenderer(ctx, scene, target.format)
    cpu, wall = [], []
    first = renderer.timer.sample_from(renderer.timer.frame + WARMUP)
    for f in range(WARMUP + frames):
        t0 = time.perf_counter()
        animate(scene, f / 60)
        renderer.render(target.output, width, height)
        t1 = time.perf_counter()
        if readback:  # the frame copied into host memory, as Panda3D's into a RAM image
            with target.mapped():
                pass
        else:
            target.sync()
        if f >= WARMUP:
            cpu.append((t1 - t0) * 1e3)
            wall.append((time.perf_counter() - t0) * 1e3)
    renderer.timer.wait_all()
    gpu = renderer.timer.totals_from(first)
    used = len({i.material for i in scene.instances})
    return record(scenario, n, cpu, gpu, wall, width, height, ctx) | {"file": file, "readback": readback,
                                                                       "materials": used}


def bench_demo(ctx, n: int, width: int, height: int, frames: int, **options) -> dict:
    """The demo world, every layer (mirror, shadows, sky, trees, fountain, character)."""
    return bench_scene(ctx, n, width, height, frames, scenario="demo", **(options | {"file": "demo"}))


def bench_api_cost(ctx, n: int, width: int, height: int, frames: int) -> dict:
    """What each wgpu call and each D3D9 state change costs the CPU (xframe.api_cost): n calls a
    timed loop; the size and frame count do not apply."""
    return api_cost.measure(ctx, n)


# scenario -> (default n values, runner(ctx, n, width, height, frames, **options) -> record)
SCENARIOS: dict[str, tuple[tuple[int, ...], Callable]] = {
    "draws": ((1, 100, 1000, 5000), bench_draws),
    "skinning-cpu": ((1,), bench_skinning_cpu),
    "skinning-vs": ((1, 10, 100), bench_skinning_gpu("vertex-shader")),
    "skinning-compute": ((1, 10, 100), bench_skinning_gpu("compute")),
    "demo": ((1,), bench_demo),
    "scene": ((1,), bench_scene),
    "api-cost": ((api_cost.DEFAULT_N,), bench_api_cost),
}
# what `xframe bench` runs without --scenario: the frame scenarios ("scene" needs a file;
# api-cost is a table of its own, asked for by name)
DEFAULT_SCENARIOS = tuple(s for s in SCENARIOS if s not in ("scene", "api-cost"))
# the scenarios that take --file, --camera and --readback
SCENE_SCENARIOS = ("demo", "scene")


# the most n a scenario takes: draws are cheap; each skinned character needs its own output
# vertices (1,000 of the character fill ~100 MB of buffers)
MAX_N = {"draws": 100_000, "skinning-cpu": 1_000, "skinning-vs": 1_000, "skinning-compute": 1_000,
         "demo": 1, "scene": 1, "api-cost": api_cost.MAX_N}
MAX_FRAMES = 10_000


def run(ctx, names=None, width=1280, height=720, frames=60, ns=None, **scene_options) -> list[dict]:
    """Every scenario of `names` (default: DEFAULT_SCENARIOS) at each n."""
    out = []
    for name in names or DEFAULT_SCENARIOS:
        defaults, fn = SCENARIOS[name]
        options = scene_options if name in SCENE_SCENARIOS else {}
        for n in ns or defaults:
            out.append(fn(ctx, n, width, height, frames, **options))
    return out
