"""Text .x lexer: bytes -> TokenStream.

Separators are only significant outside numeric runs (template member declarations); inside a
run they are whitespace, which is what lets every exporter's style through: ``1;2;3;,``,
``;;`` and ``;;;`` closers, ``AnimationKey{0;2;0;4;1,0,0,0;;,29;...}`` with no whitespace at all.
"""
from __future__ import annotations

import bisect
import re

import numpy as np

from . import numbers
from .errors import XFileError
from .tokens import (
    CBRACE,
    CBRACKET,
    COMMA,
    DOT,
    GUID,
    NAME,
    NUMBERS,
    OBRACE,
    OBRACKET,
    SEMICOLON,
    STRING,
    TEMPLATE,
    TokenStream,
)

# whitespace and comments, then one token (or the end). The skip is possessive: a plain
# (?:\s+|...)* backtracks exponentially over a long blank run before a bad character.
_TOKEN = re.compile(rb"""
(?:[\s\x00]++|//[^\n]*+|\#[^\n]*+)*+
(?:(?P<num>[-+]?\.?[0-9])
|(?P<name>[A-Za-z_\x80-\xff][A-Za-z0-9_.\-\x80-\xff]*)
|(?P<str>"[^"]*")
|(?P<guid><[^<>]*>)
|(?P<punct>[{}\[\];,.])
|(?P<end>\Z))
""", re.VERBOSE)
_SKIP = re.compile(rb"(?:[\s\x00]++|//[^\n]*+|\#[^\n]*+)*+")
_DIGIT_NAME = re.compile(rb"[0-9A-Za-z_\x80-\xff][A-Za-z0-9_.\-\x80-\xff]*")
_GUID = re.compile(rb"\s*([0-9A-Fa-f]{8}-[0-9A-Fa-f]{4}-[0-9A-Fa-f]{4}-[0-9A-Fa-f]{4}-[0-9A-Fa-f]{12})\s*")
_PUNCT = {ord("{"): OBRACE, ord("}"): CBRACE, ord("["): OBRACKET, ord("]"): CBRACKET,
          ord(";"): SEMICOLON, ord(","): COMMA, ord("."): DOT}
# names are ASCII letters, digits, _ - . and any Latin-1 letter byte (exporters write umlauts)
_IDENT_START = [c >= 0x80 or chr(c).isalpha() or chr(c) == "_" for c in range(256)]
_RUN_SEPARATORS = b" \t\r\n\f\v,;"
# bytes that may continue a numeric run map to 0, all others to 1: a run ends at the next 1,
# found with one memchr-speed bytes.find instead of a regex stepping through megabytes
_RUN_END = bytes(0 if c in b"-+0123456789.eE" + _RUN_SEPARATORS else 1 for c in range(256))
_WORD_BACK = 64  # a run's last word before a name: its separator is looked for this far back


def lex_text(data: bytes, source: str, float_bits: int = 32, start: int = 16,
             inflated: bool = False) -> TokenStream:
    # First with run ends found the quick way (_Stops); a file where that could differ from
    # the exact way (a stray byte inside a run, which the number pass refuses), or with any
    # error, is lexed again the exact way (_RunEnds), whose tokens or first error are the answer.
    stops = _Stops.of(data)
    if stops is not None:
        try:
            return _lex(data, source, float_bits, start, inflated, stops)
        except (XFileError, _Inexact):
            pass
    return _lex(data, source, float_bits, start, inflated, _RunEnds(data))


class _Inexact(Exception):
    """The number pass refused a run that the quick run ends may have made too long."""


def _lex(data: bytes, source: str, float_bits: int, start: int, inflated: bool,
         run_ends) -> TokenStream:
    tokens: list = []
    spans: dict[int, tuple[int, int]] = {}  # token index -> numeric run span
    stream = TokenStream(source, tokens, float_bits, len(data), None, text=data, inflated=inflated)
    match = _TOKEN.match
    pos, end = start, len(data)
    while True:
        m = match(data, pos)
        if m is None:
            bad = _SKIP.match(data, pos).end()
            raise stream.error(bad, _unexpected(data, bad))
        kind = m.lastgroup
        pos = m.start(kind)
        stop = m.end()
        if kind == "num":
            stop = run_ends.find(stop)
            if stop < end and _IDENT_START[data[stop]]:
                # "3;effect" or "1Bone": the run's last word belongs to a name that follows
                cut = _last_separator(data, max(pos, stop - _WORD_BACK), stop)
                if cut < 0 and stop - _WORD_BACK > pos:
                    cut = _last_separator(data, pos, stop)
                if cut < 0:
                    name = _DIGIT_NAME.match(data, pos)
                    if name is None:  # "-5abc", ".5e"+letters: neither a number nor a name
                        word = _DIGIT_NAME.match(data, stop).end()
                        raise stream.error(pos, f"expected a number or a name, found "
                                                f"'{data[pos:word][:40].decode('latin-1')}'")
                    name_end = name.end()
                    tokens.append((NAME, data[pos:name_end].decode("latin-1"), pos))
                    pos = name_end
                    continue
                stop = cut + 1
            spans[len(tokens)] = (pos, stop)
            tokens.append((NUMBERS, None, pos))
        elif kind == "name":
            word = data[pos:stop]
            if word == b"template":
                tokens.append((TEMPLATE, None, pos))
            else:
                tokens.append((NAME, word.decode("latin-1"), pos))
        elif kind == "str":
            tokens.append((STRING, data[pos + 1:stop - 1].decode("latin-1"), pos))
        elif kind == "guid":
            g = _GUID.fullmatch(data, pos + 1, stop - 1)
            if g is None:
                raise stream.error(pos, f"expected a GUID like <3D82AB43-62DA-11CF-AB39-0020AF71E433>, "
                                        f"found {data[pos:min(stop, pos + 60)]!r}")
            tokens.append((GUID, g.group(1).decode().upper(), pos))
        elif kind == "punct":
            tokens.append((_PUNCT[data[pos]], None, pos))
        else:
            break
        pos = stop
    _fill_numbers(data, tokens, spans, stream, exact=isinstance(run_ends, _RunEnds))
    return stream


class _Stops:
    """Where numeric runs end, found the quick way: the first byte after ``;`` other than
    ``e``/``E`` (names, braces, Latin-1), or a ``"``, ``#`` or ``/`` (strings and comments),
    from a sorted list of such places made once. The other bytes that end a run (controls and
    ``! $ % & ' ( ) * :``) are not looked for: the number pass refuses a run holding one, and
    the file is then lexed the exact way. One comparison over the file and a flatnonzero,
    against a translate of every byte (3x the time on tiny.x)."""

    MAX_MARKS = 1 << 16  # quotes, hashes and slashes past this: the exact way

    def __init__(self, data: bytes, places: list[int]):
        self.data, self.places = data, places

    @classmethod
    def of(cls, data: bytes):
        raw = np.frombuffer(data, np.uint8)
        big = np.flatnonzero(raw > 0x3B)
        big = big[(raw[big] | 0x20) != 0x65]
        marks = []
        for c in b'"#/':
            at = data.find(c)
            while at >= 0:
                marks.append(at)
                if len(marks) > cls.MAX_MARKS:
                    return None
                at = data.find(c, at + 1)
        # disjoint (bytes above ';' and three below it): one sort, no union1d (1 ms here)
        places = np.sort(np.concatenate((big, np.array(marks, np.int64)))) if marks else big
        return cls(data, places.tolist())

    def find(self, pos: int) -> int:
        i = bisect.bisect_left(self.places, pos)
        return self.places[i] if i < len(self.places) else len(self.data)


class _RunEnds:
    """Where numeric runs end: the first byte no run holds, found in the file classified a
    block at a time as the lexer moves forward (each byte once, and never a classified copy
    of the whole file, whose fresh pages would cost more than the translate)."""

    BLOCK = 1 << 16

    def __init__(self, data: bytes):
        self.data = data
        self.base, self.block = -1, b""

    def find(self, pos: int) -> int:
        data, size = self.data, self.BLOCK
        while pos < len(data):
            base = pos - pos % size
            if base != self.base:
                self.base, self.block = base, data[base:base + size].translate(_RUN_END)
            found = self.block.find(1, pos - base)
            if found >= 0:
                return base + found
            pos = base + size
        return len(data)


def _last_separator(data: bytes, start: int, stop: int) -> int:
    return max(data.rfind(bytes((c,)), start, stop) for c in _RUN_SEPARATORS)


def _fill_numbers(data, tokens, spans, stream, exact: bool):
    order = list(spans)
    view = memoryview(data)  # runs as views: joining them is the only copy
    runs = [view[s:e] for s, e in spans.values()]
    try:
        arrays = numbers.parse_runs(runs)
    except numbers.BadNumber as bad:
        if not exact:
            raise _Inexact from None
        offset = spans[order[bad.run]][0] + bad.offset
        text = bad.text[:40].decode("latin-1")
        raise stream.error(offset, f"expected a number, found '{text}'") from None
    for index, values in zip(order, arrays):
        tokens[index] = (NUMBERS, values, tokens[index][2])

    def locate(index: int, k: int) -> int:
        s, e = spans[index]
        offsets = numbers.word_offsets(data[s:e])
        return s + offsets[min(k, len(offsets) - 1)]

    stream.locate = locate


def _unexpected(data: bytes, pos: int) -> str:
    c = data[pos:pos + 1]
    if c == b'"':
        return "unterminated string: expected a closing '\"'"
    if c == b"<":
        return "unterminated GUID: expected '>'"
    return f"expected a name, number, string, GUID or one of {{ }} [ ] ; , found {c!r}"
