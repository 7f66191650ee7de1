"""The object table is written when the worlds change, and only then (SceneGpu.upload_objects)."""
from __future__ import annotations

import numpy as np
from xframe.capture import load_scene
from xframe.render import SceneRenderer
from xframe.targets.offscreen import OffscreenTarget


def test_worlds_edited_in_place_reach_the_gpu_and_still_ones_are_not_written_again(gpu, monkeypatch):
    scene, animate = load_scene("conventions")
    animate(scene, 0.0)
    tgt = OffscreenTarget(gpu, 96, 54)
    r = SceneRenderer(gpu, scene, tgt.format)
    writes = []
    queue_type = type(gpu.queue)
    real = queue_type.write_buffer

    def counting(self, buffer, *args, **kwargs):
        writes.append(buffer is r.scene_gpu.object_buffer)
        return real(self, buffer, *args, **kwargs)

    monkeypatch.setattr(queue_type, "write_buffer", counting)
    r.render(tgt.output, 96, 54)
    first = tgt.read()
    writes.clear()
    r.render(tgt.output, 96, 54)
    assert not any(writes)  # nothing moved: the table is not written again
    np.testing.assert_array_equal(tgt.read(), first)
    scene.worlds[0, 3, :3] += (0.5, 0.3, 0.0)  # moved in place
    r.render(tgt.output, 96, 54)
    assert any(writes)
    assert not np.array_equal(tgt.read(), first)
    scene.worlds[0, 3, :3] -= (0.5, 0.3, 0.0)
    r.render(tgt.output, 96, 54)
    np.testing.assert_array_equal(tgt.read(), first)
