"""Per-pass timing table and the bench command's record format (not timed assertions)."""
from __future__ import annotations

import json
import re

from xframe_apps.cli import main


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
        assert set(r) == {"scenario", "n", "cpu_ms", "gpu_ms", "frame_ms", "width", "height", "adapter"}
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

    from engine.gpu.timing import PassTimer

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
