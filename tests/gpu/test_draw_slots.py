"""Draws tell forward.wgsl their object slot as first_instance, and large ones also as immediate
data (xframe.gpu.scene.DrawSlots): both ways draw the same pixels."""
from __future__ import annotations

import numpy as np
import pytest
from xframe.gpu.scene import DrawSlots
from xframe.render import SceneRenderer
from xframe.scenes import demo, terrain
from xframe.targets.offscreen import OffscreenTarget

W, H = 320, 180


def test_only_large_draws_pass_the_slot_as_immediate_data():
    slots = DrawSlots(("immediates",), 4)
    big = DrawSlots.IMMEDIATE_MIN_INDICES
    assert not slots.immediate_for(big - 1) and slots.immediate_for(big)
    assert not DrawSlots((), 4).immediate_for(10 * big)  # a device without `immediates`


def _frame(gpu, features, module=demo, samples=1):
    """A built-in scene at t = 0.4 s, by a renderer made as if the device had `features`."""
    full = gpu.features
    gpu.features = features
    try:
        scene = module.build()
        tgt = OffscreenTarget(gpu, W, H)
        r = SceneRenderer(gpu, scene, tgt.format, samples=samples)
        module.animate(scene, 0.4)
        r.render(tgt.output, W, H)
    finally:
        gpu.features = full
    return r, tgt.read()


def _slot_kinds(r) -> dict[tuple[int, int], bool]:
    """(layer, object slot) -> whether its draw runs with an IMMEDIATE_SLOT pipeline, and the
    (layer, slot) -> index count of what it draws, over every layer drawn with MeshPass."""
    kinds, counts = {}, {}
    ranges = r.scene_gpu.geometry.ranges
    for n, layer in enumerate(r.layers):
        if not hasattr(layer.drawer, "commands"):
            continue
        kind = None
        for k, first, count, base, slot in ((c[0], *c[2:]) for c in layer.drawer.commands()):
            kind = k if k is not None else kind
            kinds[n, slot], counts[n, slot] = kind[1], count
        for _, mesh, slot in layer.drawer.draws:
            assert (n, slot) in kinds or ranges[mesh] is None or not ranges[mesh][1]
    return kinds, counts


def test_immediate_slots_draw_what_instance_slots_draw(gpu):
    if "immediates" not in gpu.features:
        pytest.skip("the adapter has no immediates")
    plain_r, plain = _frame(gpu, tuple(f for f in gpu.features if f != "immediates"))
    imm_r, imm = _frame(gpu, gpu.features)
    assert not any(_slot_kinds(plain_r)[0].values())
    kinds, counts = _slot_kinds(imm_r)
    big = {key for key, n in counts.items() if n >= DrawSlots.IMMEDIATE_MIN_INDICES}
    assert big and {key for key, k in kinds.items() if k} == big  # the ball and its shadow
    skinned = next(layer.drawer for layer in imm_r.layers if layer.name == "skinned")
    assert any(key[-1] for key in skinned._pipelines)  # the character: 14,688 indices
    assert np.array_equal(plain, imm)  # every layer: mirror, shadows, the skinned character


def test_a_terrain_under_msaa_draws_the_same_either_way(gpu):
    if "immediates" not in gpu.features:
        pytest.skip("the adapter has no immediates")
    _, plain = _frame(gpu, tuple(f for f in gpu.features if f != "immediates"), terrain, samples=4)
    imm_r, imm = _frame(gpu, gpu.features, terrain, samples=4)
    assert any(_slot_kinds(imm_r)[0].values())  # the heightmap: one large draw
    assert np.array_equal(plain, imm)
