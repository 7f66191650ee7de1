"""Per-pass GPU time from timestamp queries, sampled, and read back without stalling the frame.

One frame in EVERY is timed: lavapipe pays for timestamps on the GPU side too (static.x's fenced
frame 0.896 / 0.926 and tiny.x's ~0.96 of their time without them, A, B, B, A; the demo's
0.996), so a frame that is not measured is not slowed. Timed frames write their passes'
timestamps one after another into a batch's query set; the batch is resolved, copied and mapped
once when BATCH timed frames have filled it, and its times are collected a frame or two later,
when the map has completed, while the next batch fills. Resolving, copying, mapping and
collecting every frame cost 0.18 ms of CPU a frame on lavapipe (tiny.x's `render()` 0.58 ms
against 0.40 without timestamps). A batch still being read back when its turn comes again means
that frame is not timed (counted in `dropped`), never waited for. Without the timestamp-query
feature, `available` is False and every GPU time is None.
"""
from __future__ import annotations

import time
from collections import deque

import numpy as np
import wgpu
from xframe.gpu.mapping import fulfilled

EVERY = 4  # one frame in this many is timed (1: every frame; benchmarks of GPU time set it)
BATCH = 4  # timed frames read back together (GPU times arrive up to EVERY x BATCH frames late)
RING = 2  # batches: one filling while the other is read back


class _Batch:
    __slots__ = ("frames", "promise", "query_set", "readback", "resolve", "sealed", "used")

    def __init__(self, device, count):
        self.query_set = device.create_query_set(label="pass-timestamps", type="timestamp", count=count)
        self.resolve = device.create_buffer(label="timestamps-resolve", size=count * 8,
                                            usage=wgpu.BufferUsage.QUERY_RESOLVE | wgpu.BufferUsage.COPY_SRC)
        self.readback = device.create_buffer(label="timestamps-readback", size=count * 8,
                                             usage=wgpu.BufferUsage.COPY_DST | wgpu.BufferUsage.MAP_READ)
        self.promise = None
        self.reset()

    def reset(self) -> None:
        self.frames: list[tuple[int, tuple[str, ...]]] = []  # each timed frame: number, passes
        self.used = 0  # queries written: two a pass, frame after frame
        self.sealed = False  # resolved and copied: mapped after this frame's submission

    def seal(self, encoder) -> None:
        encoder.resolve_query_set(self.query_set, 0, self.used, self.resolve, 0)
        encoder.copy_buffer_to_buffer(self.resolve, 0, self.readback, 0, 8 * self.used)
        self.sealed = True


class PassTimer:
    def __init__(self, ctx, max_passes: int = 32, every: int = EVERY):
        self.ctx = ctx
        self.max_passes = max_passes
        self.every = every  # one frame in `every` is timed
        self.available = ctx.caps.timestamps
        self.gpu_ms: dict[str, float | None] = {}  # latest timed frame
        self.cpu_ms: dict[str, float] = {}  # latest frame's encoding time per pass
        self.timed: deque[tuple[int, float]] = deque(maxlen=1024)  # (frame number, GPU ms) per timed frame
        self.frame = 0  # frames begun
        self._phase = 0  # the timed frames are those numbered phase + k * every
        self.dropped = 0
        self._build(ctx.device)
        ctx.on_rebuild(self)

    def rebuild(self, ctx) -> None:
        self._build(ctx.device)

    def _build(self, device) -> None:
        self._active: _Batch | None = None
        self._filling = 0
        self._names: list[str] = []
        self._base = 0
        self._ring = [_Batch(device, 2 * self.max_passes * BATCH) for _ in range(RING)] if self.available else []

    # --- recording ------------------------------------------------------------------------------
    def begin_frame(self) -> None:
        self.collect()
        self._names = []
        self._cpu_start: dict[str, float] = {}
        self._active = None
        self.frame += 1
        if self.available and (self.frame - 1 - self._phase) % self.every == 0:
            batch = self._ring[self._filling]
            if batch.sealed and batch.promise is None:  # its frame was never submitted
                batch.reset()
            if batch.promise is not None:  # still read back: skip, never wait
                self.dropped += 1
            else:
                self._active, self._base = batch, batch.used

    def timestamp_writes(self, name: str) -> dict | None:
        """The `timestamp_writes` for a pass named `name` (None when not timed this frame)."""
        if self._active is None or len(self._names) >= self.max_passes:
            self._names.append(name)
            return None
        i = self._base + 2 * len(self._names)
        self._names.append(name)
        return {"query_set": self._active.query_set, "beginning_of_pass_write_index": i,
                "end_of_pass_write_index": i + 1}

    def cpu_begin(self, name: str) -> None:
        self._cpu_start[name] = time.perf_counter()

    def cpu_end(self, name: str) -> None:
        self.cpu_ms[name] = (time.perf_counter() - self._cpu_start.pop(name)) * 1e3

    def end_frame(self, encoder) -> None:
        """Count this frame into its batch, and resolve the batch when it is full (call before
        finishing `encoder`)."""
        batch = self._active
        if batch is None:
            return
        n = min(len(self._names), self.max_passes)
        if n:
            batch.frames.append((self.frame - 1, tuple(self._names[:n])))
            batch.used += 2 * n
        if len(batch.frames) == BATCH:  # at most max_passes a frame: the query set is full
            batch.seal(encoder)

    def after_submit(self) -> None:
        batch, self._active = self._active, None
        if batch is not None and batch.sealed and batch.promise is None:
            # "READ" makes wgpu-py 0.32 submit an empty command buffer first (a workaround for
            # wgpu-native#305), which waits for the frame on lavapipe: 23 ms per frame at 1000
            # draws. The resolve copy is already in this frame's submission, so no sync is needed.
            batch.promise = batch.readback.map_async("READ_NOSYNC", 0, 8 * batch.used)
            self._filling = (self._filling + 1) % RING

    # --- results --------------------------------------------------------------------------------
    def collect(self) -> None:
        """Pick up every batch read back (cheap; never blocks)."""
        device = self.ctx.device
        for batch in self._ring:
            if batch.promise is None or not fulfilled(device, batch.promise):
                continue
            batch.promise.sync_wait()  # already fulfilled: returns at once
            ticks = np.frombuffer(batch.readback.read_mapped(0, 8 * batch.used, copy=False), np.uint64)
            ticks = ticks.astype(np.int64)
            batch.readback.unmap()
            batch.promise = None
            at = 0
            for frame, names in batch.frames:
                begin, end = ticks[at:at + 2 * len(names):2], ticks[at + 1:at + 2 * len(names):2]
                at += 2 * len(names)
                # timestamps are nanoseconds in WebGPU; a reversed pair (clock domain change) is unusable
                self.gpu_ms = {n: (float(e - b) / 1e6 if e >= b else None) for n, b, e in zip(names, begin, end)}
                if all(v is not None for v in self.gpu_ms.values()):
                    self.timed.append((frame, sum(self.gpu_ms.values())))
            batch.reset()

    def wait_all(self, timeout_s: float = 5.0) -> None:
        """Tests and benchmarks: read back every timed frame, the batch still filling too, and
        wait (bounded) until all of them are collected."""
        batch = self._ring[self._filling] if self._ring else None
        if batch is not None and batch.frames and not batch.sealed and batch.promise is None:
            encoder = self.ctx.device.create_command_encoder(label="timestamps")
            batch.seal(encoder)  # its frames' queries were written by earlier submissions
            self.ctx.queue.submit([encoder.finish()])
            batch.promise = batch.readback.map_async("READ_NOSYNC", 0, 8 * batch.used)
            self._filling = (self._filling + 1) % RING
        deadline = time.perf_counter() + timeout_s
        while any(b.promise is not None for b in self._ring) and time.perf_counter() < deadline:
            self.ctx.device._poll(True)
            self.collect()

    def sample_from(self, frame: int) -> int:
        """Time the frame numbered `frame` and every `every`-th after it (a benchmark's first
        measured frame on); returns `frame`."""
        self._phase = frame % self.every
        return frame

    def totals_from(self, frame: int) -> list[float]:
        """GPU ms of the timed frames numbered `frame` on (the first frame begun is 0): a
        benchmark's measured frames, its warm-up left out."""
        return [ms for f, ms in self.timed if f >= frame]

    def table(self) -> str:
        """Per-pass timings as a text table (`xframe capture --timings`)."""
        names = list(dict.fromkeys([*self.cpu_ms, *self.gpu_ms]))
        rows = [f"{'pass':<24}{'cpu ms':>10}{'gpu ms':>10}"]
        for n in names:
            g = self.gpu_ms.get(n)
            gtxt = "n/a" if not self.available else ("-" if g is None else f"{g:.3f}")
            rows.append(f"{n:<24}{self.cpu_ms.get(n, float('nan')):>10.3f}{gtxt:>10}")
        if not self.available:
            rows.append("GPU timings not available: the adapter lacks timestamp-query")
        return "\n".join(rows)
