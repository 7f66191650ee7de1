"""Sampling a bound animation set: every animated frame of every character in one pass.

Time runs in seconds; the set's ticks per second turn it into ticks. A closed (looping) row
wraps over the set's period (its last key time over all frames, as in D3DX), an open row holds
its first and last keys outside its range. Rotation rows slerp along the shorter arc
(``d3dx.quaternion_slerp``); scale lerps; translation lerps, or follows the Catmull-Rom spline
when the Animation's AnimationOptions ask for spline position quality.
"""

from __future__ import annotations

import numpy as np
from xframe import d3dx
from xframe.anim.srt import LocalPose
from xframe.anim.tracks import BoundSet, Channel, KeyIndex


def sample_pose(bound: BoundSet, seconds) -> LocalPose:
    """Pose of every frame at ``seconds`` (C,) -> LocalPose of shape (C, N, ...).

    Frames (and channels) the set has no keys for keep their rest value.
    """
    ticks = np.asarray(seconds, dtype=np.float64).reshape(-1) * bound.ticks_per_second
    c = len(ticks)
    i0, i1, u, h = _segments(bound.keys, ticks, bound.period_ticks)
    out = []
    for ch, base, sampler, (a, b, key0, _, _) in zip(
            (bound.scale, bound.rotation, bound.translation),
            (bound.base.scale, bound.base.rotation, bound.base.translation),
            (_lerp, _slerp, _translation), bound.keys.parts):
        arr = np.empty((c,) + base.shape)
        arr[:] = base  # the rest values under every query (broadcast_to + copy is slower)
        if len(ch):
            j0, j1 = (i0[:, a:b], i1[:, a:b]) if not key0 else (i0[:, a:b] - key0, i1[:, a:b] - key0)
            arr[:, ch.frames] = sampler(ch, j0, j1, u[:, a:b], h[:, a:b])
        out.append(arr)
    return LocalPose(scale=out[0], rotation=out[1], translation=out[2])


def sample_locals(bound: BoundSet, seconds) -> np.ndarray:
    """(C, N, 4, 4) local matrices; frames the set does not animate keep their rest matrix."""
    m = sample_pose(bound, seconds).matrices()
    return np.where(bound.animated[:, None, None], m, bound.rest_locals).astype(np.float32)


def _segments(keys: KeyIndex, ticks: np.ndarray, period: float):
    """Key pair (i0, i1) around each query and the fraction u in [0, 1], all (C, M), for the
    rows of every channel at once (indices into keys.times)."""
    # plain ufuncs (np.minimum / np.maximum) instead of np.clip and broadcast_to: the same
    # values, without their Python-level wrappers (a third of this function's time)
    t = np.repeat(ticks[:, None], len(keys), axis=1)
    if period > 0.0:
        t = np.where(keys.closed, np.mod(t, period), t)
    t = np.minimum(np.maximum(t, keys.t_first), keys.t_last)
    i0 = np.empty(t.shape, np.intp)
    for a, b, key0, search, row_shift in keys.parts:
        if b > a:  # each channel searches its own keys, shifted per row as when alone
            i0[:, a:b] = np.searchsorted(search, t[:, a:b] + row_shift, side="right") + (key0 - 1)
    i0 = np.minimum(np.maximum(i0, keys.first), keys.last)
    i1 = np.minimum(i0 + 1, keys.last)
    t0 = keys.times[i0]
    h = keys.times[i1] - t0
    u = np.where(h > 0.0, (t - t0) / np.where(h > 0.0, h, 1.0), 0.0)
    return i0, i1, np.minimum(np.maximum(u, 0.0), 1.0), h


def _lerp(ch: Channel, i0, i1, u, h) -> np.ndarray:
    v0 = ch.values[i0]
    return v0 + u[..., None] * (ch.values[i1] - v0)


def _slerp(ch: Channel, i0, i1, u, h) -> np.ndarray:
    return d3dx.quaternion_slerp(ch.values[i0], ch.values[i1], u).astype(np.float64)


def _translation(ch: Channel, i0, i1, u, h) -> np.ndarray:
    linear = _lerp(ch, i0, i1, u, h)
    if not ch.spline.any():
        return linear
    # Cubic Hermite with Catmull-Rom tangents; tangents are per tick, so scale by the span h.
    u2, u3 = u * u, u * u * u
    h00, h10 = 2 * u3 - 3 * u2 + 1, u3 - 2 * u2 + u
    h01, h11 = -2 * u3 + 3 * u2, u3 - u2
    hh = h[..., None]
    spline = (h00[..., None] * ch.values[i0] + (h10[..., None] * hh) * ch.tangents[i0]
              + h01[..., None] * ch.values[i1] + (h11[..., None] * hh) * ch.tangents[i1])
    return np.where(ch.spline[:, None], spline, linear)
