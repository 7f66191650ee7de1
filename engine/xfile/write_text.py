"""Tree -> text .x, in the separator style D3DX writes.

A scalar ends with ``;``, array elements are joined by ``,`` and the array ends with ``;``, a
nested template ends with one more ``;`` (``1;1;1;1;;``), so ``3;0,1,2;,`` and ``0;16;...;;,``
come out as D3DX writes them. Floats are written with enough digits to read back the same value
(9 significant digits for 32-bit, ``repr`` for 64-bit), so loading the written file gives equal
arrays. Large arrays are formatted with one ``%`` over a pattern, not number by number.
"""
from __future__ import annotations

import numpy as np

from .records import flatten, interleave
from .templates import Layout, Templates
from .tree import DataObject, Guid, Reference

_CODES = {"i": "%d", 32: "%.9g", 64: "%r"}


def _code(prim) -> str:
    return _CODES["i"] if prim.kind == "i" else _CODES[prim.dtype.itemsize * 8]


def _string(text: str) -> str:
    if '"' in text:
        raise ValueError(f'a .x text string can not hold a double quote: {text!r}')
    return f'"{text}"'


def _format(pattern: str, values) -> str:
    flat = np.asarray(values, np.float64).reshape(-1)
    text = pattern % tuple(flat.tolist())
    if not np.isfinite(flat).all():
        if np.isnan(flat).any():
            raise ValueError("text .x has no way to write NaN")
        text = text.replace("inf", "1e999")  # what the text format can say for infinity
    return text


def element_pattern(layout: Layout, code: str) -> str:
    """One element of a uniform template, without its closing ';': ``%.9g;%.9g;%.9g;``."""
    out = []
    for member, _prim, sub in layout.members:
        count = int(np.prod(member.dims)) if member.dims else 1
        one = element_pattern(sub, code) if sub is not None else code
        if member.dims:
            out.append(",".join([one] * count) + ";")
        else:
            out.append(one + ";")
    return "".join(out)


def member_text(templates: Templates, layout: Layout, values: dict, indent: str) -> list[str]:
    lines = []
    for member, prim, sub in layout.members:
        value = values[member.name]
        lines.append(indent + _value(templates, member, prim, sub, value, indent))
    return lines


def _value(templates, member, prim, sub, value, indent) -> str:
    if prim is not None and prim.kind == "s":
        if member.dims:
            return ",".join(_string(s) for s in value) + ";"
        return _string(value) + ";"
    if prim is not None:
        if not member.dims:
            return _format(_code(prim) + ";", [value])
        flat = np.asarray(value).reshape(-1)
        return _format(",".join([_code(prim)] * len(flat)) + ";", flat) if len(flat) else ";"
    if not member.dims:
        if sub.uniform is not None:
            return _format(element_pattern(sub, _code(sub.uniform)) + ";", value)
        inner = member_text(templates, sub, value, "")
        return " ".join(inner) + ";"
    return _array(templates, sub, value, indent)


def _array(templates, sub: Layout, value, indent: str) -> str:
    sep = ",\n" + indent
    if sub.uniform is not None:
        rows = np.asarray(value).reshape(-1, sub.width)
        one = element_pattern(sub, _code(sub.uniform))
        return (_format(sep.join([one] * len(rows)), rows) if len(rows) else "") + ";"
    if isinstance(value, list):  # records with strings: one by one
        return sep.join(" ".join(member_text(templates, sub, v, "")) for v in value) + ";"
    items, _counters = flatten(sub)
    n = len(_column0(value))
    numbers, sizes = interleave(items, value, n)
    patterns: dict[tuple, str] = {}
    parts = []
    for row in map(tuple, sizes.tolist()):
        pattern = patterns.get(row)
        if pattern is None:
            pattern = patterns[row] = _record_pattern(items, row)
        parts.append(pattern)
    return (_format(sep.join(parts), numbers) if parts else "") + ";"


def _column0(columns: dict):
    first = next(iter(columns.values()))
    return _column0(first) if isinstance(first, dict) else first


def _record_pattern(items, sizes: tuple) -> str:
    out = []
    for item, size in zip(items, sizes):
        code = _code(item.prim)
        if item.sub is not None:  # elements are uniform templates
            one = element_pattern(item.sub, code)
            count = size // item.width
            text = ",".join([one] * count) + ";" if item.spec else one + ";"
        elif item.spec:
            text = ",".join([code] * size) + ";"
        else:
            text = code + ";"
        out.append(text + ";" * item.closes)
    return "".join(out)


def _template_text(t) -> list[str]:
    lines = [f"template {t.name} {{"]
    if t.guid:
        lines.append(f" <{t.guid}>")
    for m in t.members:
        dims = "".join(f"[{d}]" for d in m.dims)
        lines.append(f" {'array ' if m.dims else ''}{m.type} {m.name}{dims};")
    if t.open:
        lines.append(" [...]")
    elif t.restrictions:
        names = ", ".join(f"{n} <{g}>" if g else n for n, g in t.restrictions)
        lines.append(f" [{names}]")
    lines.append("}")
    return lines


def _object_text(templates: Templates, obj: DataObject, indent: str, out: list[str]) -> None:
    head = f"{obj.type} {obj.name}" if obj.name else obj.type
    out.append(f"{indent}{head} {{")
    inner = indent + " "
    if obj.guid:
        out.append(f"{inner}<{obj.guid}>")
    if obj.template is not None:
        out.extend(member_text(templates, templates.layout(obj.template), obj.values, inner))
    for part in obj.parts:
        if isinstance(part, Reference):
            label = " ".join(x for x in (part.name, f"<{part.guid}>" if part.guid else None) if x)
            out.append(f"{inner}{{ {label} }}")
        elif isinstance(part, DataObject):
            _object_text(templates, part, inner, out)  # depth <= parse.MAX_DEPTH
        elif isinstance(part, Guid):
            out.append(f"{inner}<{part}>")
        elif isinstance(part, str):
            out.append(f"{inner}{_string(part)};")
        else:
            out.append(inner + _format(",".join(["%r"] * len(part)) + ";", part))
    out.append(f"{indent}}}")


def write_text(tree) -> bytes:
    """A Tree or XFile as text .x bytes (Latin-1), keeping its version and float size."""
    header = tree.header
    templates = Templates(dict(tree.templates), header.float_bits, tree.source)
    out = [f"xof {header.version}txt {header.float_bits:04d}"]
    for t in tree.templates.values():
        out.extend(_template_text(t))
        out.append("")
    for obj in tree.objects:
        _object_text(templates, obj, "", out)
        out.append("")
    return ("\n".join(out) + "\n").encode("latin-1")
