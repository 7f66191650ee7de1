"""tiny.x's frame by a minimal hand-written wgpu renderer beside xframe's, in one process (a
script, not a test): what the Panda3D row of docs/performance.md leaves to the renderer.

    .venv/bin/python tests/bench/tiny_floor.py [--rounds 8]

The floor draws tiny.x's mesh posed at t = 0 (skinned once, in NumPy, so the frame has no
skinning), lit per vertex by one directional light and textured with its skin, back faces
culled, into 1280x720 with a depth-stencil buffer cleared each frame, and reads the whole frame
back as xframe's `--readback` and Panda3D's peer do. It runs in four configurations, each of
xframe's quality choices taken away in turn: an sRGB target, an sRGB texture decoded on read,
mipmaps sampled trilinearly; the last has none (what Panda3D's defaults give). xframe's rows:
the animated frame (`bench --scenario scene --file tiny.x --readback`) and the same frame
without animating. Rounds alternate the configurations (blocks of 30 frames, medians).
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

W, H = 1280, 720
SHADER = """
@group(0) @binding(0) var<uniform> view_proj: mat4x4f;
@group(0) @binding(1) var skin: texture_2d<f32>;
@group(0) @binding(2) var smp: sampler;
struct Out { @builtin(position) p: vec4f, @location(0) uv: vec2f, @location(1) c: vec3f };
@vertex fn vs(@location(0) p: vec3f, @location(1) n: vec3f, @location(2) uv: vec2f) -> Out {
  var o: Out;
  o.p = view_proj * vec4f(p, 1.0);
  o.uv = uv;
  o.c = vec3f(0.2) + vec3f(max(dot(normalize(n), normalize(vec3f(-0.3, 0.8, -0.6))), 0.0));
  return o;
}
@fragment fn fs(i: Out) -> @location(0) vec4f { return vec4f(i.c, 1.0) * textureSample(skin, smp, i.uv); }
"""
# name -> (sRGB target, sRGB texture, mipmaps)
CONFIGS = {
    "floor, xframe's choices (sRGB target and texture, trilinear mips)": (True, True, True),
    "floor, no mipmaps": (True, True, False),
    "floor, linear texture": (True, False, True),
    "floor, linear target": (False, True, True),
    "floor, none of them (Panda3D's defaults)": (False, False, False),
}


def tiny_path() -> Path:
    return (ROOT / ".." / "shared" / "xcorpus" / "dxsdk" / "tiny.x").resolve()


class Floor:
    def __init__(self, device, positions, normals, uvs, indices, texels, view_proj, srgb_target, srgb_texture, mips):
        import wgpu

        self.device = device
        verts = np.ascontiguousarray(np.concatenate([positions, normals, uvs], 1), np.float32)
        self.vb = device.create_buffer_with_data(data=verts, usage=wgpu.BufferUsage.VERTEX)
        self.ib = device.create_buffer_with_data(data=indices.astype(np.uint32), usage=wgpu.BufferUsage.INDEX)
        self.count = len(indices)
        ub = device.create_buffer_with_data(data=np.ascontiguousarray(view_proj, np.float32),
                                            usage=wgpu.BufferUsage.UNIFORM)
        levels = [np.ascontiguousarray(texels)]
        while mips and min(levels[-1].shape[:2]) > 1:
            a = levels[-1].astype(np.float32)
            levels.append(((a[0::2, 0::2] + a[1::2, 0::2] + a[0::2, 1::2] + a[1::2, 1::2]) / 4).astype(np.uint8))
        tex = device.create_texture(size=(texels.shape[1], texels.shape[0], 1),
                                    format="rgba8unorm-srgb" if srgb_texture else "rgba8unorm",
                                    mip_level_count=len(levels),
                                    usage=wgpu.TextureUsage.TEXTURE_BINDING | wgpu.TextureUsage.COPY_DST)
        for k, level in enumerate(levels):
            level = np.ascontiguousarray(level)
            device.queue.write_texture({"texture": tex, "mip_level": k}, level, {"bytes_per_row": level.shape[1] * 4},
                                       (level.shape[1], level.shape[0], 1))
        sampler = device.create_sampler(mag_filter="linear", min_filter="linear",
                                        mipmap_filter="linear" if mips else "nearest",
                                        address_mode_u="repeat", address_mode_v="repeat")
        color = "rgba8unorm-srgb" if srgb_target else "rgba8unorm"
        module = device.create_shader_module(code=SHADER)
        self.pipeline = device.create_render_pipeline(
            layout="auto",
            vertex={"module": module, "entry_point": "vs", "buffers": [{"array_stride": 32, "attributes": [
                {"format": "float32x3", "offset": 0, "shader_location": 0},
                {"format": "float32x3", "offset": 12, "shader_location": 1},
                {"format": "float32x2", "offset": 24, "shader_location": 2}]}]},
            primitive={"topology": "triangle-list", "cull_mode": "back", "front_face": "cw"},  # D3D's winding
            depth_stencil={"format": "depth24plus-stencil8", "depth_write_enabled": True, "depth_compare": "less"},
            fragment={"module": module, "entry_point": "fs", "targets": [{"format": color}]})
        self.group = device.create_bind_group(layout=self.pipeline.get_bind_group_layout(0), entries=[
            {"binding": 0, "resource": {"buffer": ub}}, {"binding": 1, "resource": tex.create_view()},
            {"binding": 2, "resource": sampler}])
        self.color = device.create_texture(size=(W, H, 1), format=color,
                                           usage=wgpu.TextureUsage.RENDER_ATTACHMENT | wgpu.TextureUsage.COPY_SRC)
        self.color_view = self.color.create_view()
        self.depth_view = device.create_texture(size=(W, H, 1), format="depth24plus-stencil8",
                                                usage=wgpu.TextureUsage.RENDER_ATTACHMENT).create_view()
        self.readback = device.create_buffer(size=W * 4 * H, usage=wgpu.BufferUsage.COPY_DST | wgpu.BufferUsage.MAP_READ)

    def frame(self, _f: int) -> np.ndarray:
        import wgpu

        enc = self.device.create_command_encoder()
        rp = enc.begin_render_pass(
            color_attachments=[{"view": self.color_view, "load_op": "clear", "store_op": "store",
                                "clear_value": (0.3, 0.3, 0.4, 1.0)}],
            depth_stencil_attachment={"view": self.depth_view, "depth_load_op": "clear", "depth_store_op": "store",
                                      "depth_clear_value": 1.0, "stencil_load_op": "clear",
                                      "stencil_store_op": "store"})
        rp.set_pipeline(self.pipeline)
        rp.set_bind_group(0, self.group)
        rp.set_vertex_buffer(0, self.vb)
        rp.set_index_buffer(self.ib, "uint32")
        rp.draw_indexed(self.count)
        rp.end()
        enc.copy_texture_to_buffer({"texture": self.color}, {"buffer": self.readback, "bytes_per_row": W * 4,
                                                             "rows_per_image": H}, (W, H, 1))
        self.device.queue.submit([enc.finish()])
        self.readback.map_sync(wgpu.MapMode.READ)  # the frame in host memory, viewed in place
        pixels = np.frombuffer(self.readback.read_mapped(copy=False), np.uint8).reshape(H, W, 4)
        first = int(pixels[0, 0, 0])
        self.readback.unmap()
        return first


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=8)
    args = ap.parse_args()
    path = tiny_path()
    if not path.is_file():
        print(f"skipped: {path} is absent (the shared corpus)")
        return 0
    warnings.simplefilter("ignore")  # tiny.x's missing-texture notices when run from elsewhere
    from xframe.capture import load_scene
    from xframe.gpu.context import get_context
    from xframe.render import SceneRenderer
    from xframe.targets.offscreen import OffscreenTarget

    ctx = get_context()
    posed, pose = load_scene(str(path), skinning="software")
    pose(posed, 0.0)
    mesh = posed.meshes[0]
    positions, normals = posed.skins[0].software[:2]
    texels = posed.materials[posed.instances[0].material].texture.pixels
    view_proj = posed.camera.view() @ posed.camera.projection(W / H)
    cases = {name: Floor(ctx.device, positions, normals, mesh.uvs, mesh.indices, texels, view_proj, *flags).frame
             for name, flags in CONFIGS.items()}
    scene, animate = load_scene(str(path))
    target = OffscreenTarget(ctx, W, H)
    renderer = SceneRenderer(ctx, scene, target.format)

    def animated(f):
        animate(scene, f / 60)
        return still(f)

    def still(_f):
        renderer.render(target.output, W, H)
        with target.mapped() as pixels:  # as `--readback` reads: one copy, viewed in place
            return int(pixels[0, 0, 0])

    cases = {"xframe, animated": animated, "xframe, not animated": still, **cases}
    times: dict[str, list[float]] = {name: [] for name in cases}
    for _ in range(args.rounds):
        for name, frame in cases.items():
            ts = []
            for f in range(30):
                t0 = time.perf_counter()
                frame(f)
                ts.append(time.perf_counter() - t0)
            times[name].append(statistics.median(ts[3:]) * 1e3)
    print(f"adapter: {ctx.describe()}; {W}x{H}, whole frame read back; ms, medians of {args.rounds} rounds")
    for name, v in times.items():
        print(f"  {name:70s} {statistics.median(v):6.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
