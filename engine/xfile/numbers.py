"""Bulk parsing of the numeric runs of a text .x file.

All runs of a file are parsed together, joined by a sentinel ``!``. The fast path (no number
with an exponent, as exporters write them) parses the whole text twice as int64 with numpy:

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
import warnings

import numpy as np

_SEPARATORS = b",;\t\r\n\f\v"
_MANTISSA = bytes.maketrans(_SEPARATORS + b"!", b" " * len(_SEPARATORS) + b"0")
_LAYOUT = bytes.maketrans(_SEPARATORS + b"!0123456789.-+",
                          b" " * len(_SEPARATORS) + b"2" + b"0" * 10 + b"150")
_FLOATS = bytes.maketrans(_SEPARATORS, b" " * len(_SEPARATORS))
_POW10 = 10 ** np.arange(19, dtype=np.int64)
_INT64_MAX = np.iinfo(np.int64).max
_WORD = re.compile(rb"[^\s,;]+")


class BadNumber(Exception):
    """A run holds something that is not a number: (run index, byte offset in the run, text)."""

    def __init__(self, run: int, offset: int, text: bytes):
        super().__init__(run, offset, text)
        self.run, self.offset, self.text = run, offset, text


def parse_runs(runs: list[bytes]) -> list[np.ndarray]:
    """Parse each run (bytes of numbers and separators) into a float64 array."""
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


def _ints(buf: bytes):
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return np.fromstring(buf, dtype=np.int64, sep=" ")
    except ValueError:
        return None


def _fast(joined: bytes):
    mantissa = _ints(joined.translate(_MANTISSA, b"."))
    layout = _ints(joined.translate(_LAYOUT))
    if mantissa is None or layout is None or len(mantissa) != len(layout):
        return None
    if len(mantissa) and (np.abs(mantissa).max() >= 2 ** 53 or layout.max() == _INT64_MAX):
        return None
    # layout = sign * 10**(length-1) + point, sign in {0, 5}, point 0 or 10**digits_after
    top = _POW10[np.maximum(np.searchsorted(_POW10, layout, side="right") - 1, 0)]
    negative = (layout // top == 5) & (layout > 0)
    point = np.where(negative, layout - 5 * top, layout)
    sentinel = layout == 2
    point_top = _POW10[np.maximum(np.searchsorted(_POW10, point, side="right") - 1, 0)]
    ok = sentinel | (point == 0) | (point == point_top)
    if not ok.all():
        return None  # two points, a stray sign: let the careful path say where
    values = mantissa / np.where(point == 0, 1, point)
    values[negative & (mantissa == 0)] = -0.0  # "-0.000000" keeps its sign, as float() does
    cuts = np.flatnonzero(sentinel)
    pieces = np.split(values, cuts)
    return [pieces[0]] + [p[1:] for p in pieces[1:]]


def _slow(runs: list[bytes]):
    out = []
    for run in runs:
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                out.append(np.fromstring(run.translate(_FLOATS), dtype=np.float64, sep=" "))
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
