"""Declaring a frame: passes name the resources they read and write (FrameGraph/Granite style).

    graph = RenderGraph()
    graph.import_texture("swapchain", TextureDesc("bgra8unorm-srgb", usage={"RENDER_ATTACHMENT"}))
    with graph.add_pass("shadow") as p:
        p.write_depth("shadow_depth", TextureDesc("depth32float", size=(1024, 1024)), clear=1.0)
        p.set_execute(draw_shadow)
    with graph.add_pass("scene") as p:
        p.sample("shadow_depth")
        p.write_color("swapchain", clear=(0, 0, 0, 1))
    plan = graph.compile((1280, 720), pool)

Writes of one name are versioned in declaration order (v1, v2, ...; an import is v0), so
write-after-write order is explicit. A read binds to the version current where the pass is
declared; a name that no earlier pass wrote (and that is not imported) means its final version,
so a consumer may be declared before its producers. Adding a pass closes the previous one.
Declaration only records; compile checks and decides.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Self

from .resources import BufferDesc, GraphError, ResourceVersion, TextureDesc

__all__ = ["READS", "WRITES", "Access", "Import", "PassBuilder", "PassDecl", "RenderGraph"]

# Access kinds. Reads bind an existing version; writes create the next version.
READS = ("sample", "read_depth", "storage_read", "copy_src")
WRITES = ("color", "depth", "storage_write", "resolve", "copy_dst")
_ALLOWED = {  # which pass kind may declare which access (WebGPU copies live outside passes)
    "render": {"sample", "read_depth", "storage_read", "color", "depth", "storage_write",
               "resolve"},
    "compute": {"sample", "storage_read", "storage_write"},
    "transfer": {"copy_src", "copy_dst"},
}


@dataclass(frozen=True)
class Access:
    """One declared use of a named resource by a pass."""

    kind: str
    name: str
    desc: TextureDesc | BufferDesc | None = None
    version: int | None = None            # writes: the version this pass creates
    clear: tuple | float | None = None    # colour rgba or depth value; None keeps contents
    stencil_clear: int | None = None
    depth_read_only: bool = False
    stencil_read_only: bool = False
    read_write: bool = False              # storage: also reads the previous version
    source: str | None = None             # resolve: the multisampled colour attachment

    @property
    def is_write(self) -> bool:
        return self.kind in WRITES


@dataclass
class PassDecl:
    name: str
    kind: str
    index: int  # declaration order: the tie-break of the stable topological sort
    accesses: list[Access]
    side_effect: bool = False
    execute: Callable | None = None


@dataclass(frozen=True)
class Import:
    name: str
    desc: TextureDesc | BufferDesc
    handle: object = None  # None: the executor supplies it by name (a new swapchain image)


class PassBuilder:
    """Returned by RenderGraph.add_pass; a context manager whose exit closes the declaration."""

    def __init__(self, graph: RenderGraph, decl: PassDecl):
        self._graph = graph
        self._decl = decl
        self._closed = False

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc) -> None:
        self._closed = True

    @property
    def name(self) -> str:
        return self._decl.name

    # -- reads: bind an existing version, create none
    def sample(self, name: str) -> None:
        self._add(Access("sample", name))

    def read_depth(self, name: str) -> None:
        """Depth-stencil attachment with both aspects read-only (depth test, no depth write)."""
        self._add(Access("read_depth", name, depth_read_only=True, stencil_read_only=True))

    def read_storage(self, name: str) -> None:
        self._add(Access("storage_read", name))

    def copy_from(self, name: str) -> None:
        self._add(Access("copy_src", name))

    # -- writes: each returns the new version
    def write_color(self, name: str, desc: TextureDesc | None = None, *,
                    clear: tuple | None = None) -> ResourceVersion:
        if clear is not None:
            clear = tuple(float(c) for c in clear)
            if len(clear) != 4:
                raise GraphError(f"pass {self.name!r}: clear of {name!r} needs rgba, got {clear}")
        return self._write(Access("color", name, desc, clear=clear))

    def write_depth(self, name: str, desc: TextureDesc | None = None, *,
                    clear: float | None = None, stencil_clear: int | None = None,
                    depth_read_only: bool = False,
                    stencil_read_only: bool = False) -> ResourceVersion:
        """Clear values None keep the aspect's contents (load); a read-only aspect is kept too."""
        if depth_read_only and stencil_read_only:
            raise GraphError(f"pass {self.name!r}: {name!r} is read-only in both aspects; "
                             "use read_depth")
        if (depth_read_only and clear is not None) or \
                (stencil_read_only and stencil_clear is not None):
            raise GraphError(f"pass {self.name!r}: {name!r} clears a read-only aspect")
        if stencil_clear is not None and not (isinstance(stencil_clear, int)
                                              and 0 <= stencil_clear <= 0xFFFFFFFF):
            raise GraphError(f"pass {self.name!r}: stencil_clear of {name!r} must be a u32, "
                             f"got {stencil_clear!r}")
        return self._write(Access(
            "depth", name, desc, clear=None if clear is None else float(clear),
            stencil_clear=stencil_clear, depth_read_only=depth_read_only,
            stencil_read_only=stencil_read_only))

    def write_storage(self, name: str, desc: TextureDesc | BufferDesc | None = None, *,
                      read_write: bool = False) -> ResourceVersion:
        return self._write(Access("storage_write", name, desc, read_write=read_write))

    def resolve(self, source: str, target: str,
                desc: TextureDesc | None = None) -> ResourceVersion:
        """Resolve the multisampled colour attachment `source` of this pass into `target`."""
        if not any(a.kind == "color" and a.name == source for a in self._decl.accesses):
            raise GraphError(f"pass {self.name!r}: resolve source {source!r} is not a colour "
                             "attachment of this pass (declare write_color first)")
        if any(a.kind == "resolve" and a.source == source for a in self._decl.accesses):
            raise GraphError(f"pass {self.name!r}: {source!r} is resolved twice")
        return self._write(Access("resolve", target, desc, source=source))

    def copy_to(self, name: str, desc: TextureDesc | BufferDesc | None = None) -> ResourceVersion:
        return self._write(Access("copy_dst", name, desc))

    # -- the rest
    def side_effect(self) -> None:
        """Never cull this pass (present, readback, capture): its effect is outside the graph."""
        self._check_open()
        self._decl.side_effect = True

    def set_execute(self, fn: Callable) -> None:
        self._check_open()
        self._decl.execute = fn

    def _write(self, access: Access) -> ResourceVersion:
        self._check(access)  # before numbering: a refused write must not use up a version
        version = self._graph._next_version(access.name)
        self._decl.accesses.append(replace(access, version=version))
        return ResourceVersion(access.name, version)

    def _add(self, access: Access) -> None:
        self._check(access)
        self._decl.accesses.append(access)

    def _check(self, access: Access) -> None:
        self._check_open()
        if not isinstance(access.name, str) or not access.name:
            raise GraphError(f"pass {self.name!r}: resource names are non-empty strings")
        if access.kind not in _ALLOWED[self._decl.kind]:
            raise GraphError(f"{self._decl.kind} pass {self.name!r} cannot declare "
                             f"{access.kind} of {access.name!r}")

    def _check_open(self) -> None:
        if self._closed:
            raise GraphError(f"pass {self.name!r} is closed: its declarations end with its "
                             "with-block or when the next pass is added")


class RenderGraph:
    """The declarations of one frame. Build a new one per frame or keep one; compile is pure."""

    def __init__(self):
        self.passes: list[PassDecl] = []
        self.imports: dict[str, Import] = {}
        self._versions: dict[str, int] = {}
        self._open: PassBuilder | None = None

    def add_pass(self, name: str, kind: str = "render",
                 execute: Callable | None = None) -> PassBuilder:
        if kind not in _ALLOWED:
            raise GraphError(f"pass {name!r}: kind must be one of {sorted(_ALLOWED)}, got {kind!r}")
        if any(p.name == name for p in self.passes):
            raise GraphError(f"pass {name!r} is declared twice")
        if self._open is not None:
            self._open._closed = True  # one pass at a time keeps versions in declaration order
        decl = PassDecl(name, kind, len(self.passes), [], execute=execute)
        self.passes.append(decl)
        self._open = PassBuilder(self, decl)
        return self._open

    def import_texture(self, name: str, desc: TextureDesc, handle: object = None
                       ) -> ResourceVersion:
        """A texture owned outside the graph (swapchain, history): never pooled, always stored."""
        if not isinstance(desc, TextureDesc):
            raise GraphError(f"import {name!r}: import_texture needs a TextureDesc")
        return self._import(Import(name, desc, handle))

    def import_buffer(self, name: str, desc: BufferDesc, handle: object = None
                      ) -> ResourceVersion:
        if not isinstance(desc, BufferDesc):
            raise GraphError(f"import {name!r}: import_buffer needs a BufferDesc")
        return self._import(Import(name, desc, handle))

    def compile(self, output_size: tuple[int, int], pool=None):
        from .compile import compile_graph
        return compile_graph(self, output_size, pool)

    def _import(self, imp: Import) -> ResourceVersion:
        if imp.name in self.imports:
            raise GraphError(f"resource {imp.name!r} is imported twice")
        self.imports[imp.name] = imp
        return ResourceVersion(imp.name, 0)

    def _next_version(self, name: str) -> int:
        self._versions[name] = self._versions.get(name, 0) + 1
        return self._versions[name]
