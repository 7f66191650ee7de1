"""Benchmark of the .x loader: load time and MB/s, and the ratio to assimp's importer.

    .venv/bin/python tests/bench/bench_xfile.py [--runs 7] [--json]

Files: tiny.x from the corpus (1.4 MB text, skinned and animated) and a generated grid mesh of
500,000 vertices (about 1,000,000 triangles, texture coordinates; over 20 MB of text, written
into a temporary folder and deleted afterwards) in its text, binary and MSZIP (bzip) forms, the
last two written by xframe.xfile.write_binary. Each figure is the median of ``--runs`` in-process
``xframe.xfile.load`` calls on bytes already in memory (each run the median of 3 loads). When
the ``assimp`` command (Debian assimp-utils) is installed, ``assimp info FILE -r`` runs once per
run, alternating with ours so both see the same machine, and the median of its reported "import
took approx. N seconds" gives the ratio (ours / assimp); tiny.x's runs, ours and assimp's, are
all on one core (both are single-threaded; the 2-core VM's cores differ in speed from moment to
moment), the grid's keep every core for the threaded number pass. Memory: the peak tracemalloc sees during
one load (the input bytes not counted) over the bytes of the arrays the file yields. Targets
(issue 14): text >= 150 MB/s on the grid, binary >= 800 MB/s, tiny.x at most 0.8x assimp's
import time, text memory <= 3x the arrays.
"""
from __future__ import annotations

import argparse
import contextlib
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import tracemalloc
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from xframe.xfile import load, read_tree
from xframe.xfile.write_binary import write_binary

GRID = (1000, 500)  # 500,000 vertices
TARGETS = {"txt": 150.0, "bin": 800.0}
TINY_RATIO_TARGET, MEMORY_TARGET = 0.8, 3.0


def memory_ratio(data: bytes) -> float:
    """Peak traced memory of one load over the bytes of the arrays it yields."""
    tracemalloc.start()
    try:
        xf = load(data)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    arrays = sum(a.nbytes for m in xf.meshes for a in (
        m.positions, m.face_sizes, m.face_indices, m.triangles, m.triangle_faces, m.normals,
        m.normal_indices, m.texcoords, m.colors) if a is not None)
    return peak / max(arrays, 1)


def corpus() -> Path:
    override = os.environ.get("XFRAME_XCORPUS")
    return Path(override) if override else (ROOT / ".." / "shared" / "xcorpus").resolve()


def grid_text(width: int, height: int) -> bytes:
    """A wavy grid as an exporter writes it: "%f" vertices, "3;a,b,c;," triangles, UVs."""
    u, v = np.meshgrid(np.linspace(0, 1, width), np.linspace(0, 1, height))
    pos = np.stack([u * 100, np.sin(u * 40) * np.cos(v * 30) * 2, v * 50], -1).reshape(-1, 3)
    i = np.arange((height - 1) * (width - 1))
    r, c = i // (width - 1), i % (width - 1)
    a = r * width + c
    quads = np.stack([a, a + width, a + width + 1, a + 1], -1)
    tris = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]], 1).reshape(-1, 3)
    uv = np.stack([u, v], -1).reshape(-1, 2)

    def rows(pattern: str, values: np.ndarray) -> str:
        body = ",\n".join([pattern] * len(values)) % tuple(values.reshape(-1).tolist())
        return body + ";\n"

    text = [("xof 0303txt 0032\nFrame grid {\n FrameTransformMatrix {\n"
            "  1.000000,0.000000,0.000000,0.000000,0.000000,1.000000,0.000000,0.000000,"
            "0.000000,0.000000,1.000000,0.000000,0.000000,0.000000,0.000000,1.000000;;\n }\n"
            " Mesh grid {\n"), f"  {len(pos)};\n", rows("  %f;%f;%f;", pos),
            f"  {len(tris)};\n", rows("  3;%d,%d,%d;", tris),
            f"  MeshTextureCoords {{\n   {len(uv)};\n", rows("   %f;%f;", uv), "  }\n }\n}\n"]
    return "".join(text).encode()


def median_load(data: bytes, runs: int) -> float:
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        load(data)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def assimp_once(path: Path) -> float | None:
    exe = shutil.which("assimp")
    if exe is None:
        return None
    out = subprocess.run([exe, "info", str(path), "-r"], capture_output=True, text=True,
                         timeout=600, check=False).stdout
    m = re.search(r"import took approx\. ([0-9.eE+-]+) seconds", out)
    return float(m.group(1)) if m else None


@contextlib.contextmanager
def one_core():
    """This process, and the assimp processes it starts, on one CPU: on a VM whose cores run at
    different speeds from moment to moment, a single-threaded load on one core against an
    import on the other compares the cores. A no-op where affinity cannot be set."""
    if not hasattr(os, "sched_setaffinity"):
        yield
        return
    cpus = os.sched_getaffinity(0)
    os.sched_setaffinity(0, {min(cpus)})
    try:
        yield
    finally:
        os.sched_setaffinity(0, cpus)


def measure(path: Path, runs: int, pin: bool = False):
    """Medians of our load and assimp's import, alternated so both see the same machine (and,
    with pin, the same core), and the median of each run's ratio (a run's loads against the
    import right after them: what the machine's drift between runs does not move)."""
    data = path.read_bytes()
    ours, theirs = [], []
    with one_core() if pin else contextlib.nullcontext():
        for _ in range(runs):
            ours.append(median_load(data, 3))
            theirs.append(assimp_once(path))
    pairs = [a / b for a, b in zip(ours, theirs) if b]
    known = [t for t in theirs if t is not None]
    return (statistics.median(ours), statistics.median(known) if known else None,
            statistics.median(pairs) if pairs else None)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=int, default=9)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    warnings.simplefilter("ignore")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        files = []
        tiny = corpus() / "dxsdk" / "tiny.x"
        if tiny.is_file():
            files.append(("tiny.x", "txt", tiny))
        text = grid_text(*GRID)
        tree = read_tree(text)
        for fmt, data in (("txt", text), ("bin", write_binary(tree)),
                          ("bzip", write_binary(tree, compressed=True))):
            path = Path(tmp) / f"grid500k_{fmt}.x"
            path.write_bytes(data)
            files.append((f"grid 500k vertices ({fmt})", fmt, path))
        for label, fmt, path in files:
            data = path.read_bytes()
            xf = load(data)
            # tiny.x loads on one thread, as assimp imports: both on one core; the grid's text
            # parses its numbers on a thread per core, so its files keep every core
            ours, theirs, paired = measure(path, args.runs, pin=label == "tiny.x")
            # MSZIP files: also the rate over the inflated size (the work after inflating)
            inflated = int.from_bytes(data[16:20], "little") if fmt == "bzip" else len(data)
            rows.append({
                "file": label, "format": fmt, "bytes": len(data),
                "vertices": sum(len(m.positions) for m in xf.meshes),
                "seconds": round(ours, 4), "mb_per_s": round(len(data) / ours / 1e6, 1),
                "inflated_mb_per_s": round(inflated / ours / 1e6, 1),
                "assimp_seconds": theirs,
                "ratio_to_assimp": None if theirs is None else round(ours / theirs, 2),
                "paired_ratio": None if paired is None else round(paired, 2),
                "target_mb_per_s": TARGETS.get(fmt),
                "memory_ratio": round(memory_ratio(data), 2),
            })
    if args.json:
        print(json.dumps(rows, indent=1))
    else:
        print(f"{'file':32} {'MB':>7} {'seconds':>9} {'MB/s':>7} {'assimp s':>9} {'ratio':>6} "
              f"{'paired':>6} {'memory':>7}")
        for r in rows:
            a = "-" if r["assimp_seconds"] is None else f"{r['assimp_seconds']:.4f}"
            q, p = ("-" if r[k] is None else f"{r[k]:.2f}" for k in ("ratio_to_assimp", "paired_ratio"))
            print(f"{r['file']:32} {r['bytes'] / 1e6:7.2f} {r['seconds']:9.4f} "
                  f"{r['mb_per_s']:7.1f} {a:>9} {q:>6} {p:>6} {r['memory_ratio']:6.2f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
