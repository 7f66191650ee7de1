"""A frame hierarchy as parallel arrays, and its world matrices (combined = local × parent).

Input, one entry per .x Frame (any order, as long as parents are valid indices):

- ``names``: tuple of str, ``""`` for an unnamed frame (unnamed frames cannot be looked up).
- ``parents``: (N,) int, the parent's index or -1 for a top-level frame; several roots are fine.
- ``locals``: (N, 4, 4) float32, each frame's FrameTransformMatrix (D3DX row-vector layout).

The constructor checks the parents (range, no cycles) and precomputes the depth levels once;
``world_matrices`` then does one batched matmul per depth level instead of visiting frames one
by one. Every function here takes extra leading axes, so (C, N, 4, 4) locals for C characters
sharing one skeleton are combined in the same number of NumPy calls as one character.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from xframe.errors import InputError


class HierarchyError(InputError):
    """Malformed hierarchy: a parent out of range, a cycle, or mismatched array lengths."""


@dataclass(frozen=True, eq=False)
class Hierarchy:
    names: tuple[str, ...]
    parents: np.ndarray
    locals: np.ndarray
    # Derived in __post_init__: depth per frame, a parent-first order, and per depth level the
    # (children, their parents) index arrays that world_matrices walks.
    depth: np.ndarray = field(init=False, repr=False)
    order: np.ndarray = field(init=False, repr=False)
    levels: tuple[tuple[np.ndarray, np.ndarray], ...] = field(init=False, repr=False)
    _by_name: dict[str, int] = field(init=False, repr=False)
    # world_matrices' walk in parent-first order: per level the (start, stop) of its frames
    # there and their parents' positions there, and the way back to file order
    _runs: tuple[tuple[int, int, np.ndarray], ...] = field(init=False, repr=False)
    _back: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        names = tuple(self.names)
        parents = np.asarray(self.parents, dtype=np.int64).reshape(-1)
        local = np.ascontiguousarray(self.locals, dtype=np.float32)
        n = len(names)
        if parents.shape != (n,) or local.shape != (n, 4, 4):
            raise HierarchyError(
                f"hierarchy arrays disagree: {n} names, parents {parents.shape}, "
                f"locals {local.shape} (expected ({n},) and ({n}, 4, 4))")
        bad = np.flatnonzero((parents < -1) | (parents >= n) | (parents == np.arange(n)))
        if bad.size:
            i = int(bad[0])
            raise HierarchyError(f"frame {i} ({names[i]!r}) has invalid parent {int(parents[i])}")
        depth = _depths(parents, names)
        order = np.argsort(depth, kind="stable")
        levels = []
        for d in range(1, int(depth.max(initial=0)) + 1):
            child = np.flatnonzero(depth == d)
            levels.append((child, parents[child]))
        back = np.empty(n, np.intp)
        back[order] = np.arange(n)
        bounds = np.searchsorted(depth[order], np.arange(len(levels) + 2))
        runs = tuple((int(bounds[d]), int(bounds[d + 1]), back[parents[order[bounds[d]:bounds[d + 1]]]])
                     for d in range(1, len(levels) + 1))
        by_name: dict[str, int] = {}
        for i, name in enumerate(names):
            # .x names should be unique; if not, the first frame in file order wins (as a
            # depth-first D3DXFrameFind would find it).
            if name and name not in by_name:
                by_name[name] = i
        parents.setflags(write=False)
        local.setflags(write=False)
        for k, v in (("names", names), ("parents", parents), ("locals", local), ("depth", depth),
                     ("order", order), ("levels", tuple(levels)), ("_by_name", by_name),
                     ("_runs", runs), ("_back", back)):
            object.__setattr__(self, k, v)

    def __len__(self) -> int:
        return len(self.names)

    def __repr__(self) -> str:
        roots = [self.names[i] or f"#{i}" for i in np.flatnonzero(self.parents < 0)]
        return f"Hierarchy({len(self)} frames, depth {len(self.levels) + 1}, roots {roots})"

    def index(self, name: str) -> int:
        """Index of the frame called ``name``; KeyError naming it when there is none."""
        try:
            return self._by_name[name]
        except KeyError:
            if not name:
                raise KeyError("unnamed frames cannot be looked up by name") from None
            raise KeyError(f"no frame named {name!r} in the hierarchy "
                           f"({len(self._by_name)} named frames)") from None

    def indices(self, names) -> np.ndarray:
        return np.array([self.index(n) for n in names], dtype=np.int64)

    def __contains__(self, name: object) -> bool:
        return isinstance(name, str) and name in self._by_name

    def world_matrices(self, locals: np.ndarray | None = None) -> np.ndarray:
        """combined = local × parent for every frame: (..., N, 4, 4) -> (..., N, 4, 4) float32.

        ``locals`` defaults to the FrameTransformMatrix values (the rest pose).
        """
        src = np.asarray(self.locals if locals is None else locals, dtype=np.float32)
        if src.shape[-3:] != (len(self), 4, 4):
            raise HierarchyError(f"locals have shape {src.shape}, expected (..., {len(self)}, 4, 4)")
        # Parents of level d are all finished after level d-1, so each level is one matmul; in
        # parent-first order a level's frames are one slice, combined in place.
        out = src[..., self.order, :, :]  # a copy
        for start, stop, parents in self._runs:
            level = out[..., start:stop, :, :]
            np.matmul(level, out[..., parents, :, :], out=level)
        return out[..., self._back, :, :]


def _depths(parents: np.ndarray, names: tuple[str, ...]) -> np.ndarray:
    n = len(parents)
    depth = np.full(n, -1, dtype=np.int64)
    for start in range(n):
        chain = []
        i = start
        while i >= 0 and depth[i] < 0:
            if len(chain) > n:
                raise HierarchyError(f"frame {start} ({names[start]!r}) is in a parent cycle")
            chain.append(i)
            i = int(parents[i])
        base = depth[i] if i >= 0 else -1
        for k, j in enumerate(reversed(chain)):
            depth[j] = base + 1 + k
    return depth
