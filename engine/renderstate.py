"""D3D9 render states, the engine's one render-state vocabulary, mapped onto WebGPU.

`RenderState` holds D3DRS_* values with D3D9's documented defaults. The mapping functions turn
it into plain dicts in the form wgpu-py 0.32's `device.create_render_pipeline` takes, shader
variant defines, dynamic pass state and the RenderParams uniform (xframe.layouts). No wgpu
import: keys and descriptors can be built and tested without a GPU. docs/render-states.md has
the full table and every refusal.
"""
from __future__ import annotations

import difflib
import functools
import math
from dataclasses import dataclass, fields, replace
from enum import IntEnum

import numpy as np
from xframe import layouts
from xframe.errors import InputError
from xframe.texels import srgb_to_linear


class RenderStateError(InputError):
    """A render state or a combination WebGPU cannot express; the message names the states."""


# D3D9 enums with their d3d9types.h values, so DWORDs from state blocks or .fx files also work
class D3DCMP(IntEnum):
    NEVER = 1
    LESS = 2
    EQUAL = 3
    LESSEQUAL = 4
    GREATER = 5
    NOTEQUAL = 6
    GREATEREQUAL = 7
    ALWAYS = 8


class D3DBLEND(IntEnum):
    ZERO = 1
    ONE = 2
    SRCCOLOR = 3
    INVSRCCOLOR = 4
    SRCALPHA = 5
    INVSRCALPHA = 6
    DESTALPHA = 7
    INVDESTALPHA = 8
    DESTCOLOR = 9
    INVDESTCOLOR = 10
    SRCALPHASAT = 11
    BOTHSRCALPHA = 12
    BOTHINVSRCALPHA = 13
    BLENDFACTOR = 14
    INVBLENDFACTOR = 15


class D3DBLENDOP(IntEnum):
    ADD = 1
    SUBTRACT = 2
    REVSUBTRACT = 3
    MIN = 4
    MAX = 5


class D3DSTENCILOP(IntEnum):
    KEEP = 1
    ZERO = 2
    REPLACE = 3
    INCRSAT = 4
    DECRSAT = 5
    INVERT = 6
    INCR = 7
    DECR = 8


class D3DFOG(IntEnum):
    NONE = 0
    EXP = 1
    EXP2 = 2
    LINEAR = 3


class D3DCULL(IntEnum):
    NONE = 1
    CW = 2
    CCW = 3


class D3DFILL(IntEnum):
    POINT = 1
    WIREFRAME = 2
    SOLID = 3


class D3DZB(IntEnum):
    FALSE = 0
    TRUE = 1  # a Z buffer: depth z/w from the projection, LESS is nearer, cleared to 1
    USEW = 2  # a W buffer: depth linear in view-space w between the near and far planes
    # not a D3D9 value: xframe's reversed Z (depth 1 - z, nearer is GREATER, cleared to 0) in the
    # same vocabulary, so one state says how the frame's depth buffer is kept (xframe.depth)
    REVERSED = 3


# --- values --------------------------------------------------------------------------------------
def _show(value) -> str:
    big = isinstance(value, int) and not isinstance(value, bool) and value > 0xFF
    return f"0x{value:X}" if big else repr(value)  # masks and colours read best in hex


def _enum(cls, exclude=()):
    prefix = f"D3D{cls.__name__[3:]}_"

    def norm(name, value):
        member = None
        if isinstance(value, cls):
            member = value
        elif isinstance(value, str):
            key = value.strip().upper()
            member = cls.__members__.get(key.removeprefix(prefix))
        elif isinstance(value, int) and not isinstance(value, bool):
            member = cls._value2member_map_.get(value)
        if member is None or member in exclude:
            allowed = ", ".join(m.name for m in cls if m not in exclude)
            raise RenderStateError(f"{name}={_show(value)}: not a {cls.__name__} value ({allowed})")
        return member
    return norm


def _bool(name, value):
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, int) and value in (0, 1):
        return bool(value)
    if isinstance(value, str) and value.strip().upper() in ("TRUE", "FALSE"):
        return value.strip().upper() == "TRUE"
    raise RenderStateError(f"{name}={_show(value)}: expected TRUE or FALSE")


def _zenable(name, value):
    if isinstance(value, (bool, np.bool_)):
        return D3DZB.TRUE if value else D3DZB.FALSE
    return _enum(D3DZB)(name, value)


def _dword(maximum):
    def norm(name, value):
        integer = isinstance(value, (int, np.integer)) and not isinstance(value, bool)
        if not integer or not 0 <= value <= maximum:
            raise RenderStateError(f"{name}={_show(value)}: expected an integer 0..0x{maximum:X}")
        return int(value)
    return norm


def _float(lo=-math.inf, hi=math.inf):
    def norm(name, value):
        if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)) \
                or not math.isfinite(value) or not lo <= value <= hi:
            span = "a finite number" if math.isinf(lo) else f"a number in [{lo}, {hi}]"
            raise RenderStateError(f"{name}={_show(value)}: expected {span}")
        return float(value)
    return norm


def _planes(name, value):
    """Up to 6 planes (a, b, c, d), world space; stored as exactly 6 (missing ones are zero)."""
    try:
        planes = [tuple(float(c) for c in p) for p in value]
    except (TypeError, ValueError):
        raise RenderStateError(f"{name}={_show(value)}: expected up to 6 planes (a, b, c, d)") from None
    if len(planes) > MAX_CLIP_PLANES or any(len(p) != 4 or not all(map(math.isfinite, p)) for p in planes):
        raise RenderStateError(f"{name}={_show(value)}: expected up to 6 planes of 4 finite numbers")
    return tuple(planes) + ((0.0, 0.0, 0.0, 0.0),) * (MAX_CLIP_PLANES - len(planes))


MAX_CLIP_PLANES = 6  # D3DMAXUSERCLIPPLANES
_CMPV, _OPV, _FOGV = _enum(D3DCMP), _enum(D3DSTENCILOP), _enum(D3DFOG)
_RULES = {
    "ZENABLE": _zenable, "ZWRITEENABLE": _bool, "ZFUNC": _CMPV, "CULLMODE": _enum(D3DCULL),
    "FILLMODE": _enum(D3DFILL),
    "ALPHABLENDENABLE": _bool, "SRCBLEND": _enum(D3DBLEND),
    # D3D9 documents BOTH(INV)SRCALPHA for SRCBLEND only: it sets both factors at once
    "DESTBLEND": _enum(D3DBLEND, exclude=(D3DBLEND.BOTHSRCALPHA, D3DBLEND.BOTHINVSRCALPHA)),
    "BLENDOP": _enum(D3DBLENDOP), "BLENDFACTOR": _dword(0xFFFFFFFF),
    "ALPHATESTENABLE": _bool, "ALPHAREF": _dword(0xFF), "ALPHAFUNC": _CMPV,
    "STENCILENABLE": _bool, "STENCILFUNC": _CMPV, "STENCILREF": _dword(0xFFFFFFFF),
    "STENCILMASK": _dword(0xFFFFFFFF), "STENCILWRITEMASK": _dword(0xFFFFFFFF),
    "STENCILPASS": _OPV, "STENCILFAIL": _OPV, "STENCILZFAIL": _OPV,
    "COLORWRITEENABLE": _dword(0xF),
    "FOGENABLE": _bool, "FOGCOLOR": _dword(0xFFFFFFFF),
    "FOGTABLEMODE": _FOGV, "FOGVERTEXMODE": _FOGV,
    "FOGSTART": _float(), "FOGEND": _float(), "FOGDENSITY": _float(0.0, 1.0),
    "RANGEFOGENABLE": _bool,
    "SRGBWRITEENABLE": _bool, "MULTISAMPLEANTIALIAS": _bool,
    "SRGBTEXTURE": _bool,  # D3DSAMP_SRGBTEXTURE of stage 0: a sampler state in D3D9
    "DEPTHBIAS": _float(), "SLOPESCALEDEPTHBIAS": _float(),
    "CLIPPLANEENABLE": _dword(0x3F),  # D3DCLIPPLANE0..5
    "CLIPPLANES": _planes,  # what IDirect3DDevice9::SetClipPlane sets: not a D3DRS state in D3D9
}


@dataclass(frozen=True)
class RenderState:
    """D3DRS_* values; the defaults are D3D9's documented ones (D3DRENDERSTATETYPE).

    Build with D3D names: `RenderState().set(ZENABLE=True, SRCBLEND="SRCALPHA")`; enum states take
    a member, its value or its name with or without the D3DBLEND_-style prefix.
    """

    ZENABLE: D3DZB = D3DZB.TRUE  # D3D9's default with an auto depth buffer, which targets have
    ZWRITEENABLE: bool = True
    ZFUNC: D3DCMP = D3DCMP.LESSEQUAL
    CULLMODE: D3DCULL = D3DCULL.CCW
    FILLMODE: D3DFILL = D3DFILL.SOLID  # WIREFRAME, POINT: the rasteriser's polygon mode
    ALPHABLENDENABLE: bool = False
    SRCBLEND: D3DBLEND = D3DBLEND.ONE
    DESTBLEND: D3DBLEND = D3DBLEND.ZERO
    BLENDOP: D3DBLENDOP = D3DBLENDOP.ADD
    BLENDFACTOR: int = 0xFFFFFFFF  # D3DCOLOR for D3DBLEND_(INV)BLENDFACTOR
    ALPHATESTENABLE: bool = False
    ALPHAREF: int = 0
    ALPHAFUNC: D3DCMP = D3DCMP.ALWAYS
    STENCILENABLE: bool = False
    STENCILFUNC: D3DCMP = D3DCMP.ALWAYS
    STENCILREF: int = 0
    STENCILMASK: int = 0xFFFFFFFF
    STENCILWRITEMASK: int = 0xFFFFFFFF
    STENCILPASS: D3DSTENCILOP = D3DSTENCILOP.KEEP
    STENCILFAIL: D3DSTENCILOP = D3DSTENCILOP.KEEP
    STENCILZFAIL: D3DSTENCILOP = D3DSTENCILOP.KEEP
    COLORWRITEENABLE: int = 0xF
    FOGENABLE: bool = False
    FOGCOLOR: int = 0  # D3DCOLOR 0xAARRGGBB, sRGB-encoded like every colour of that era
    FOGTABLEMODE: D3DFOG = D3DFOG.NONE
    FOGVERTEXMODE: D3DFOG = D3DFOG.NONE
    FOGSTART: float = 0.0
    FOGEND: float = 1.0
    FOGDENSITY: float = 1.0
    RANGEFOGENABLE: bool = False
    SRGBWRITEENABLE: bool = False  # TRUE: writes go through the target's -srgb view (encoded)
    MULTISAMPLEANTIALIAS: bool = True
    # D3DSAMP_SRGBTEXTURE, the sampler state of stage 0 (every material's texture is stage 0):
    # TRUE decodes a colour texture to linear light on read, FALSE reads its bytes as they are
    SRGBTEXTURE: bool = False
    DEPTHBIAS: float = 0.0
    SLOPESCALEDEPTHBIAS: float = 0.0
    CLIPPLANEENABLE: int = 0
    # SetClipPlane's planes, world space as in the fixed-function pipeline: a point p is kept
    # where a*x + b*y + c*z + d >= 0. A uniform, so changing them never changes the pipeline.
    CLIPPLANES: tuple = ()

    def __post_init__(self):
        for f in fields(self):
            object.__setattr__(self, f.name, _RULES[f.name](f.name, getattr(self, f.name)))

    def set(self, **states) -> RenderState:
        """A copy with `states` changed (names as in D3D9, with or without D3DRS_)."""
        changes = {}
        for name, value in states.items():
            key = name.removeprefix("D3DRS_").removeprefix("D3DSAMP_")
            if key not in _RULES:
                near = difflib.get_close_matches(key, _RULES, n=1)
                hint = f" (did you mean {near[0]}?)" if near else ""
                raise RenderStateError(f"{name}={_show(value)}: unknown render state{hint}")
            changes[key] = value
        return replace(self, **changes)



# --- WebGPU vocabulary ---------------------------------------------------------------------------
_CMP = {D3DCMP.NEVER: "never", D3DCMP.LESS: "less", D3DCMP.EQUAL: "equal",
        D3DCMP.LESSEQUAL: "less-equal", D3DCMP.GREATER: "greater", D3DCMP.NOTEQUAL: "not-equal",
        D3DCMP.GREATEREQUAL: "greater-equal", D3DCMP.ALWAYS: "always"}
_BLEND = {D3DBLEND.ZERO: "zero", D3DBLEND.ONE: "one", D3DBLEND.SRCCOLOR: "src",
          D3DBLEND.INVSRCCOLOR: "one-minus-src", D3DBLEND.SRCALPHA: "src-alpha",
          D3DBLEND.INVSRCALPHA: "one-minus-src-alpha", D3DBLEND.DESTALPHA: "dst-alpha",
          D3DBLEND.INVDESTALPHA: "one-minus-dst-alpha", D3DBLEND.DESTCOLOR: "dst",
          D3DBLEND.INVDESTCOLOR: "one-minus-dst", D3DBLEND.SRCALPHASAT: "src-alpha-saturated",
          D3DBLEND.BLENDFACTOR: "constant", D3DBLEND.INVBLENDFACTOR: "one-minus-constant"}
_BOTH = {D3DBLEND.BOTHSRCALPHA: ("src-alpha", "one-minus-src-alpha"),
         D3DBLEND.BOTHINVSRCALPHA: ("one-minus-src-alpha", "src-alpha")}
_BLENDOP = {D3DBLENDOP.ADD: "add", D3DBLENDOP.SUBTRACT: "subtract",
            D3DBLENDOP.REVSUBTRACT: "reverse-subtract", D3DBLENDOP.MIN: "min",
            D3DBLENDOP.MAX: "max"}
_STENCILOP = {D3DSTENCILOP.KEEP: "keep", D3DSTENCILOP.ZERO: "zero", D3DSTENCILOP.REPLACE: "replace",
              D3DSTENCILOP.INCRSAT: "increment-clamp", D3DSTENCILOP.DECRSAT: "decrement-clamp",
              D3DSTENCILOP.INVERT: "invert", D3DSTENCILOP.INCR: "increment-wrap",
              D3DSTENCILOP.DECR: "decrement-wrap"}
# D3D front faces are clockwise (DESIGN): D3DCULL_CCW, the default, culls the back faces
FRONT_FACE = "cw"
_CULL = {D3DCULL.NONE: "none", D3DCULL.CW: "front", D3DCULL.CCW: "back"}
# D3DRS_FILLMODE: wgpu-native's polygon mode (its enum names), each behind a native device feature
_POLYGON_MODE = {D3DFILL.WIREFRAME: ("Line", "polygon-mode-line"), D3DFILL.POINT: ("Point", "polygon-mode-point")}

# depth format -> (has depth, has stencil, depth-bias units per 1.0 of depth)
# Float depth has no fixed unit (the step is 2^(exponent(z) - 23)); 2^24 makes DEPTHBIAS exact for
# z in [0.5, 1), where perspective depth mostly lies, and matches depth24plus (itself often float).
DEPTH_FORMATS = {
    "stencil8": (False, True, 0),
    "depth16unorm": (True, False, 2 ** 16),
    "depth24plus": (True, False, 2 ** 24),
    "depth24plus-stencil8": (True, True, 2 ** 24),
    "depth32float": (True, False, 2 ** 24),
    "depth32float-stencil8": (True, True, 2 ** 24),
}
_SRGB_VIEWS = {"rgba8unorm": "rgba8unorm-srgb", "bgra8unorm": "bgra8unorm-srgb"}
_STENCIL_BITS = 0xFF  # WebGPU stencil is 8-bit; D3D's 32-bit masks and ref keep their low byte
_I32 = 2 ** 31


def _blendable(color_format: str, features) -> bool:
    if color_format.endswith(("uint", "sint")):
        return False
    return "32float" not in color_format or "float32-blendable" in features


def _srgb_format(color_format: str) -> str | None:
    return color_format if color_format.endswith("-srgb") else _SRGB_VIEWS.get(color_format)


def linear_format(color_format: str) -> str:
    """The view of `color_format`'s texture that stores values unchanged (rgba8unorm-srgb ->
    rgba8unorm); a format without an sRGB twin is its own."""
    return color_format.removesuffix("-srgb")


def target_format(state: RenderState, color_format: str) -> str:
    """The view a pass attaches under `state` (D3DRS_SRGBWRITEENABLE): the target's -srgb view,
    which encodes the shader's linear values on write, or its plain view, which stores them as
    they are. `color_format` names either view of the target's texture."""
    if state.SRGBWRITEENABLE:
        return _srgb_format(color_format) or color_format  # validate() refuses the missing view
    return linear_format(color_format)


def changed(state: RenderState) -> dict:
    """The states `state` sets away from D3D9's defaults, by name (to apply them to another base)."""
    default = RenderState()
    return {f.name: getattr(state, f.name) for f in fields(state) if getattr(state, f.name) != getattr(default, f.name)}


def base_state(color_format: str) -> RenderState:
    """Where a frame's render state starts for a target of `color_format`: D3D9's defaults but
    for the colour space, which xframe keeps gamma-correct: writes encoded when the target is an
    sRGB one (SRGBWRITEENABLE), colour textures decoded on read (SRGBTEXTURE). D3D9 applications
    of the era rendered with both FALSE: `--state SRGBWRITEENABLE=FALSE --state SRGBTEXTURE=FALSE`."""
    return RenderState(SRGBWRITEENABLE=color_format.endswith("-srgb"), SRGBTEXTURE=True)


def validate(state: RenderState, color_format: str, depth_format: str | None, sample_count: int,
             *, features=()) -> None:
    """Refuse combinations WebGPU cannot express, naming every offending state at once."""
    s, problems = state, []
    if sample_count not in (1, 4):
        problems.append(f"sample_count={sample_count}: WebGPU renders with 1 or 4 samples")
    # without ZENABLE the bias changes nothing (the mapping drops it), so it needs no depth either
    bias = [n for n in ("DEPTHBIAS", "SLOPESCALEDEPTHBIAS") if s.ZENABLE and getattr(s, n)]
    needs_depth = ([f"ZENABLE={s.ZENABLE.name}"] if s.ZENABLE else []) + [f"{n}={getattr(s, n)}" for n in bias]
    needs_stencil = ["STENCILENABLE=TRUE"] if s.STENCILENABLE else []
    if depth_format is None:
        if needs_depth or needs_stencil:
            states = ", ".join(needs_depth + needs_stencil)
            problems.append(f"{states} need a depth-stencil target; this one has none "
                            "(set ZENABLE=FALSE for passes without depth)")
    elif depth_format not in DEPTH_FORMATS:
        problems.append(f"depth format {depth_format!r} is not one of {', '.join(DEPTH_FORMATS)}")
    else:
        has_depth, has_stencil, _ = DEPTH_FORMATS[depth_format]
        if needs_depth and not has_depth:
            states = ", ".join(needs_depth)
            problems.append(f"{states} need a depth aspect; {depth_format} has none")
        if needs_stencil and not has_stencil:
            problems.append(f"STENCILENABLE=TRUE needs a stencil aspect; {depth_format} has none")
        if depth_format == "depth32float-stencil8" and depth_format not in features:
            problems.append("depth32float-stencil8 needs the device feature of that name")
    if s.ALPHABLENDENABLE and not _blendable(color_format, features):
        why = "integer formats never blend" if color_format.endswith(("uint", "sint")) \
            else "32-bit float blending needs the device feature float32-blendable"
        problems.append(f"ALPHABLENDENABLE=TRUE on {color_format}: {why}")
    if s.SRGBWRITEENABLE and _srgb_format(color_format) is None:
        problems.append(f"SRGBWRITEENABLE=TRUE on {color_format}: no sRGB view format exists "
                        f"(sRGB-capable: {', '.join(_SRGB_VIEWS)} and their -srgb views)")
    if s.FILLMODE is not D3DFILL.SOLID and _POLYGON_MODE[s.FILLMODE][1] not in features:
        problems.append(f"FILLMODE={s.FILLMODE.name} needs the device feature {_POLYGON_MODE[s.FILLMODE][1]} "
                        "(WebGPU itself fills triangles only)")
    if not s.MULTISAMPLEANTIALIAS and sample_count > 1:
        problems.append(f"MULTISAMPLEANTIALIAS=FALSE on a {sample_count}-sample target: WebGPU "
                        "cannot turn multisampling off per pipeline; draw into a 1-sample target")
    if problems:
        raise RenderStateError("render state refused: " + "; ".join(problems))


# --- mapping -------------------------------------------------------------------------------------
def _blend(s: RenderState) -> dict | None:
    if not s.ALPHABLENDENABLE:
        return None
    if s.SRCBLEND in _BOTH:
        src, dst = _BOTH[s.SRCBLEND]  # the obsolete one-state form; DESTBLEND is overridden
    else:
        src, dst = _BLEND[s.SRCBLEND], _BLEND[s.DESTBLEND]
    if s.BLENDOP in (D3DBLENDOP.MIN, D3DBLENDOP.MAX):
        src = dst = "one"  # D3D9 ignores the factors for MIN/MAX; WebGPU requires "one"
    # no SEPARATEALPHABLENDENABLE: alpha blends with the colour's factors, as in D3D9
    return {"color": {"operation": _BLENDOP[s.BLENDOP], "src_factor": src, "dst_factor": dst},
            "alpha": {"operation": _BLENDOP[s.BLENDOP], "src_factor": src, "dst_factor": dst}}


# reversed Z keeps D3D's meaning of ZFUNC (LESS passes the nearer) by flipping the comparison
_REVERSED_CMP = {D3DCMP.LESS: D3DCMP.GREATER, D3DCMP.LESSEQUAL: D3DCMP.GREATEREQUAL,
                 D3DCMP.GREATER: D3DCMP.LESS, D3DCMP.GREATEREQUAL: D3DCMP.LESSEQUAL}


def _depth_stencil(s: RenderState, depth_format: str) -> dict:
    scale = DEPTH_FORMATS[depth_format][2]
    zb = s.ZENABLE
    # no depth test: bias changes nothing; a W buffer's depth comes from the fragment shader,
    # which applies the bias itself (shader_defines), as rasterised depth is replaced
    biased = zb in (D3DZB.TRUE, D3DZB.REVERSED)
    sign = -1 if zb is D3DZB.REVERSED else 1  # towards the eye is towards 1 there
    bias = sign * round(s.DEPTHBIAS * scale) if biased else 0
    if not -_I32 <= bias < _I32:
        raise RenderStateError(f"DEPTHBIAS={s.DEPTHBIAS}: {bias} units overflow WebGPU's "
                               "32-bit depth_bias")
    if s.STENCILENABLE:
        face = {"compare": _CMP[s.STENCILFUNC], "fail_op": _STENCILOP[s.STENCILFAIL],
                "depth_fail_op": _STENCILOP[s.STENCILZFAIL], "pass_op": _STENCILOP[s.STENCILPASS]}
        read, write = s.STENCILMASK & _STENCIL_BITS, s.STENCILWRITEMASK & _STENCIL_BITS
    else:  # WebGPU's "stencil off": masks are canonical so they do not split the pipeline key
        face = {"compare": "always", "fail_op": "keep", "depth_fail_op": "keep", "pass_op": "keep"}
        read = write = _STENCIL_BITS
    return {
        "format": depth_format,
        "depth_write_enabled": bool(zb) and s.ZWRITEENABLE,
        "depth_compare": _CMP[_REVERSED_CMP.get(s.ZFUNC, s.ZFUNC) if zb is D3DZB.REVERSED else s.ZFUNC]
        if zb else "always",
        "stencil_front": face,
        "stencil_back": dict(face),  # D3D9 one-sided stencil (no TWOSIDEDSTENCILMODE)
        "stencil_read_mask": read,
        "stencil_write_mask": write,
        "depth_bias": bias,
        "depth_bias_slope_scale": sign * s.SLOPESCALEDEPTHBIAS if biased else 0.0,
        "depth_bias_clamp": 0.0,  # D3D9 has no bias clamp
    }


def pipeline_descriptor_parts(state: RenderState, color_format: str, depth_format: str | None,
                              sample_count: int = 1, *, features=()) -> dict:
    """The render-state parts of create_render_pipeline's arguments, as fresh dicts.

    Keys: "primitive", "depth_stencil" (None without a depth format), "multisample",
    "color_target" (one entry of fragment.targets). Its format is target_format(): the -srgb or
    the plain view of the target's texture, as SRGBWRITEENABLE says (D3D9 converts the same
    surface on write, or does not).
    `features`: the device's features (device.features), for formats that need one.
    """
    validate(state, color_format, depth_format, sample_count, features=features)
    s = state
    fmt = target_format(s, color_format)
    return {
        "primitive": {"topology": "triangle-list", "front_face": FRONT_FACE, "cull_mode": _CULL[s.CULLMODE],
                      **({} if s.FILLMODE is D3DFILL.SOLID else {"polygon_mode": _POLYGON_MODE[s.FILLMODE][0]})},
        "depth_stencil": None if depth_format is None else _depth_stencil(s, depth_format),
        "multisample": {"count": sample_count, "mask": 0xFFFFFFFF,
                        "alpha_to_coverage_enabled": False},
        "color_target": {"format": fmt, "blend": _blend(s), "write_mask": s.COLORWRITEENABLE},
    }


def _fog_source(s: RenderState) -> tuple[D3DFOG, bool]:
    """(mode, from vertex mode): D3D9 applies table (pixel) fog when both modes are set."""
    if not s.FOGENABLE:
        return D3DFOG.NONE, False
    if s.FOGTABLEMODE is not D3DFOG.NONE:
        return s.FOGTABLEMODE, False
    return s.FOGVERTEXMODE, s.FOGVERTEXMODE is not D3DFOG.NONE


def shader_defines(state: RenderState) -> dict[str, object]:
    """Variant defines for xframe.gpu.shaders (shaders/common/alphatest.wgsl, fog.wgsl, depth.wgsl)."""
    s, defines = state, {}
    if s.ALPHATESTENABLE and s.ALPHAFUNC is not D3DCMP.ALWAYS:  # ALWAYS discards nothing
        defines["ALPHA_TEST"] = s.ALPHAFUNC.name
    mode, vertex = _fog_source(s)
    defines["FOG_MODE"] = mode.name.lower()
    if vertex:  # the factor at the vertices, interpolated; table fog computes it per pixel
        defines["FOG_VERTEX"] = 1
    if vertex and s.RANGEFOGENABLE:  # D3D9 range fog is a vertex-fog feature only
        defines["FOG_RANGE"] = 1
    if s.CLIPPLANEENABLE:
        defines["CLIP_PLANES"] = s.CLIPPLANEENABLE.bit_count()  # planes packed in bit order
    if s.ZENABLE is D3DZB.USEW:  # the fragment shader writes w (shaders/common/depth.wgsl)
        defines |= {"DEPTH_W": 1, "DEPTH_BIAS": f"{s.DEPTHBIAS!r}", "SLOPE_BIAS": f"{s.SLOPESCALEDEPTHBIAS!r}"}
    elif s.ZENABLE is D3DZB.REVERSED:  # what stands at the far plane stands at 0 (the sky)
        defines["DEPTH_REVERSED"] = 1
    return defines


def _freeze(value):
    if isinstance(value, dict):
        return tuple(sorted((k, _freeze(v)) for k, v in value.items()))
    return value


@dataclass(frozen=True)
class PipelineKey:
    """Everything of a RenderState that changes the pipeline object, and nothing else."""

    primitive: tuple
    depth_stencil: tuple | None
    multisample: tuple
    color_target: tuple
    defines: tuple


def pipeline_key(state: RenderState, color_format: str, depth_format: str | None,
                 sample_count: int = 1, *, features=()) -> PipelineKey:
    """Hashable key of the pipeline-relevant subset: dynamic values and uniforms do not split it."""
    return _pipeline_key(state, color_format, depth_format, sample_count, frozenset(features))


@functools.lru_cache(maxsize=4096)  # per-draw lookups in the frame loop stay a dict hit
def _pipeline_key(state, color_format, depth_format, sample_count, features) -> PipelineKey:
    parts = pipeline_descriptor_parts(state, color_format, depth_format, sample_count,
                                      features=features)
    return PipelineKey(_freeze(parts["primitive"]), _freeze(parts["depth_stencil"]),
                       _freeze(parts["multisample"]), _freeze(parts["color_target"]),
                       _freeze(shader_defines(state)))


# --- dynamic state and uniforms ------------------------------------------------------------------
def _d3dcolor(c: int) -> tuple[float, float, float, float]:
    """0xAARRGGBB -> (r, g, b, a) in [0, 1], bytes unchanged."""
    return tuple(((c >> shift) & 0xFF) / 255.0 for shift in (16, 8, 0, 24))


@dataclass(frozen=True)
class DynamicState:
    """Pass state set per draw, outside the pipeline.

    apply() takes a render pass: WebGPU render bundles cannot set either value. It sets only
    what the state's pipeline reads (the stencil reference with the stencil on, the blend
    constant with a BLENDFACTOR blend): a value left by an earlier draw changes nothing for a
    pipeline that does not read it, and most layers read neither (44 of the demo's 234 calls a
    frame were these).
    """

    stencil_reference: int
    blend_constant: tuple[float, float, float, float]
    stencil_used: bool = True
    blend_constant_used: bool = True

    def apply(self, render_pass) -> None:
        if self.stencil_used:
            render_pass.set_stencil_reference(self.stencil_reference)
        if self.blend_constant_used:
            render_pass.set_blend_constant(self.blend_constant)


def dynamic_state(state: RenderState) -> DynamicState:
    blend = _blend(state)
    constant = blend is not None and any("constant" in blend["color"][k] for k in ("src_factor", "dst_factor"))
    # the blend factor is a weight, not a colour: its bytes are used as is (no sRGB decode)
    return DynamicState(state.STENCILREF & _STENCIL_BITS, _d3dcolor(state.BLENDFACTOR),
                        stencil_used=bool(state.STENCILENABLE), blend_constant_used=constant)


def uniform_values(state: RenderState) -> np.ndarray:
    """The RenderParams uniform (xframe.layouts.RENDER_PARAMS) for this state."""
    s = state
    mode, _ = _fog_source(s)
    if mode is D3DFOG.LINEAR and s.FOGSTART == s.FOGEND:
        raise RenderStateError(f"FOGSTART=FOGEND={s.FOGSTART} with LINEAR fog: "
                               "(end - d)/(end - start) divides by zero")
    r, g, b, a = _d3dcolor(s.FOGCOLOR)
    params = np.zeros((), layouts.RENDER_PARAMS)
    params["fog_color"] = (*(float(c) for c in srgb_to_linear(np.array((r, g, b)))), a)
    params["fog_start"], params["fog_end"] = s.FOGSTART, s.FOGEND
    params["fog_density"] = s.FOGDENSITY
    params["alpha_ref"] = s.ALPHAREF / 255.0
    enabled = [s.CLIPPLANES[i] for i in range(MAX_CLIP_PLANES) if s.CLIPPLANEENABLE >> i & 1]
    for k, plane in enumerate(enabled):  # packed in bit order, as shader_defines counts them
        params[f"clip{k}"] = plane
    return params
