"""Bulk parsing of the numeric runs of a text .x file.

A run holds only what the lexer puts in one: the bytes of numbers (``0-9 . - + e E``) and
separators (whitespace, ``,`` ``;``). The fast path (plain decimals of at most 15 characters
after the sign: what exporters write) is vectorised over the bytes, 256 KiB of runs at a
time (1 MiB, a chunk per thread, for files from 4 MB on; memory stays a few chunks, not a few
copies of the file):

- four byte comparisons mark the separators (whitespace, ``,`` and ``;``; every other byte is
  a number's, a stray one included, which the word pass then refuses) and one comparison of
  neighbours gives every number's first byte and the byte after its last;
- the 8 bytes that end each number are gathered as one little-endian uint64 word (from an
  unaligned view of the text, no copy), the 8 before them only for the numbers longer than a
  word, and the bytes before the number masked off; per
  word, SWAR finds the one lane that is not a digit and checks that it is the point, shifts the
  digits after the point down over it (so the word reads as the digits with a 0 appended) and
  joins the 8 digit lanes in three multiply-and-shift steps (1+1, 2+2, 4+4 digits);
- a chunk whose first point stands d characters before its number's end ("%f" and every
  fixed-precision exporter) is first read as if every point stood there: one masked shift
  drops them all, and a point anywhere else shows as a lane that is not a digit, when the
  chunk is read again with the per-lane point search (mixed widths);
- the two words give ``m`` (the digits, times 10 when there is a point) and ``e`` (the digits
  from the point on, 0 without one), and ``value = m / 10**e``: with ``m < 10**15 < 2**53``
  both operands are exact doubles, so one IEEE division gives the correctly rounded decimal,
  the same double ``float()`` gives; a negative number divides by ``-10**e``, so "-0" keeps
  its sign.

A chunk the fast path does not vouch for (exponents, more digits, anything odd) goes through
numpy's float parser; a malformed number is then located run by run for the error message.
"""
from __future__ import annotations

import itertools
import os
import re
import threading
import warnings
from concurrent.futures import ThreadPoolExecutor

import numpy as np

_SEPARATORS = b",;\t\r\n\f\v"
_FLOATS = bytes.maketrans(_SEPARATORS, b" " * len(_SEPARATORS))
_RAISES = np.lib.NumpyVersion(np.__version__) >= "2.0.0"  # fromstring raises on bad data
_WORD = re.compile(rb"[^\s,;]+")
_CUT = re.compile(rb"[\s,;]")
CHUNK_BYTES = 1 << 20
SMALL_CHUNK_BYTES = 1 << 18
THREADED_BYTES = 4 << 20
_PAD = b" " * 16  # before a chunk: every 16-byte window ending at a number lies inside it
_MAX_LANES = 15  # digits and point: m = digits (x10 with a point) stays below 10**15 < 2**53


def _keep(n: int, word: int) -> int:
    """Mask of the last n of 16 characters that fall in word 0 (first 8) or 1 (last 8)."""
    return sum(0xFF << 8 * (lane % 8) for lane in range(16 - n, 16) if lane // 8 == word)


_KEEP_LO = np.array([_keep(n, 0) for n in range(_MAX_LANES + 1)], np.uint64)
_KEEP_HI = np.array([_keep(n, 1) for n in range(_MAX_LANES + 1)], np.uint64)
# 10**e, and -10**e from index 16 on for negative numbers
_DIVISORS = np.concatenate([10.0 ** np.arange(16), -(10.0 ** np.arange(16))])
_ZEROS = np.uint64(0x3030303030303030)
_POINTS = np.uint64(0x1E1E1E1E1E1E1E1E)  # "." ^ "0" in every lane
_NOT_DIGIT = np.uint64(0x7676767676767676)  # lane + 0x76 sets the lane's top bit iff lane >= 10
_HIGH = np.uint64(0x8080808080808080)
# byte 7 - p is 8 - p: (1 << 8p) * _LANES_FROM >> 56 counts the lanes from a point at lane p on
_LANES_FROM = np.uint64(0x0807060504030201)
_U1, _U7, _U8, _U56 = np.uint64(1), np.uint64(7), np.uint64(8), np.uint64(56)

class BadNumber(Exception):
    """A run holds something that is not a number: (run index, byte offset in the run, text)."""

    def __init__(self, run: int, offset: int, text: bytes):
        super().__init__(run, offset, text)
        self.run, self.offset, self.text = run, offset, text


def parse_runs(runs: list) -> list[np.ndarray]:
    """Parse each run (bytes or memoryview of numbers and separators) into a float64 array."""
    if not runs:
        return []
    result = _fast(runs)
    if result is None:
        result = _slow(runs)
    if result is None:
        _locate(runs)
        raise AssertionError("unreachable: the runs failed to parse but each parses alone")
    return result


def _parse(buf: bytes, dtype):
    """np.fromstring that fails on anything unparsable (numpy 1.x only warned and stopped)."""
    if _RAISES:
        return np.fromstring(buf, dtype=dtype, sep=" ")
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)
        try:
            return np.fromstring(buf, dtype=dtype, sep=" ")
        except DeprecationWarning as exc:
            raise ValueError(str(exc)) from None


def _chunks(runs: list, limit: int = CHUNK_BYTES):
    """Lists of (run index, piece) of about ``limit`` bytes; a longer run is cut between
    numbers."""
    chunk, size = [], 0
    for index, run in enumerate(runs):
        at, n = 0, len(run)
        while n - at > limit - size:
            cut = _CUT.search(run, at + max(limit - size, 1))
            if cut is None:
                break
            chunk.append((index, run[at:cut.start()]))
            yield chunk
            chunk, size, at = [], 0, cut.start()
        chunk.append((index, run[at:] if at else run))
        size += n - at + 1
        if size >= limit:
            yield chunk
            chunk, size = [], 0
    if chunk:
        yield chunk


def _fast(runs: list):
    pieces: list[list[np.ndarray]] = [[] for _ in runs]
    total = sum(len(run) + 1 for run in runs)
    # A file of a few MB parses on one thread in chunks of 256 KiB: its temporaries are then
    # reused chunk after chunk instead of faulted in fresh (glibc trims a freed heap top
    # larger than twice its biggest block), and waking threads would cost more than they
    # save. A larger one parses in chunks of 1 MiB on a thread per core.
    pool = _pool() if total >= THREADED_BYTES else None
    limit = CHUNK_BYTES if pool is not None else min(CHUNK_BYTES, SMALL_CHUNK_BYTES)
    chunks = list(_chunks(runs, limit))
    done = pool.map(_chunk_values, chunks) if pool else map(_chunk_values, chunks)
    for chunk, values in zip(chunks, done):
        if values is None:
            return None
        for (index, _), v in zip(chunk, values):
            pieces[index].append(v)
    return [p[0] if len(p) == 1 else np.concatenate(p) for p in pieces]


def _chunk_values(chunk: list):
    values = _fast_chunk([piece for _, piece in chunk])
    if values is None:  # an exponent, or something to locate: this chunk the careful way
        values = _slow([piece for _, piece in chunk])
    return values


_WORKERS = min(len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity")
               else os.cpu_count() or 1, 4)
_POOL: list = []
_POOL_LOCK = threading.Lock()


def _pool() -> ThreadPoolExecutor | None:
    """Threads for the chunks of a large file: numpy lets go of the GIL in its loops over a
    chunk, so the chunks of one file parse on every core (None on a single core)."""
    if _WORKERS < 2:
        return None
    with _POOL_LOCK:
        # a forked child has none of its parent's threads, while the parent's pool would count
        # them as idle and never start new ones: the child makes its own
        if not _POOL or _POOL[0][0] != os.getpid():
            _POOL[:] = [(os.getpid(), ThreadPoolExecutor(_WORKERS, thread_name_prefix="xfile-numbers"))]
        return _POOL[0][1]


def _fast_chunk(pieces: list):
    """float64 arrays of the pieces, or None when one holds anything but plain decimals."""
    text = b" ".join([_PAD[1:], *pieces, b""])  # the pad, each piece and a space: one copy
    raw = np.frombuffer(text, np.uint8)
    other = np.empty(len(raw), bool)  # one buffer for the other byte masks
    # a number's bytes: all but the separators (whitespace , ;), so that a stray byte (a
    # control, ! $ % & ' ( ) * :) is part of a number, which the word pass then refuses
    mask = np.less_equal(raw - np.uint8(9), 4)  # \t \n \v \f \r
    mask |= np.equal(raw, 0x20, out=other)
    mask |= np.equal(raw, 0x2C, out=other)
    mask |= np.equal(raw, 0x3B, out=other)
    np.logical_not(mask, out=mask)
    edges = np.flatnonzero(np.not_equal(mask[1:], mask[:-1], out=other[1:]))
    edges += 1  # first byte, byte after the last, ...
    starts, ends = edges[0::2], edges[1::2]
    n = len(ends)
    sign = raw[starts]
    negative = sign == 45
    lanes = ends - starts
    lanes -= negative | (sign == 43)  # digits and the point, if any
    longest = int(lanes.max()) if n else 0
    if n and (int(lanes.min()) < 1 or longest > _MAX_LANES):
        return None  # a sign alone, or more digits than a double holds exactly
    # every 8-byte word of the text (unaligned views, no copy): a number's last 8 bytes are
    # the word 8 before its end, the 8 before those (only long numbers read them) 16 before
    words = np.ndarray((len(text) - 7,), np.uint64, text, strides=(1,))
    points = b"." in text  # integers only (faces, indices): no point to look for
    decimals = _decimals(text, ends) if points else None
    got = _words(words, ends, lanes, longest, points, decimals)
    if got is None and decimals is not None:  # points at other places too: each found alone
        decimals = None
        got = _words(words, ends, lanes, longest, points, None)
    if got is None:
        return None
    value, e = got
    values = value.astype(np.float64)
    if decimals is not None:  # e: uint8 decimals
        e |= negative.view(np.uint8) << np.uint8(4)
        values /= _DIVISORS[e]  # (take with uint8 indices is 5x slower than this)
    elif points:
        if np.any((lanes == 1) & (e != 0)):
            return None  # a point alone
        e += negative * np.uint64(16)
        values /= _DIVISORS[e.view(np.int64)]
    else:
        np.negative(values, out=values, where=negative)
    # each piece's numbers: where its first byte falls among the numbers' first bytes (slices
    # in a comprehension: np.split's Python loop cost ~4 us a piece, tiny.x has 142 a load)
    offsets = np.cumsum([len(_PAD)] + [len(p) + 1 for p in pieces[:-1]])
    bounds = [0, *np.searchsorted(starts, offsets[1:]).tolist(), n]
    return [values[a:b] for a, b in itertools.pairwise(bounds)]


def _decimals(text: bytes, ends) -> int | None:
    """d (1..7) when the chunk's points that it samples stand d characters before their
    numbers' ends: the fixed path then tries d for every number (as "%f" and every
    fixed-precision exporter write them); None otherwise."""
    n = len(text)
    # the first point, the last, and the first after each quarter: mixed widths show in one of
    # them most of the time (%g: in every one of 10 chunks of normal(0, 100)), and then no try
    at = [text.find(b"."), *(text.find(b".", n * q // 4) for q in (1, 2, 3)), text.rfind(b".")]
    at = np.array([a for a in at if a >= 0])
    k = np.searchsorted(ends, at, side="right")  # the numbers holding them
    if k[-1] == len(ends):
        return None
    d = ends[k] - at - 1
    return int(d[0]) if 0 < d[0] < 8 and (d == d[0]).all() else None


def _words(words, ends, lanes, longest: int, points: bool, decimals: int | None):
    """(m, e) of every number (see the module's notes), or None when one is not plain."""
    value = words[ends - 8]  # (take would copy the overlapping view first)
    value ^= _ZEROS
    value &= _KEEP_HI.take(lanes, mode="wrap")  # lanes 1..15: no check needed
    got = _word(value, points) if decimals is None else _fixed_word(value, decimals)
    if got is not None and longest > 8:
        got = _first_words(words, ends, lanes, *got, points, decimals)
    return got


def _fixed_word(x: np.ndarray, d: int):
    """_word for numbers whose point, if any, is lane 7 - d (the keep mask zeroed that lane of
    numbers too short to have it there): the lanes before it move up over it, a 0 in front (one
    masked shift for all numbers), and e is d for those. A point anywhere else is a lane that is
    not a digit: None."""
    p = 7 - d
    low = x >> np.uint64(8 * p)
    low &= np.uint64(0xFF)
    has = low == 0x1E  # "." ^ "0"
    through = np.uint64((1 << 8 * (p + 1)) - 1)  # the lanes before the point, and the point
    np.multiply(has, through, out=low)
    low &= x
    x ^= low
    low &= np.uint64((1 << 8 * p) - 1)
    low <<= _U8
    x |= low
    odd = np.add(x, _NOT_DIGIT, out=low)
    odd &= _HIGH
    if np.any(odd):
        return None
    return _join_digits(x), has.view(np.uint8) * np.uint8(d)


def _first_words(words, ends, lanes, value, e, points: bool, decimals=None):
    """Numbers longer than one word: their first 8 characters joined in front of the last 8;
    only those numbers' words are read when they are few (most exporters write 8 or fewer)."""
    few = np.flatnonzero(lanes > 8)
    if 2 * len(few) > len(lanes):
        few = slice(None)
    high = words[ends[few] - 16]
    high ^= _ZEROS
    high &= _KEEP_LO[lanes[few]]
    if decimals is not None:  # the point is in the last word: the first holds digits only
        got = _word(high, False)
        if got is None:
            return None
        # the last word holds 7 digits of a number with a point, 8 of one without
        scale = np.where(e[few] != 0, np.uint64(10_000_000), np.uint64(100_000_000))
        high = got[0]
        high *= scale
        last = value[few]
        last += high
        value[few] = last
        return value, e
    got = _word(high, points)
    if got is None:
        return None
    high, high_e = got
    last, last_e = value[few], e[few] if points else 0
    if points:
        in_high = high_e != 0
        if (in_high & (last_e != 0)).any():
            return None  # two points
        # a point in the first word: the last 8 digits follow its appended 0, times 10
        factor = in_high * np.uint64(9)
        factor += _U1
        last *= factor
        high_e += _U8
        high_e *= in_high
        last_e += high_e
        e[few] = last_e
    high *= np.uint64(100_000_000)
    last += high
    value[few] = last
    return value, e


def _word(x: np.ndarray, points: bool):
    """SWAR over words of characters minus "0" (masked lanes 0), in place: (m, e) with m the
    digits read as a number, the point dropped and a 0 appended when there is one, and e the
    lanes from the point on (0 without one, and always 0 when not ``points``); None when a
    lane is neither a digit nor the one point. In place where it can: fresh megabytes cost
    page faults (glibc gives freed ones back), more than the arithmetic on them."""
    odd = x + _NOT_DIGIT
    odd &= _HIGH
    if not points:
        if np.any(odd):
            return None
        return _join_digits(x), 0
    t = odd - _U1
    t &= odd
    if np.any(t):
        return None  # two characters that are not digits
    point = odd
    point >>= _U7  # the lowest bit of the point's lane, or 0
    lane = point * np.uint64(0xFF)
    np.bitwise_xor(x, _POINTS, out=t)
    t &= lane
    if np.any(t):
        return None  # a sign or an exponent inside the number
    before = np.subtract(point, _U1, out=t)  # the lanes before the point (all when none)
    lane |= before
    np.invert(lane, out=lane)
    lane &= x
    lane >>= _U8
    x &= before
    x |= lane
    point *= _LANES_FROM
    point >>= _U56
    return _join_digits(x), point


def _join_digits(x: np.ndarray) -> np.ndarray:
    """The 8 digit lanes of each word as one number, in place: 1+1, 2+2 and 4+4 digits."""
    for mask, multiplier, shift in _JOINS:
        x &= mask
        x *= multiplier
        x >>= shift
    return x


_JOINS = [(np.uint64(m), np.uint64(f), np.uint64(s)) for m, f, s in (
    (0x0F0F0F0F0F0F0F0F, 2561, 8), (0x00FF00FF00FF00FF, 6553601, 16),
    (0x0000FFFF0000FFFF, 42949672960001, 32))]


def _slow(runs: list[bytes]):
    out = []
    for run in runs:
        text = bytes(run).translate(_FLOATS)
        if not text.strip():  # the separators ending a run that a chunk cut
            out.append(np.empty(0))
            continue
        try:
            out.append(_parse(text, np.float64))
        except ValueError:
            return None
    return out


def _locate(runs: list[bytes]) -> None:
    """Raise BadNumber for the first word of the first run that is not a number."""
    for index, run in enumerate(runs):
        for m in _WORD.finditer(run):
            try:
                float(m.group())
            except ValueError:
                raise BadNumber(index, m.start(), m.group()) from None


def word_offsets(run: bytes) -> list[int]:
    """Offsets of each number in a run: to name the place of one value in an error."""
    return [m.start() for m in _WORD.finditer(run)]
