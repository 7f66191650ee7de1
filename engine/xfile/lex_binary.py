"""Binary .x lexer: bytes -> the same TokenStream the text lexer makes.

Each token is a little-endian WORD id, some followed by data: NAME and STRING carry a DWORD
length and the characters (a STRING then a ``;`` or ``,`` token), INTEGER one DWORD, GUID 16
bytes, INTEGER_LIST and FLOAT_LIST a DWORD count and the items. Lists become NUMBERS tokens that
view the file's bytes (np.frombuffer), so a large mesh is never copied here. Every length is
checked against the bytes that are left before anything is read.
"""
from __future__ import annotations

import struct

import numpy as np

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

_NAME, _STRING, _INTEGER, _GUID, _INTEGER_LIST, _FLOAT_LIST = 1, 2, 3, 5, 6, 7
_SIMPLE = {10: OBRACE, 11: CBRACE, 14: OBRACKET, 15: CBRACKET, 18: DOT, 19: COMMA,
           20: SEMICOLON, 31: TEMPLATE}
# primitive type keywords of template declarations become the names the text format spells
_KEYWORDS = {12: "(", 13: ")", 16: "<", 17: ">", 40: "WORD", 41: "DWORD", 42: "FLOAT",
             43: "DOUBLE", 44: "CHAR", 45: "UCHAR", 46: "SWORD", 47: "SDWORD", 48: "VOID",
             49: "LPSTR", 50: "UNICODE", 51: "CSTRING", 52: "array"}
_U32 = np.dtype("<u4")


def format_guid(raw: bytes) -> str:
    d1, d2, d3 = struct.unpack_from("<IHH", raw)
    tail = raw[8:16].hex().upper()
    return f"{d1:08X}-{d2:04X}-{d3:04X}-{tail[:4]}-{tail[4:]}"


def lex_binary(data: bytes, source: str, float_bits: int, start: int = 16,
               inflated: bool = False) -> TokenStream:
    tokens: list = []
    value_at: dict[int, tuple[int, int]] = {}  # token index -> (offset of first item, item size)
    stream = TokenStream(source, tokens, float_bits, len(data), None, inflated=inflated)
    floats = np.dtype("<f4") if float_bits == 32 else np.dtype("<f8")
    unpack = struct.unpack_from
    pos, end = start, len(data)

    def need(at, size, what, token=None):
        if at + size > end:
            raise stream.error(at if token is None else token, f"expected {what} ({size} bytes), "
                               f"found only {end - at} bytes before the end of the data")

    while pos < end:
        need(pos, 2, "a token id")
        (tid,) = unpack("<H", data, pos)
        here = pos
        pos += 2
        simple = _SIMPLE.get(tid)
        if simple is not None:
            tokens.append((simple, None, here))
        elif tid == _NAME or tid == _STRING:
            need(pos, 4, "a length")
            (count,) = unpack("<I", data, pos)
            need(pos + 4, count, "the characters of a name or string", here)
            text = data[pos + 4:pos + 4 + count].decode("latin-1")
            pos += 4 + count
            if tid == _STRING:
                # the terminator that follows a string is part of the string token
                if pos + 2 <= end and unpack("<H", data, pos)[0] in (19, 20):
                    pos += 2
                tokens.append((STRING, text.rstrip("\0"), here))
            else:
                tokens.append((NAME, text, here))
        elif tid == _INTEGER:
            need(pos, 4, "an integer")
            value_at[len(tokens)] = (pos, 4)
            tokens.append((NUMBERS, np.frombuffer(data, _U32, 1, pos), here))
            pos += 4
        elif tid == _GUID:
            need(pos, 16, "a GUID")
            tokens.append((GUID, format_guid(data[pos:pos + 16]), here))
            pos += 16
        elif tid == _INTEGER_LIST or tid == _FLOAT_LIST:
            need(pos, 4, "a list count")
            (count,) = unpack("<I", data, pos)
            dtype = _U32 if tid == _INTEGER_LIST else floats
            need(pos + 4, count * dtype.itemsize, f"a list of {count} items", here)
            value_at[len(tokens)] = (pos + 4, dtype.itemsize)
            tokens.append((NUMBERS, np.frombuffer(data, dtype, count, pos + 4), here))
            pos += 4 + count * dtype.itemsize
        elif tid in _KEYWORDS:
            tokens.append((NAME, _KEYWORDS[tid], here))
        else:
            raise stream.error(here, f"expected a binary token id, found unknown id {tid}")

    def locate(index: int, k: int) -> int:
        first, size = value_at[index]
        return first + k * size

    stream.locate = locate
    return stream
