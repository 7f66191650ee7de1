"""Per-pass timing table and the bench command's record format (not timed assertions)."""
from __future__ import annotations

import json
import re

import pytest
from xframe.apps.cli import main


def test_capture_timings_table(gpu, tmp_path, capsys):
    assert main(["-q", "capture", "monitor", "--out", str(tmp_path / "m.png"), "--size", "64x36",
                 "--frames", "3", "--timings"]) == 0
    out = capsys.readouterr().out.splitlines()
    rows = {ln.split()[0]: ln.split()[1:] for ln in out[2:] if ln.strip()}
    assert set(rows) >= {"view:monitor", "forward"}
    for cpu, gpu_ms in rows.values():
        assert float(cpu) >= 0
        if gpu.caps.timestamps:
            assert float(gpu_ms) > 0  # the timestamps were resolved and read back
        else:
            assert gpu_ms == "n/a"


def test_bench_json_records(gpu, capsys):
    assert main(["-q", "bench", "--json", "--scenario", "draws", "--n", "1", "--n", "20",
                 "--frames", "3", "--size", "64x36"]) == 0
    records = json.loads(capsys.readouterr().out)
    assert [r["n"] for r in records] == [1, 20]
    for r in records:
        assert set(r) == {"scenario", "n", "cpu_ms", "gpu_ms", "frame_ms", "width", "height", "adapter", "driver"}
        assert r["scenario"] == "draws" and (r["width"], r["height"]) == (64, 36)
        assert r["cpu_ms"] > 0 and r["frame_ms"] >= r["cpu_ms"]
        assert (r["gpu_ms"] is None) == (not gpu.caps.timestamps)
        assert re.search("Vulkan", r["adapter"])


def test_bench_rejects_unknown_scenario(capsys):
    assert main(["bench", "--scenario", "nope"]) == 2
    assert "nope" in capsys.readouterr().err


def test_timer_without_timestamp_feature_says_not_available(gpu):
    from dataclasses import replace
    from types import SimpleNamespace

    from xframe.gpu.timing import PassTimer

    fake = SimpleNamespace(device=gpu.device, caps=replace(gpu.caps, timestamps=False),
                           on_rebuild=lambda owner: None)
    timer = PassTimer(fake)
    timer.begin_frame()
    assert timer.timestamp_writes("forward") is None
    timer.cpu_begin("forward")
    timer.cpu_end("forward")
    assert "not available" in timer.table() and "n/a" in timer.table()


def test_skinning_bench_scenarios_run(gpu, capsys):
    assert main(["-q", "bench", "--json", "--scenario", "skinning-cpu", "--scenario", "skinning-vs",
                 "--scenario", "skinning-compute", "--n", "2", "--frames", "2", "--size", "64x36"]) == 0
    records = json.loads(capsys.readouterr().out)
    assert [r["scenario"] for r in records] == ["skinning-cpu", "skinning-vs", "skinning-compute"]
    assert records[0]["gpu_ms"] is None and all(r["cpu_ms"] > 0 for r in records)


def test_bench_any_scene_with_a_camera_and_read_back(gpu, capsys, tmp_path):
    from xframe.resources import asset_path

    character = str(asset_path("character/character.x"))
    assert main(["-q", "bench", "--json", "--scenario", "scene", "--file", character, "--frames", "2",
                 "--size", "64x36", "--camera", "0,1,-4,0,1,0,50", "--readback"]) == 0
    (r,) = json.loads(capsys.readouterr().out)
    assert r["scenario"] == "scene" and r["file"] == character and r["readback"] is True
    assert r["materials"] >= 1
    assert r["frame_ms"] >= r["cpu_ms"] > 0
    assert main(["-q", "bench", "--json", "--scenario", "demo", "--frames", "2", "--size", "64x36"]) == 0
    (r,) = json.loads(capsys.readouterr().out)
    assert (r["scenario"], r["file"], r["readback"]) == ("demo", "demo", False)


@pytest.mark.parametrize("argv, message", [
    (["--scenario", "scene"], "--scenario scene: needs --file"),
    (["--file", "nowhere"], "nowhere: unknown scene"),
    (["--scenario", "draws", "--camera", "0,0,0,0,0,1"], "--camera, --readback and --materials apply to"),
    (["--file", "demo", "--materials", "0"], "--materials 0: out of range"),
    (["--file", "demo", "--camera", "1,2,3"], "--camera '1,2,3': expected EYE_X"),
    (["--file", "demo", "--camera", "1,1,1,1,1,1"], "the eye and the point looked at are the same"),
])
def test_bench_scene_arguments_fail_in_one_line(gpu, capsys, argv, message):
    assert main(["bench", "--frames", "1", "--size", "8x8", *argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err


def test_timestamps_are_read_back_a_batch_at_a_time_and_every_frame_is_timed(gpu):
    from xframe.gpu import timing
    from xframe.targets.offscreen import OffscreenTarget

    if not gpu.caps.timestamps:
        pytest.skip("the adapter has no timestamp queries")
    timer = timing.PassTimer(gpu, every=1)
    tgt = OffscreenTarget(gpu, 16, 16)
    frames = 2 * timing.BATCH + 3  # two whole batches and part of a third
    maps = 0
    for f in range(frames):
        timer.begin_frame()
        enc = gpu.device.create_command_encoder()
        for name in ("a", "b") if f % 2 else ("a",):
            rp = enc.begin_render_pass(color_attachments=[{"view": tgt.color_view, "load_op": "clear",
                                                           "store_op": "store", "clear_value": (0, 0, 0, 1)}],
                                       timestamp_writes=timer.timestamp_writes(name))
            rp.end()
        timer.end_frame(enc)
        gpu.queue.submit([enc.finish()])
        timer.after_submit()
        maps += any(b.promise is not None for b in timer._ring)
        gpu.device._poll(True)
    assert maps <= 2 * 3  # mapped once a batch (and seen in flight for a frame or two), not every frame
    timer.wait_all()
    assert len(timer.timed) == frames and timer.dropped == 0  # the partial batch too
    last = {"a", "b"} if (frames - 1) % 2 else {"a"}  # the latest frame's passes, not a batch's union
    assert set(timer.gpu_ms) == last and all(v is not None and v >= 0 for v in timer.gpu_ms.values())


def test_one_frame_in_every_is_timed_from_the_frame_asked_for(gpu):
    from xframe.gpu import timing
    from xframe.targets.offscreen import OffscreenTarget

    if not gpu.caps.timestamps:
        pytest.skip("the adapter has no timestamp queries")
    timer = timing.PassTimer(gpu, every=4)
    tgt = OffscreenTarget(gpu, 16, 16)
    timer.sample_from(6)  # frames 2, 6, 10, ... (a benchmark's first measured frame: 6)
    writes = []
    for f in range(15):
        timer.begin_frame()
        enc = gpu.device.create_command_encoder()
        w = timer.timestamp_writes("a")
        writes.append(w is not None)
        rp = enc.begin_render_pass(color_attachments=[{"view": tgt.color_view, "load_op": "clear",
                                                       "store_op": "store", "clear_value": (0, 0, 0, 1)}],
                                   timestamp_writes=w)
        rp.end()
        timer.end_frame(enc)
        gpu.queue.submit([enc.finish()])
        timer.after_submit()
    timer.wait_all()
    assert [f for f, timed in enumerate(writes) if timed] == [2, 6, 10, 14]
    assert [f for f, _ in timer.timed] == [2, 6, 10, 14] and len(timer.totals_from(6)) == 3
