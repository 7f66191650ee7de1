"""A read position in a token stream, with numbers taken in bulk across NUMBERS tokens.

Numbers in both formats arrive in chunks that have nothing to do with template members (a
binary list may hold a count, the vertices and the next count; a text comment splits a run), so
values are taken ``n`` at a time from the current chunk onwards. ``values_left`` knows exactly
how many numbers the rest of the file holds, which lets every count be checked before anything
is allocated.
"""
from __future__ import annotations

import bisect
import itertools

import numpy as np

from .templates import Primitive
from .tokens import COMMA, EOF, NUMBERS, SEMICOLON, describe

_EMPTY = np.zeros(0)
_SEPARATORS = (SEMICOLON, COMMA)


class Cursor:
    def __init__(self, stream):
        self.stream = stream
        self.tokens = stream.tokens
        self.peeks = self.tokens + [(EOF, None, stream.end)]  # EOF at the end: peek is one index
        self.i = 0  # next token
        self.chunk = _EMPTY  # current numbers; the unread ones start at k
        self.k = 0
        self.segs = [(0, -1, 0)]  # (chunk offset, token index, value offset in that token)
        # numbers from each token on, to the end of the file
        lengths = [len(v) if t == NUMBERS else 0 for t, v, _ in reversed(self.tokens)]
        self.after = [*itertools.accumulate(lengths)][::-1] + [0]

    # -- tokens ---------------------------------------------------------------------------
    def peek(self):
        return self.peeks[self.i]

    def next(self):
        tok = self.peeks[self.i]
        if tok[0] != EOF:  # never past the end: EOF stays EOF
            self.i += 1
        return tok

    def pending_offset(self) -> int:
        if self.k < len(self.chunk):
            return self.offset_of(self.mark(), 0)
        return self.peek()[2]

    def error(self, offset: int, message: str):
        return self.stream.error(offset, message)

    # -- numbers --------------------------------------------------------------------------
    def values_left(self) -> int:
        return len(self.chunk) - self.k + self.after[self.i]

    def skip_separators(self) -> None:
        """``;`` and ``,`` between values outside numeric runs (after a string) mean nothing."""
        tokens, i = self.tokens, self.i
        while i < len(tokens) and tokens[i][0] in _SEPARATORS:
            i += 1
        self.i = i

    def load_chunk(self) -> bool:
        self.skip_separators()
        tok = self.peek()
        if tok[0] != NUMBERS:
            return False
        self.chunk, self.k, self.segs = tok[1], 0, [(0, self.i, 0)]
        self.i += 1
        return True

    def take(self, n: int, what: str) -> np.ndarray:
        """The next ``n`` numbers (a view where they lie in one chunk)."""
        if n > self.values_left():
            raise self.error(self.pending_offset(), f"{what}: expected {n} numbers, but only "
                             f"{self.values_left()} numbers follow in the whole file")
        pieces, need = [], n
        while need:
            if self.k >= len(self.chunk) and not self.load_chunk():
                raise self.error(self.peek()[2], f"{what}: expected {need} more numbers, "
                                 f"found {describe(self.peek())}")
            got = min(len(self.chunk) - self.k, need)
            pieces.append(self.chunk[self.k:self.k + got])
            self.k += got
            need -= got
        if not pieces:
            return _EMPTY
        return pieces[0] if len(pieces) == 1 else np.concatenate(pieces)

    def window(self) -> np.ndarray:
        """Every number from here to the next token that is not a number, as one array.

        The merged array becomes the current chunk, so windows taken one after another over
        the same numbers copy them once.
        """
        if self.k >= len(self.chunk):
            self.load_chunk()
        self.skip_separators()
        if self.peek()[0] != NUMBERS:
            return self.chunk[self.k:]
        first_tok, first_off = self._locate_in_chunk(self.k)
        parts, segs, at = [self.chunk[self.k:]], [(0, first_tok, first_off)], len(self.chunk) - self.k
        while self.peek()[0] == NUMBERS:
            values = self.tokens[self.i][1]
            segs.append((at, self.i, 0))
            parts.append(values)
            at += len(values)
            self.i += 1
            self.skip_separators()
        self.chunk, self.k, self.segs = np.concatenate(parts), 0, segs
        return self.chunk

    def skip(self, n: int) -> None:
        """Consume ``n`` numbers of the current chunk (after ``window``)."""
        self.k += n

    # -- places of numbers, for error messages ------------------------------------------
    def mark(self):
        return (self.chunk, self.k, self.segs, self.i)

    def _locate_in_chunk(self, j: int, segs=None):
        segs = self.segs if segs is None else segs
        s = segs[bisect.bisect_right(segs, (j, float("inf"), 0)) - 1]
        return s[1], s[2] + j - s[0]

    def offset_of(self, mark, e: int) -> int:
        """Byte offset of the ``e``-th number taken from ``mark`` on."""
        chunk, k, segs, i = mark
        j = k + e
        if j < len(chunk):
            tok, off = self._locate_in_chunk(j, segs)
            return self.stream.locate(tok, off) if tok >= 0 else self.stream.end
        j -= len(chunk)
        while i < len(self.tokens) and self.tokens[i][0] in (NUMBERS,) + _SEPARATORS:
            if self.tokens[i][0] == NUMBERS:
                if j < len(self.tokens[i][1]):
                    return self.stream.locate(i, j)
                j -= len(self.tokens[i][1])
            i += 1
        return self.tokens[i][2] if i < len(self.tokens) else self.stream.end

    def convert(self, values: np.ndarray, prim: Primitive, what: str, where) -> np.ndarray:
        """Numbers as ``prim``'s dtype; ``where(e)`` gives the byte offset of value ``e`` (in
        C order when ``values`` has more than one axis).

        Runs under load()'s np.errstate: a 32-bit FLOAT of 1e39 is inf, as strtof makes it,
        and nan or huge values cast to int fail the integer check below.
        """
        if values.dtype == prim.dtype:
            return values.copy()  # binary lists: already exact (and a view of the file)
        if prim.kind == "f":
            return values.astype(prim.dtype)
        if values.dtype.kind == "f":
            ints = values.astype(prim.dtype)  # not whole or out of range: differs cast back
            if not (ints != values).any():
                return ints
        values = values.reshape(-1)  # the careful way: which value is bad, and why
        if values.dtype.kind == "f":
            ints = values.astype(np.int64)
            bad = ints != values
            if bad.any():
                e = int(np.argmax(bad))
                raise self.error(where(e), f"{what}: expected an integer ({prim.name}), "
                                 f"found {float(values[e]):g}")
        elif prim.lo < 0 and values.dtype == np.uint32:
            ints = values.view(np.int32).astype(np.int64)  # binary lists hold two's complement
        else:
            ints = values.astype(np.int64)
        if len(ints) and (int(ints.min()) < prim.lo or int(ints.max()) > prim.hi):
            e = int(np.argmax((ints < prim.lo) | (ints > prim.hi)))
            raise self.error(where(e), f"{what}: {prim.name} value {ints[e]} is out of range "
                             f"{prim.lo}..{prim.hi}")
        return ints.astype(prim.dtype)
