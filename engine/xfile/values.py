"""Reading template members from a Cursor; the shapes they take are described in tree.py.

Arrays are read in bulk. An array of a template with a constant number count is one block,
reshaped. An array of variable-length records (``MeshFace``, ``TimedFloatKeys``) is read from a
window of numbers: the first record is walked to learn its size, and when every record's counts
equal the first's (all triangles, all 16-value keys) the whole array is a strided view of the
window; otherwise record starts are found one record at a time and each member is gathered with
one fancy index. Either way, numbers are converted per member column, never one by one.
"""
from __future__ import annotations

import math

import numpy as np

from .records import flatten, ranges
from .templates import Layout, Primitive, Templates
from .tokens import STRING, describe


class ValueReader:
    def __init__(self, cursor, templates: Templates):
        self.cur = cursor
        self.templates = templates

    def read(self, layout: Layout, what: str) -> dict:
        scope: dict = {}
        marks: dict = {}  # where each scalar was read: a count that is too big is named there
        cur = self.cur
        for member, prim, sub in layout.members:
            name = f"{what}.{member.name}"
            if not member.dims:
                if cur.k >= len(cur.chunk):
                    cur.load_chunk()
                marks[member.name] = cur.mark()
                scope[member.name] = self._single(prim, sub, name)
                continue
            dims = tuple(scope[d] if isinstance(d, str) else d for d in member.dims)
            n = math.prod(dims)
            least = n * (sub.min_numbers if prim is None else int(prim.kind != "s"))
            if least > cur.values_left():
                counts = [d for d in member.dims if isinstance(d, str)]
                at = cur.offset_of(marks[counts[0]], 0) if counts else cur.pending_offset()
                kind = f"'{sub.template.name}'" if prim is None else prim.name
                raise cur.error(at, f"{name}: {n} x {kind} needs at least {least} numbers, but "
                                f"only {cur.values_left()} numbers follow in the whole file")
            if prim is None:
                scope[member.name] = self._template_array(sub, n, dims, name)
            elif prim.kind == "s":
                scope[member.name] = [self._string(f"{name}[{i}]") for i in range(n)]
            else:
                scope[member.name] = self._numbers(n, prim, name).reshape(dims)
        return scope

    # -- single values --------------------------------------------------------------------
    def _single(self, prim: Primitive | None, sub: Layout | None, what: str):
        if prim is None:
            if sub.uniform is not None:
                return self._numbers(sub.width, sub.uniform, what)
            return self.read(sub, what)
        if prim.kind == "s":
            return self._string(what)
        return self._scalar(prim, what)

    def _scalar(self, prim: Primitive, what: str):
        cur = self.cur
        if cur.k >= len(cur.chunk) and not cur.load_chunk():
            raise cur.error(cur.peek()[2], f"{what}: expected a number ({prim.name}), "
                            f"found {describe(cur.peek())}")
        value = float(cur.chunk[cur.k])
        if prim.kind == "i" and not (value.is_integer() and prim.lo <= value <= prim.hi):
            raise cur.error(cur.offset_of(cur.mark(), 0), f"{what}: expected an integer "
                            f"{prim.name} in {prim.lo}..{prim.hi}, found {value:g}")
        cur.k += 1
        if prim.kind == "i":
            return int(value)
        return float(np.asarray(value, prim.dtype)) if prim.dtype == np.float32 else value

    def _string(self, what: str) -> str:
        cur = self.cur
        if cur.k >= len(cur.chunk):
            cur.skip_separators()
        tok = cur.peek()
        if cur.k < len(cur.chunk) or tok[0] != STRING:
            pending = cur.k < len(cur.chunk)
            found = f"number {float(cur.chunk[cur.k]):g}" if pending else describe(tok)
            raise cur.error(cur.pending_offset(), f"{what}: expected a string, found {found}")
        cur.next()
        return tok[1]

    def _numbers(self, n: int, prim: Primitive, what: str) -> np.ndarray:
        cur = self.cur
        mark = cur.mark()
        values = cur.take(n, what)
        return cur.convert(values, prim, what, lambda e: cur.offset_of(mark, e))

    # -- arrays of templates --------------------------------------------------------------
    def _template_array(self, sub: Layout, n: int, dims: tuple, what: str):
        cur = self.cur
        if sub.min_numbers == 0 and sub.min_strings == 0 and n:
            raise cur.error(cur.pending_offset(), f"{what}: array of {n} '{sub.template.name}' "
                            "which holds no data")
        if sub.uniform is not None:
            return self._numbers(n * sub.width, sub.uniform, what).reshape(dims + (sub.width,))
        if not sub.flat:
            return [self._single(None, sub, f"{what}[{i}]") for i in range(n)]
        return self._records(sub, n, what)

    def _records(self, layout: Layout, n: int, what: str) -> dict:
        items, counters = flatten(layout)
        if n == 0:
            return _nest((item.path, np.zeros(_column_shape(item, 0), item.prim.dtype))
                         for item in items)
        cur = self.cur
        window = cur.window()
        mark = cur.mark()
        starts, lengths, size = _walk(cur, items, counters, window, 0, mark, what, 0)
        uniform = n * size <= len(window) and all(
            (window[starts[j]:starts[j] + n * size:size] == window[starts[j]]).all()
            for j in counters)
        gathered = []
        if uniform:  # every record laid out like the first: strided views
            block = window[:n * size].reshape(n, size)
            for j, item in enumerate(items):
                col = block[:, starts[j]:starts[j] + lengths[j]]
                gathered.append((item, col, _strided(cur, mark, size, starts[j], lengths[j])))
            used = n * size
        else:  # find each record's start, then one fancy index per leaf
            offs = np.empty((n, len(items)), np.int64)
            lens = np.empty((n, len(items)), np.int64)
            p = 0
            for i in range(n):
                o, ln, p = _walk(cur, items, counters, window, p, mark, what, i)
                offs[i], lens[i] = o, ln
            for j, item in enumerate(items):
                index = ranges(offs[:, j], lens[:, j])
                gathered.append((item, window[index], _indexed(cur, mark, index)))
            used = p
        columns = []
        for item, col, where in gathered:
            values = cur.convert(col, item.prim, f"{what}.{'.'.join(item.path)}", where)
            columns.append((item.path, values.reshape(_column_shape(item, n))))
        cur.skip(used)
        return _nest(columns)


def _column_shape(item, n: int) -> tuple:
    """A fixed leaf is (n, *shape); a variable one is all records' values, flat."""
    if not item.var:
        return (n,) + item.shape
    rows = -1 if n else 0  # no records: an empty column, not a reshape
    return (rows, item.width) if item.width > 1 else (rows,)


def _walk(cur, items, counters, window, p, mark, what, record):
    """Offsets and lengths of one record's leaves starting at ``p``; returns the end too."""
    starts, lengths, counts = [], [], {}
    for j, item in enumerate(items):
        length = item.width
        for s in item.spec:
            length *= counts[s[1]] if isinstance(s, tuple) else s
        if p + length > len(window):
            found = cur.peek()  # point at what stands where the numbers run out
            raise cur.error(found[2], f"{what}[{record}].{'.'.join(item.path)}: expected "
                            f"{length} numbers, found {len(window) - p} before {describe(found)}")
        if j in counters:
            value = float(window[p])
            if not (value.is_integer() and 0 <= value <= item.prim.hi):
                raise cur.error(cur.offset_of(mark, p), f"{what}[{record}].{'.'.join(item.path)}"
                                f": expected a count ({item.prim.name}), found {value:g}")
            counts[j] = int(value)
        starts.append(p)
        lengths.append(length)
        p += length
    return starts, lengths, p


def _nest(columns) -> dict:
    """{("tfkeys", "values"): a} -> {"tfkeys": {"values": a}}"""
    out: dict = {}
    for path, values in columns:
        target = out
        for key in path[:-1]:
            target = target.setdefault(key, {})
        target[path[-1]] = values
    return out


def _strided(cur, mark, size, base, stride):
    return lambda e: cur.offset_of(mark, (e // stride) * size + base + e % stride) if stride \
        else cur.offset_of(mark, base)


def _indexed(cur, mark, index):
    return lambda e: cur.offset_of(mark, int(index[e]))
