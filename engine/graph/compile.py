"""Compile a RenderGraph for one output size into a Plan. No GPU: the pool's allocator is the
only thing that could touch one. The phases, in order, each with why it exists:

1. check_passes  same-pass conflicts (sample and write one texture, write twice): WebGPU
                 rejects them later with no pass name, so reject them here with one.
2. resolve       one descriptor per name, every read bound to a version: edges between
                 versions, not names, are what make write-after-write order explicit.
3. order         stable topological sort of all passes (ties by declaration): the same graph
                 gives the same plan; a cycle is reported with its passes and resources.
4. cull          keep side-effect passes, writers of imported outputs and what they read:
                 work whose result nobody sees is never recorded.
5. size          resolve descriptors against the output, union usages, check attachments agree:
                 size, format and sample count errors surface before any GPU call.
                 A 0x0 output stops here with a "skip" plan (a minimised window).
6. lifetimes     first and last plan index per resource: what the pool may alias.
7. allocate      transient slots from the persistent pool, keyed by descriptor.
8. ops           load/store per attachment: clear on first write, store only if read later or
                 imported: the executor makes no decisions.
"""
from __future__ import annotations

import heapq
from collections import defaultdict
from dataclasses import dataclass, field

from .graph import Access, Import, PassDecl, RenderGraph
from .plan import (
    ColorAttachment,
    CulledPass,
    DepthStencilAttachment,
    LogicalResource,
    PassPlan,
    PhysicalResource,
    Plan,
    ResourceUse,
)
from .pool import Lifetime, TransientPool
from .resources import (
    BufferDesc,
    GraphError,
    PhysicalBuffer,
    PhysicalTexture,
    ResourceVersion,
    TextureDesc,
    has_depth,
    has_stencil,
    is_depth_format,
)

__all__ = ["compile_graph"]

_TEXTURE_ONLY = {"sample", "read_depth", "color", "depth", "resolve"}
_USAGE = {"sample": "TEXTURE_BINDING", "read_depth": "RENDER_ATTACHMENT",
          "color": "RENDER_ATTACHMENT", "depth": "RENDER_ATTACHMENT",
          "resolve": "RENDER_ATTACHMENT", "copy_src": "COPY_SRC", "copy_dst": "COPY_DST"}
_DEFAULT_CLEAR = {"color": (0.0, 0.0, 0.0, 0.0), "depth": 1.0, "stencil": 0}


@dataclass
class _Version:
    ref: ResourceVersion
    writer: int | None                # pass index; None for an import's v0
    consumers: list[tuple[int, frozenset]] = field(default_factory=list)  # (pass, aspects)


@dataclass
class _Resource:
    name: str
    desc: TextureDesc | BufferDesc
    imported: Import | None
    versions: list[_Version]          # v0 (imports only), then v1, v2, ... in declaration order

    @property
    def aspects(self) -> frozenset:
        fmt = getattr(self.desc, "format", "")
        if is_depth_format(fmt):
            return frozenset(a for a, ok in (("depth", has_depth(fmt)),
                                             ("stencil", has_stencil(fmt))) if ok)
        return frozenset({"color"})

    def version(self, v: int) -> _Version:
        return next(x for x in self.versions if x.ref.version == v)


def compile_graph(graph: RenderGraph, output_size: tuple[int, int],
                  pool: TransientPool | None = None) -> Plan:
    output = _check_output(output_size)
    passes = graph.passes
    _check_passes(passes)
    res, bound, loads = _resolve(graph)
    order = _order(passes, _edges(res))
    alive = _cull(graph, res, bound, loads)
    order = [i for i in order if i in alive]
    if output[0] == 0 or output[1] == 0:
        return Plan(output, (), (), {}, {}, frozenset(graph.imports), skip=True)
    physical = _physical(passes, order, res, output)
    extents = {i: _check_attachments(passes[i], physical) for i in order
               if passes[i].kind == "render"}
    lifetimes = _lifetimes(passes, order)
    pool = pool if pool is not None else TransientPool()
    slots = pool.allocate([Lifetime(n, physical[n], *lifetimes[n]) for n in lifetimes
                           if not res[n].imported])
    slots.update({n: f"imported:{n}" for n in lifetimes if res[n].imported})
    plans = tuple(_emit(k, passes[i], res, bound, loads, slots, alive, extents.get(i))
                  for k, i in enumerate(order))
    culled = tuple(CulledPass(p.name, p.kind, *_reads_writes(p, bound, loads))
                   for p in passes if p.index not in alive)
    logical = {n: LogicalResource(n, slots[n], bool(res[n].imported), *lifetimes[n])
               for n in lifetimes}
    table = _physical_resources(res, physical, slots, lifetimes, pool)
    return Plan(output, plans, culled, table, logical, frozenset(graph.imports))


def _check_output(size) -> tuple[int, int]:
    if not (isinstance(size, (tuple, list)) and len(size) == 2
            and all(isinstance(v, int) and v >= 0 for v in size)):
        raise GraphError(f"output size must be (width, height) non-negative ints, got {size!r}")
    return (size[0], size[1])


# -- 1. check_passes
def _check_passes(passes: list[PassDecl]) -> None:
    for p in passes:
        by_name: dict[str, list[Access]] = defaultdict(list)
        for a in p.accesses:
            by_name[a.name].append(a)
        for name, accs in by_name.items():
            writes = [a.kind for a in accs if a.is_write]
            reads = [a.kind for a in accs if not a.is_write]
            if len(writes) > 1:
                raise GraphError(f"pass {p.name!r} writes {name!r} twice ({', '.join(writes)})")
            if writes and reads:
                raise GraphError(
                    f"pass {p.name!r} reads {name!r} ({', '.join(reads)}) and writes it "
                    f"({writes[0]}) in the same pass: a texture cannot be sampled and written "
                    "at once; write a new resource or split the pass")
        depth = [a.name for a in p.accesses if a.kind in ("depth", "read_depth")]
        if len(depth) > 1:
            raise GraphError(f"pass {p.name!r} has two depth-stencil attachments {depth}")


# -- 2. resolve
def _resolve(graph: RenderGraph):
    passes = graph.passes
    names = list(graph.imports)
    for p in passes:
        names += [a.name for a in p.accesses if a.name not in names]
    res: dict[str, _Resource] = {}
    for name in names:
        imp = graph.imports.get(name)
        writers = [(p, a) for p in passes for a in p.accesses if a.name == name and a.is_write]
        if not writers and imp is None:
            reader = next(p for p in passes for a in p.accesses if a.name == name)
            raise GraphError(f"pass {reader.name!r} reads {name!r}, but no pass writes it "
                             "and it is not imported")
        res[name] = _Resource(name, _one_desc(name, imp, writers), imp,
                              ([_Version(ResourceVersion(name, 0), None)] if imp else [])
                              + [_Version(ResourceVersion(name, a.version), p.index)
                                 for p, a in writers])
    bound: dict[tuple[int, int], ResourceVersion] = {}   # (pass, access) -> version read
    loads: dict[tuple[int, int], ResourceVersion] = {}   # (pass, access) -> version kept
    for p in passes:
        for k, a in enumerate(p.accesses):
            r = res[a.name]
            _check_kind(p, a, r)
            if not a.is_write:
                earlier = [v for v in r.versions if v.writer is None or v.writer < p.index]
                v = earlier[-1] if earlier else r.versions[-1]  # none earlier: the final one
                v.consumers.append((p.index, r.aspects))
                bound[p.index, k] = v.ref
                continue
            kept = _kept_aspects(a, r)
            if kept and (a.version > 1 or r.imported):
                v = r.version(a.version - 1)
                v.consumers.append((p.index, kept))
                loads[p.index, k] = v.ref
            elif a.depth_read_only or a.stencil_read_only:
                raise GraphError(f"pass {p.name!r} keeps {a.name!r} read-only, but no earlier "
                                 "pass writes it and it is not imported")
    return res, bound, loads


def _one_desc(name: str, imp: Import | None, writers) -> TextureDesc | BufferDesc:
    given = ([("import", imp.desc)] if imp else []) + \
        [(f"pass {p.name!r}", a.desc) for p, a in writers if a.desc is not None]
    if not given:
        raise GraphError(f"resource {name!r} has no descriptor: give one on a write "
                         f"(pass {writers[0][0].name!r}) or import it")
    where0, desc0 = given[0]
    for where, desc in given[1:]:
        if desc != desc0:
            raise GraphError(f"resource {name!r} is described differently by {where0} "
                             f"({desc0}) and {where} ({desc}): a new version keeps the "
                             "descriptor; pass desc=None to inherit it")
    return desc0


def _check_kind(p: PassDecl, a: Access, r: _Resource) -> None:
    if a.kind in _TEXTURE_ONLY and not isinstance(r.desc, TextureDesc):
        raise GraphError(f"pass {p.name!r}: {a.kind} of {a.name!r} needs a texture, "
                         "it is a buffer")
    if a.kind in ("color", "resolve") and is_depth_format(r.desc.format):
        raise GraphError(f"pass {p.name!r}: {a.kind} attachment {a.name!r} has depth format "
                         f"{r.desc.format!r}")
    if a.kind in ("depth", "read_depth") and not is_depth_format(r.desc.format):
        raise GraphError(f"pass {p.name!r}: depth attachment {a.name!r} has colour format "
                         f"{r.desc.format!r}")
    for aspect, clear, ro in (("depth", a.clear, a.depth_read_only),
                              ("stencil", a.stencil_clear, a.stencil_read_only)):
        if a.kind == "depth" and aspect not in r.aspects and (clear is not None or ro):
            raise GraphError(f"pass {p.name!r}: {a.name!r} ({r.desc.format}) has no {aspect} "
                             "to clear or keep")


def _kept_aspects(a: Access, r: _Resource) -> frozenset:
    """The aspects a write keeps from the previous version (so it reads that version)."""
    if a.kind == "color":
        return r.aspects if a.clear is None else frozenset()
    if a.kind == "depth":
        keep = {"depth": a.clear is None or a.depth_read_only,
                "stencil": a.stencil_clear is None or a.stencil_read_only}
        return frozenset(x for x in r.aspects if keep[x])
    if a.kind == "storage_write" and a.read_write:
        return r.aspects
    return frozenset()


# -- 3. order
def _edges(res: dict[str, _Resource]) -> dict[tuple[int, int], str]:
    """(before, after) -> resource: read after write, write after read, write after write."""
    edges: dict[tuple[int, int], str] = {}

    def add(a, b, name):
        if a is not None and a != b:
            edges.setdefault((a, b), name)

    for r in res.values():
        prev = None
        for v in r.versions:
            if prev is not None and v.writer is not None:
                add(prev.writer, v.writer, r.name)
                for reader, _ in prev.consumers:
                    add(reader, v.writer, r.name)
            for reader, _ in v.consumers:
                add(v.writer, reader, r.name)
            prev = v
    return edges


def _order(passes: list[PassDecl], edges) -> list[int]:
    succ: dict[int, list[int]] = defaultdict(list)
    indegree = [0] * len(passes)
    for a, b in edges:
        succ[a].append(b)
        indegree[b] += 1
    ready = [i for i, d in enumerate(indegree) if d == 0]
    heapq.heapify(ready)
    order = []
    while ready:
        i = heapq.heappop(ready)
        order.append(i)
        for j in succ[i]:
            indegree[j] -= 1
            if indegree[j] == 0:
                heapq.heappush(ready, j)
    if len(order) < len(passes):
        raise _cycle_error(passes, edges, set(range(len(passes))) - set(order))
    return order


def _cycle_error(passes, edges, left: set[int]) -> GraphError:
    # Every pass left has a predecessor left: walk predecessors until one repeats.
    walk, cur = [], min(left)
    while cur not in walk:
        walk.append(cur)
        cur = min(a for a, b in edges if b == cur and a in left)
    cycle = list(reversed(walk[walk.index(cur):]))
    start = cycle.index(min(cycle))  # begin at the first declared pass: a stable message
    cycle = cycle[start:] + cycle[:start]
    text = repr(passes[cycle[0]].name)
    for a, b in zip(cycle, cycle[1:] + cycle[:1]):
        text += f" -({edges[a, b]})-> {passes[b].name!r}"
    return GraphError(f"cycle in render graph: {text}")


# -- 4. cull
def _cull(graph: RenderGraph, res, bound, loads) -> set[int]:
    needed = [p.index for p in graph.passes if p.side_effect]
    needed += [res[n].versions[-1].writer for n in graph.imports
               if res[n].versions[-1].writer is not None]
    writer = {v.ref: v.writer for r in res.values() for v in r.versions}
    reads: dict[int, list[ResourceVersion]] = defaultdict(list)
    for (i, _), ref in list(bound.items()) + list(loads.items()):
        reads[i].append(ref)
    alive: set[int] = set()
    while needed:
        i = needed.pop()
        if i in alive:
            continue
        alive.add(i)
        needed += [writer[ref] for ref in reads[i] if writer[ref] is not None]
    return alive


# -- 5. size
def _physical(passes, order, res, output) -> dict[str, PhysicalTexture | PhysicalBuffer]:
    usage: dict[str, set[str]] = defaultdict(set)
    needs: dict[tuple[str, str], str] = {}  # (name, flag) -> first pass needing it
    for i in order:
        for a in passes[i].accesses:
            r = res[a.name]
            flag = _USAGE.get(a.kind) or ("STORAGE_BINDING" if isinstance(r.desc, TextureDesc)
                                          else "STORAGE")
            usage[a.name].add(flag)
            needs.setdefault((a.name, flag), passes[i].name)
    out = {}
    for name, flags in usage.items():
        r = res[name]
        if r.imported:
            missing = sorted(flags - r.desc.usage)
            if missing:
                users = ", ".join(f"{needs[name, f]!r} needs {f}" for f in missing)
                raise GraphError(f"imported {name!r} has usage {sorted(r.desc.usage)}: {users}")
            flags = r.desc.usage
        flags = frozenset(flags | r.desc.usage)
        if isinstance(r.desc, TextureDesc):
            w, h = r.desc.size.resolve(output)
            out[name] = PhysicalTexture(w, h, r.desc.format, r.desc.sample_count, flags)
        else:
            out[name] = PhysicalBuffer(r.desc.size, flags)
    return out


def _check_attachments(p: PassDecl, physical) -> tuple[int, int]:
    atts = [a for a in p.accesses if a.kind in ("color", "depth", "read_depth", "resolve")]
    if not atts:
        raise GraphError(f"render pass {p.name!r} has no colour or depth attachment")
    sizes = {a.name: (physical[a.name].width, physical[a.name].height) for a in atts}
    if len(set(sizes.values())) > 1:
        listed = ", ".join(f"{n!r} {w}x{h}" for n, (w, h) in sizes.items())
        raise GraphError(f"pass {p.name!r}: attachment sizes differ: {listed}")
    samples = {a.name: physical[a.name].sample_count for a in atts if a.kind != "resolve"}
    if len(set(samples.values())) > 1:
        listed = ", ".join(f"{n!r} x{s}" for n, s in samples.items())
        raise GraphError(f"pass {p.name!r}: attachment sample counts differ: {listed}")
    for a in atts:
        if a.kind != "resolve":
            continue
        src, dst = physical[a.source], physical[a.name]
        if dst.sample_count != 1:
            raise GraphError(f"pass {p.name!r}: resolve target {a.name!r} has sample_count "
                             f"{dst.sample_count}, needs 1")
        if src.sample_count == 1:
            raise GraphError(f"pass {p.name!r}: resolve source {a.source!r} is not "
                             "multisampled (sample_count 1)")
        if src.format != dst.format:
            raise GraphError(f"pass {p.name!r}: resolve {a.source!r} ({src.format}) into "
                             f"{a.name!r} ({dst.format}) needs equal formats")
    return next(iter(sizes.values()))


# -- 6. lifetimes
def _lifetimes(passes, order) -> dict[str, tuple[int, int]]:
    span: dict[str, tuple[int, int]] = {}
    for k, i in enumerate(order):
        for a in passes[i].accesses:
            span[a.name] = (span.get(a.name, (k, k))[0], k)
    return span


# -- 7. allocate (the pool) and the physical table
def _physical_resources(res, physical, slots, lifetimes, pool) -> dict[str, PhysicalResource]:
    held: dict[str, list[str]] = defaultdict(list)
    for name in lifetimes:  # first-use order: the table reads like the plan
        held[slots[name]].append(name)
    table = {}
    for slot, names in held.items():
        imp = res[names[0]].imported
        table[slot] = PhysicalResource(
            slot, physical[names[0]], imp is not None, min(lifetimes[n][0] for n in names),
            max(lifetimes[n][1] for n in names), tuple(names),
            imp.handle if imp else pool.handle(slot))
    return table


# -- 8. ops, and the pass plans
def _store(res, ref: ResourceVersion, aspect: str, alive) -> str:
    r = res[ref.name]
    used = any(p in alive and aspect in aspects for p, aspects in r.version(ref.version).consumers)
    return "store" if r.imported or used else "discard"


def _load(aspect: str, clear, kept: bool):
    """(op, clear value): keep when asked and there is something to keep, else clear."""
    if clear is not None:
        return "clear", clear
    return ("load", None) if kept else ("clear", _DEFAULT_CLEAR[aspect])


def _emit(k, p: PassDecl, res, bound, loads, slots, alive, extent) -> PassPlan:
    colors, resolves, depth = [], {}, None
    uses = defaultdict(list)
    for j, a in enumerate(p.accesses):
        slot = slots[a.name]
        new = ResourceVersion(a.name, a.version) if a.is_write else None
        kept = (p.index, j) in loads
        if a.kind in ("sample", "storage_read", "copy_src"):
            uses[a.kind].append(ResourceUse(bound[p.index, j], slot, "read"))
        elif a.kind in ("storage_write", "copy_dst"):
            uses[a.kind].append(ResourceUse(new, slot, "read_write" if a.read_write else "write"))
        elif a.kind == "resolve":
            resolves[a.source] = ResourceUse(new, slot, "write")
        elif a.kind == "color":
            op, value = _load("color", a.clear, kept)
            colors.append((a.name, new, slot, op, value, _store(res, new, "color", alive)))
        elif a.kind == "read_depth":
            depth = DepthStencilAttachment(bound[p.index, j], slot, None, None, None, True,
                                           None, None, None, "stencil" in res[a.name].aspects)
        elif a.kind == "depth":
            aspects = res[a.name].aspects
            ops = {}
            for aspect, clear, ro in (("depth", a.clear, a.depth_read_only),
                                      ("stencil", a.stencil_clear, a.stencil_read_only)):
                if aspect not in aspects or ro:
                    ops[aspect] = (None, None, None)
                else:
                    ops[aspect] = (*_load(aspect, clear, kept), _store(res, new, aspect, alive))
            depth = DepthStencilAttachment(new, slot, *ops["depth"], a.depth_read_only,
                                           *ops["stencil"], a.stencil_read_only)
    color_atts = tuple(ColorAttachment(ref, slot, op, value, store, resolves.get(name))
                       for name, ref, slot, op, value, store in colors)
    return PassPlan(k, p.name, p.kind, p.side_effect, extent, color_atts, depth,
                    tuple(uses["sample"]), tuple(uses["storage_read"]),
                    tuple(uses["storage_write"]), tuple(uses["copy_src"]),
                    tuple(uses["copy_dst"]), *_reads_writes(p, bound, loads), execute=p.execute)


def _reads_writes(p: PassDecl, bound, loads):
    reads = tuple(ref for (i, _), ref in list(bound.items()) + list(loads.items())
                  if i == p.index)
    writes = tuple(ResourceVersion(a.name, a.version) for a in p.accesses if a.is_write)
    return reads, writes
