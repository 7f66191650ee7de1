"""Per-vertex data of DeclData (vertex elements) and FVFData (an FVF code), decoded.

Both store each vertex's values as DWORDs: floats bit for bit, smaller types packed into DWORDs
(D3DCOLOR, UBYTE4, SHORT2, FLOAT16_2, ...). Attributes are named by usage and usage index
(``texcoord0``, ``tangent0``; FVFData ones get an ``fvf.`` prefix).
"""
from __future__ import annotations

import numpy as np

USAGES = ("position", "blendweight", "blendindices", "normal", "psize", "texcoord", "tangent",
          "binormal", "tessfactor", "positiont", "color", "fog", "depth", "sample")

# D3DDECLTYPE -> (DWORDs per vertex, decoder of a (V, dwords) uint32 array)
def _floats(n):
    return lambda d: d.view(np.float32).reshape(-1, n)


def _packed(dtype, scale=None):
    def decode(d):
        v = np.ascontiguousarray(d).view(dtype).reshape(len(d), -1)
        return v if scale is None else np.maximum(v.astype(np.float32) / scale, -1.0)
    return decode


def _color(d):  # D3DCOLOR 0xAARRGGBB: bytes B, G, R, A in memory
    bgra = np.ascontiguousarray(d).view(np.uint8).reshape(-1, 4).astype(np.float32) / 255.0
    return bgra[:, [2, 1, 0, 3]]


def _dec3(signed):
    def decode(d):
        d = d.reshape(-1).astype(np.int64)
        parts = np.stack([(d >> s) & 0x3FF for s in (0, 10, 20)], axis=1)
        if not signed:
            return parts.astype(np.float32)
        parts = np.where(parts >= 512, parts - 1024, parts)
        return np.maximum(parts.astype(np.float32) / 511.0, -1.0)
    return decode


DECL_TYPES = {
    0: (1, _floats(1)), 1: (2, _floats(2)), 2: (3, _floats(3)), 3: (4, _floats(4)),
    4: (1, _color), 5: (1, _packed(np.uint8)), 6: (1, _packed(np.int16)),
    7: (2, _packed(np.int16)), 8: (1, _packed(np.uint8, 255.0)), 9: (1, _packed(np.int16, 32767.0)),
    10: (2, _packed(np.int16, 32767.0)), 11: (1, _packed(np.uint16, 65535.0)),
    12: (2, _packed(np.uint16, 65535.0)), 13: (1, _dec3(False)), 14: (1, _dec3(True)),
    15: (1, lambda d: _packed(np.float16)(d).astype(np.float32)),
    16: (2, lambda d: _packed(np.float16)(d).astype(np.float32)), 17: (0, None),
}


def usage_name(usage: int, index: int) -> str:
    return f"{USAGES[usage] if usage < len(USAGES) else f'usage{usage}'}{index}"


def decode_decl(elements: np.ndarray, data: np.ndarray, vertices: int, fail) -> dict:
    """elements: (n, 4) Type, Method, Usage, UsageIndex; data: (nDWords,) uint32."""
    sizes = []
    for i, (kind, _method, _usage, _index) in enumerate(elements.tolist()):
        if kind not in DECL_TYPES:
            raise fail(f"vertex element {i} has unknown type {kind}")
        sizes.append(DECL_TYPES[kind][0])
    stride = sum(sizes)
    if len(data) != stride * vertices:
        raise fail(f"{len(data)} DWORDs of vertex data, expected {vertices} vertices x "
                   f"{stride} DWORDs per vertex = {stride * vertices}")
    rows = data.reshape(vertices, stride) if stride else data.reshape(vertices, 0)
    out, at = {}, 0
    for (kind, _method, usage, index), size in zip(elements.tolist(), sizes):
        if size:
            out[usage_name(usage, index)] = DECL_TYPES[kind][1](rows[:, at:at + size])
        at += size
    return out


_FVF_POSITION = {0x002: ("position", 3), 0x004: ("positiont", 4), 0x006: ("position", 4),
                 0x008: ("position", 5), 0x00A: ("position", 6), 0x00C: ("position", 7),
                 0x00E: ("position", 8), 0x4002: ("position", 4)}
_FVF_TEXCOORD_FLOATS = (2, 3, 4, 1)


def decode_fvf(code: int, data: np.ndarray, vertices: int, fail) -> dict:
    """FVF bits -> fields in D3D order: position, normal, psize, diffuse, specular, texcoords."""
    fields = []
    position = code & 0x400E
    if position:
        if position not in _FVF_POSITION:
            raise fail(f"FVF code {code:#x} has an unknown position format {position:#x}")
        fields.append(("position", _FVF_POSITION[position][1], "f"))
    for bit, name, size, kind in ((0x10, "normal", 3, "f"), (0x20, "psize", 1, "f"),
                                  (0x40, "diffuse", 1, "c"), (0x80, "specular", 1, "c")):
        if code & bit:
            fields.append((name, size, kind))
    for i in range((code >> 8) & 0xF):
        fields.append((f"texcoord{i}", _FVF_TEXCOORD_FLOATS[(code >> (16 + 2 * i)) & 3], "f"))
    stride = sum(size for _, size, _ in fields)
    if len(data) != stride * vertices:
        raise fail(f"{len(data)} DWORDs of FVF data, expected {vertices} vertices x {stride} "
                   f"DWORDs per vertex (FVF {code:#x}) = {stride * vertices}")
    rows = data.reshape(vertices, stride)
    out, at = {}, 0
    for name, size, kind in fields:
        cols = rows[:, at:at + size]
        out[f"fvf.{name}"] = _color(cols) if kind == "c" else _floats(size)(
            np.ascontiguousarray(cols))
        at += size
    return out
