"""Arrays of variable-length records (MeshFace, TimedFloatKeys) as flat leaf items.

A flat template is inlined into its leaves: numeric members and members of a uniform template
(Vector, Matrix4x4). Reader and writers share this view: the reader gathers each leaf of every
record into one column, the writers interleave the columns back into record order.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .templates import Layout, Primitive


class Item(NamedTuple):
    path: tuple  # member names from the record down to this leaf
    prim: Primitive  # the leaf's number type
    width: int  # numbers per element: 1, or the width of a uniform template
    spec: tuple  # dims: ints and ("item", index) for counts read earlier in the record
    var: bool  # its length depends on a count: stored as one flat column
    shape: tuple  # per-record shape when not var
    closes: int  # nested templates that end after this leaf (each writes a ';')
    sub: Layout | None  # the uniform template of the elements, if any


def flatten(layout: Layout) -> tuple[list[Item], list[int]]:
    """(leaf items, indices of the items other items take their length from)."""
    if layout.records is not None:
        return layout.records
    items: list[Item] = []
    counters: set[int] = set()

    def add(lay: Layout, prefix: tuple) -> None:
        scope: dict[str, int] = {}
        for member, prim, sub in lay.members:
            spec = tuple(("item", scope[d]) if isinstance(d, str) else d for d in member.dims)
            counters.update(s[1] for s in spec if isinstance(s, tuple))
            var = any(isinstance(s, tuple) for s in spec)
            if prim is None and sub.uniform is None:
                add(sub, prefix + (member.name,))  # a nested template, inlined
                last = items[-1]
                items[-1] = last._replace(closes=last.closes + 1)
                continue
            width = 1 if prim is not None else sub.width
            shape = () if var else tuple(spec) + ((width,) if width > 1 else ())
            scope[member.name] = len(items)
            items.append(Item(prefix + (member.name,), prim if prim is not None else sub.uniform,
                              width, spec, var, shape, 0, sub))

    add(layout, ())
    layout.records = (items, sorted(counters))
    return layout.records


def column(columns: dict, path: tuple) -> np.ndarray:
    for key in path:
        columns = columns[key]
    return columns


def lengths(items: list[Item], columns: dict, n: int) -> np.ndarray:
    """(n, len(items)) number counts of every leaf of every record."""
    out = np.empty((n, len(items)), np.int64)
    for j, item in enumerate(items):
        length = np.full(n, item.width, np.int64)
        for s in item.spec:
            length *= column(columns, items[s[1]].path).astype(np.int64) if isinstance(s, tuple) \
                else s
        out[:, j] = length
    return out


def ranges(starts: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """Concatenated ``arange(s, s + n)`` for every (s, n), vectorised."""
    total = int(counts.sum())
    if total == 0:
        return np.zeros(0, np.int64)
    first = np.cumsum(counts) - counts
    return np.repeat(starts - first, counts) + np.arange(total)


def interleave(items: list[Item], columns: dict, n: int):
    """Columns -> (numbers in record order as float64, per-record leaf lengths)."""
    sizes = lengths(items, columns, n)
    flat_sizes = sizes.reshape(-1)
    starts = (np.cumsum(flat_sizes) - flat_sizes).reshape(n, len(items))
    out = np.empty(int(flat_sizes.sum()), np.float64)
    for j, item in enumerate(items):
        values = np.asarray(column(columns, item.path)).reshape(-1)
        index = ranges(starts[:, j], sizes[:, j])
        if len(values) != len(index):
            raise ValueError(f"column {'.'.join(item.path)} holds {len(values)} numbers, its "
                             f"counts say {len(index)}")
        out[index] = values
    return out, sizes
