"""Bulk parsing of the numeric runs of a text .x file.

All runs of a file are parsed together, joined by a sentinel ``!``. The fast path (no number
with an exponent, as exporters write them) parses the whole text twice as int64 with numpy
(the two passes in parallel for files over a megabyte: numpy's parser releases the GIL):

- once with the decimal points deleted: the mantissa ``m`` of every number ("-12.5" -> -125);
- once with digits mapped to 0, the point to 1, a minus to 5 and the sentinel to 2: each number
  becomes an integer that spells its layout ("-12.5" -> 5000 + 10, so a minus sign and
  10**digits-after-the-point; "7" -> 0; the sentinel -> 2).

Then ``value = m / 10**k``. With ``|m| < 2**53`` both operands are exact doubles, so one IEEE
division gives the correctly rounded decimal, the same double ``float()`` gives. Anything the
fast path does not vouch for (exponents, two points, more digits) goes through numpy's float
parser; a malformed number is then located run by run for the error message.
"""
from __future__ import annotations

import re
import threading
import warnings

import numpy as np

_SEPARATORS = b",;\t\r\n\f\v"
_MANTISSA = bytes.maketrans(_SEPARATORS + b"!", b" " * len(_SEPARATORS) + b"0")
_LAYOUT = bytes.maketrans(_SEPARATORS + b"!0123456789.-+",
                          b" " * len(_SEPARATORS) + b"2" + b"0" * 10 + b"150")
_FLOATS = bytes.maketrans(_SEPARATORS, b" " * len(_SEPARATORS))
_POW10 = 10 ** np.arange(19, dtype=np.int64)
_INT64_MAX = np.iinfo(np.int64).max
_THREADED_BYTES = 1 << 20
_RAISES = np.lib.NumpyVersion(np.__version__) >= "2.0.0"  # fromstring raises on bad data
_WORD = re.compile(rb"[^\s,;]+")


class BadNumber(Exception):
    """A run holds something that is not a number: (run index, byte offset in the run, text)."""

    def __init__(self, run: int, offset: int, text: bytes):
        super().__init__(run, offset, text)
        self.run, self.offset, self.text = run, offset, text


def parse_runs(runs: list) -> list[np.ndarray]:
    """Parse each run (bytes or memoryview of numbers and separators) into a float64 array."""
    if not runs:
        return []
    joined = b" ! ".join(runs)
    result = None if b"e" in joined or b"E" in joined else _fast(joined)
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


def _ints(buf: bytes):
    try:
        return _parse(buf, np.int64)
    except ValueError:
        return None


def _mantissa(joined: bytes):
    digits = joined.translate(_MANTISSA, b".")
    return len(joined) - len(digits), _ints(digits)


def _fast(joined: bytes):
    # numpy parses without the GIL: on big files the two passes run on two cores
    if len(joined) >= _THREADED_BYTES and _RAISES:
        result = []
        # a thread per call, not a pool: nothing to go stale in a forked child
        worker = threading.Thread(target=lambda: result.append(_mantissa(joined)),
                                  name="xfile-numbers", daemon=True)
        worker.start()
        layout = _ints(joined.translate(_LAYOUT))
        worker.join()
        points, mantissa = result[0]
    else:
        points, mantissa = _mantissa(joined)
        layout = _ints(joined.translate(_LAYOUT))
    if mantissa is None or layout is None or len(mantissa) != len(layout):
        return None
    if len(mantissa) and (max(-int(mantissa.min()), int(mantissa.max())) >= 2 ** 53
                          or int(layout.max()) >= 2 ** 53):
        return None
    sentinel = layout == 2
    # layout = 5 * 10**(length-1) for a minus sign + 10**(digits after the point), if any.
    # The binary exponent of the layout tells the cases apart: 10**k and 5 * 10**m (+ at most
    # 2 % more) never share an exponent, so a table by exponent gives the sign part.
    exponent = (layout.astype(np.float64).view(np.int64) >> 52) & 0x7FF
    five_top = _FIVE_BY_EXPONENT.take(exponent)
    negative = five_top > 0
    point = np.subtract(layout, five_top, out=layout)
    # every point in one number: as many numbers with a point as points in the text
    if np.count_nonzero(point) - np.count_nonzero(sentinel) != points:
        return None  # a number with two points: let the careful path say where
    values = mantissa / np.maximum(point, 1, out=point)
    np.negative(values, out=values, where=negative & (mantissa == 0))  # "-0.0" keeps its sign
    pieces = np.split(values, np.flatnonzero(sentinel))
    return [pieces[0]] + [p[1:] for p in pieces[1:]]


def _five_by_exponent() -> np.ndarray:
    """Biased float64 exponent of 5 * 10**m -> 5 * 10**m (0 for every other exponent)."""
    table = np.zeros(2048, np.int64)
    for m in range(17):
        value = 5 * 10 ** m
        table[(np.array([value], np.float64).view(np.int64)[0] >> 52) & 0x7FF] = value
    return table


_FIVE_BY_EXPONENT = _five_by_exponent()


def _slow(runs: list[bytes]):
    out = []
    for run in runs:
        try:
            out.append(_parse(bytes(run).translate(_FLOATS), np.float64))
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
