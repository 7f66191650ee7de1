"""Per-pass GPU time from timestamp queries, read back without stalling the frame.

A ring of readback buffers: frame N resolves its queries into ring[N % K] and maps it; the
result is collected a few frames later when the map has completed. A slot still in flight when
its turn comes again means that frame is not timed (counted in `dropped`), never waited for.
Without the timestamp-query feature, `available` is False and every GPU time is None.
"""
from __future__ import annotations

import time
from collections import deque

import numpy as np
import wgpu

RING = 3


def _promise_done(device, promise) -> bool:
    # wgpu-py 0.32 only advances map_async when the device is polled; poll without blocking.
    device._poll(False)
    return promise._state in ("fulfilled", "pending-fulfilled")


class _Slot:
    __slots__ = ("names", "promise", "readback", "resolve")

    def __init__(self, device, nbytes):
        self.resolve = device.create_buffer(label="timestamps-resolve", size=nbytes,
                                            usage=wgpu.BufferUsage.QUERY_RESOLVE | wgpu.BufferUsage.COPY_SRC)
        self.readback = device.create_buffer(label="timestamps-readback", size=nbytes,
                                             usage=wgpu.BufferUsage.COPY_DST | wgpu.BufferUsage.MAP_READ)
        self.promise = None
        self.names: tuple[str, ...] = ()


class PassTimer:
    def __init__(self, ctx, max_passes: int = 32):
        self.ctx = ctx
        self.max_passes = max_passes
        self.available = ctx.caps.timestamps
        self.gpu_ms: dict[str, float | None] = {}  # latest completed frame
        self.cpu_ms: dict[str, float] = {}  # latest frame's encoding time per pass
        self.totals: deque[float] = deque(maxlen=1024)  # GPU ms per completed frame (bench medians)
        self.dropped = 0
        self._build(ctx.device)
        ctx.on_rebuild(self)

    def rebuild(self, ctx) -> None:
        self._build(ctx.device)

    def _build(self, device) -> None:
        self._frame = 0
        self._active: _Slot | None = None
        self._names: list[str] = []
        if not self.available:
            self.query_set, self._ring = None, []
            return
        count = 2 * self.max_passes
        self.query_set = device.create_query_set(label="pass-timestamps", type="timestamp", count=count)
        self._ring = [_Slot(device, count * 8) for _ in range(RING)]

    # --- recording ------------------------------------------------------------------------------
    def begin_frame(self) -> None:
        self.collect()
        self._names = []
        self._cpu_start: dict[str, float] = {}
        self._active = None
        if self.available:
            slot = self._ring[self._frame % RING]
            if slot.promise is not None:  # still in flight from RING frames ago: skip, never wait
                self.dropped += 1
            else:
                self._active = slot
        self._frame += 1

    def timestamp_writes(self, name: str) -> dict | None:
        """The `timestamp_writes` for a pass named `name` (None when not timed this frame)."""
        if self._active is None or len(self._names) >= self.max_passes:
            self._names.append(name)
            return None
        i = len(self._names)
        self._names.append(name)
        return {"query_set": self.query_set, "beginning_of_pass_write_index": 2 * i,
                "end_of_pass_write_index": 2 * i + 1}

    def cpu_begin(self, name: str) -> None:
        self._cpu_start[name] = time.perf_counter()

    def cpu_end(self, name: str) -> None:
        self.cpu_ms[name] = (time.perf_counter() - self._cpu_start.pop(name)) * 1e3

    def end_frame(self, encoder) -> None:
        """Resolve this frame's queries into its ring slot (call before finishing `encoder`)."""
        slot = self._active
        if slot is None:
            return
        n = min(len(self._names), self.max_passes)
        if n == 0:
            self._active = None
            return
        encoder.resolve_query_set(self.query_set, 0, 2 * n, slot.resolve, 0)
        encoder.copy_buffer_to_buffer(slot.resolve, 0, slot.readback, 0, 16 * n)
        slot.names = tuple(self._names[:n])

    def after_submit(self) -> None:
        slot, self._active = self._active, None
        if slot is not None and slot.names:
            # "READ" makes wgpu-py 0.32 submit an empty command buffer first (a workaround for
            # wgpu-native#305), which waits for the frame on lavapipe: 23 ms per frame at 1000
            # draws. The resolve copy is already in this frame's submission, so no sync is needed.
            slot.promise = slot.readback.map_async("READ_NOSYNC", 0, 16 * len(slot.names))

    # --- results --------------------------------------------------------------------------------
    def collect(self) -> None:
        """Pick up every finished slot (cheap; never blocks)."""
        device = self.ctx.device
        for slot in self._ring:
            if slot.promise is None or not _promise_done(device, slot.promise):
                continue
            slot.promise.sync_wait()  # already fulfilled: returns at once
            ticks = np.frombuffer(slot.readback.read_mapped(0, 16 * len(slot.names), copy=False), np.uint64)
            slot.readback.unmap()
            slot.promise = None
            begin, end = ticks[0::2].astype(np.int64), ticks[1::2].astype(np.int64)
            # timestamps are nanoseconds in WebGPU; a reversed pair (clock domain change) is unusable
            self.gpu_ms = {n: (float(e - b) / 1e6 if e >= b else None)
                           for n, b, e in zip(slot.names, begin, end)}
            if all(v is not None for v in self.gpu_ms.values()):
                self.totals.append(sum(self.gpu_ms.values()))

    def wait_all(self, timeout_s: float = 5.0) -> None:
        """Tests and benchmarks: wait (bounded) until every in-flight slot has been collected."""
        deadline = time.perf_counter() + timeout_s
        while any(s.promise is not None for s in self._ring) and time.perf_counter() < deadline:
            self.ctx.device._poll(True)
            self.collect()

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
