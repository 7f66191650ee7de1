"""Mapping a buffer for reading, waited for on the calling thread.

wgpu-py 0.32's `map_sync` waits on its poll thread, which completes the map there and then wakes
the caller: two thread switches a map (and, for mode "READ", an empty submission first, its
workaround for wgpu-native#305). Polling the device on the caller's thread after the copy that
fills the buffer has been submitted reads 1280x720 back 0.24 ms sooner on lavapipe (tiny.x's
frame 4.81 -> 4.55 ms, alternated in one process). The wgpu-py internals this uses (the device's
`_poll`, the promise's `_state`) are those of the pinned wgpu 0.32.0.
"""
from __future__ import annotations

import time

POLL_SECONDS = 5.0  # after this, wgpu-py's own wait takes over (it raises if the map failed)


def fulfilled(device, promise) -> bool:
    """Whether a map has completed, polling the device once without blocking."""
    device._poll(False)
    return promise._state in ("fulfilled", "pending-fulfilled")


def map_read(device, buffer, offset: int = 0, size: int | None = None) -> None:
    """Map `buffer` for reading; the work that fills it must be submitted already (so no
    synchronising submission is needed: "READ_NOSYNC")."""
    promise = buffer.map_async("READ_NOSYNC", offset, size)
    deadline = time.perf_counter() + POLL_SECONDS
    while promise._state == "pending" and time.perf_counter() < deadline:
        device._poll(True)  # blocks until the submitted work is done, then runs the callbacks
    promise.sync_wait()  # settled: returns at once, or raises the map's error
