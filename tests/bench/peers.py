"""xframe beside its peers, measured in one run (a script, not a test): the table of
docs/performance.md.

    .venv/bin/python tests/bench/peers.py [--rounds 3] [--json out.json]
        [--peers-python ~/.cache/xframe-peers/bin/python] [--shared ../shared]

Each round runs, one after another, every case below as its own process (rows interleaved, so
a change in the machine's speed hits them all alike); the table gives each case's median over
the rounds. The peers (../shared/peers, installed in a venv of their own as its README says)
are skipped, with a note, when that venv or the folder is absent.

  floor           peers/static_limit.py: static.x by a minimal hand-written wgpu renderer
  pygfx           peers/pygfx_bench.py --only static:texture:lean
  xframe static   xframe bench --scenario scene --file static.x with the peers' camera
  xframe static 1 the same scene, every instance given one material
  panda3d tiny    peers/panda3d_tiny.py tiny.x (animated, CPU skinning, whole frame read back)
  xframe tiny     xframe bench --scenario scene --file tiny.x --readback
  xframe demo     xframe bench --scenario demo
  first frame     process start to PNG: xframe capture demo / tiny.x, Panda3D's own figure
Times are medians in ms (first frame: seconds), 1280x720, lavapipe.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
STATIC_CAMERA = "0,9,-22,0,3,0,60"  # the peers' camera (peers/README.md)
# tries of a case per round: Panda3D 1.10.16 loses tiny.x's animation in some processes (an
# IndexError in its Actor; with PYTHONHASHSEED=1 every time), which cost whole rounds before.
# The first try inherits the hash seed; a retry fixes it to one that loaded in every try seen
# (0, 2, 4-7 did; a run with random seeds still lost two of three rounds after three tries)
ATTEMPTS = 3
RETRY_HASH_SEEDS = ("0", "2")


def _json_lines(out: str) -> list[dict]:
    rows = []
    for line in out.splitlines():
        line = line.strip()
        if line.startswith(("{", "[")):
            try:
                value = json.loads(line)
            except json.JSONDecodeError:
                continue
            rows += value if isinstance(value, list) else [value]
    return rows


def _run(cmd, timeout=600, env=None) -> tuple[str, float]:
    t0 = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env, check=False, cwd=ROOT)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(map(str, cmd))} failed: {r.stderr[-800:]}")
    return r.stdout, time.perf_counter() - t0


def cases(shared: Path, peers_python: Path | None, folder: Path) -> dict:
    xf = [sys.executable, "-m", "xframe.apps.cli", "-q"]
    static = shared / "peers" / "static_scene" / "static.x"
    tiny = shared / "xcorpus" / "dxsdk" / "tiny.x"
    bench = [*xf, "bench", "--json", "--frames", "60"]
    out = {}
    if peers_python is not None:
        out["floor"] = ([str(peers_python), str(shared / "peers" / "static_limit.py"), "60"],
                        lambda rows: rows[0]["median_ms"])
        out["pygfx"] = ([str(peers_python), str(shared / "peers" / "pygfx_bench.py"), "--only",
                         "static:texture:lean"], lambda rows: rows[-1]["median_ms"])
    if static.is_file():
        out["xframe static"] = ([*bench, "--file", str(static), "--camera", STATIC_CAMERA],
                                lambda rows: rows[0]["frame_ms"])
        out["xframe static 1"] = ([*bench, "--file", str(static), "--camera", STATIC_CAMERA, "--materials", "1"],
                                  lambda rows: rows[0]["frame_ms"])
    if tiny.is_file():
        if peers_python is not None:
            out["panda3d tiny"] = ([str(peers_python), str(shared / "peers" / "panda3d_tiny.py"), str(tiny)],
                                   lambda rows: rows[0]["frame_ms"])
            out["panda3d first frame"] = ([str(peers_python), str(shared / "peers" / "panda3d_tiny.py"), str(tiny)],
                                          lambda rows: rows[0]["first_frame_s"])
        out["xframe tiny"] = ([*bench, "--file", str(tiny), "--readback", "--frames", "150"],
                              lambda rows: rows[0]["frame_ms"])
        out["first frame tiny"] = ([*xf, "capture", str(tiny), "--out", str(folder / "t.png")], None)
    out["xframe demo"] = ([*bench, "--scenario", "demo"], lambda rows: rows[0]["frame_ms"])
    out["demo gpu"] = ([*bench, "--scenario", "demo"], lambda rows: rows[0]["gpu_ms"])
    out["first frame demo"] = ([*xf, "capture", "demo", "--out", str(folder / "d.png")], None)
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--first-frame-rounds", type=int, default=5)
    p.add_argument("--shared", default=str(ROOT.parent / "shared"))
    p.add_argument("--peers-python", default=os.path.expanduser("~/.cache/xframe-peers/bin/python"))
    p.add_argument("--json", help="also write the raw figures here")
    args = p.parse_args(argv)
    shared = Path(args.shared)
    peers_python = Path(args.peers_python)
    if not peers_python.is_file() or not (shared / "peers").is_dir():
        print(f"note: no peers venv at {peers_python} (or no {shared / 'peers'}): peers skipped", file=sys.stderr)
        peers_python = None
    results: dict[str, list[float]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        table = cases(shared, peers_python, Path(tmp))
        for r in range(max(args.rounds, args.first_frame_rounds)):
            for name, (cmd, pick) in table.items():
                first_frame = pick is None or name == "panda3d first frame"
                if r >= (args.first_frame_rounds if first_frame else args.rounds):
                    continue
                if name == "demo gpu" or name == "panda3d first frame":
                    continue  # read from the same process as their partner row below
                got = None
                for attempt in range(1, ATTEMPTS + 1):
                    env = None if attempt == 1 else os.environ | {
                        "PYTHONHASHSEED": RETRY_HASH_SEEDS[(attempt - 2) % len(RETRY_HASH_SEEDS)]}
                    try:
                        got = _run(cmd, env=env)
                        break
                    except RuntimeError as exc:  # a peer that fails now and then (Panda3D's Actor has)
                        print(f"note: {name} failed (attempt {attempt} of {ATTEMPTS} this round): "
                              f"{str(exc)[-300:]}", file=sys.stderr)
                if got is None:
                    continue
                out, wall = got
                rows = _json_lines(out)
                if pick is None:
                    results.setdefault(name, []).append(wall)
                    continue
                results.setdefault(name, []).append(pick(rows))
                if name == "xframe demo" and rows[0].get("gpu_ms") is not None:
                    results.setdefault("demo gpu", []).append(rows[0]["gpu_ms"])
                if name == "panda3d tiny":
                    results.setdefault("panda3d first frame", []).append(rows[0]["first_frame_s"])
            print(f"round {r + 1} done", file=sys.stderr)
    medians = {k: round(statistics.median(v), 3) for k, v in results.items()}
    print(json.dumps({"medians": medians, "all": results}, indent=1))
    if args.json:
        Path(args.json).write_text(json.dumps({"medians": medians, "all": results}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
