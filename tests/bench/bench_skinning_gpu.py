"""GPU skinning benchmark (a script, not a test): VERTEX_SHADER and COMPUTE against NumPy.

    .venv/bin/python tests/bench/bench_skinning_gpu.py [--frames 60] [--size 1280x720] [--n 1 10 100]

n characters of tiny.x's size (4,400 vertices, 35 bones, 70 % of the vertices on one bone and
30 % on two, like tiny.x's 3036 / 1396; a synthetic tube, each character in its own pose every
frame), drawn lit at the given size. Medians after warm-up, per row and n:
  cpu_ms    palette uploads + encode + submit (poses precomputed: no animation here)
  gpu_ms    the frame's pass timestamps, summed
  frame_ms  the whole frame, waiting for the GPU included
  skin_ms   time of the skinning alone, from waited-for submissions apart from the frame:
            compute        palettes + compute pass + a 16-byte read-back, minus the same
                           without the dispatch
            copy           the same with the compute shader's COPY_ONLY variant: the bind pose
                           copied through, no skinning. The floor of any compute pre-skinning
                           on this adapter (dispatch, invocations, vertex loads and stores)
            vertex-shader  the forward pass into a 32x18 target (vertex work, no fill),
                           SKINNED minus the same draws of already-skinned buffers
            Wall-clock differences: lavapipe's timestamps put a compute pass at ~0 ms (its
            begin timestamp is taken when the rasterizer flushes, after the dispatch).
and the NumPy reference (xframe.skin.software.skin_vertices, one character) as a row of its
own, for the ratio. Rows are interleaved frame by frame, the reference among them, so a change
in machine load (it swings 2x within minutes on the shared 2-core machine) hits them all alike.
"""
from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import wgpu
from xframe import d3dx
from xframe.drawlist import Camera, DrawList, Light, Material
from xframe.gpu.context import get_context
from xframe.gpu.scene import DEPTH_FORMAT, SceneGpu, ViewUniforms
from xframe.gpu.skinning import (
    SkinnedCrowdGpu,
    skin_compute_pipeline,
)
from xframe.gpu.timing import PassTimer
from xframe.passes.skinning import SkinnedDraw, SkinnedMeshPass
from xframe.skin.methods import SkinMethod
from xframe.skin.software import skin_vertices
from xframe.targets.offscreen import OffscreenTarget

# the tests' synthetic character and its bend poses
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "gpu"))
from test_skinning_gpu import bend, skinned_tube

BONES, RINGS, AROUND, LENGTH = 35, 110, 40, 4.0  # 4,400 vertices, 8,720 triangles
BLEND = 0.3  # share of each bone's length blended with the next bone
WARMUP, POSES = 10, 32
VS, CS = SkinMethod.VERTEX_SHADER, SkinMethod.COMPUTE
STATIC = "bind-pose"  # already-skinned buffers through the plain forward pipeline: skins nothing
NUMPY = "numpy-reference"  # one character through xframe.skin.software.skin_vertices
SMALL = (32, 18)  # target of the vertex-work rows: the fill is negligible there


def poses() -> np.ndarray:
    """(POSES, BONES, 4, 4): a gentle sway, bent to either side."""
    angles = 0.04 * np.sin(np.linspace(0.0, 2 * np.pi, POSES, endpoint=False))
    return np.stack([bend(BONES, LENGTH, a) for a in angles])


def character():
    """The tube with tiny.x-like influences: one bone, or two near each joint."""
    mesh, _, _ = skinned_tube(RINGS, AROUND, BONES, LENGTH)
    t = mesh.positions[:, 1] / (LENGTH / BONES)
    bone = np.clip(np.floor(t), 0, BONES - 1).astype(np.uint32)
    frac = t - bone
    nxt = np.where(frac > 1.0 - BLEND, (frac - (1.0 - BLEND)) / BLEND * 0.5, 0.0)
    idx = np.zeros((len(t), 4), np.uint32)
    w = np.zeros((len(t), 4), np.float32)
    idx[:, 0], idx[:, 1] = bone, np.minimum(bone + 1, BONES - 1)
    w[:, 0], w[:, 1] = 1.0 - nxt, nxt  # largest first, as xframe.skin sorts them
    return mesh, idx, w


class Crowd:
    """n characters on a grid, one SceneGpu instance each (world matrix and material), one crowd."""

    def __init__(self, ctx, n: int, size: tuple[int, int], mesh, idx, w):
        self.ctx, self.n, self.size = ctx, n, size
        self.mesh, self.idx, self.w = mesh, idx, w
        side = int(np.ceil(np.sqrt(n)))
        placed = [(0, 0, d3dx.translation((k % side - (side - 1) / 2) * 1.2, 0.0, (k // side) * 1.2))
                  for k in range(n)]
        depth = side * 1.2
        cam = Camera(eye=(0.0, LENGTH * 0.6 + depth * 0.5, -depth * 0.8 - 4.0), at=(0.0, LENGTH / 2, depth / 2),
                     zfar=depth * 4 + 20)
        scene = DrawList.place([mesh], [Material("skin", diffuse=(0.8, 0.5, 0.3, 1.0))], placed, cam, light=Light())
        self.scene_gpu = SceneGpu(ctx, scene)
        self.scene_gpu.upload_objects()
        self.view = ViewUniforms(self.scene_gpu)
        self.view.update(cam, size[0] / size[1])
        self.crowd = SkinnedCrowdGpu(ctx, mesh, idx, w, BONES, count=n)
        self.chars = self.crowd.characters
        draws = [SkinnedDraw(c, 0, k) for k, c in enumerate(self.chars)]
        self.passes = {m: SkinnedMeshPass(self.scene_gpu, draws, "rgba8unorm-srgb", method=m) for m in (VS, CS)}
        self.targets = {s: self._target(s) for s in (size, SMALL)}
        self.timer = PassTimer(ctx, every=1)  # every frame timed: the GPU times are the measurement
        self.readback = ctx.device.create_buffer(size=16, usage=wgpu.BufferUsage.COPY_DST | wgpu.BufferUsage.MAP_READ)

    def _target(self, size):
        depth = self.ctx.device.create_texture(size=(*size, 1), format=DEPTH_FORMAT,
                                               usage=wgpu.TextureUsage.RENDER_ATTACHMENT)
        return OffscreenTarget(self.ctx, *size), depth.create_view()

    def upload(self, f: int, pal: np.ndarray) -> None:
        self.crowd.upload_palettes([pal[(f + k) % POSES] for k in range(self.n)])

    def frame(self, method, f: int, pal: np.ndarray, size) -> float:
        """A renderer's frame (palettes, [compute pass], forward pass, submit); its CPU ms."""
        t0 = time.perf_counter()
        timer, (target, depth) = self.timer, self.targets[size]
        timer.begin_frame()
        fpass = self.passes[VS if method == VS else CS]
        if method != STATIC:
            self.upload(f, pal)
        enc = self.ctx.device.create_command_encoder()
        if method == CS:
            cpass = enc.begin_compute_pass(timestamp_writes=timer.timestamp_writes("skin"))
            fpass.dispatch(cpass)
            cpass.end()
        rpass = enc.begin_render_pass(
            color_attachments=[{"view": target.color_view, "load_op": "clear", "store_op": "store",
                                "clear_value": (0.1, 0.1, 0.1, 1.0)}],
            depth_stencil_attachment={"view": depth, "depth_clear_value": 1.0, "depth_load_op": "clear",
                                      "depth_store_op": "store", "stencil_load_op": "clear",
                                      "stencil_store_op": "store"},
            timestamp_writes=timer.timestamp_writes("forward"))
        fpass.draw(rpass, self.view)
        rpass.end()
        timer.end_frame(enc)
        self.ctx.queue.submit([enc.finish()])
        timer.after_submit()
        cpu = (time.perf_counter() - t0) * 1e3
        target.sync()
        return cpu

    def skin_alone(self, f: int, pal: np.ndarray, dispatch: str | None = "skin") -> float:
        """COMPUTE's pass in its own submission, waited for by reading back part of its output.

        dispatch: "skin" (the real shader), "copy" (its COPY_ONLY floor) or None (no dispatch)."""
        t0 = time.perf_counter()
        timer = self.timer
        timer.begin_frame()
        self.upload(f, pal)
        enc = self.ctx.device.create_command_encoder()
        cpass = enc.begin_compute_pass(timestamp_writes=timer.timestamp_writes("skin"))
        if dispatch:
            cpass.set_pipeline(skin_compute_pipeline(self.ctx, copy_only=dispatch == "copy"))
            self.crowd.dispatch_bound(cpass)
        cpass.end()
        enc.copy_buffer_to_buffer(self.crowd.output_buffer, self.chars[-1].output_offset, self.readback, 0, 16)
        timer.end_frame(enc)
        self.ctx.queue.submit([enc.finish()])
        timer.after_submit()
        cpu = (time.perf_counter() - t0) * 1e3
        self.readback.map_sync(wgpu.MapMode.READ)
        self.readback.unmap()
        return cpu

    def numpy(self, f: int, pal: np.ndarray) -> float:
        """The reference: one character skinned by NumPy; its ms."""
        t0 = time.perf_counter()
        skin_vertices(self.mesh.positions, self.mesh.normals, self.idx, self.w, pal[f % POSES])
        return (time.perf_counter() - t0) * 1e3

    def run(self, frames: int, pal: np.ndarray) -> dict[str, dict]:
        small = f"@{SMALL[0]}x{SMALL[1]}"
        rows = {
            "vertex-shader": lambda f: self.frame(VS, f, pal, self.size),
            "compute": lambda f: self.frame(CS, f, pal, self.size),
            STATIC: lambda f: self.frame(STATIC, f, pal, self.size),
            "compute-alone": lambda f: self.skin_alone(f, pal),
            "copy-alone": lambda f: self.skin_alone(f, pal, dispatch="copy"),
            "no-dispatch-alone": lambda f: self.skin_alone(f, pal, dispatch=None),
            "vertex-shader" + small: lambda f: self.frame(VS, f, pal, SMALL),
            STATIC + small: lambda f: self.frame(STATIC, f, pal, SMALL),
            NUMPY: lambda f: self.numpy(f, pal),
        }
        self.frame(CS, 0, pal, SMALL)  # the bind-pose rows draw skinned buffers
        cpu, wall = ({r: [] for r in rows} for _ in range(2))
        gpu = {r: {"skin": [], "forward": []} for r in rows}
        for f in range(WARMUP + frames):
            for r, step in rows.items():
                t0 = time.perf_counter()
                c = step(f)
                t1 = time.perf_counter()
                self.timer.wait_all()  # this frame's timestamps, before the next row's frame
                if f >= WARMUP:
                    cpu[r].append(c)
                    wall[r].append((t1 - t0) * 1e3)
                    for name, ms in self.timer.gpu_ms.items():
                        if ms is not None and r != NUMPY:  # the timer still holds the last GPU row's
                            gpu[r][name].append(ms)
        out = {}
        for r in rows:
            med = {k: statistics.median(v) if v else None for k, v in gpu[r].items()}
            parts = [v for v in med.values() if v is not None]
            out[r] = {"row": r, "n": self.n, "cpu_ms": statistics.median(cpu[r]),
                      "gpu_ms": sum(parts) if parts else None, "frame_ms": statistics.median(wall[r]),
                      "gpu_skin_pass_ms": med["skin"], "gpu_forward_ms": med["forward"], "frames": len(wall[r])}
        vs_skin = out["vertex-shader" + small]["frame_ms"] - out[STATIC + small]["frame_ms"]
        cs_skin = out["compute-alone"]["frame_ms"] - out["no-dispatch-alone"]["frame_ms"]
        copy = out["copy-alone"]["frame_ms"] - out["no-dispatch-alone"]["frame_ms"]
        for r, rec in out.items():
            rec["skin_ms"] = (vs_skin if r.startswith("vertex-shader") else cs_skin if r.startswith("compute")
                              else copy if r.startswith("copy") else None)
        return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=60)
    ap.add_argument("--size", default="1280x720")
    ap.add_argument("--n", type=int, nargs="+", default=[1, 10, 100])
    ap.add_argument("--json", action="store_true", help="print the records as JSON")
    args = ap.parse_args(argv)
    size = tuple(int(v) for v in args.size.lower().split("x"))
    ctx = get_context()
    mesh, idx, w = character()
    pal = poses()
    records = []
    for n in args.n:
        rows = Crowd(ctx, n, size, mesh, idx, w).run(args.frames, pal)
        ref_ms = rows[NUMPY]["frame_ms"]  # measured among this crowd's rows
        for rec in rows.values():
            per = None if rec["skin_ms"] is None else rec["skin_ms"] / n
            rec["skin_ms_per_char"] = per
            rec["numpy_over_gpu_per_char"] = ref_ms / per if per is not None and per > 0 else None
            records.append(rec)
    if args.json:
        print(json.dumps({"adapter": ctx.describe(), "size": list(size), "vertices": len(mesh.positions),
                          "bones": BONES, "frames": args.frames, "records": records}, indent=1))
        return 0
    print(f"adapter: {ctx.describe()}; {size[0]}x{size[1]}; {len(mesh.positions)} vertices, {BONES} bones "
          f"per character; medians over {args.frames} frames after {WARMUP} warm-up")
    print(f"numpy/gpu: the {NUMPY} row's ms (one character) over skin/char, both from the same crowd's run")
    print(f"{'row':<22}{'n':>4}{'cpu ms':>9}{'gpu ms':>9}{'frame ms':>10}{'skin ms':>9}{'skin/char':>11}"
          f"{'numpy/gpu':>11}")

    def fmt(v, spec=".3f"):
        return "-" if v is None else format(v, spec)

    for r in records:
        print(f"{r['row']:<22}{r['n']:>4}{r['cpu_ms']:>9.3f}{fmt(r['gpu_ms']):>9}{r['frame_ms']:>10.3f}"
              f"{fmt(r['skin_ms']):>9}{fmt(r['skin_ms_per_char'], '.4f'):>11}"
              f"{fmt(r['numpy_over_gpu_per_char'], '.1f'):>11}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
