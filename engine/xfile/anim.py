"""AnimationSet / Animation / AnimationKey objects -> typed animation data.

Keys stay as the file stores them (rotation quaternions as (w, x, y, z), matrices as 16 floats
in row-vector layout); turning them into local matrices is the animation stage's job.
"""
from __future__ import annotations

import numpy as np

from .errors import XFileError
from .fast_read import cast_together
from .mesh import fail, members, numbers
from .model import KEY_WIDTHS, Animation, AnimationKey, AnimationOptions, AnimationSet
from .tree import DataObject


def build_animation_set(ctx, obj: DataObject) -> AnimationSet:
    children = [child for child in obj.children if child.kind == "Animation"]
    try:  # every key's numpy checks and conversion done once for the set
        keys = _build_keys(ctx, [k for a in children for k in a.children if k.kind == "AnimationKey"])
    except XFileError:
        keys = None  # the keys one by one, in file order: the first bad one names the error
    animations = [build_animation(ctx, child, keys) for child in children]
    last = [int(k.times.max()) for a in animations for k in a.keys if len(k.times)]
    return AnimationSet(obj.name, animations, ctx.ticks_per_second, ctx.ticks_source,
                        max(last, default=0), obj.position)


def build_animation(ctx, obj: DataObject, built: dict | None = None) -> Animation:
    keys, options = [], None
    for child in obj.children:
        if child.kind == "AnimationKey":
            key = built.get(id(child)) if built is not None else None
            keys.append(key if key is not None else build_key(ctx, child))
        elif child.kind == "AnimationOptions":
            v = members(ctx, child, 2)
            options = AnimationOptions(open=int(v[0]) == 1, linear_positions=int(v[1]) == 1)
    refs = obj.references
    target = refs[0].name if refs else None
    if refs and target is None:  # { <GUID> }: the frame with that instance GUID
        target = getattr(ctx.by_guid.get(refs[0].guid), "name", None)
    return Animation(obj.name, target, keys, options, obj.position)


def _build_keys(ctx, objs: list[DataObject]) -> dict | None:
    """id(AnimationKey object) -> AnimationKey for all of a set's keys, or None when one is
    irregular (build_key then builds each and names the error): the checks of build_key on
    all keys' concatenated counts and times, the values of each key width cast together."""
    if not objs:
        return {}
    parts = [_key_parts(ctx, obj) for obj in objs]
    sizes = [len(times) for _, times, _, _ in parts]
    widths = np.repeat(np.array([KEY_WIDTHS[t] for t, *_ in parts]), sizes)
    if (np.concatenate([counts for *_, counts, _ in parts]) != widths).any():
        return None
    times = np.concatenate([times for _, times, _, _ in parts])
    starts = np.cumsum(sizes[:-1], dtype=np.int64)  # where each key after the first starts
    down = times[1:] < times[:-1]
    # a key's first time may be below the last key's last (keys without times start nothing)
    down[starts[(starts > 0) & (starts < len(times))] - 1] = False
    if down.any():
        return None
    values = cast_together([flat.reshape(-1, KEY_WIDTHS[t]) for t, _, _, flat in parts], np.float64)
    return {id(obj): AnimationKey(key_type, times, rows)
            for obj, (key_type, times, _, _), rows in zip(objs, parts, values)}


def _key_parts(ctx, obj: DataObject):
    """(key type, times, counts, flat values) of an AnimationKey, its structure checked."""
    v = members(ctx, obj, 3)
    key_type = int(v[0])
    if key_type not in KEY_WIDTHS:
        raise fail(ctx, obj, f"keyType {key_type}: expected 0 (rotation), 1 (scale), "
                   "2 (position), 3 or 4 (matrix)")
    cols = list(v[2].values()) if isinstance(v[2], dict) else []
    timed = list(cols[1].values()) if len(cols) == 2 and isinstance(cols[1], dict) else []
    if len(timed) != 2:
        raise fail(ctx, obj, "keys: expected TimedFloatKeys records (time, nValues, values)")
    times = numbers(ctx, obj, cols[0], (-1,), "keys.time").astype(np.uint32, copy=False)
    counts = numbers(ctx, obj, timed[0], (-1,), "keys.tfkeys.nValues")
    flat = numbers(ctx, obj, timed[1], (-1,), "keys.tfkeys.values")
    return key_type, times, counts, flat


def build_key(ctx, obj: DataObject) -> AnimationKey:
    key_type, times, counts, flat = _key_parts(ctx, obj)
    width = KEY_WIDTHS[key_type]
    if len(counts) and (counts != width).any():
        k = int(np.argmax(counts != width))
        raise fail(ctx, obj, f"key {k} has {int(counts[k])} values; a type {key_type} key has "
                   f"{width}")
    if len(times) > 1 and (times[1:] < times[:-1]).any():
        k = int(np.argmax(times[1:] < times[:-1])) + 1
        raise fail(ctx, obj, f"key times must not decrease: key {k} at {int(times[k])} follows "
                   f"{int(times[k - 1])}")
    return AnimationKey(key_type, times, flat.astype(np.float64).reshape(-1, width))
