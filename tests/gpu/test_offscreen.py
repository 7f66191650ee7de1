"""Offscreen targets: any size, exact readback through WebGPU's 256-byte row padding."""
from __future__ import annotations

import numpy as np
import pytest
from xframe.targets.offscreen import OffscreenTarget, padded_row_bytes


def test_padded_row_bytes():
    assert padded_row_bytes(1) == 256
    assert padded_row_bytes(64) == 256
    assert padded_row_bytes(65) == 512
    assert padded_row_bytes(1280) == 5120


@pytest.mark.parametrize("size", [(1, 1), (63, 5), (64, 3), (65, 7), (301, 17)])
def test_readback_is_exact_for_unaligned_widths(gpu, size):
    w, h = size
    tgt = OffscreenTarget(gpu, w, h, color_space="linear")
    rng = np.random.default_rng(w * 1000 + h)
    pixels = rng.integers(0, 256, (h, w, 4), dtype=np.uint8)
    gpu.queue.write_texture({"texture": tgt.color}, pixels.tobytes(),
                            {"bytes_per_row": w * 4, "rows_per_image": h}, (w, h, 1))
    assert np.array_equal(tgt.read(), pixels)


def test_linear_and_srgb_targets_store_what_they_say(gpu):
    # a clear to linear 0.5 is stored as 128 in a linear target and as sRGB 188 in an sRGB one
    out = {}
    for space in ("linear", "srgb"):
        tgt = OffscreenTarget(gpu, 4, 4, color_space=space)
        enc = gpu.device.create_command_encoder()
        rp = enc.begin_render_pass(color_attachments=[{
            "view": tgt.color_view, "load_op": "clear", "store_op": "store",
            "clear_value": (0.5, 0.5, 0.5, 1.0)}])
        rp.end()
        gpu.queue.submit([enc.finish()])
        out[space] = tgt.read()
    assert set(np.unique(out["linear"][..., :3])) <= {127, 128}
    assert set(np.unique(out["srgb"][..., :3])) <= {187, 188}  # 255 * (1.055 * 0.5^(1/2.4) - 0.055) = 187.5
    assert np.all(out["srgb"][..., 3] == 255)


def test_bad_sizes_and_spaces_are_refused(gpu):
    with pytest.raises(ValueError, match="positive"):
        OffscreenTarget(gpu, 0, 10)
    with pytest.raises(ValueError, match="color_space"):
        OffscreenTarget(gpu, 4, 4, color_space="rec2020")


def test_mapped_view_and_read_into_give_the_frame_without_allocating(gpu):
    w, h = 65, 7  # a padded row: the view skips the padding
    tgt = OffscreenTarget(gpu, w, h, color_space="linear")
    pixels = np.random.default_rng(5).integers(0, 256, (h, w, 4), dtype=np.uint8)
    gpu.queue.write_texture({"texture": tgt.color}, pixels.tobytes(),
                            {"bytes_per_row": w * 4, "rows_per_image": h}, (w, h, 1))
    with tgt.mapped() as view:
        assert view.shape == (h, w, 4) and not view.flags.writeable
        assert np.array_equal(view, pixels)
    out = np.zeros((h, w, 4), np.uint8)
    assert tgt.read(out=out) is out and np.array_equal(out, pixels)
    with tgt.mapped():  # the buffer was unmapped on leaving the block: it maps again
        for nested in (tgt.read, tgt.sync):
            with pytest.raises(RuntimeError, match="mapped"):
                nested()  # a clear error, not wgpu's from inside the map
    with pytest.raises(ValueError, match="shape"):
        tgt.read(out=np.zeros((h, w, 3), np.uint8))
