"""The data-object tree: what a .x file says, before any meaning is given to it.

``DataObject.values`` maps each template member to its value:

- integer / float scalar: ``int`` / ``float``; string: ``str``
- array of a primitive: a numpy array shaped by its dims
- a template whose numbers are all of one type (Vector, Matrix4x4, ColorRGBA, ...): a numpy
  array, shape ``(width,)`` for one, ``dims + (width,)`` for an array of them
- any other single template: a dict of its members, by the same rules
- an array of any other template: a dict of columns, one per member, each with the records
  along the first axis; a member whose length varies per record (``MeshFace`` indices) is one
  flat array of all records' values, its lengths given by the count member beside it
- an array of strings, or of templates holding strings: a list

An object whose type has no template keeps its numbers (arrays), strings and GUIDs (``Guid``)
among its parts, in file order; ``data`` lists them.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from .errors import Position
from .header import Header
from .templates import Template


class Guid(str):
    """A GUID value in the data of an object with no template (a str that writes as <GUID>)."""


@dataclass(eq=False)
class Reference:
    """``{ name }``, ``{ name <GUID> }`` or ``{ <GUID> }`` inside an object."""

    name: str | None
    guid: str | None
    position: Position

    def __repr__(self) -> str:
        return f"Reference({self.name!r}{', ' + self.guid if self.guid else ''})"


@dataclass(eq=False)
class DataObject:
    type: str  # as the file spells it
    name: str | None
    guid: str | None
    template: Template | None
    position: Position
    values: dict[str, Any] = field(default_factory=dict)
    parts: list = field(default_factory=list)  # child objects, references, loose data: in order

    @property
    def children(self) -> list[DataObject]:
        return [p for p in self.parts if isinstance(p, DataObject)]

    @property
    def references(self) -> list[Reference]:
        return [p for p in self.parts if isinstance(p, Reference)]

    @property
    def data(self) -> list:
        """Loose values (arrays, strings, Guids) of an object with no template."""
        return [p for p in self.parts if not isinstance(p, (DataObject, Reference))]

    @property
    def kind(self) -> str:
        """The template name (canonical spelling) or, without a template, the type as written."""
        return self.template.name if self.template is not None else self.type

    def walk(self):
        """This object and every descendant, depth first, parents before children."""
        stack = [self]
        while stack:
            obj = stack.pop()
            yield obj
            stack.extend(reversed(obj.children))

    def __repr__(self) -> str:
        name = f" {self.name}" if self.name else ""
        return (f"<DataObject {self.type}{name} at {self.position}: {len(self.values)} values, "
                f"{len(self.children)} children, {len(self.references)} references>")


@dataclass(eq=False)
class Tree:
    source: str
    header: Header
    templates: dict[str, Template]  # declared in the file, in order
    objects: list[DataObject]  # top-level data objects

    def walk(self):
        for obj in self.objects:
            yield from obj.walk()
