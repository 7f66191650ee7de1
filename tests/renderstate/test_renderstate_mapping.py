"""D3D9 states -> WebGPU pipeline fields, shader defines, dynamic state and uniforms (no GPU)."""
from __future__ import annotations

import numpy as np
import pytest
from xframe import layouts
from xframe.renderstate import (
    D3DBLEND,
    D3DCMP,
    D3DSTENCILOP,
    RenderState,
    RenderStateError,
    dynamic_state,
    pipeline_descriptor_parts,
    shader_defines,
    uniform_values,
)

COLOR, DEPTH = "rgba8unorm", "depth24plus-stencil8"


def parts(state, color=COLOR, depth=DEPTH, samples=1, **kw):
    return pipeline_descriptor_parts(state, color, depth, samples, **kw)


def test_defaults_map_to_webgpu():
    p = parts(RenderState())
    assert p["primitive"] == {"topology": "triangle-list", "front_face": "cw", "cull_mode": "back"}
    assert p["multisample"] == {"count": 1, "mask": 0xFFFFFFFF, "alpha_to_coverage_enabled": False}
    assert p["color_target"] == {"format": COLOR, "blend": None, "write_mask": 0xF}
    ds = p["depth_stencil"]
    assert (ds["depth_write_enabled"], ds["depth_compare"], ds["depth_bias"]) == (True, "less-equal", 0)
    off = {"compare": "always", "fail_op": "keep", "depth_fail_op": "keep", "pass_op": "keep"}
    assert ds["stencil_front"] == ds["stencil_back"] == off


@pytest.mark.parametrize("cull, webgpu", [("NONE", "none"), ("CW", "front"), ("CCW", "back")])
def test_cull_modes_with_clockwise_front_faces(cull, webgpu):
    # D3D fronts are clockwise: CULL_CCW culls counter-clockwise faces, i.e. WebGPU's back faces
    assert parts(RenderState(CULLMODE=cull))["primitive"]["cull_mode"] == webgpu


@pytest.mark.parametrize("func, webgpu", [
    ("NEVER", "never"), ("LESS", "less"), ("EQUAL", "equal"), ("LESSEQUAL", "less-equal"),
    ("GREATER", "greater"), ("NOTEQUAL", "not-equal"), ("GREATEREQUAL", "greater-equal"),
    ("ALWAYS", "always")])
def test_compare_functions(func, webgpu):
    p = parts(RenderState(ZFUNC=func, STENCILENABLE=True, STENCILFUNC=func))
    assert p["depth_stencil"]["depth_compare"] == webgpu
    assert p["depth_stencil"]["stencil_front"]["compare"] == webgpu


def test_zenable_false_means_no_test_no_write_no_bias():
    s = RenderState(ZENABLE=False, ZWRITEENABLE=True, ZFUNC="LESS", DEPTHBIAS=0.01)
    ds = parts(s)["depth_stencil"]
    assert (ds["depth_compare"], ds["depth_write_enabled"], ds["depth_bias"]) == ("always", False, 0)


def test_zwriteenable_false_keeps_the_test():
    ds = parts(RenderState(ZWRITEENABLE=False))["depth_stencil"]
    assert (ds["depth_compare"], ds["depth_write_enabled"]) == ("less-equal", False)


@pytest.mark.parametrize("op, webgpu", [
    ("KEEP", "keep"), ("ZERO", "zero"), ("REPLACE", "replace"), ("INCRSAT", "increment-clamp"),
    ("DECRSAT", "decrement-clamp"), ("INVERT", "invert"), ("INCR", "increment-wrap"),
    ("DECR", "decrement-wrap")])
def test_stencil_ops(op, webgpu):
    s = RenderState(STENCILENABLE=True, STENCILPASS=op, STENCILFAIL=op, STENCILZFAIL=op)
    face = parts(s)["depth_stencil"]["stencil_front"]
    assert face == {"compare": "always", "fail_op": webgpu, "depth_fail_op": webgpu, "pass_op": webgpu}


def test_stencil_faces_differ_per_op_and_masks_keep_their_low_byte():
    s = RenderState(STENCILENABLE=True, STENCILFUNC="EQUAL", STENCILFAIL="ZERO", STENCILZFAIL="INCR",
                    STENCILPASS="REPLACE", STENCILMASK=0xFFFF0F0F, STENCILWRITEMASK=0x1F0)
    ds = parts(s)["depth_stencil"]
    assert ds["stencil_front"] == ds["stencil_back"] == {
        "compare": "equal", "fail_op": "zero", "depth_fail_op": "increment-wrap", "pass_op": "replace"}
    assert (ds["stencil_read_mask"], ds["stencil_write_mask"]) == (0x0F, 0xF0)


def test_blend_factors_and_ops():
    s = RenderState(ALPHABLENDENABLE=True, SRCBLEND="SRCALPHA", DESTBLEND="INVSRCALPHA",
                    BLENDOP="REVSUBTRACT")
    comp = {"operation": "reverse-subtract", "src_factor": "src-alpha",
            "dst_factor": "one-minus-src-alpha"}
    assert parts(s)["color_target"]["blend"] == {"color": comp, "alpha": comp}


@pytest.mark.parametrize("d3d, webgpu", [
    ("ZERO", "zero"), ("ONE", "one"), ("SRCCOLOR", "src"), ("INVSRCCOLOR", "one-minus-src"),
    ("SRCALPHA", "src-alpha"), ("INVSRCALPHA", "one-minus-src-alpha"), ("DESTALPHA", "dst-alpha"),
    ("INVDESTALPHA", "one-minus-dst-alpha"), ("DESTCOLOR", "dst"), ("INVDESTCOLOR", "one-minus-dst"),
    ("SRCALPHASAT", "src-alpha-saturated"), ("BLENDFACTOR", "constant"),
    ("INVBLENDFACTOR", "one-minus-constant")])
def test_each_blend_factor_on_both_sides(d3d, webgpu):
    s = RenderState(ALPHABLENDENABLE=True, SRCBLEND=d3d, DESTBLEND=d3d)
    blend = parts(s)["color_target"]["blend"]["color"]
    assert (blend["src_factor"], blend["dst_factor"]) == (webgpu, webgpu)


@pytest.mark.parametrize("src, factors", [
    ("BOTHSRCALPHA", ("src-alpha", "one-minus-src-alpha")),
    ("BOTHINVSRCALPHA", ("one-minus-src-alpha", "src-alpha"))])
def test_both_factors_override_destblend(src, factors):
    s = RenderState(ALPHABLENDENABLE=True, SRCBLEND=src, DESTBLEND="DESTCOLOR")
    blend = parts(s)["color_target"]["blend"]["alpha"]
    assert (blend["src_factor"], blend["dst_factor"]) == factors


@pytest.mark.parametrize("op", ["MIN", "MAX"])
def test_min_max_ignore_factors_as_in_d3d9(op):
    s = RenderState(ALPHABLENDENABLE=True, SRCBLEND="SRCALPHA", DESTBLEND="INVSRCALPHA", BLENDOP=op)
    assert parts(s)["color_target"]["blend"]["color"] == {
        "operation": op.lower(), "src_factor": "one", "dst_factor": "one"}


def test_color_write_enable_bits_are_webgpus():
    # D3DCOLORWRITEENABLE_RED 1, GREEN 2, BLUE 4, ALPHA 8 == wgpu.ColorWrite bits
    assert parts(RenderState(COLORWRITEENABLE=0b1010))["color_target"]["write_mask"] == 0b1010


@pytest.mark.parametrize("depth, bias, units", [
    ("depth24plus-stencil8", 1 / 2 ** 24, 1), ("depth24plus", 0.001, 16777),
    ("depth24plus", -0.00002, -336), ("depth16unorm", 0.001, 66), ("depth32float", 0.0005, 8389)])
def test_depth_bias_in_format_units(depth, bias, units):
    ds = parts(RenderState(DEPTHBIAS=bias, SLOPESCALEDEPTHBIAS=1.5), depth=depth)["depth_stencil"]
    assert (ds["depth_bias"], ds["depth_bias_slope_scale"], ds["depth_bias_clamp"]) == (units, 1.5, 0.0)


def test_depth_bias_overflow_is_refused():
    with pytest.raises(RenderStateError, match="DEPTHBIAS=200.0"):
        parts(RenderState(DEPTHBIAS=200.0))


def test_srgb_write_renders_through_the_srgb_view():
    assert parts(RenderState(SRGBWRITEENABLE=True))["color_target"]["format"] == "rgba8unorm-srgb"
    assert parts(RenderState(SRGBWRITEENABLE=True), color="bgra8unorm-srgb")["color_target"]["format"] \
        == "bgra8unorm-srgb"


def test_no_depth_format_gives_no_depth_stencil():
    assert parts(RenderState(ZENABLE=False), depth=None)["depth_stencil"] is None


def test_multisample_count_passes_through():
    assert parts(RenderState(), samples=4)["multisample"]["count"] == 4
    assert parts(RenderState(MULTISAMPLEANTIALIAS=False), samples=1)["multisample"]["count"] == 1


def test_parts_are_fresh_dicts():
    # wgpu-py pops keys out of `primitive`: callers must never share one dict between pipelines
    a, b = parts(RenderState()), parts(RenderState())
    assert a == b and a["primitive"] is not b["primitive"]


# --- shader defines ---------------------------------------------------------------------------
def test_default_defines():
    assert shader_defines(RenderState()) == {"FOG_MODE": "none"}


@pytest.mark.parametrize("func", [f.name for f in D3DCMP if f is not D3DCMP.ALWAYS])
def test_alpha_test_define_names_the_compare(func):
    assert shader_defines(RenderState(ALPHATESTENABLE=True, ALPHAFUNC=func))["ALPHA_TEST"] == func


def test_alpha_test_off_or_always_has_no_variant():
    assert "ALPHA_TEST" not in shader_defines(RenderState(ALPHATESTENABLE=False, ALPHAFUNC="GREATER"))
    assert "ALPHA_TEST" not in shader_defines(RenderState(ALPHATESTENABLE=True, ALPHAFUNC="ALWAYS"))


@pytest.mark.parametrize("table, vertex, range_fog, expected", [
    ("NONE", "NONE", True, {"FOG_MODE": "none"}),
    ("LINEAR", "NONE", False, {"FOG_MODE": "linear"}),
    ("EXP", "LINEAR", True, {"FOG_MODE": "exp"}),  # table wins; range fog is vertex-only
    ("NONE", "EXP2", False, {"FOG_MODE": "exp2", "FOG_VERTEX": 1}),
    ("NONE", "EXP2", True, {"FOG_MODE": "exp2", "FOG_VERTEX": 1, "FOG_RANGE": 1}),
    ("NONE", "LINEAR", True, {"FOG_MODE": "linear", "FOG_VERTEX": 1, "FOG_RANGE": 1}),
])
def test_fog_defines(table, vertex, range_fog, expected):
    s = RenderState(FOGENABLE=True, FOGTABLEMODE=table, FOGVERTEXMODE=vertex, RANGEFOGENABLE=range_fog)
    assert shader_defines(s) == expected


def test_fogenable_false_means_no_fog():
    s = RenderState(FOGENABLE=False, FOGTABLEMODE="LINEAR", FOGVERTEXMODE="EXP", RANGEFOGENABLE=True)
    assert shader_defines(s) == {"FOG_MODE": "none"}


@pytest.mark.parametrize("mask, count", [(0, None), (0b1, 1), (0b101, 2), (0x3F, 6)])
def test_clip_planes_count(mask, count):
    assert shader_defines(RenderState(CLIPPLANEENABLE=mask)).get("CLIP_PLANES") == count


# --- dynamic state and uniforms ------------------------------------------------------------------
def test_dynamic_state():
    d = dynamic_state(RenderState(STENCILREF=0x1234, BLENDFACTOR=0x80FF4000))
    assert d.stencil_reference == 0x34  # the low byte: WebGPU stencil is 8-bit
    assert d.blend_constant == (1.0, 0x40 / 255, 0.0, 0x80 / 255)  # 0xAARRGGBB -> (r, g, b, a)


def test_dynamic_state_applies_to_a_pass():
    calls = []

    class FakePass:
        def set_stencil_reference(self, ref):
            calls.append(("ref", ref))

        def set_blend_constant(self, color):
            calls.append(("blend", color))

    dynamic_state(RenderState(STENCILENABLE=True, STENCILREF=7, ALPHABLENDENABLE=True, SRCBLEND="BLENDFACTOR",
                              DESTBLEND="INVBLENDFACTOR")).apply(FakePass())
    assert calls == [("ref", 7), ("blend", (1.0, 1.0, 1.0, 1.0))]
    calls.clear()  # neither read by the pipeline: neither set
    dynamic_state(RenderState(STENCILREF=7, ALPHABLENDENABLE=True, SRCBLEND="SRCALPHA")).apply(FakePass())
    assert calls == []
    dynamic_state(RenderState(ALPHABLENDENABLE=True, SRCBLEND="ONE", DESTBLEND="BLENDFACTOR")).apply(FakePass())
    assert calls == [("blend", (1.0, 1.0, 1.0, 1.0))]


def test_uniform_values():
    u = uniform_values(RenderState(ALPHAREF=0x80, FOGCOLOR=0x40FF8000, FOGSTART=2.0, FOGEND=30.0,
                                   FOGDENSITY=0.25))
    assert u.dtype == layouts.RENDER_PARAMS and u.shape == ()
    # sRGB bytes -> linear: 0xFF -> 1, 0x80 -> 0.2158605 (the sRGB curve), 0x00 -> 0; alpha linear
    np.testing.assert_allclose(u["fog_color"], [1.0, 0.2158605, 0.0, 0x40 / 255], rtol=1e-6)
    assert (u["fog_start"], u["fog_end"], u["fog_density"]) == (2.0, 30.0, 0.25)
    assert u["alpha_ref"] == np.float32(128 / 255)


def test_linear_fog_with_start_equal_end_is_refused():
    s = RenderState(FOGENABLE=True, FOGTABLEMODE="LINEAR", FOGSTART=5.0, FOGEND=5.0)
    with pytest.raises(RenderStateError, match="FOGSTART=FOGEND=5.0"):
        uniform_values(s)
    uniform_values(s.set(FOGTABLEMODE="EXP"))  # only the linear formula divides by end - start


def test_d3d_enum_values_are_d3d9types():
    # DWORDs from state blocks and .fx files must mean what d3d9types.h says
    assert (D3DCMP.LESSEQUAL, D3DBLEND.INVBLENDFACTOR, D3DSTENCILOP.DECR) == (4, 15, 8)
