"""After warm-up a frame creates no pipeline, shader module, layout, bind group, buffer or texture."""
from __future__ import annotations

import pytest
import wgpu.backends.wgpu_native._api as api

from engine.capture import Capturer, CaptureSpec

CREATORS = ["create_buffer", "create_buffer_with_data", "create_texture", "create_sampler",
            "create_bind_group", "create_bind_group_layout", "create_pipeline_layout",
            "create_render_pipeline", "create_compute_pipeline", "create_shader_module",
            "create_query_set", "create_render_bundle_encoder"]


@pytest.fixture
def counts(monkeypatch):
    seen = dict.fromkeys(CREATORS, 0)
    for name in CREATORS:
        original = getattr(api.GPUDevice, name)

        def counting(self, *a, _name=name, _orig=original, **kw):
            seen[_name] += 1
            return _orig(self, *a, **kw)

        monkeypatch.setattr(api.GPUDevice, name, counting)
    return seen


@pytest.mark.parametrize("scene", ["demo", "monitor"])
def test_100_frames_create_nothing_after_warm_up(gpu, counts, scene):
    cap = Capturer(gpu, CaptureSpec(scene, 160, 90))
    for i in range(3):  # warm-up: pipelines, pooled textures, bundles, render-target bind groups
        cap.frame(i / 30)
    assert counts["create_render_pipeline"] > 0 or gpu.pipelines.pipelines_created > 0
    before = dict(counts)
    for i in range(100):
        cap.frame(1 + i / 30)  # animated: the worlds change every frame
    created = {k: counts[k] - before[k] for k in CREATORS if counts[k] != before[k]}
    assert created == {}
    assert cap.renderer.runner.compiles == 1  # same size: the plan is reused
