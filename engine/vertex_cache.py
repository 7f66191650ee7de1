"""Triangle order for the post-transform vertex cache: Direct3D 9's D3DXMESHOPT_VERTEXCACHE,
which the SDK's SkinnedMesh sample asks for when it converts a skinned mesh for drawing.

Tipsify (Sander, Nehab and Barczak, "Fast triangle reordering for vertex locality and reduced
overdraw", 2007): fan around a vertex, emitting its triangles not yet emitted, then move to the
neighbour that will still be in a FIFO cache of `cache` entries longest, or back along the
vertices emitted lately when none is; linear in the triangles. lavapipe shades an indexed draw
in segments of 1,024 indices with a 256-entry cache of vertex indices each (Mesa's
draw_pt_vsplit.c): tiny.x's triangles in file order shade 8,091 vertices a draw for its 4,432,
in this order 4,909, and its forward pass took 0.953 of its GPU time (A, B, B, A, the same
pixels). Each triangle keeps its own corner order (its winding).
"""
from __future__ import annotations

import numpy as np

CACHE = 24  # entries: lavapipe's shading count was lowest at 24-32 for tiny.x and the demo's character


def vertex_cache_order(indices: np.ndarray, cache: int = CACHE) -> np.ndarray:
    """A flat triangle index list with the same triangles in vertex-cache order."""
    indices = np.asarray(indices)
    tris = indices.reshape(-1, 3)
    if len(tris) < 2:
        return indices.copy()
    corners = tris.reshape(-1).astype(np.intp)
    count = int(corners.max()) + 1
    by_vertex = (np.argsort(corners, kind="stable") // 3).tolist()  # each vertex's triangles
    uses = np.bincount(corners, minlength=count)
    start = np.concatenate([[0], np.cumsum(uses)]).tolist()
    live = uses.tolist()  # triangles not yet emitted, per vertex
    stamp = [0] * count  # when a vertex last entered the cache
    emitted = [False] * len(tris)
    tri_list = tris.tolist()
    order: list[int] = []
    recent: list[int] = []  # vertices emitted, most recent last: where a dead end restarts
    clock, cursor, fan = cache + 1, 0, int(corners[0])
    while fan >= 0:
        ring = []
        for t in by_vertex[start[fan]:start[fan + 1]]:
            if emitted[t]:
                continue
            emitted[t] = True
            order.append(t)
            for v in tri_list[t]:
                recent.append(v)
                ring.append(v)
                live[v] -= 1
                if clock - stamp[v] > cache:  # not in the cache: it enters now
                    stamp[v] = clock
                    clock += 1
        fan, best = -1, -1
        for v in ring:  # the neighbour that stays cached longest after its own fan
            if live[v] > 0:
                age = clock - stamp[v]
                score = age if age + 2 * live[v] <= cache else 0
                if score > best:
                    fan, best = v, score
        if fan < 0:
            while recent:
                v = recent.pop()
                if live[v] > 0:
                    fan = v
                    break
            else:
                while cursor < count and live[cursor] == 0:
                    cursor += 1
                fan = cursor if cursor < count else -1
    return tris[np.asarray(order, np.intp)].reshape(-1)
