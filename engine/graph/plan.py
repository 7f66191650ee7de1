"""The compiled plan: a small frozen value an executor walks, pass by pass, in order.

Everything the GPU side needs is resolved here (slots, load/store ops, clear values, extents),
so the executor makes no decisions: it looks up plan.resources[slot].handle, begins the pass
with the listed attachments, binds the listed uses and calls the pass's execute callback.
"""
from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

from .resources import PhysicalBuffer, PhysicalTexture, ResourceVersion

__all__ = [
    "ColorAttachment",
    "CulledPass",
    "DepthStencilAttachment",
    "LogicalResource",
    "PassPlan",
    "PhysicalResource",
    "Plan",
    "ResourceUse",
]


@dataclass(frozen=True)
class ResourceUse:
    """A resource a pass binds (sampled, storage, copy, resolve): which version, in which slot."""

    resource: ResourceVersion
    slot: str
    access: str  # "read" | "write" | "read_write"

    def __str__(self) -> str:
        return f"{self.resource}[{self.slot}]" + ("" if self.access == "read" else
                                                  f" {self.access}")


@dataclass(frozen=True)
class ColorAttachment:
    resource: ResourceVersion   # the version this pass writes
    slot: str
    load_op: str                # "clear" | "load"
    clear_value: tuple | None   # rgba when load_op is "clear"
    store_op: str               # "store" | "discard"
    resolve_target: ResourceUse | None = None

    def __str__(self) -> str:
        load = f"clear{self.clear_value}" if self.load_op == "clear" else "load"
        res = f" resolve->{self.resolve_target}" if self.resolve_target else ""
        return f"color {self.resource}[{self.slot}] {load}/{self.store_op}{res}"


@dataclass(frozen=True)
class DepthStencilAttachment:
    """Ops are None where WebGPU wants them absent: read-only aspects, a missing stencil."""

    resource: ResourceVersion   # version written; the version read when fully read-only
    slot: str
    depth_load_op: str | None
    depth_clear_value: float | None
    depth_store_op: str | None
    depth_read_only: bool
    stencil_load_op: str | None
    stencil_clear_value: int | None
    stencil_store_op: str | None
    stencil_read_only: bool

    def __str__(self) -> str:
        def aspect(load, value, store, ro):
            if ro:
                return "read-only"
            if load is None:
                return "-"
            return (f"clear({value:g})" if load == "clear" else "load") + f"/{store}"
        d = aspect(self.depth_load_op, self.depth_clear_value, self.depth_store_op,
                   self.depth_read_only)
        s = aspect(self.stencil_load_op, self.stencil_clear_value, self.stencil_store_op,
                   self.stencil_read_only)
        return f"depth {self.resource}[{self.slot}] depth {d} stencil {s}"


@dataclass(frozen=True)
class PassPlan:
    index: int                  # position in the plan (lifetimes count in these)
    name: str
    kind: str                   # "render" | "compute" | "transfer"
    side_effect: bool
    extent: tuple[int, int] | None  # render passes: the attachments' common size (viewport)
    color_attachments: tuple[ColorAttachment, ...]
    depth_stencil: DepthStencilAttachment | None
    sampled: tuple[ResourceUse, ...]
    storage_reads: tuple[ResourceUse, ...]
    storage_writes: tuple[ResourceUse, ...]
    copy_sources: tuple[ResourceUse, ...]
    copy_destinations: tuple[ResourceUse, ...]
    reads: tuple[ResourceVersion, ...]   # every version consumed (incl. kept attachments)
    writes: tuple[ResourceVersion, ...]  # every version created
    execute: Callable | None = field(default=None, compare=False, repr=False)

    def __str__(self) -> str:
        head = f"{self.index} {self.name} [{self.kind}]" + (" side-effect" if self.side_effect
                                                            else "")
        if self.extent:
            head += f" {self.extent[0]}x{self.extent[1]}"
        lines = [head]
        lines += [f"    {a}" for a in self.color_attachments]
        if self.depth_stencil:
            lines.append(f"    {self.depth_stencil}")
        for label, uses in (("sample", self.sampled), ("storage read", self.storage_reads),
                            ("storage write", self.storage_writes),
                            ("copy from", self.copy_sources),
                            ("copy to", self.copy_destinations)):
            if uses:
                lines.append(f"    {label} " + ", ".join(str(u) for u in uses))
        return "\n".join(lines)


@dataclass(frozen=True)
class CulledPass:
    """A declared pass nothing needed; kept in the plan only so exports can show it."""

    name: str
    kind: str
    reads: tuple[ResourceVersion, ...]
    writes: tuple[ResourceVersion, ...]


@dataclass(frozen=True)
class PhysicalResource:
    slot: str
    desc: PhysicalTexture | PhysicalBuffer
    imported: bool
    first: int                  # first and last plan index using the slot
    last: int
    names: tuple[str, ...]      # logical resources held, in order (aliasing when several)
    handle: object = field(default=None, compare=False)  # allocator's or the import's

    def __str__(self) -> str:
        origin = "imported" if self.imported else "transient"
        return (f"{self.slot}: {self.desc} {origin} passes {self.first}..{self.last} "
                f"holds {', '.join(self.names)}")


@dataclass(frozen=True)
class LogicalResource:
    name: str
    slot: str
    imported: bool
    first: int
    last: int


@dataclass(frozen=True)
class Plan:
    output_size: tuple[int, int]
    passes: tuple[PassPlan, ...]
    culled: tuple[CulledPass, ...]
    resources: Mapping[str, PhysicalResource]   # slot id -> physical resource
    logical: Mapping[str, LogicalResource]      # resource name -> slot and lifetime
    imported: frozenset = frozenset()           # names of imported resources
    skip: bool = False                          # 0x0 output: render nothing this frame

    def __post_init__(self):
        object.__setattr__(self, "resources", MappingProxyType(dict(self.resources)))
        object.__setattr__(self, "logical", MappingProxyType(dict(self.logical)))

    @property
    def order(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.passes)

    def pass_named(self, name: str) -> PassPlan:
        for p in self.passes:
            if p.name == name:
                return p
        raise KeyError(f"no pass {name!r} in plan (culled: {[c.name for c in self.culled]})")

    def slot_of(self, name: str) -> str:
        return self.logical[name].slot

    def __str__(self) -> str:
        w, h = self.output_size
        if self.skip:
            return f"plan {w}x{h}: skip (nothing to render)"
        lines = [(f"plan {w}x{h}: {len(self.passes)} passes, {len(self.culled)} culled, "
                  f"{len(self.resources)} physical resources")]
        lines += [f"  {p}".replace("\n", "\n  ") for p in self.passes]
        if self.culled:
            lines.append("  culled: " + ", ".join(c.name for c in self.culled))
        lines += [f"  {r}" for r in self.resources.values()]
        return "\n".join(lines)
