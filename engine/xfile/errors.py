"""The loader's one error type, its warning type, and the place an error points at."""
from __future__ import annotations

import os
import sys
import warnings

import numpy as np
from xframe.errors import InputError, XframeWarning


class Position:
    """A place in a .x file: line:column for text, a byte offset for binary.

    ``inflated`` marks places inside MSZIP-compressed data, where the offset (or line) counts in
    the inflated stream, header included, as if the file had been stored uncompressed. A text
    position made with ``lines`` works out its line and column when first asked: every object
    of a file gets a position, and only the ones named in a message need the line.
    """

    __slots__ = ("_column", "_line", "_lines", "inflated", "offset")

    def __init__(self, offset: int, line: int | None = None, column: int | None = None,
                 inflated: bool = False, lines: LineIndex | None = None):
        self.offset, self.inflated = offset, inflated
        self._line, self._column, self._lines = line, column, lines

    def _resolve(self) -> None:
        self._line, self._column = self._lines.line_column(self.offset)
        self._lines = None

    @property
    def line(self) -> int | None:
        if self._lines is not None:
            self._resolve()
        return self._line

    @property
    def column(self) -> int | None:
        if self._lines is not None:
            self._resolve()
        return self._column

    def _key(self) -> tuple:
        return (self.offset, self.line, self.column, self.inflated)

    def __eq__(self, other) -> bool:
        return isinstance(other, Position) and self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())

    def __repr__(self) -> str:
        return (f"Position(offset={self.offset}, line={self.line}, column={self.column}, "
                f"inflated={self.inflated})")

    def __str__(self) -> str:
        where = f"{self.line}:{self.column}" if self.line is not None else f"byte {self.offset}"
        return f"{where} (inflated)" if self.inflated else where


class LineIndex:
    """Line starts of a text file, found once (one vectorised pass) when a line is first asked."""

    __slots__ = ("_breaks", "text")

    def __init__(self, text: bytes):
        self.text, self._breaks = text, None

    def line_column(self, offset: int) -> tuple[int, int]:
        if self._breaks is None:
            self._breaks = np.flatnonzero(np.frombuffer(self.text, np.uint8) == 10)
        line = int(np.searchsorted(self._breaks, offset))  # newlines before offset
        start = int(self._breaks[line - 1]) + 1 if line else 0
        return line + 1, offset - start + 1


class XFileError(InputError):
    """Bad .x content. The message names the file, the place, what was expected and what was found."""

    def __init__(self, source: str, position: Position | None, message: str):
        self.source = source
        self.position = position
        self.detail = message
        if position is None:
            text = f"{source}: {message}"
        elif position.line is not None:
            text = f"{source}:{position}: {message}"
        else:
            text = f"{source}: {position}: {message}"
        super().__init__(text)


class XFileWarning(XframeWarning):
    """Something a loader can work around but should not hide: a missing texture, a dropped weight."""


_PACKAGE = os.path.dirname(os.path.abspath(__file__))


def warn(message: str) -> None:
    """An XFileWarning attributed to the first caller outside this package (the load() call)."""
    level, frame = 1, sys._getframe(1)
    while frame is not None and os.path.dirname(os.path.abspath(frame.f_code.co_filename)) == _PACKAGE:
        frame, level = frame.f_back, level + 1
    warnings.warn(message, XFileWarning, stacklevel=level + 1)
