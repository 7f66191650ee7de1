"""Materials edited at run time, and saved to / loaded from a material file, change the pixels."""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from xframe.materials_io import MaterialFileError, load_materials, save_materials
from xframe.render import SceneRenderer
from xframe.scenes import demo, textures
from xframe.targets.offscreen import OffscreenTarget

W, H = 160, 90


@pytest.fixture
def setup(gpu):
    scene = demo.build(glass=False)  # the ball pixel, unobstructed
    tgt = OffscreenTarget(gpu, W, H)
    r = SceneRenderer(gpu, scene, tgt.format)

    def frame():
        r.render(tgt.output, W, H)
        return tgt.read()[..., :3].astype(int)

    return scene, r, frame


def ball_pixel(img):
    c, r = 96, 52  # the ball's centre at 160x90 (tests/gpu/test_demo.py projects it)
    return img[r, c]


def test_colour_edit_is_a_buffer_write(gpu, setup, gpu_creations):
    scene, r, frame = setup
    before = frame()
    assert ball_pixel(before)[2] > ball_pixel(before)[0]  # blue
    created = dict(gpu_creations)
    r.scene_gpu.set_material(2, replace(scene.materials[2], diffuse=(0.9, 0.1, 0.1, 1.0)))
    after = frame()
    # red now (the sky it reflects, bluish, times the red diffuse)
    assert ball_pixel(after)[0] > 2 * ball_pixel(after)[2] and ball_pixel(after)[0] > ball_pixel(before)[0] + 20
    assert gpu_creations == created  # no pipeline, group or buffer for a colour edit


def test_new_texture_rebinds_only_that_material(gpu, setup):
    scene, r, frame = setup
    before = frame()
    r.scene_gpu.set_material(1, replace(scene.materials[1], texture=textures.checker("c", 16, 2)))
    after = frame()
    assert np.mean(np.any(before != after, axis=2)) > 0.005  # the crate changed


def test_material_file_round_trip_and_bad_file(gpu, setup, tmp_path):
    scene, r, frame = setup
    path = tmp_path / "demo.materials.json"
    edited = [replace(m, power=m.power + 1.0) for m in scene.materials[:4]]
    save_materials(path, "demo-yard", edited)
    loaded = load_materials(path, "demo-yard", scene.materials[:4])
    assert [m.power for m in loaded] == [m.power for m in edited]
    for i, m in enumerate(loaded):
        r.scene_gpu.set_material(i, m)
    frame()
    path.write_text(path.read_text().replace('"version": 1', '"version": 1,,'))
    current = list(scene.materials)
    with pytest.raises(MaterialFileError, match=r"demo.materials.json:\d+:\d+"):
        load_materials(path, "demo-yard", scene.materials[:4])
    assert scene.materials == current  # a bad file leaves the current materials as they were


def effective_kinds(drawer) -> dict[int, int]:
    """object slot -> texture-stage variant its draw runs with (1 plain texture stage, 0 general)."""
    out, kind = {}, None
    for k, *_, slot in drawer.commands():
        kind = k if k is not None else kind  # (plain, immediate)
        out[slot] = int(kind[0])
    return out


def test_a_material_made_a_flipbook_leaves_the_plain_stage_pipeline(gpu, setup):
    scene, r, frame = setup
    slots = [i for i, inst in enumerate(scene.instances) if inst.material == 1]  # the crate
    drawers = [layer.drawer for layer in r.layers if hasattr(layer.drawer, "commands")
               and any(s in effective_kinds(layer.drawer) for s in slots)]
    before = frame()
    assert drawers and all(effective_kinds(d)[s] == 1 for d in drawers for s in slots)
    r.scene_gpu.set_material(1, replace(scene.materials[1], flipbook_frames=2))
    after = frame()
    assert all(effective_kinds(d)[s] == 0 for d in drawers for s in slots)
    assert np.mean(np.any(before != after, axis=2)) > 0.002  # the crate shows one frame, stretched
    r.scene_gpu.set_material(1, replace(scene.materials[1], flipbook_frames=1))
    assert np.array_equal(frame(), before)  # and back: the plain pipeline's pixels again
