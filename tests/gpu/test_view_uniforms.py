"""ViewUniforms writes a camera's frame uniforms only when what they are made of changed."""
from __future__ import annotations

import numpy as np
from xframe import d3dx
from xframe.drawlist import Camera, DrawList, Light, Material
from xframe.gpu.scene import SceneGpu, ViewUniforms
from xframe.renderstate import D3DZB
from xframe.scenes import primitives


class _CountingQueue:
    def __init__(self, queue):
        self.queue, self.writes = queue, []

    def write_buffer(self, buffer, *args):
        self.writes.append(buffer)
        return self.queue.write_buffer(buffer, *args)

    def __getattr__(self, name):
        return getattr(self.queue, name)


def test_frame_uniforms_are_written_when_an_input_changes_and_only_then(gpu, monkeypatch):
    scene = DrawList.place([primitives.box("b")], [Material("m")], [(0, 0, None)],
                           Camera(eye=(0.0, 1.0, -5.0), at=(0.0, 0.0, 0.0)), light=Light())
    view = ViewUniforms(SceneGpu(gpu, scene))
    counting = _CountingQueue(gpu.device.queue)
    monkeypatch.setattr(type(gpu), "queue", property(lambda self: counting))

    def writes(step) -> int:
        before = len(counting.writes)
        step()
        return sum(b is view.buffer for b in counting.writes[before:])

    cam = Camera(eye=(0.0, 1.0, -5.0), at=(0.0, 0.0, 0.0))
    assert writes(lambda: view.update(cam, 16 / 9)) == 1
    first = view.view_proj.copy()
    assert writes(lambda: view.update(cam, 16 / 9)) == 0  # a still camera: nothing to do
    assert writes(lambda: view.update(Camera(eye=(0.0, 1.0, -5.0), at=(0.0, 0.0, 0.0)), 16 / 9)) == 0
    # each input on its own makes the next update write, and the uniforms follow it
    cam.eye = (1.0, 1.0, -5.0)
    assert writes(lambda: view.update(cam, 16 / 9)) == 1
    assert not np.allclose(view.view_proj, first)
    assert writes(lambda: view.update(cam, 4 / 3)) == 1
    assert writes(lambda: view.update(cam, 4 / 3, reflect=d3dx.reflect((0.0, 0.0, 1.0, -2.0)))) == 1
    assert writes(lambda: view.update(cam, 4 / 3)) == 1  # the reflection gone again
    scene.light.direction = (0.0, -1.0, 0.0)
    assert writes(lambda: view.update(cam, 4 / 3)) == 1
    assert np.allclose(view._frame["light_dir"], (0.0, -1.0, 0.0, 0.0))
    scene.light.ambient = (0.5, 0.5, 0.5)
    assert writes(lambda: view.update(cam, 4 / 3)) == 1
    view.scene_gpu.zbuffer = D3DZB.REVERSED
    assert writes(lambda: view.update(cam, 4 / 3)) == 1
    cam.zfar = 60.0
    assert writes(lambda: view.update(cam, 4 / 3)) == 1
    assert view._frame["depth_range"][1] == 60.0
    # a device rebuild makes a new buffer, which the next update fills whatever the inputs
    view.rebuild(gpu)
    assert writes(lambda: view.update(cam, 4 / 3)) == 1
