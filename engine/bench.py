"""`xframe bench` scenarios: medians over steady frames, as JSON records.

Each record: {"scenario", "n", "cpu_ms", "gpu_ms", "frame_ms", "width", "height", "adapter"}.
cpu_ms is scene update + encoding + submit; gpu_ms the sum of the frame's pass timestamps
(None without timestamp queries); frame_ms the whole frame including waiting for the GPU.
Later issues register more scenarios in SCENARIOS.
"""
from __future__ import annotations

import statistics
import time
from collections.abc import Callable

import numpy as np

from engine.drawlist import Camera, DrawList, Instance, Light, Material
from engine.scenes import primitives

WARMUP = 10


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
    from engine.render import SceneRenderer
    from engine.targets.offscreen import OffscreenTarget

    scene = draws_scene(n)
    base = scene.worlds.copy()
    target = OffscreenTarget(ctx, width, height)
    renderer = SceneRenderer(ctx, scene, target.format)
    cpu, wall = [], []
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
    timer = renderer.timer
    timer.wait_all()
    gpu = list(timer.totals)[-frames:] if timer.available else []
    return record("draws", n, cpu, gpu, wall, width, height, ctx)


def record(scenario, n, cpu, gpu, wall, width, height, ctx) -> dict:
    return {"scenario": scenario, "n": n, "cpu_ms": round(statistics.median(cpu), 4),
            "gpu_ms": round(statistics.median(gpu), 4) if gpu else None,
            "frame_ms": round(statistics.median(wall), 4), "width": width, "height": height,
            "adapter": ctx.describe()}


# scenario -> (default n values, runner(ctx, n, width, height, frames) -> record)
SCENARIOS: dict[str, tuple[tuple[int, ...], Callable]] = {
    "draws": ((1, 100, 1000, 5000), bench_draws),
}


def run(ctx, names=None, width=1280, height=720, frames=60, ns=None) -> list[dict]:
    out = []
    for name in names or SCENARIOS:
        defaults, fn = SCENARIOS[name]
        for n in ns or defaults:
            out.append(fn(ctx, n, width, height, frames))
    return out
