"""An AnimationSet bound to a Hierarchy: its keys regrouped into three channels (rotation,
scale, translation), each with the keys of every animated frame concatenated into one array.

Sampling then does one searchsorted per channel for all frames (and all characters) at once:
every row's key times are shifted by ``row * stride`` so that the concatenation stays sorted
and a query for row r can only land among row r's keys.

Done here, once per set:
- frame names resolved to hierarchy indices (an unknown frame is an AnimationError naming it);
- rotation keys converted from the file's (w, x, y, z) to conjugated D3DX quaternions and
  normalised (files round them to 6 decimals and D3DX's matrix does not normalise);
- matrix keys (types 3 and 4) decomposed into S, R, T keys at the same times
  (``srt.decompose_srt``), so they interpolate like the others: S lerp, R slerp, T lerp;
- Catmull-Rom tangents for translation rows whose AnimationOptions ask for spline quality;
- rows whose keys are all equal (exporters write many constant tracks) folded into ``base``,
  the per-set starting pose, so that sampling only visits rows that move.
A channel a frame has no keys for keeps that frame's rest value (from its FrameTransformMatrix).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from xframe.anim.keys import (
    CLOSED,
    SPLINE,
    Animation,
    AnimationError,
    AnimationKey,
    AnimationSet,
    KeyType,
    quaternions_from_x,
)
from xframe.anim.srt import LocalPose, decompose_srt
from xframe.pose.hierarchy import Hierarchy


@dataclass(frozen=True, eq=False)
class Channel:
    """One kind of key for M animated frames, K keys in all, values of width d."""

    frames: np.ndarray      # (M,) hierarchy index of each row
    first: np.ndarray       # (M,) index of the row's first key in times/values
    last: np.ndarray        # (M,) index of its last key
    t_first: np.ndarray     # (M,) its first and last key times, in ticks
    t_last: np.ndarray
    closed: np.ndarray      # (M,) bool: loops over the set's period (else clamps)
    times: np.ndarray       # (K,) key times in ticks
    values: np.ndarray      # (K, d)
    search: np.ndarray      # (K,) times shifted per row, sorted: what searchsorted runs on
    row_shift: np.ndarray   # (M,) the shift added to row r's query times
    tangents: np.ndarray | None  # (K, d) Catmull-Rom tangents (per tick), translation only
    spline: np.ndarray | None    # (M,) bool: rows interpolated with the tangents

    @property
    def width(self) -> int:
        return self.values.shape[1]

    def __len__(self) -> int:
        return len(self.frames)


@dataclass(frozen=True, eq=False)
class KeyIndex:
    """The rows of the three channels (scale, rotation, translation) side by side, so that
    the sampler finds every row's key pair and fraction in one pass: per-row arrays of all
    rows, key indices into ``times`` (the channels' key times concatenated), and per channel
    its rows, its first key there and its own sorted search (its row shifts kept, so each
    query compares the same numbers a channel alone would)."""

    first: np.ndarray       # (M,) each row's first and last key in times
    last: np.ndarray
    t_first: np.ndarray     # (M,)
    t_last: np.ndarray
    closed: np.ndarray      # (M,) bool
    times: np.ndarray       # (K,)
    parts: tuple            # per channel: (row start, row stop, first key, search, row_shift)

    def __len__(self) -> int:
        return len(self.first)


def key_index(channels) -> KeyIndex:
    rows = keys = 0
    parts, first, last = [], [], []
    for ch in channels:
        parts.append((rows, rows + len(ch), keys, ch.search, ch.row_shift))
        first.append(ch.first + keys)
        last.append(ch.last + keys)
        rows, keys = rows + len(ch), keys + len(ch.times)
    return KeyIndex(first=np.concatenate(first), last=np.concatenate(last),
                    t_first=np.concatenate([ch.t_first for ch in channels]),
                    t_last=np.concatenate([ch.t_last for ch in channels]),
                    closed=np.concatenate([ch.closed for ch in channels]),
                    times=np.concatenate([ch.times for ch in channels]), parts=tuple(parts))


@dataclass(frozen=True, eq=False)
class BoundSet:
    source: AnimationSet
    rotation: Channel       # rows that move; constant rows are already in base
    scale: Channel
    translation: Channel
    base: LocalPose         # (N, ...) rest pose with the constant rows applied
    rest_locals: np.ndarray  # (N, 4, 4) the FrameTransformMatrix values
    animated: np.ndarray    # (N,) bool: frames with keys of any kind in this set
    period_ticks: float
    keys: KeyIndex          # scale, rotation and translation rows together, in that order

    @property
    def name(self) -> str:
        return self.source.name

    @property
    def ticks_per_second(self) -> float:
        return self.source.ticks_per_second


def bind_set(hierarchy: Hierarchy, aset: AnimationSet) -> BoundSet:
    rows: dict[str, list] = {"rotation": [], "scale": [], "translation": []}
    base = dict(zip(("scale", "rotation", "translation"), decompose_srt(hierarchy.locals)))
    seen: set[int] = set()
    for anim in aset.animations:
        frame = _frame_of(hierarchy, aset, anim)
        if frame in seen:
            raise AnimationError(f"animation set {aset.name!r} animates frame "
                                 f"{anim.frame_name!r} twice")
        seen.add(frame)
        for kind, times, values in channels_of(aset, anim):
            if np.all(values == values[0]):
                base[kind][frame] = values[0]
            else:
                rows[kind].append((frame, times, values, anim))
    animated = np.zeros(len(hierarchy), dtype=bool)
    animated[list(seen)] = True
    scale, rotation = _channel(rows["scale"], 3), _channel(rows["rotation"], 4)
    translation = _channel(rows["translation"], 3, tangents=True)
    return BoundSet(
        source=aset,
        rotation=rotation,
        scale=scale,
        translation=translation,
        base=LocalPose(**base),
        rest_locals=hierarchy.locals,
        animated=animated,
        period_ticks=aset.period_ticks,
        keys=key_index((scale, rotation, translation)),
    )


def _frame_of(hierarchy: Hierarchy, aset: AnimationSet, anim: Animation) -> int:
    if anim.frame_name not in hierarchy:
        raise AnimationError(f"animation set {aset.name!r} animates frame {anim.frame_name!r}, "
                             "which is not in the hierarchy")
    return hierarchy.index(anim.frame_name)


def channels_of(aset: AnimationSet, anim: Animation):
    """[(kind, ticks, values), ...] of one Animation as the sampler plays it: rotation keys
    conjugated and normalised, matrix keys decomposed (decompose_srt); AnimationError for
    repeated or mixed key types and zero quaternions."""
    by_type: dict[KeyType, AnimationKey] = {}
    for key in anim.keys:
        kind = KeyType.MATRIX if key.key_type == KeyType.MATRIX_ALT else key.key_type
        if kind in by_type:
            raise AnimationError(f"animation set {aset.name!r}, frame {anim.frame_name!r}: "
                                 f"two {kind.name.lower()} AnimationKeys")
        by_type[kind] = key
    if KeyType.MATRIX in by_type and len(by_type) > 1:
        raise AnimationError(f"animation set {aset.name!r}, frame {anim.frame_name!r}: matrix "
                             "keys cannot be mixed with rotation, scale or position keys")
    if KeyType.MATRIX in by_type:
        key = by_type[KeyType.MATRIX]
        s, q, t = decompose_srt(key.values.reshape(-1, 4, 4))
        return [("rotation", key.times, q), ("scale", key.times, s),
                ("translation", key.times, t)]
    out = []
    if KeyType.ROTATION in by_type:
        key = by_type[KeyType.ROTATION]
        q = quaternions_from_x(key.values)
        norm = np.linalg.norm(q, axis=-1, keepdims=True)
        if np.any(norm == 0.0):
            raise AnimationError(f"animation set {aset.name!r}, frame {anim.frame_name!r}: "
                                 "a rotation key is the zero quaternion")
        out.append(("rotation", key.times, q / norm))
    if KeyType.SCALE in by_type:
        out.append(("scale", by_type[KeyType.SCALE].times, by_type[KeyType.SCALE].values))
    if KeyType.POSITION in by_type:
        key = by_type[KeyType.POSITION]
        out.append(("translation", key.times, key.values))
    return out


def _channel(rows: list, width: int, tangents: bool = False) -> Channel:
    counts = np.array([len(r[1]) for r in rows], dtype=np.int64)
    first = np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.int64) if rows else counts
    times = np.concatenate([r[1] for r in rows]) if rows else np.zeros(0)
    values = np.concatenate([r[2] for r in rows]) if rows else np.zeros((0, width))
    t_min = float(times.min(initial=0.0))
    stride = float(times.max(initial=0.0)) - t_min + 1.0
    row_shift = np.arange(len(rows)) * stride - t_min
    search = times + np.repeat(row_shift, counts)
    closed = np.array([r[3].open_closed == CLOSED for r in rows], dtype=bool)
    spline = tan = None
    if tangents:
        spline = np.array([r[3].position_quality == SPLINE for r in rows], dtype=bool)
        tan = np.zeros_like(values)
        for i, (_, t, v, anim) in enumerate(rows):
            if spline[i]:
                tan[first[i]:first[i] + counts[i]] = catmull_rom_tangents(
                    t, v, periodic=anim.open_closed == CLOSED)
    return Channel(
        frames=np.array([r[0] for r in rows], dtype=np.int64),
        first=first, last=first + counts - 1,
        t_first=times[first] if rows else np.zeros(0),
        t_last=times[first + counts - 1] if rows else np.zeros(0),
        closed=closed, times=times, values=values.astype(np.float64),
        search=search, row_shift=row_shift, tangents=tan, spline=spline)


def catmull_rom_tangents(times: np.ndarray, values: np.ndarray, periodic: bool) -> np.ndarray:
    """Per-key tangents (value per tick) for a non-uniform Catmull-Rom spline.

    Inner keys: (p[i+1] - p[i-1]) / (t[i+1] - t[i-1]). End keys: one-sided differences, or, for
    a closed track whose last key repeats the first (a seamless loop), the wrapped-around
    central difference so the loop has no kink.
    """
    t = np.asarray(times, dtype=np.float64)
    p = np.asarray(values, dtype=np.float64)
    k = len(t)
    m = np.zeros_like(p)
    if k < 2:
        return m
    m[1:-1] = _slope(p[2:] - p[:-2], t[2:] - t[:-2])
    m[0] = _slope(p[1] - p[0], t[1] - t[0])
    m[-1] = _slope(p[-1] - p[-2], t[-1] - t[-2])
    if periodic and k >= 3 and np.allclose(p[0], p[-1], rtol=0.0, atol=1e-6):
        wrap = _slope(p[1] - p[-2], (t[1] - t[0]) + (t[-1] - t[-2]))
        m[0] = m[-1] = wrap
    return m


def _slope(dp: np.ndarray, dt) -> np.ndarray:
    dt = np.asarray(dt, dtype=np.float64)
    # Keys at the same time (a step) get a flat tangent instead of a division by zero.
    safe = np.where(dt > 0.0, dt, 1.0)
    return np.where(np.expand_dims(dt > 0.0, -1), dp / np.expand_dims(safe, -1), 0.0)
