"""The standard templates an animated character is mostly made of, read on their common path.

tiny.x's 234 objects are 47 AnimationKey, 35 SkinWeights and 48 FrameTransformMatrix among
them, and the general reader (values.py) spends most of a load's parsing on them: a few dozen
Python steps and numpy calls per member, for any template. Here each of the three is read in a
handful of steps when its template is exactly the standard one (as declared in the file, or
not declared at all) and its numbers are what they should be: every count an integer the data
holds, every record of an AnimationKey laid out like the first, every DWORD whole. Anything
else returns None with the cursor where it was, and the general reader reads the object again,
giving its values or the error it names; so these readers decide nothing the general one does
not (tests/xfile/test_xfile_fast_read.py compares the two on every corpus file and fixture).
"""
from __future__ import annotations

import numpy as np

from .templates import Templates, primitive, standard_templates
from .tokens import STRING

_DWORD_MAX = 2 ** 32 - 1


def _whole(value: float) -> bool:
    return value.is_integer() and 0 <= value <= _DWORD_MAX


class FastReaders:
    """The fast reader of a template, or None: decided once per template of a file."""

    def __init__(self, templates: Templates):
        self.templates = templates
        self.float = primitive("FLOAT", templates.float_bits).dtype
        self._chosen: dict[int, object] = {}
        self._standard: dict[str, bool] = {}

    def get(self, template):
        key = id(template)
        if key not in self._chosen:
            read = _READERS.get(template.name)
            self._chosen[key] = read if read is not None and self._is_standard(template) else None
        return self._chosen[key]

    def _is_standard(self, template) -> bool:
        """The template and every template its members use have the standard members."""
        name = template.name
        if name not in self._standard:
            std = standard_templates().get(name)
            self._standard[name] = False  # a template reached again through itself: no
            same = std is not None and template.members == std.members
            for m in template.members if same else ():
                if primitive(m.type) is None:
                    sub = self.templates.get(m.type)
                    same = sub is not None and self._is_standard(sub)
                    if not same:
                        break
            self._standard[name] = same
        return self._standard[name]

    def read(self, read, cur) -> dict | None:
        saved = (cur.chunk, cur.k, cur.segs, cur.i)
        values = read(self, cur)
        if values is None:
            cur.chunk, cur.k, cur.segs, cur.i = saved
        return values


def _window(cur, least: int):
    """The numbers from the cursor on (merged across tokens), or None when fewer than least."""
    if cur.k >= len(cur.chunk) and not cur.load_chunk():
        return None
    window = cur.window()
    return window if len(window) >= least else None


def _animation_key(fast: FastReaders, cur) -> dict | None:
    w = _window(cur, 4)
    if w is None:
        return None
    key_type, n_keys, count = float(w[0]), float(w[1]), float(w[3])
    if not (_whole(key_type) and _whole(n_keys) and n_keys > 0 and _whole(count)):
        return None
    n, size = int(n_keys), 2 + int(count)
    end = 2 + n * size
    if end > len(w):
        return None
    block = w[2:end].reshape(n, size)
    if not (block[:, 1] == count).all():
        return None
    times = block[:, 0]
    whole = times.astype(np.uint32)
    if (whole != times).any():
        return None
    cur.skip(end)
    return {"keyType": int(key_type), "nKeys": n, "keys": {
        "time": whole, "tfkeys": {"nValues": np.full(n, int(count), np.uint32),
                                  "values": block[:, 2:].astype(fast.float).reshape(-1)}}}


def _skin_weights(fast: FastReaders, cur) -> dict | None:
    if cur.k < len(cur.chunk):
        return None  # numbers where the bone's name should be
    cur.skip_separators()
    tok = cur.peek()
    if tok[0] != STRING:
        return None
    cur.next()
    w = _window(cur, 17)
    if w is None or not _whole(float(w[0])):
        return None
    n = int(w[0])
    end = 1 + 2 * n + 16
    if end > len(w):
        return None
    indices = w[1:1 + n]
    whole = indices.astype(np.uint32)
    if (whole != indices).any():
        return None
    cur.skip(end)
    return {"transformNodeName": tok[1], "nWeights": n, "vertexIndices": whole,
            "weights": w[1 + n:1 + 2 * n].astype(fast.float),
            "matrixOffset": w[1 + 2 * n:end].astype(fast.float)}


def _frame_transform(fast: FastReaders, cur) -> dict | None:
    w = _window(cur, 16)
    if w is None:
        return None
    cur.skip(16)
    return {"frameMatrix": w[:16].astype(fast.float)}


_READERS = {"AnimationKey": _animation_key, "SkinWeights": _skin_weights,
            "FrameTransformMatrix": _frame_transform}
