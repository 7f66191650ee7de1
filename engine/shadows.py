"""Planar shadows, D3D9 style: casters flattened onto a plane by D3DXMatrixShadow and drawn as
one translucent dark layer over the receivers, darkening each pixel exactly once.

The stencil does both jobs of the classic technique: receivers write 1 where they are seen
(STENCILPASS REPLACE), and a shadow fragment blends only where the stencil is still 1 and then
increments it (STENCILFUNC EQUAL, STENCILPASS INCRSAT). So a shadow never floats past the edge
of its receiver, and where shadows overlap, or a flattened caster covers a pixel with several
of its own triangles, the pixel is darkened once, not twice. No wgpu here: the renderer turns
these states and matrices into passes (engine/render.py).

Because a pixel is darkened once however many flattened triangles cover it, a closed caster's
shadow needs only the triangles that face one way: every line along the light through a closed
surface enters it once for each time it leaves, so the triangles facing the light alone cover
its whole shadow. Such casters are drawn with back faces culled (`closed_mesh`), which halves
the triangles lavapipe sets up and rasterises for them; an open mesh (a plane, a sheet) keeps
both faces, since its back faces cast shadow too.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from xframe import d3dx
from xframe.renderstate import RenderState

STENCIL_RECEIVER = 1  # what receivers write; a shadowed pixel becomes 2
# The flattened caster lies in the receiver's plane: pull it towards the eye so it wins the depth
# test against the receiver (D3D9 DEPTHBIAS is in depth units, slope scale for grazing views)
DEPTH_BIAS, SLOPE_BIAS = -0.0002, -1.0


@dataclass(frozen=True)
class PlanarShadow:
    """Shadows of `casters` on the world-space plane (a, b, c, d), seen on `receivers`.

    material: index of the DrawList material the shadow is drawn with (unlit; its diffuse rgb is
    the shadow colour and alpha the opacity). Built by DrawList.add_planar_shadow.
    """

    plane: tuple[float, float, float, float]
    receivers: tuple[int, ...]
    casters: tuple[int, ...]
    material: int


def light_vector(direction) -> np.ndarray:
    """D3DXMatrixShadow's L for a directional light: towards the light, w = 0."""
    d = -np.asarray(direction, np.float64)
    return np.array([*(d / np.linalg.norm(d)), 0.0])


def shadow_worlds(worlds: np.ndarray, casters: np.ndarray, plane, direction, out: np.ndarray) -> np.ndarray:
    """out[k] = worlds[casters[k]] x Shadow(L, plane), for every caster at once (casters: an
    index array made at load time).

    A light on the far side of the plane (P.L <= 0) lights none of it: D3DXMatrixShadow would put
    every vertex at w < 0, so the matrices are zero instead and nothing is drawn."""
    light = light_vector(direction)
    if float(np.dot(d3dx.plane_normalize(plane), light)) <= 0.0:
        out[...] = 0.0
        return out
    s = d3dx.shadow(light, plane).astype(np.float32)
    np.matmul(worlds[casters], s, out=out)
    return out


def receiver_state(base: RenderState) -> RenderState:
    """`base` (fog, clip planes ...) plus: mark the receiver's visible pixels in the stencil.

    Receivers are drawn after the casters with ZFUNC LESS: where a caster stands on the ground,
    the two meet at equal depth along the contact line, and there the caster keeps its pixels
    (and the stencil stays clear) instead of losing every other one to the ground."""
    return base.set(ZFUNC="LESS", STENCILENABLE=True, STENCILFUNC="ALWAYS", STENCILPASS="REPLACE",
                    STENCILREF=STENCIL_RECEIVER)


def shadow_state(base: RenderState, closed: bool = False) -> RenderState:
    """`base` (fog and clip planes reach the shadow too) plus: blend over marked pixels once, no
    depth write, biased depth; both faces, or for `closed` casters the scene's own culling (either
    half of a closed surface covers its shadow). The scene's alpha test is not the shadow's: its
    alpha is its opacity."""
    return base.set(ZWRITEENABLE=False, ALPHATESTENABLE=False, ALPHABLENDENABLE=True, SRCBLEND="SRCALPHA",
                    DESTBLEND="INVSRCALPHA",
                    CULLMODE=base.CULLMODE if closed else "NONE", STENCILENABLE=True, STENCILFUNC="EQUAL",
                    STENCILREF=STENCIL_RECEIVER,
                    STENCILPASS="INCRSAT", STENCILFAIL="KEEP", STENCILZFAIL="KEEP",
                    DEPTHBIAS=DEPTH_BIAS, SLOPESCALEDEPTHBIAS=SLOPE_BIAS)


WELD = 2.0 ** -20  # of the mesh's extent: positions closer than this are one point


def closed_mesh(positions: np.ndarray, indices: np.ndarray) -> bool:
    """Whether the triangles form closed surfaces: once coincident positions are welded (UV and
    normal seams duplicate them), every edge is used once in each direction. Degenerate
    triangles (a pole's fan after welding) are left out; a mesh without triangles is not closed."""
    p = np.asarray(positions, np.float64).reshape(-1, 3)
    t = np.asarray(indices, np.int64).reshape(-1, 3)
    if not len(t) or not len(p) or not np.isfinite(p).all():
        return False  # nothing to weld reliably: drawn with both faces, which is always right
    extent = float(np.max(p.max(0) - p.min(0))) or 1.0
    grid = np.round(p / (extent * WELD)).astype(np.int64)
    _, weld = np.unique(grid, axis=0, return_inverse=True)
    t = weld.reshape(-1)[t]
    t = t[(t[:, 0] != t[:, 1]) & (t[:, 1] != t[:, 2]) & (t[:, 2] != t[:, 0])]
    if not len(t):
        return False
    n = np.int64(len(p))
    a, b = t.reshape(-1), np.roll(t, -1, axis=1).reshape(-1)
    edges, reverse = np.sort(a * n + b), np.sort(b * n + a)
    return not np.any(edges[1:] == edges[:-1]) and np.array_equal(edges, reverse)
