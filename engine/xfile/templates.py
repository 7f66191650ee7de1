"""Templates: declarations, primitive types, and the layout each one reads with.

A template is looked up by name: the file's own declaration first, then the standard set
(``standard.py``); an exact name first, then ignoring case (real files write ``TextureFileName``
for ``TextureFilename``). Layouts are compiled once per template and file (FLOAT is 32 or 64
bits by the header) and reject templates that contain themselves.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import cache

import numpy as np

from .errors import Position, XFileError

MAX_TEMPLATE_DEPTH = 32  # members nested this deep are a malformed (or hostile) file


@dataclass(frozen=True)
class Primitive:
    name: str
    kind: str  # "i" integer, "f" float, "s" string
    dtype: np.dtype | None
    lo: int = 0
    hi: int = 0


def _int(name, dtype):
    info = np.iinfo(dtype)
    return Primitive(name, "i", np.dtype(dtype), int(info.min), int(info.max))


_PRIMITIVES = {
    "WORD": _int("WORD", np.uint16), "DWORD": _int("DWORD", np.uint32),
    "CHAR": _int("CHAR", np.int8), "UCHAR": _int("UCHAR", np.uint8), "BYTE": _int("BYTE", np.uint8),
    "SWORD": _int("SWORD", np.int16), "SDWORD": _int("SDWORD", np.int32),
    "DOUBLE": Primitive("DOUBLE", "f", np.dtype(np.float64)),
    "STRING": Primitive("STRING", "s", None), "LPSTR": Primitive("LPSTR", "s", None),
    "CSTRING": Primitive("CSTRING", "s", None), "UNICODE": Primitive("UNICODE", "s", None),
}
_FLOATS = {32: Primitive("FLOAT", "f", np.dtype(np.float32)),
           64: Primitive("FLOAT", "f", np.dtype(np.float64))}


def primitive(name: str, float_bits: int = 32) -> Primitive | None:
    upper = name.upper()
    if upper == "FLOAT":
        return _FLOATS[float_bits]
    return _PRIMITIVES.get(upper)


@dataclass(frozen=True)
class Member:
    type: str  # a primitive name (upper case) or a template name
    name: str
    dims: tuple = ()  # () for a scalar; ints and names of earlier integer members


@dataclass
class Template:
    name: str
    guid: str | None
    members: tuple[Member, ...]
    open: bool = False  # [...]: any child object allowed
    restrictions: tuple[tuple[str, str | None], ...] = ()  # [Material <GUID>, ...]
    position: Position | None = None
    source: str = ""

    def error(self, message: str) -> XFileError:
        return XFileError(self.source or "<standard templates>", self.position,
                          f"template {self.name}: {message}")


@dataclass
class Layout:
    """How one instance of a template reads.

    ``width``: the number count of one instance when it is constant (all members numeric,
    fixed dims), else None. ``uniform``: the primitive when ``width`` is set and every number is
    of that one primitive, so arrays of it come out as one (n, width) array. ``flat``: an
    instance holds numbers only and its only variable parts are arrays of primitives or of
    uniform templates, which is what the vectorised array reader handles. ``min_numbers`` and
    ``min_strings`` bound what one instance consumes, to reject counts the data cannot hold.
    """

    template: Template
    width: int | None
    uniform: Primitive | None
    flat: bool
    min_numbers: int
    min_strings: int
    members: list = field(default_factory=list)  # [(Member, Primitive | None, Layout | None)]
    records: tuple | None = None  # records.flatten's leaf items, computed once


class Templates:
    """The templates one file sees: its declarations over the standard set."""

    def __init__(self, declared: dict[str, Template], float_bits: int, source: str):
        self.declared = declared
        self.float_bits = float_bits
        self.source = source
        self._layouts: dict[int, Layout] = {}
        self._lower = {name.lower(): t for name, t in declared.items()}
        self._found: dict[str, Template | None] = {}  # name as spelled -> get()'s answer

    def add(self, template: Template) -> None:
        self.declared[template.name] = template
        self._lower[template.name.lower()] = template
        self._found.clear()  # a name looked up before this declaration may find it now

    def get(self, name: str) -> Template | None:
        if name in self._found:
            return self._found[name]
        found = self.declared.get(name) or self._lower.get(name.lower())
        if found is None:
            std = standard_templates()
            found = std.get(name) or _standard_lower().get(name.lower())
        self._found[name] = found
        return found

    def primitive(self, name: str) -> Primitive | None:
        """The primitive type called `name` in this file (FLOAT by its header), or None."""
        return primitive(name, self.float_bits)

    def standard(self, name: str) -> Template | None:
        """The built-in declaration of the template called `name`, whatever the file declares."""
        return standard_templates().get(name)

    def layout(self, template: Template) -> Layout:
        return self._layout(template, ())

    def _layout(self, template: Template, active: tuple) -> Layout:
        cached = self._layouts.get(id(template))
        if cached is not None:
            return cached
        if template.name in active:
            raise template.error(f"contains itself through {' -> '.join(active + (template.name,))}")
        if len(active) >= MAX_TEMPLATE_DEPTH:
            raise template.error(f"members nest more than {MAX_TEMPLATE_DEPTH} templates deep")
        active = active + (template.name,)
        members, width, prims, flat, min_n, min_s = [], 0, set(), True, 0, 0
        seen: dict[str, Primitive | None] = {}
        for m in template.members:
            prim = primitive(m.type, self.float_bits)
            sub = None
            if prim is None:
                sub_t = self.get(m.type)
                if sub_t is None:
                    raise template.error(f"member '{m.name}' has unknown type '{m.type}'")
                sub = self._layout(sub_t, active)
            fixed = 1
            for d in m.dims:
                if isinstance(d, str):
                    ref = seen.get(d, "missing")
                    if ref == "missing" or ref is None or ref.kind != "i":
                        raise template.error(f"array '{m.name}[{d}]': '{d}' is not an earlier "
                                             "integer member")
                    fixed = None
                elif fixed is not None:
                    fixed *= d
            seen[m.name] = prim if not m.dims else None
            members.append((m, prim, sub))
            count = fixed if fixed is not None else 0
            if prim is not None and prim.kind == "s":
                width, flat = None, False
                min_s += count
            elif prim is not None:
                prims.add(prim)
                min_n += count
                if fixed is None:
                    width = None
                elif width is not None:
                    width += fixed
            else:
                min_n += count * sub.min_numbers
                min_s += count * sub.min_strings
                prims.update([sub.uniform] if sub.uniform else [None])
                if sub.width is None or fixed is None:
                    width = None
                else:
                    width = None if width is None else width + fixed * sub.width
                # vectorised arrays handle nested scalars that are flat, arrays of uniform ones
                if m.dims and sub.uniform is None or not sub.flat:
                    flat = False
        uniform = prims.pop() if width is not None and len(prims) == 1 and None not in prims \
            else None
        lay = Layout(template, width, uniform, flat, min_n, min_s, members)
        self._layouts[id(template)] = lay
        return lay


@cache
def standard_templates() -> dict[str, Template]:
    from .lex_text import lex_text
    from .parse import parse_stream
    from .standard import TEXT

    tree = parse_stream(lex_text(TEXT, "<standard templates>"))
    return tree.templates


@cache
def _standard_lower() -> dict[str, Template]:
    return {name.lower(): t for name, t in standard_templates().items()}


def is_standard(name: str) -> bool:
    return name in standard_templates() or name.lower() in _standard_lower()
