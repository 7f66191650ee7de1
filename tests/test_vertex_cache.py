"""Vertex-cache triangle order (xframe.vertex_cache, D3DXMESHOPT_VERTEXCACHE) and where the
.x scenes use it: skinned subsets drawn opaque."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from xframe import xfile
from xframe.resources import asset_path
from xframe.scenes.xscene import XScene
from xframe.vertex_cache import CACHE, vertex_cache_order


def fifo_misses(indices, size: int = CACHE) -> int:
    cache: list[int] = []
    misses = 0
    for v in np.asarray(indices).tolist():
        if v not in cache:
            misses += 1
            cache.append(v)
            del cache[:-size]
    return misses


def grid(n: int) -> np.ndarray:
    r, c = np.divmod(np.arange((n - 1) * (n - 1)), n - 1)
    a = r * n + c
    return np.concatenate([np.stack([a, a + n, a + 1], 1), np.stack([a + 1, a + n, a + n + 1], 1)])


def triangles(indices) -> list:
    return sorted(map(tuple, np.asarray(indices).reshape(-1, 3).tolist()))


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**16), st.integers(0, 60), st.integers(3, 40))
def test_the_same_triangles_each_with_its_winding(seed, count, vertices):
    rng = np.random.default_rng(seed)
    tris = rng.integers(0, vertices, (count, 3)).astype(np.uint32)  # degenerate ones too
    out = vertex_cache_order(tris.reshape(-1))
    assert out.dtype == np.uint32 and triangles(out) == triangles(tris)


def test_a_shuffled_grid_comes_back_cache_friendly():
    tris = grid(40)
    shuffled = tris[np.random.default_rng(1).permutation(len(tris))].reshape(-1)
    ordered = vertex_cache_order(shuffled)
    vertices = 40 * 40
    # in a FIFO cache of the size it orders for, each vertex is fetched about once (1.11x on
    # this grid) instead of once per corner or so (shuffled: 5.7x)
    assert fifo_misses(ordered) < 0.3 * fifo_misses(shuffled)
    assert fifo_misses(ordered) < 1.25 * vertices


def test_skinned_opaque_subsets_are_drawn_in_cache_order_and_blended_ones_as_filed():
    xf = xfile.load(asset_path("character/character.x"))
    xs = XScene(xf)
    scene = xs.draw_list(0.0)
    skinned = {b.mesh for b in scene.skins}
    filed = {f"{xm.name}/{xs.materials[m].name}": idx for xm in xs.meshes for m, idx in xm.subsets}
    assert skinned
    for i in skinned:
        mesh = scene.meshes[i]
        assert triangles(mesh.indices) == triangles(filed[mesh.name])
        np.testing.assert_array_equal(mesh.indices, vertex_cache_order(filed[mesh.name]))
    # a translucent material keeps the file's order: blending depends on it
    for m in xs.materials:
        m.diffuse = (*m.diffuse[:3], 0.5)
    scene = xs.draw_list(0.0)
    for i in skinned:
        np.testing.assert_array_equal(scene.meshes[i].indices, filed[scene.meshes[i].name])


@pytest.mark.parametrize("count", [0, 1])
def test_no_triangle_or_one(count):
    tris = np.arange(3 * count, dtype=np.uint32)
    np.testing.assert_array_equal(vertex_cache_order(tris), tris)
