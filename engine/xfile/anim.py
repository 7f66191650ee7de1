"""AnimationSet / Animation / AnimationKey objects -> typed animation data.

Keys stay as the file stores them (rotation quaternions as (w, x, y, z), matrices as 16 floats
in row-vector layout); turning them into local matrices is the animation stage's job.
"""
from __future__ import annotations

import numpy as np

from .mesh import fail, members, numbers
from .model import KEY_WIDTHS, Animation, AnimationKey, AnimationOptions, AnimationSet
from .tree import DataObject


def build_animation_set(ctx, obj: DataObject) -> AnimationSet:
    animations = [build_animation(ctx, child) for child in obj.children
                  if child.kind == "Animation"]
    last = [int(k.times.max()) for a in animations for k in a.keys if len(k.times)]
    return AnimationSet(obj.name, animations, ctx.ticks_per_second, ctx.ticks_source,
                        max(last, default=0), obj.position)


def build_animation(ctx, obj: DataObject) -> Animation:
    keys, options = [], None
    for child in obj.children:
        if child.kind == "AnimationKey":
            keys.append(build_key(ctx, child))
        elif child.kind == "AnimationOptions":
            v = members(ctx, child, 2)
            options = AnimationOptions(open=int(v[0]) == 1, linear_positions=int(v[1]) == 1)
    refs = obj.references
    target = refs[0].name if refs else None
    if refs and target is None:  # { <GUID> }: the frame with that instance GUID
        target = getattr(ctx.by_guid.get(refs[0].guid), "name", None)
    return Animation(obj.name, target, keys, options, obj.position)


def build_key(ctx, obj: DataObject) -> AnimationKey:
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
