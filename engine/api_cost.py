"""`xframe bench --scenario api-cost`: what each wgpu call and each D3D9 render-state change
costs the CPU here, beside the table of Microsoft's "Accurately Profiling Direct3D API Calls
(Direct3D 9)" (D3D9_CYCLES; docs/api-cost.md puts the two side by side).

Method: each row is a tight loop of `calls` calls (inside one render pass for the encoder
calls), timed with perf_counter_ns; the same loop with an empty body is subtracted, and the
per-call figure is the median of `repeats` loops. Cycles = microseconds x the clock that
/proc/cpuinfo reports (cpu_clock_mhz). Every call crosses Python -> cffi -> wgpu-native, so
the encoder rows also time the same C function called straight through cffi (native_us: what
wgpu-py's wrapper adds is us - native_us), next to the floors of an empty Python call and a
no-op cffi call; and wgpu-native validates and encodes a pass's commands when the pass ends,
so deferred_us is each call's share of end() + finish() beyond an empty pass's (for the
queue writes: of the next submit, which flushes them, beyond an empty submit's). Encoded
command buffers are dropped, never submitted: no GPU work is timed.

Record: {"scenario": "api-cost", "n", "repeats", "clock_mhz", "clock_source", "adapter",
"driver", "rows", "states"}. A row: {"call", "group", "detail", "calls", "us", "cycles",
"native_us", "deferred_us", "d3d9"}; a state: {"state", "becomes", "via", "us", "cycles",
"d3d9_cycles", "note"}.
"""
from __future__ import annotations

import os
import re
import statistics
import time
from dataclasses import fields
from enum import IntEnum
from types import SimpleNamespace

import numpy as np
from xframe import layouts, renderstate
from xframe.depth import FORMAT_FLOAT, DepthMode
from xframe.renderstate import D3DCMP, RenderState, RenderStateError

SOURCE = "https://learn.microsoft.com/en-us/windows/win32/direct3d9/accurately-profiling-direct3d-api-calls"
# The article's appendix table, "Average number of Cycles" per call or render state (low, high)
D3D9_CYCLES = {
    "SetVertexDeclaration": (6500, 11250), "SetFVF": (6400, 11200),
    "SetVertexShader": (3000, 12100), "SetPixelShader": (6300, 7000),
    "SPECULARENABLE": (1900, 11200), "SetRenderTarget": (6000, 6250),
    "SetPixelShaderConstant (1 Constant)": (1500, 9000), "NORMALIZENORMALS": (2200, 8100),
    "LightEnable": (1300, 9000), "SetStreamSource": (3700, 5800), "LIGHTING": (1700, 7500),
    "DIFFUSEMATERIALSOURCE": (900, 8300), "AMBIENTMATERIALSOURCE": (900, 8200),
    "COLORVERTEX": (800, 7800), "SetLight": (2200, 5100), "SetTransform": (3200, 3750),
    "SetIndices": (900, 5600), "AMBIENT": (1150, 4800), "SetTexture": (2500, 3100),
    "SPECULARMATERIALSOURCE": (900, 4600), "EMISSIVEMATERIALSOURCE": (900, 4500),
    "SetMaterial": (1000, 3700), "ZENABLE": (700, 3900), "WRAP0": (1600, 2700),
    "MINFILTER": (1700, 2500), "MAGFILTER": (1700, 2400),
    "SetVertexShaderConstant (1 Constant)": (1000, 2700), "COLOROP": (1500, 2100),
    "COLORARG2": (1300, 2000), "COLORARG1": (1300, 1980), "CULLMODE": (500, 2570),
    "CLIPPING": (500, 2550), "DrawIndexedPrimitive": (1200, 1400), "ADDRESSV": (1090, 1500),
    "ADDRESSU": (1070, 1500), "DrawPrimitive": (1050, 1150), "SRGBTEXTURE": (150, 1500),
    "STENCILMASK": (570, 700), "STENCILZFAIL": (500, 800), "STENCILREF": (550, 700),
    "ALPHABLENDENABLE": (550, 700), "STENCILFUNC": (560, 680), "STENCILWRITEMASK": (520, 700),
    "STENCILFAIL": (500, 750), "ZFUNC": (510, 700), "ZWRITEENABLE": (520, 680),
    "STENCILENABLE": (540, 650), "STENCILPASS": (560, 630), "SRCBLEND": (500, 685),
    "Two_Sided_StencilMODE": (450, 590), "ALPHATESTENABLE": (470, 525), "ALPHAREF": (460, 530),
    "ALPHAFUNC": (450, 540), "DESTBLEND": (475, 510), "COLORWRITEENABLE": (465, 515),
    "CCW_STENCILFAIL": (340, 560), "CCW_STENCILPASS": (340, 545), "CCW_STENCILZFAIL": (330, 495),
    "SCISSORTESTENABLE": (375, 440), "CCW_STENCILFUNC": (250, 480), "SetScissorRect": (150, 340),
}
# D3D9 call -> the row of this table that does its job in xframe (render states: `states`)
D3D9_EQUIVALENT = {
    "SetVertexDeclaration": "set_pipeline", "SetFVF": "set_pipeline",
    "SetVertexShader": "set_pipeline", "SetPixelShader": "set_pipeline",
    "SetRenderTarget": "begin_render_pass + end", "SetStreamSource": "set_vertex_buffer",
    "SetIndices": "set_index_buffer", "SetTexture": "set_bind_group",
    "SetPixelShaderConstant (1 Constant)": "write_buffer 64 B",
    "SetVertexShaderConstant (1 Constant)": "write_buffer 64 B",
    "SetTransform": "write_buffer 64 B", "SetMaterial": "write_buffer 64 B",
    "DrawIndexedPrimitive": "draw_indexed", "DrawPrimitive": "draw",
    "SetScissorRect": "set_scissor_rect",
}

SHADER = "passes/api_cost.wgsl"
COLOR, PLAIN, DEPTH = "rgba8unorm-srgb", "rgba8unorm", "depth24plus-stencil8"
# the device features the state mapping assumes (xframe requests them where the adapter has them):
# FILLMODE's polygon modes are pipeline state only with them
MAPPING_FEATURES = frozenset({"polygon-mode-line", "polygon-mode-point"})
SIZE = 16  # the targets' side: nothing is ever drawn into them
BUNDLE_DRAWS = 100
REPEATS = 5
DEFAULT_N = 5000
MAX_N = 20_000  # 64 KiB writes are n/20 a loop: 64 MiB staged at most

# where a state's change lands -> the row measuring the call xframe makes for it
PATHS = {"pipeline": "state -> pipeline", "render pass": "begin_render_pass + end",
         "depth buffer": "begin_render_pass + end",
         "uniform": "state -> uniform", "stencil reference": "state -> dynamic",
         "blend constant": "state -> dynamic", "bind group": "set_bind_group", "nothing": None}
# states no renderstate mapping function reacts to: what they become instead
OUTSIDE_MAPPING = {
    "SRGBTEXTURE": ("bind group", ("a pass binds the other view's texture groups (sRGB-decoding "
                                   "or raw); a MeshPass then records its render bundle again")),
    "MULTISAMPLEANTIALIAS": ("nothing", ("the sample count is the target's, fixed when it is made; "
                                         "FALSE on a 4-sample target is refused")),
}
# where every state matters: blending, a stencil test that does something, alpha test, vertex
# fog, and two clip planes set of which one is on
_CONTEXT = RenderState(ALPHABLENDENABLE=True, STENCILENABLE=True, STENCILFUNC=D3DCMP.EQUAL, STENCILPASS="REPLACE",
                       ALPHATESTENABLE=True, ALPHAFUNC=D3DCMP.GREATER, FOGENABLE=True, FOGVERTEXMODE="LINEAR",
                       CLIPPLANEENABLE=1, CLIPPLANES=((0.0, 1.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0)),
                       SRGBWRITEENABLE=True)


# --- what each render state becomes (no GPU) -----------------------------------------------------
def _candidates(value) -> list:
    if isinstance(value, bool):
        return [not value]
    if isinstance(value, IntEnum):
        return [m for m in type(value) if m is not value]
    if isinstance(value, int):
        return [value ^ 1, value ^ 2]
    if isinstance(value, float):
        return [value + 0.5, value / 2]
    return [((0.0, 0.0, 1.0, 0.5),)]  # CLIPPLANES


def _depth_buffer(state: RenderState) -> tuple[str, float]:
    """The depth buffer's format and clear value a frame under `state` opens (xframe.depth)."""
    mode = DepthMode.of(state.ZENABLE)
    return mode.format((FORMAT_FLOAT,)), mode.clear


def _value_name(value) -> str:
    if isinstance(value, bool):
        return "TRUE" if value else "FALSE"
    return value.name if isinstance(value, IntEnum) else repr(value)


def _effects(a: RenderState, b: RenderState, color_format: str, depth_format: str) -> set[str]:
    out = set()
    if (renderstate.pipeline_key(a, color_format, depth_format, features=MAPPING_FEATURES)
            != renderstate.pipeline_key(b, color_format, depth_format, features=MAPPING_FEATURES)):
        out.add("pipeline")
    if renderstate.target_format(a, color_format) != renderstate.target_format(b, color_format):
        out.add("render pass")
    if renderstate.uniform_values(a).tobytes() != renderstate.uniform_values(b).tobytes():
        out.add("uniform")
    if _depth_buffer(a) != _depth_buffer(b):
        out.add("depth buffer")
    da, db = renderstate.dynamic_state(a), renderstate.dynamic_state(b)
    if da.stencil_reference != db.stencil_reference:
        out.add("stencil reference")
    if da.blend_constant != db.blend_constant:
        out.add("blend constant")
    return out


def state_mapping(color_format: str = COLOR, depth_format: str = DEPTH) -> dict[str, tuple[str, ...]]:
    """Every field of RenderState -> what changing it becomes ("pipeline", "render pass",
    "depth buffer", "uniform", "stencil reference", "blend constant"; OUTSIDE_MAPPING's for the
    rest), found by changing it from _CONTEXT's value, where every state matters, to each other
    valid value and seeing which of renderstate's mappings move. A state whose values land in
    different places gets one entry per group, named "STATE=VALUE, VALUE"."""
    out = {}
    for f in fields(RenderState):
        groups: dict[tuple[str, ...], list[str]] = {}
        for value in _candidates(getattr(_CONTEXT, f.name)):
            try:
                other = _CONTEXT.set(**{f.name: value})
                found = _effects(_CONTEXT, other, color_format, depth_format)
            except RenderStateError:
                continue  # a value WebGPU refuses here is no change xframe makes
            groups.setdefault(tuple(sorted(found)), []).append(_value_name(getattr(other, f.name)))
        groups.pop((), None)
        if not groups:
            out[f.name] = (OUTSIDE_MAPPING[f.name][0],) if f.name in OUTSIDE_MAPPING else ()
        elif len(groups) == 1:
            out[f.name] = next(iter(groups))
        else:
            for found, values in groups.items():
                out[f"{f.name}={', '.join(values)}"] = found
    return out


# --- clock and timing ----------------------------------------------------------------------------
def cpu_clock_mhz(path: str = "/proc/cpuinfo") -> tuple[float | None, str]:
    """(MHz, where it came from): the median of /proc/cpuinfo's "cpu MHz" lines (what the kernel,
    or a VM's hypervisor, reports; no cycle counter is read). None where there is none."""
    try:
        with open(path) as f:
            values = [float(v) for v in re.findall(r"^cpu MHz\s*:\s*([0-9.]+)", f.read(), re.MULTILINE)]
    except OSError:
        values = []
    if not values:
        return None, f"no 'cpu MHz' in {path}: cycles not given"
    return statistics.median(values), f"{path} 'cpu MHz' (median of {len(values)} cores)"


def _timed(call, args) -> int:
    """ns of `call(*a) for a in args` less the same loop with an empty body."""
    t0 = time.perf_counter_ns()
    for a in args:
        call(*a)
    t1 = time.perf_counter_ns()
    for a in args:
        pass
    return (t1 - t0) - (time.perf_counter_ns() - t1)


def _nothing():
    pass


def _alternate(a, b, n: int) -> list:
    return [a, b] * (n // 2) + [a] * (n % 2)


class _Rig:
    """The GPU objects the loops use: two targets (sRGB and plain view), depth-stencil, two of
    each buffer and bind group, pipelines through xframe's own state_pipeline and a private
    PipelineCache (the context's caches stay as they were)."""

    def __init__(self, ctx, repeats: int):
        import wgpu
        from xframe.gpu.pipelines import PipelineCache, state_pipeline
        from xframe.gpu.shaders import create_module, preprocess

        self.ctx, self.device, self.queue, self.repeats = ctx, ctx.device, ctx.queue, repeats
        self.wgpu, self.state_pipeline = wgpu, state_pipeline
        self.create_module, self.preprocess = create_module, preprocess
        d, U = ctx.device, wgpu.BufferUsage
        tex = {f: d.create_texture(label=f"api-cost-{f}", size=(SIZE, SIZE, 1), format=f,
                                   usage=wgpu.TextureUsage.RENDER_ATTACHMENT) for f in (COLOR, PLAIN)}
        self.views = {f: t.create_view() for f, t in tex.items()}
        self.depth = d.create_texture(label="api-cost-depth", size=(SIZE, SIZE, 1), format=DEPTH,
                                      usage=wgpu.TextureUsage.RENDER_ATTACHMENT).create_view()
        tri = np.zeros((3, layouts.VERTEX_STRIDE // 4), np.float32)
        self.vbs = [d.create_buffer_with_data(data=tri, usage=U.VERTEX) for _ in range(2)]
        self.ibs = [d.create_buffer_with_data(data=np.arange(3, dtype=np.uint32), usage=U.INDEX) for _ in range(2)]
        self.ubufs = [d.create_buffer(size=256, usage=U.UNIFORM | U.COPY_DST) for _ in range(2)]
        self.cache = PipelineCache(ctx)
        self.shim = SimpleNamespace(features=ctx.features, pipelines=self.cache)
        self.layout = self.cache.bind_group_layout("api-cost", [{
            "binding": 0, "visibility": wgpu.ShaderStage.VERTEX | wgpu.ShaderStage.FRAGMENT,
            "buffer": {"type": "uniform"}}])
        self.groups = [self.bind_group(u) for u in self.ubufs]
        self.params = d.create_buffer(size=layouts.RENDER_PARAMS.itemsize, usage=U.UNIFORM | U.COPY_DST)
        self.module = create_module(d, preprocess(SHADER, {"SALT": 0.0}))
        self.base = renderstate.base_state(COLOR)
        self.pipes = [self.pipeline(self.base), self.pipeline(self.base.set(ZFUNC="LESS"))]
        self._fence_src = d.create_buffer(size=4, usage=U.COPY_SRC)
        self._fence_dst = d.create_buffer(size=4, usage=U.COPY_DST | U.MAP_READ)
        self._salt = os.getpid() % 10_000 * 1000  # a new run's shaders are new code too

    def bind_group(self, buffer):
        return self.device.create_bind_group(layout=self.layout, entries=[
            {"binding": 0, "resource": {"buffer": buffer, "offset": 0, "size": 256}}])

    def pipeline(self, state, key="api-cost", module=None):
        module = module or self.module
        return self.state_pipeline(self.shim, key, lambda: module, state, COLOR, DEPTH, 1, [self.layout],
                                   [layouts.VERTEX_LAYOUT], label="api-cost")

    def begin(self, enc, fmt: str = COLOR):
        return enc.begin_render_pass(
            color_attachments=[{"view": self.views[fmt], "load_op": "load", "store_op": "store"}],
            depth_stencil_attachment={"view": self.depth, "depth_load_op": "load", "depth_store_op": "store",
                                      "stencil_load_op": "load", "stencil_store_op": "store"})

    def ready(self, rp, indexed: bool = True) -> None:
        """What a draw needs bound."""
        rp.set_pipeline(self.pipes[0])
        rp.set_bind_group(0, self.groups[0])
        rp.set_vertex_buffer(0, self.vbs[0])
        if indexed:
            rp.set_index_buffer(self.ibs[0], "uint32")

    def fence(self) -> None:
        """Wait for the queue (and let it free what write_* staged)."""
        enc = self.device.create_command_encoder()
        enc.copy_buffer_to_buffer(self._fence_src, 0, self._fence_dst, 0, 4)
        self.queue.submit([enc.finish()])
        self._fence_dst.map_sync(self.wgpu.MapMode.READ)
        self._fence_dst.unmap()

    def salt(self) -> float:
        self._salt += 1
        return float(self._salt)

    # --- the three kinds of loop: each returns per-repeat ns lists ------------------------------
    def in_pass(self, make, prepare=None):
        """make(rp) -> (call, args), timed inside a render pass; also end() + finish() against an
        empty pass with the same `prepare`: (loop ns, deferred ns) per repeat."""
        loops, deferred = [], []
        for _ in range(self.repeats):
            spans = []
            for body in (True, False):
                enc = self.device.create_command_encoder()
                rp = self.begin(enc)
                if prepare:
                    prepare(rp)
                if body:
                    call, args = make(rp)
                    loops.append(_timed(call, args))
                t0 = time.perf_counter_ns()
                rp.end()
                enc.finish()
                spans.append(time.perf_counter_ns() - t0)
            deferred.append(spans[0] - spans[1])
        return loops, deferred

    def outside(self, make, after=None):
        """make() -> (call, args), timed outside any pass; after(): untimed clean-up."""
        loops = []
        for _ in range(self.repeats):
            call, args = make()
            loops.append(_timed(call, args))
            if after:
                after()
        return loops

    def queued(self, make):
        """make() -> (call, args) of queue writes: (loop ns, deferred ns) per repeat, deferred
        being what the next submit takes beyond an empty queue's submit."""
        loops, deferred = [], []
        for _ in range(self.repeats):
            call, args = make()
            loops.append(_timed(call, args))
            spans = []
            for _pending in (True, False):
                t0 = time.perf_counter_ns()
                self.queue.submit([])
                spans.append(time.perf_counter_ns() - t0)
                self.fence()
            deferred.append(spans[0] - spans[1])
        return loops, deferred


def _rows(rig: _Rig, n: int) -> list[tuple]:
    """(call, group, detail, calls, loop ns, native ns or None, deferred ns or None) per row."""
    from wgpu.backends.wgpu_native._api import libf
    from wgpu.backends.wgpu_native._ffi import ffi, lib
    from wgpu.backends.wgpu_native._mappings import enummap

    whole, u32 = lib.WGPU_WHOLE_SIZE, enummap["IndexFormat.uint32"]
    p, g, vb, ib, q = rig.pipes, rig.groups, rig.vbs, rig.ibs, rig.queue
    few = max(2, n // 10)  # the calls that allocate, copy kilobytes or replay a bundle
    out = []

    def add(name, group, detail, calls, loops, native=None, deferred=None):
        out.append((name, group, detail, calls, loops, native, deferred))

    # floors: what any call from Python pays before it does anything
    for name, detail, call in (
            ("python call", "an empty Python function, no arguments", _nothing),
            ("cffi call", "wgpuGetVersion() straight through cffi: the smallest Python -> C crossing",
             lib.wgpuGetVersion),
            ("cffi call, checked", "the same through wgpu-py's error capture (every wgpu-py call has it)",
             libf.wgpuGetVersion)):
        add(name, "floor", detail, n, rig.outside(lambda c=call: (c, [()] * n)))

    # encoder calls inside one render pass: wgpu-py, the bare C function, the share of end()
    def encoder(name, detail, method, args, native, native_args, prepare=None, calls=n):
        loops, deferred = rig.in_pass(lambda rp: (getattr(rp, method), args), prepare)
        raw, _ = rig.in_pass(lambda rp: (native, native_args(rp._internal)), prepare)
        add(name, "encoder", detail, calls, loops, raw, deferred)

    def both(a, b, count=n):
        return _alternate(a, b, count)

    encoder("set_pipeline", "alternating between 2 cached pipelines", "set_pipeline",
            both((p[0],), (p[1],)), lib.wgpuRenderPassEncoderSetPipeline,
            lambda h: both((h, p[0]._internal), (h, p[1]._internal)))
    encoder("set_bind_group", "group 0, alternating between 2 bind groups (one uniform buffer each)",
            "set_bind_group", both((0, g[0]), (0, g[1])), lib.wgpuRenderPassEncoderSetBindGroup,
            lambda h: both((h, 0, g[0]._internal, 0, ffi.NULL), (h, 0, g[1]._internal, 0, ffi.NULL)))
    encoder("set_vertex_buffer", "slot 0, alternating between 2 buffers", "set_vertex_buffer",
            both((0, vb[0]), (0, vb[1])), lib.wgpuRenderPassEncoderSetVertexBuffer,
            lambda h: both((h, 0, vb[0]._internal, 0, whole), (h, 0, vb[1]._internal, 0, whole)))
    encoder("set_index_buffer", "uint32, alternating between 2 buffers", "set_index_buffer",
            both((ib[0], "uint32"), (ib[1], "uint32")), lib.wgpuRenderPassEncoderSetIndexBuffer,
            lambda h: both((h, ib[0]._internal, u32, 0, whole), (h, ib[1]._internal, u32, 0, whole)))
    encoder("draw", "3 vertices, nothing bound between draws", "draw", [(3, 1, 0, 0)] * n,
            lib.wgpuRenderPassEncoderDraw, lambda h: [(h, 3, 1, 0, 0)] * n,
            prepare=lambda rp: rig.ready(rp, indexed=False))
    encoder("draw_indexed", "3 indices, first_instance = the object slot (as xframe draws)",
            "draw_indexed", [(3, 1, 0, 0, k) for k in range(n)], lib.wgpuRenderPassEncoderDrawIndexed,
            lambda h: [(h, 3, 1, 0, 0, k) for k in range(n)], prepare=rig.ready)
    encoder("set_stencil_reference", "alternating 1, 2", "set_stencil_reference", both((1,), (2,)),
            lib.wgpuRenderPassEncoderSetStencilReference, lambda h: both((h, 1), (h, 2)))
    red, green = (1.0, 0.0, 0.0, 1.0), (0.0, 1.0, 0.0, 1.0)
    colors = [ffi.new("WGPUColor *", dict(zip("rgba", c))) for c in (red, green)]
    encoder("set_blend_constant", "alternating 2 colours", "set_blend_constant", both((red,), (green,)),
            lib.wgpuRenderPassEncoderSetBlendConstant, lambda h: both((h, colors[0]), (h, colors[1])))
    encoder("set_scissor_rect", "alternating 2 rectangles", "set_scissor_rect",
            both((0, 0, 8, 8), (4, 4, 8, 8)), lib.wgpuRenderPassEncoderSetScissorRect,
            lambda h: both((h, 0, 0, 8, 8), (h, 4, 4, 8, 8)))
    view_a, view_b = (0.0, 0.0, 8.0, 8.0, 0.0, 1.0), (4.0, 4.0, 8.0, 8.0, 0.0, 1.0)
    encoder("set_viewport", "alternating 2 rectangles", "set_viewport", both(view_a, view_b),
            lib.wgpuRenderPassEncoderSetViewport, lambda h: both((h, *view_a), (h, *view_b)))

    def record_bundle():
        enc = rig.device.create_render_bundle_encoder(color_formats=[COLOR], depth_stencil_format=DEPTH,
                                                      sample_count=1)
        rig.ready(enc)
        for k in range(BUNDLE_DRAWS):
            enc.draw_indexed(3, 1, 0, 0, k)
        return enc.finish()

    add("record bundle", "encoder", f"create_render_bundle_encoder, bind all, {BUNDLE_DRAWS} "
        "draw_indexed, finish", few, rig.outside(lambda: (record_bundle, [()] * few)))
    bundle = record_bundle()
    handles = ffi.new("WGPURenderBundle[]", [bundle._internal])
    encoder("execute_bundles", f"one bundle of {BUNDLE_DRAWS} draw_indexed a call", "execute_bundles",
            [([bundle],)] * few, lib.wgpuRenderPassEncoderExecuteBundles,
            lambda h: [(h, 1, handles)] * few, calls=few)
    enc = rig.device.create_command_encoder()
    add("begin_render_pass + end", "encoder", "colour + depth-stencil, alternating the target's sRGB "
        "and plain textures (a render target switch)", few,
        rig.outside(lambda: (lambda f: rig.begin(enc, f).end(), both((COLOR,), (PLAIN,), few))))
    enc.finish()

    # queue calls; after each loop a fence lets the queue free what they staged
    def queue(name, detail, call, args, native=None, native_args=None):
        loops, deferred = rig.queued(lambda: (call, args))
        raw = rig.outside(lambda: (native, native_args), rig.fence) if native else None
        add(name, "queue", detail, len(args), loops, raw, deferred)

    U = rig.wgpu.BufferUsage
    small, big = np.zeros(16, np.float32), np.zeros(16384, np.float32)
    big_buffer = rig.device.create_buffer(size=big.nbytes, usage=U.COPY_DST)
    big_n = max(1, n // 20)
    queue("write_buffer 64 B", "64 bytes into a uniform buffer (one matrix)", q.write_buffer,
          [(rig.ubufs[0], 0, small)] * n, lib.wgpuQueueWriteBuffer,
          [(q._internal, rig.ubufs[0]._internal, 0, ffi.from_buffer(small), small.nbytes)] * n)
    queue("write_buffer 64 KiB", "65,536 bytes into one buffer", q.write_buffer, [(big_buffer, 0, big)] * big_n,
          lib.wgpuQueueWriteBuffer, [(q._internal, big_buffer._internal, 0, ffi.from_buffer(big), big.nbytes)] * big_n)
    texture = rig.device.create_texture(size=(64, 64, 1), format="rgba8unorm",
                                        usage=rig.wgpu.TextureUsage.COPY_DST | rig.wgpu.TextureUsage.TEXTURE_BINDING)
    queue("write_texture", "64x64 RGBA8 (16 KiB), mip 0", q.write_texture,
          [({"texture": texture}, np.zeros((64, 64, 4), np.uint8), {"bytes_per_row": 256}, (64, 64, 1))] * few)
    # a command buffer submits once: each loop gets its own, encoded untimed
    add("submit", "queue", "one empty command buffer a submit", few, rig.outside(
        lambda: (q.submit, [([rig.device.create_command_encoder().finish()],) for _ in range(few)]), rig.fence))

    # creation; what was made is destroyed (untimed) after each loop
    made = []

    def create(name, detail, make, calls):
        def clean():
            for obj in made:
                getattr(obj, "destroy", _nothing)()
            made.clear()
        add(name, "device", detail, calls, rig.outside(make, clean))

    create("create_buffer", "4 KiB, uniform | copy-dst",
           lambda: (lambda: made.append(rig.device.create_buffer(size=4096, usage=U.UNIFORM | U.COPY_DST)),
                    [()] * few), few)
    create("create_bind_group", "one uniform buffer binding",
           lambda: (lambda: made.append(rig.bind_group(rig.ubufs[1])), [()] * few), few)
    misses = max(2, min(8, n // 250))
    sources = iter([[(rig.preprocess(SHADER, {"SALT": rig.salt()}),) for _ in range(misses)]
                    for _ in range(rig.repeats)])
    modules = []
    create("create_shader_module", "api_cost.wgsl with a new SALT: new code each time",
           lambda: (lambda src: modules.append(rig.create_module(rig.device, src)), next(sources)), misses)
    states = [rig.base.set(ZFUNC=f, CULLMODE=c) for f in D3DCMP for c in (1, 2, 3)]
    fresh = iter(modules)
    create("create_render_pipeline", "state_pipeline's cache miss: a state and a module it has not seen",
           lambda: (lambda s, m: rig.pipeline(s, ("miss", rig.salt()), m),
                    [(states[k % len(states)], next(fresh)) for k in range(misses)]), misses)

    # what a D3D9 state change becomes in xframe: the calls xframe makes for it
    add("RenderState.set", "xframe", "one state changed: a new frozen, validated RenderState", n,
        rig.outside(lambda: (lambda s, v: s.set(ZFUNC=v),
                             both((rig.base, D3DCMP.LESS), (rig.base, D3DCMP.GREATER)))))
    other = rig.base.set(ZFUNC="LESS")
    loops, deferred = rig.in_pass(lambda rp: (lambda s: rp.set_pipeline(rig.pipeline(s)),
                                              both((rig.base,), (other,))))
    add("state -> pipeline", "xframe", "state_pipeline (a cache hit: key, lookup) + set_pipeline", n,
        loops, None, deferred)
    fog = rig.base.set(FOGSTART=0.5)
    add("state -> uniform", "xframe", "uniform_values + write_buffer of RenderParams "
        f"({layouts.RENDER_PARAMS.itemsize} B)", n, rig.outside(lambda: (
            lambda s: q.write_buffer(rig.params, 0, renderstate.uniform_values(s).tobytes()),
            both((rig.base,), (fog,))), rig.fence))
    # states whose pipelines read both values (apply sets only what a pipeline reads)
    reads = rig.base.set(STENCILENABLE=True, ALPHABLENDENABLE=True, SRCBLEND="BLENDFACTOR")
    stencil = reads.set(STENCILREF=1)
    loops, deferred = rig.in_pass(lambda rp: (lambda s: renderstate.dynamic_state(s).apply(rp),
                                              both((reads,), (stencil,))))
    add("state -> dynamic", "xframe", "dynamic_state + apply: set_stencil_reference and set_blend_constant",
        n, loops, None, deferred)
    return out


def measure(ctx, n: int = DEFAULT_N, repeats: int = REPEATS) -> dict:
    """The api-cost record (module docstring) for `n` calls a loop, `repeats` loops a row."""
    from xframe.gpu.context import driver_description

    rig = _Rig(ctx, repeats)
    mhz, source = cpu_clock_mhz()
    equivalents: dict[str, list] = {}
    for call, row in D3D9_EQUIVALENT.items():
        equivalents.setdefault(row, []).append({"call": call, "cycles": list(D3D9_CYCLES[call])})

    def us(values, calls):
        return None if values is None else round(statistics.median(values) / calls / 1e3, 4)

    def cycles(micro):
        return None if micro is None or mhz is None else round(micro * mhz)

    rows = []
    for call, group, detail, calls, loops, native, deferred in _rows(rig, n):
        per = us(loops, calls)
        rows.append({"call": call, "group": group, "detail": detail, "calls": calls, "us": per,
                     "cycles": cycles(per), "native_us": us(native, calls), "deferred_us": us(deferred, calls),
                     "d3d9": equivalents.get(call, [])})
    bundle = next(r for r in rows if r["call"] == "execute_bundles")
    rows.append({"call": "bundle draw", "group": "encoder", "calls": bundle["calls"] * BUNDLE_DRAWS,
                 "detail": f"one draw_indexed inside execute_bundles: its cost over {BUNDLE_DRAWS}",
                 "us": round(bundle["us"] / BUNDLE_DRAWS, 6), "cycles": cycles(bundle["us"] / BUNDLE_DRAWS),
                 "native_us": None, "deferred_us": round(bundle["deferred_us"] / BUNDLE_DRAWS, 6), "d3d9": []})
    by_name = {r["call"]: r for r in rows}
    states = []
    for name, becomes in state_mapping().items():
        field = name.partition("=")[0]
        via = sorted({PATHS[b] for b in becomes if PATHS[b]})
        total = round(sum(by_name[v]["us"] for v in via), 4) if via else None
        states.append({"state": name, "becomes": list(becomes), "via": via, "us": total, "cycles": cycles(total),
                       "d3d9_cycles": list(D3D9_CYCLES[field]) if field in D3D9_CYCLES else None,
                       "note": OUTSIDE_MAPPING[field][1] if field in OUTSIDE_MAPPING else ""})
    return {"scenario": "api-cost", "n": n, "repeats": repeats, "clock_mhz": mhz, "clock_source": source,
            "adapter": ctx.describe(), "driver": driver_description(ctx.adapter), "rows": rows, "states": states}


def _num(v, fmt=".3f") -> str:
    return "-" if v is None else format(v, fmt)


def table(record: dict) -> str:
    """The record as two plain-text tables: the calls, then the render states."""
    lines = [f"{'call':<26}{'us':>9}{'cycles':>9}{'native us':>11}{'deferred us':>13}  D3D9 (cycles)"]
    for r in record["rows"]:
        d3d9 = ", ".join(f"{e['call']} {e['cycles'][0]}-{e['cycles'][1]}" for e in r["d3d9"])
        lines.append(f"{r['call']:<26}{_num(r['us']):>9}{_num(r['cycles'], 'd'):>9}{_num(r['native_us']):>11}"
                     f"{_num(r['deferred_us']):>13}  {d3d9}")
    lines += ["", f"{'render state':<22}{'becomes':<30}{'us':>9}{'cycles':>9}  D3D9 cycles"]
    for s in record["states"]:
        d3d9 = "-" if s["d3d9_cycles"] is None else f"{s['d3d9_cycles'][0]}-{s['d3d9_cycles'][1]}"
        lines.append(f"{s['state']:<22}{' + '.join(s['becomes']):<30}{_num(s['us']):>9}"
                     f"{_num(s['cycles'], 'd'):>9}  {d3d9}")
    clock = "no clock" if record["clock_mhz"] is None else f"{record['clock_mhz']:.0f} MHz ({record['clock_source']})"
    lines.append(f"n={record['n']}, median of {record['repeats']}; cycles at {clock}")
    return "\n".join(lines)
