"""Token stream -> data-object tree (templates, objects, references).

Iterative: open objects live on an explicit stack capped at MAX_DEPTH, so no file can reach
Python's recursion limit here or in the tree walks that follow. The parser never asks which
format it reads; template members are read by ValueReader, driven by the template.
"""
from __future__ import annotations

from .cursor import Cursor
from .errors import XFileError
from .fast_read import FastReaders
from .header import Header
from .templates import Member, Template, Templates, primitive
from .tokens import (
    CBRACE,
    CBRACKET,
    COMMA,
    DOT,
    EOF,
    GUID,
    NAME,
    NUMBERS,
    OBRACE,
    OBRACKET,
    SEMICOLON,
    STRING,
    TEMPLATE,
    describe,
    short,
)
from .tree import DataObject, Guid, Reference, Tree
from .values import ValueReader

MAX_DEPTH = 256  # objects nested deeper than this are rejected (real skeletons stay below 100)


def parse_stream(stream, header: Header | None = None) -> Tree:
    # with the fast readers first (fast_read.py); a file they cannot vouch for, or one with an
    # error anywhere, is read again by the general reader alone, whose result is the answer
    try:
        tree = _Parser(stream, fast=True).parse(header)
    except XFileError:
        tree = None
    return tree if tree is not None else _Parser(stream, fast=False).parse(header)


def _label(obj: DataObject) -> str:
    return f"{short(obj.type)} '{short(obj.name)}'" if obj.name else short(obj.type)


class _Parser:
    def __init__(self, stream, fast: bool = False):
        self.stream = stream
        self.cur = Cursor(stream)
        self.declared: dict[str, Template] = {}
        self.templates = Templates(self.declared, stream.float_bits, stream.source)
        self.reader = ValueReader(self.cur, self.templates)
        self.fast = FastReaders(self.templates) if fast else None

    def fail(self, tok, expected: str):
        return self.cur.error(tok[2], f"expected {expected}, found {describe(tok)}")

    def expect(self, kind: int, expected: str):
        tok = self.cur.next()
        if tok[0] != kind:
            raise self.fail(tok, expected)
        return tok

    def parse(self, header: Header | None) -> Tree | None:
        cur = self.cur
        objects: list[DataObject] = []
        stack: list[DataObject] = []
        peeks = cur.peeks
        while True:
            top = stack[-1] if stack else None
            tok = peeks[cur.i]
            kind = tok[0]
            if cur.k < len(cur.chunk) or kind == NUMBERS:
                if top is None or top.template is not None:
                    where = f"in {_label(top)} after its template members" if top else "at top level"
                    raise cur.error(cur.pending_offset(), f"unexpected number {where}; expected a "
                                    "child object, a reference or '}'")
                top.parts.append(cur.window().copy())
                cur.skip(len(cur.chunk) - cur.k)
                continue
            if kind == NAME:
                obj = self.open_object(stack)
                (top.parts if top is not None else objects).append(obj)
                stack.append(obj)
            elif kind == CBRACE:
                if top is None:
                    raise self.fail(tok, "a data object or template (this '}' closes nothing)")
                cur.next()
                stack.pop()
            elif kind == OBRACE:
                if top is None:
                    raise self.fail(tok, "a data object or template (references belong in objects)")
                top.parts.append(self.reference())
            elif kind in (SEMICOLON, COMMA):
                cur.next()  # stray separators between objects: ``}`` ``;`` in some exporters
            elif kind == TEMPLATE and top is None:
                self.template()
            elif kind in (STRING, GUID) and top is not None and top.template is None:
                value = cur.next()[1]
                top.parts.append(Guid(value) if kind == GUID else value)
            elif kind == EOF:
                if stack:
                    raise cur.error(tok[2], f"expected '}}' closing {_label(stack[-1])} opened at "
                                    f"{stack[-1].position}, found end of file")
                break
            else:
                where = f"in {_label(top)}" if top is not None else "at top level"
                raise self.fail(tok, f"a data object, a reference or '}}' {where}")
        if self.fast is not None and not self.fast.finish():
            return None
        return Tree(self.stream.source, header, dict(self.declared), objects)

    def open_object(self, stack: list[DataObject]) -> DataObject:
        cur = self.cur
        type_tok = cur.next()
        if len(stack) >= MAX_DEPTH:
            raise cur.error(type_tok[2], f"objects nest deeper than {MAX_DEPTH} levels")
        name = None
        if cur.peek()[0] == NAME:
            name = cur.next()[1]
        brace = cur.next()
        if brace[0] != OBRACE:
            label = f"{short(type_tok[1])}{' ' + short(name) if name else ''}"
            raise self.fail(brace, f"'{{' to open {label}")
        guid = cur.next()[1] if cur.peek()[0] == GUID else None
        template = self.templates.get(type_tok[1])
        obj = DataObject(type_tok[1], name, guid, template, self.stream.position(type_tok[2]))
        if template is not None:
            fast = self.fast.get(template) if self.fast is not None else None
            values = self.fast.read(fast, cur) if fast is not None else None
            if values is None:
                layout = self.templates.layout(template)
                # "Frame 'Root'/Mesh 'body'": where the reader's messages say they are
                values = self.reader.read(layout, "/".join(_label(o) for o in (*stack, obj))) \
                    if layout.members else {}
            obj.values = values
        return obj

    def reference(self) -> Reference:
        cur = self.cur
        brace = cur.next()
        name = cur.next()[1] if cur.peek()[0] == NAME else None
        guid = cur.next()[1] if cur.peek()[0] == GUID else None
        if name is None and guid is None:
            raise self.fail(cur.peek(), "a name or GUID in a reference '{ name }'")
        self.expect(CBRACE, "'}' closing the reference")
        return Reference(name, guid, self.stream.position(brace[2]))

    # -- templates ------------------------------------------------------------------------
    def template(self) -> None:
        cur = self.cur
        start = cur.next()
        name = self.expect(NAME, "a template name")[1]
        self.expect(OBRACE, f"'{{' opening template {name}")
        guid = cur.next()[1] if cur.peek()[0] == GUID else None
        members: list[Member] = []
        is_open, restrictions = False, []
        while True:
            tok = cur.peek()
            if tok[0] == CBRACE:
                cur.next()
                break
            if tok[0] == OBRACKET:
                cur.next()
                is_open, restrictions = self.restrictions(is_open, restrictions)
            elif tok[0] == NAME:
                members.append(self.member(len(members)))
            elif tok[0] in (SEMICOLON, COMMA):
                cur.next()
            else:
                raise self.fail(tok, f"a member, a restriction or '}}' in template {name}")
        position = self.stream.position(start[2])
        declared = Template(name, guid, tuple(members), is_open, tuple(restrictions), position,
                            self.stream.source)
        self.templates.add(declared)

    def member(self, index: int) -> Member:
        cur = self.cur
        first = cur.next()
        is_array = first[1] == "array"
        type_tok = self.expect(NAME, "the member's type after 'array'") if is_array else first
        prim = primitive(type_tok[1])
        type_name = prim.name if prim is not None else type_tok[1]
        name = cur.next()[1] if cur.peek()[0] == NAME else f"member{index}"
        dims = []
        while is_array and cur.peek()[0] == OBRACKET:
            cur.next()
            tok = cur.next()
            if tok[0] == NAME:
                dims.append(tok[1])
            elif tok[0] == NUMBERS and len(tok[1]) == 1 and float(tok[1][0]).is_integer() \
                    and 0 <= tok[1][0] < 2 ** 32:
                dims.append(int(tok[1][0]))
            else:
                raise self.fail(tok, f"an array size (a number or a member name) for '{name}'")
            self.expect(CBRACKET, f"']' after the size of '{name}'")
        if is_array and not dims:
            raise self.fail(cur.peek(), f"'[' with the size of array '{name}'")
        self.expect(SEMICOLON, f"';' after member '{name}'")
        return Member(type_name, name, tuple(dims))

    def restrictions(self, is_open, restrictions):
        cur = self.cur
        dots = 0
        while cur.peek()[0] == DOT:
            cur.next()
            dots += 1
        if dots:
            if dots != 3:
                raise self.fail(cur.peek(), "'...' (three dots) in an open template")
            self.expect(CBRACKET, "']' after '[...'")
            return True, restrictions
        while True:
            tok = self.expect(NAME, "a template name in a restriction list")
            guid = cur.next()[1] if cur.peek()[0] == GUID else None
            restrictions.append((tok[1], guid))
            tok = cur.next()
            if tok[0] == CBRACKET:
                return is_open, restrictions
            if tok[0] != COMMA:
                raise self.fail(tok, "',' or ']' in a restriction list")
