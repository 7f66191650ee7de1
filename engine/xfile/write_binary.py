"""Tree -> binary .x (``bin``), and MSZIP-compressed (``bzip``), the tokens lex_binary reads.

Numbers of consecutive members go into one INTEGER_LIST or FLOAT_LIST while their kind stays
the same, as D3DX writes them (a Mesh is a list [nVertices], a float list of all vertices and a
list [nFaces, 3, a, b, c, ...]).
"""
from __future__ import annotations

import struct

import numpy as np

from .header import Header
from .mszip import deflate
from .records import flatten, interleave
from .templates import Layout, Templates
from .tree import DataObject, Guid, Reference

_NAME, _STRING, _INTEGER, _GUID, _INTEGER_LIST, _FLOAT_LIST = 1, 2, 3, 5, 6, 7
_OBRACE, _CBRACE, _OBRACKET, _CBRACKET, _DOT, _SEMICOLON, _TEMPLATE, _ARRAY = (
    10, 11, 14, 15, 18, 20, 31, 52)
_TYPES = {"WORD": 40, "DWORD": 41, "FLOAT": 42, "DOUBLE": 43, "CHAR": 44, "UCHAR": 45,
          "SWORD": 46, "SDWORD": 47, "VOID": 48, "STRING": 49, "LPSTR": 49, "UNICODE": 50,
          "CSTRING": 51, "BYTE": 45}


def guid_bytes(guid: str) -> bytes:
    hexes = guid.replace("-", "")
    return struct.pack("<IHH", int(hexes[0:8], 16), int(hexes[8:12], 16),
                       int(hexes[12:16], 16)) + bytes.fromhex(hexes[16:32])


class _Writer:
    def __init__(self, templates: Templates, float_bits: int):
        self.templates = templates
        self.floats = "<f4" if float_bits == 32 else "<f8"
        self.out: list[bytes] = []

    def token(self, tid: int) -> None:
        self.out.append(struct.pack("<H", tid))

    def name(self, text: str) -> None:
        raw = text.encode("latin-1")
        self.out.append(struct.pack("<HI", _NAME, len(raw)) + raw)

    def string(self, text: str) -> None:
        raw = text.encode("latin-1")
        self.out.append(struct.pack("<HI", _STRING, len(raw)) + raw + struct.pack("<H", _SEMICOLON))

    def guid(self, guid: str) -> None:
        self.out.append(struct.pack("<H", _GUID) + guid_bytes(guid))

    def numbers(self, values: np.ndarray, floats: bool) -> None:
        if floats:
            self.out.append(struct.pack("<HI", _FLOAT_LIST, len(values))
                            + np.asarray(values, self.floats).tobytes())
        else:
            ints = np.asarray(values, np.float64).astype(np.int64).astype("<u4")
            self.out.append(struct.pack("<HI", _INTEGER_LIST, len(values)) + ints.tobytes())

    def template(self, t) -> None:
        self.token(_TEMPLATE)
        self.name(t.name)
        self.token(_OBRACE)
        if t.guid:
            self.guid(t.guid)
        for m in t.members:
            if m.dims:
                self.token(_ARRAY)
            tid = _TYPES.get(m.type)
            self.token(tid) if tid is not None else self.name(m.type)
            self.name(m.name)
            for d in m.dims:
                self.token(_OBRACKET)
                if isinstance(d, str):
                    self.name(d)
                else:
                    self.out.append(struct.pack("<HI", _INTEGER, d))
                self.token(_CBRACKET)
            self.token(_SEMICOLON)
        if t.open or t.restrictions:
            self.token(_OBRACKET)
            if t.open:
                for _ in range(3):
                    self.token(_DOT)
            for i, (name, guid) in enumerate(t.restrictions):
                if i:
                    self.token(19)
                self.name(name)
                if guid:
                    self.guid(guid)
            self.token(_CBRACKET)
        self.token(_CBRACE)

    def obj(self, obj: DataObject) -> None:
        self.name(obj.type)
        if obj.name:
            self.name(obj.name)
        self.token(_OBRACE)
        if obj.guid:
            self.guid(obj.guid)
        if obj.template is not None:
            atoms: list = []
            _atoms(self.templates.layout(obj.template), obj.values, atoms)
            self.emit(atoms)
        for part in obj.parts:
            if isinstance(part, DataObject):
                self.obj(part)  # depth <= parse.MAX_DEPTH
            elif isinstance(part, Reference):
                self.token(_OBRACE)
                if part.name:
                    self.name(part.name)
                if part.guid:
                    self.guid(part.guid)
                self.token(_CBRACE)
            elif isinstance(part, Guid):
                self.guid(part)
            elif isinstance(part, str):
                self.string(part)
            else:
                integral = np.array_equal(part, np.round(part)) and (len(part) == 0 or (
                    part.min() >= 0 and part.max() < 2 ** 32))
                self.numbers(part, floats=not integral)
        self.token(_CBRACE)

    def emit(self, atoms: list) -> None:
        pending: list = []
        kind = None
        for atom in atoms + [("end", None)]:
            if atom[0] in ("i", "f") and (kind is None or atom[0] == kind):
                kind = atom[0]
                pending.append(atom[1])
                continue
            if pending:
                self.numbers(np.concatenate(pending) if len(pending) > 1 else pending[0],
                             floats=kind == "f")
                pending, kind = [], None
            if atom[0] in ("i", "f"):
                kind, pending = atom[0], [atom[1]]
            elif atom[0] == "s":
                self.string(atom[1])


def _kind(prim) -> str:
    return "i" if prim.kind == "i" else "f"


def _atoms(layout: Layout, values: dict, out: list) -> None:
    """Member values -> [("i" | "f", numbers) | ("s", text)] in file order."""
    for member, prim, sub in layout.members:
        value = values[member.name]
        if prim is not None and prim.kind == "s":
            out.extend(("s", s) for s in (value if member.dims else [value]))
        elif prim is not None:
            out.append((_kind(prim), np.asarray(value, np.float64).reshape(-1)))
        elif sub.uniform is not None:
            out.append((_kind(sub.uniform), np.asarray(value, np.float64).reshape(-1)))
        elif not member.dims:
            _atoms(sub, value, out)
        elif isinstance(value, list):
            for v in value:
                _atoms(sub, v, out)
        else:
            _records(sub, value, out)


def _records(sub: Layout, columns: dict, out: list) -> None:
    items, _ = flatten(sub)
    n = len(_first(columns))
    numbers, sizes = interleave(items, columns, n)
    kinds = np.repeat(np.tile([_kind(i.prim) == "f" for i in items], n), sizes.reshape(-1))
    cuts = np.flatnonzero(np.diff(kinds.astype(np.int8))) + 1
    for a, b in zip(np.concatenate(([0], cuts)), np.concatenate((cuts, [len(numbers)]))):
        if b > a:
            out.append(("f" if kinds[a] else "i", numbers[a:b]))


def _first(columns: dict):
    first = next(iter(columns.values()))
    return _first(first) if isinstance(first, dict) else first


def write_binary(tree, compressed: bool = False) -> bytes:
    """A Tree or XFile as binary .x bytes (``bzip`` with MSZIP when ``compressed``)."""
    h = tree.header
    templates = Templates(dict(tree.templates), h.float_bits, tree.source)
    writer = _Writer(templates, h.float_bits)
    for t in tree.templates.values():
        writer.template(t)
    for obj in tree.objects:
        writer.obj(obj)
    body = b"".join(writer.out)
    header = Header(h.version, "bzip" if compressed else "bin", h.float_bits).to_bytes()
    return header + (deflate(body) if compressed else body)
