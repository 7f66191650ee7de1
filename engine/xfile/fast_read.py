"""The standard templates an animated character is mostly made of, read on their common path.

tiny.x's 234 objects are 47 AnimationKey, 35 SkinWeights and 48 FrameTransformMatrix among
them, and the general reader (values.py) spends most of a load's parsing on them: a few dozen
Python steps and numpy calls per member, for any template. Here each of the three is read in a
few steps when its template is exactly the standard one (as declared in the file, or not
declared at all): the counts are checked as the numbers are taken, and what needs numpy (that
every record of an AnimationKey is laid out like the first, that times and vertex indices are
whole DWORDs, the conversions to the template's types) is done once for all objects of a kind
when the parse ends (`finish`), instead of a handful of small numpy calls per object. An object
whose counts do not fit declines at once (the cursor where it was, the general reader reads
it); a failed check at the end, or any error during such a parse, makes the parser read the
whole file again with the general reader alone, whose values or first error in file order are
then what the load gives. So these readers decide nothing the general one does not
(tests/xfile/test_xfile_fast_read.py compares the two on every corpus file and fixture).
"""
from __future__ import annotations

import itertools

import numpy as np

from .tokens import COMMA, NUMBERS, SEMICOLON, STRING

_DWORD_MAX = 2 ** 32 - 1
_MORE = (NUMBERS, SEMICOLON, COMMA)  # tokens after which Cursor.window may find more numbers


def _whole(value: float) -> bool:
    return value.is_integer() and 0 <= value <= _DWORD_MAX


class FastReaders:
    """The fast reader of a template (or None), decided once per template of a file, and the
    checks and conversions its objects left for `finish`."""

    def __init__(self, templates):
        self.templates = templates  # templates.Templates (not imported: parse imports this)
        self.float = templates.primitive("FLOAT").dtype
        self._chosen: dict[int, object] = {}
        self._standard: dict[str, bool] = {}
        self.keys: list = []  # (the keys dict to fill, the (n, 2 + count) block, count)
        self.skins: list = []  # (the values dict to fill, the numbers after nWeights, n)
        self.matrices: list = []  # (the values dict to fill, the 16 numbers)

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
            std = self.templates.standard(name)
            self._standard[name] = False  # a template reached again through itself: no
            same = std is not None and template.members == std.members
            for m in template.members if same else ():
                if self.templates.primitive(m.type) is None:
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

    def finish(self) -> bool:
        """Every deferred check and conversion, in bulk; False when a check fails (the caller
        then reads the file with the general reader alone)."""
        return self._finish_keys() and self._finish_skins() and self._finish_matrices()

    def _finish_keys(self) -> bool:
        if not self.keys:
            return True
        blocks = [b for _, b, _ in self.keys]
        sizes = [len(b) for b in blocks]
        counts = np.repeat(np.array([c for *_, c in self.keys]), sizes)
        if (np.concatenate([b[:, 1] for b in blocks]) != counts).any():
            return False  # a record whose count differs from its key's first
        times = np.concatenate([b[:, 0] for b in blocks])
        whole = times.astype(np.uint32)
        if (whole != times).any():
            return False
        counts = counts.astype(np.uint32)
        values = cast_together([b[:, 2:] for b in blocks], self.float)  # by key width: 16, 4, 3
        for (keys, _, _), a, b, rows in zip(self.keys, *_bounds(sizes), values):
            keys["time"] = whole[a:b]
            keys["tfkeys"]["nValues"] = counts[a:b]
            keys["tfkeys"]["values"] = rows.reshape(-1)
        return True

    def _finish_skins(self) -> bool:
        if not self.skins:
            return True
        sizes = [n for *_, n in self.skins]
        indices = np.concatenate([w[:n] for _, w, n in self.skins])
        whole = indices.astype(np.uint32)
        if (whole != indices).any():
            return False
        weights = np.concatenate([w[n:2 * n] for _, w, n in self.skins]).astype(self.float)
        offsets = np.stack([w[2 * n:2 * n + 16] for _, w, n in self.skins]).astype(self.float)
        for (values, _, _), a, b, offset in zip(self.skins, *_bounds(sizes), offsets):
            values["vertexIndices"], values["weights"] = whole[a:b], weights[a:b]
            values["matrixOffset"] = offset
        return True

    def _finish_matrices(self) -> bool:
        if self.matrices:
            for (values, _), m in zip(self.matrices, np.stack([w for _, w in self.matrices])
                                      .astype(self.float)):
                values["frameMatrix"] = m
        return True


def _bounds(sizes: list[int]):
    ends = list(itertools.accumulate(sizes))
    return [0, *ends[:-1]], ends


def cast_together(parts: list[np.ndarray], dtype) -> list[np.ndarray]:
    """Each 2-D part cast to dtype, in order; the parts with the same column count in one cast,
    then sliced back (a cast per part costs more than the slicing; np.split costs microseconds
    a piece)."""
    out: list = [None] * len(parts)
    for width in {p.shape[1] for p in parts}:
        group = [i for i, p in enumerate(parts) if p.shape[1] == width]
        rows, at = np.concatenate([parts[i] for i in group]).astype(dtype), 0
        for i in group:
            out[i], at = rows[at:at + len(parts[i])], at + len(parts[i])
    return out


def _window(cur, least: int):
    """The numbers from the cursor on (merged across tokens), or None when fewer than least."""
    if cur.k >= len(cur.chunk) and not cur.load_chunk():
        return None
    if cur.peeks[cur.i][0] in _MORE:  # numbers may go on past this token
        window = cur.window()
    else:  # the usual case: the current token's numbers are all there is
        window = cur.chunk[cur.k:] if cur.k else cur.chunk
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
    keys = {"time": None, "tfkeys": {"nValues": None, "values": None}}
    fast.keys.append((keys, w[2:end].reshape(n, size), count))
    cur.skip(end)
    return {"keyType": int(key_type), "nKeys": n, "keys": keys}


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
    values = {"transformNodeName": tok[1], "nWeights": n, "vertexIndices": None,
              "weights": None, "matrixOffset": None}
    fast.skins.append((values, w[1:end], n))
    cur.skip(end)
    return values


def _frame_transform(fast: FastReaders, cur) -> dict | None:
    w = _window(cur, 16)
    if w is None:
        return None
    values = {"frameMatrix": None}
    fast.matrices.append((values, w[:16]))
    cur.skip(16)
    return values


_READERS = {"AnimationKey": _animation_key, "SkinWeights": _skin_weights,
            "FrameTransformMatrix": _frame_transform}
