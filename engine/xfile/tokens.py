"""The token stream both lexers produce; the parser reads only this.

A token is a plain tuple ``(kind, value, offset)``, cheap to build in bulk:

- NAME: str (identifiers and primitive type keywords; binary type tokens become their name)
- STRING: str (Latin-1 decoded, quotes removed)
- GUID: str, canonical upper case ``XXXXXXXX-XXXX-XXXX-XXXX-XXXXXXXXXXXX``
- NUMBERS: a 1-D numpy array (float64 from text; uint32, float32 or float64 lists from binary).
  A text run like ``1.0;2.0;3.0;,`` is one token: separators inside numeric runs carry no
  meaning once the template says how many values come next.
- OBRACE, CBRACE, OBRACKET, CBRACKET, DOT, COMMA, SEMICOLON, TEMPLATE: value None.

``offset`` is a byte offset in the (inflated) file; ``TokenStream.position`` turns it into
line:column for text or keeps it as a byte offset for binary.
"""
from __future__ import annotations

from .errors import LineIndex, Position, XFileError

NAME, STRING, GUID, NUMBERS = 1, 2, 5, 6
OBRACE, CBRACE, OBRACKET, CBRACKET, DOT, COMMA, SEMICOLON, TEMPLATE = 10, 11, 14, 15, 18, 19, 20, 31
EOF = 0

PUNCT_TEXT = {OBRACE: "{", CBRACE: "}", OBRACKET: "[", CBRACKET: "]", DOT: ".", COMMA: ",",
              SEMICOLON: ";"}


def short(text: str, limit: int = 40) -> str:
    """Names and strings as error messages quote them: at most ``limit`` characters."""
    return text if len(text) <= limit else text[:limit - 3] + "..."


def describe(token) -> str:
    """How an error message names a token: "'}'", "name 'Frame'", "number 3", ..."""
    kind, value, _ = token
    if kind == EOF:
        return "end of file"
    if kind == NAME:
        return f"name '{short(value)}'"
    if kind == STRING:
        return f'string "{short(value)}"'
    if kind == GUID:
        return f"GUID <{value}>"
    if kind == NUMBERS:
        first = value[0] if len(value) else ""
        first = int(first) if first != "" and float(first).is_integer() else first
        return f"number {first}" if len(value) == 1 else f"numbers ({len(value)}, first {first})"
    if kind == TEMPLATE:
        return "keyword 'template'"
    return f"'{PUNCT_TEXT[kind]}'"


class TokenStream:
    """Tokens plus what is needed to name places in the source.

    ``text`` is the file's bytes for the text format (line:column worked out only for the
    positions a message prints) and None for binary.
    ``locate`` maps (token index, value index) to the byte offset of one value of a NUMBERS token.
    """

    def __init__(self, source, tokens, float_bits, end, locate, text=None, inflated=False):
        self.source = source
        self.tokens = tokens
        self.float_bits = float_bits
        self.end = end
        self.locate = locate
        self.text = text
        self.inflated = inflated
        self._lines = LineIndex(text) if text is not None else None

    def position(self, offset: int) -> Position:
        return Position(offset, inflated=self.inflated, lines=self._lines)

    def error(self, offset: int, message: str) -> XFileError:
        return XFileError(self.source, self.position(offset), message)

    def value_error(self, index: int, k: int, message: str) -> XFileError:
        return self.error(self.locate(index, k), message)
