"""The 16-byte .x header: ``xof `` + version + format + float size."""
from __future__ import annotations

from dataclasses import dataclass

from .errors import Position, XFileError

HEADER_SIZE = 16
FORMATS = {b"txt ": "txt", b"bin ": "bin", b"tzip": "tzip", b"bzip": "bzip"}
FLOAT_SIZES = {b"0032": 32, b"0064": 64}
VERSIONS = {b"0302": "0302", b"0303": "0303"}


@dataclass(frozen=True)
class Header:
    version: str  # "0302" | "0303"
    format: str  # "txt" | "bin" | "tzip" | "bzip"
    float_bits: int  # 32 | 64

    @property
    def binary(self) -> bool:
        return self.format in ("bin", "bzip")

    @property
    def compressed(self) -> bool:
        return self.format in ("tzip", "bzip")

    def to_bytes(self) -> bytes:
        fmt = {v: k for k, v in FORMATS.items()}[self.format]
        return b"xof " + self.version.encode() + fmt + b"%04d" % self.float_bits


def read_header(data: bytes, source: str) -> Header:
    if not data:
        raise XFileError(source, Position(0), "file is empty; expected the 'xof ' header")
    if len(data) < HEADER_SIZE:
        raise XFileError(source, Position(len(data)),
                         f"expected a 16-byte header, found only {len(data)} bytes")
    magic, version, fmt, floats = data[0:4], data[4:8], data[8:12], data[12:16]
    checks = (
        (magic == b"xof ", 0, "'xof '", magic),
        (version in VERSIONS, 4, "version 0302 or 0303", version),
        (fmt in FORMATS, 8, "format 'txt ', 'bin ', 'tzip' or 'bzip'", fmt),
        (floats in FLOAT_SIZES, 12, "float size 0032 or 0064", floats),
    )
    for ok, offset, expected, found in checks:
        if not ok:
            raise XFileError(source, Position(offset, 1, offset + 1),
                             f"bad header: expected {expected}, found {found!r}")
    return Header(VERSIONS[version], FORMATS[fmt], FLOAT_SIZES[floats])
