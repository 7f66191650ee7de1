"""A compiled plan as Graphviz DOT or Mermaid, for docs and debugging.

Passes are boxes numbered in execution order, resource versions are ellipses labelled with
their slot; write edges go pass -> version, read edges version -> pass. Culled passes and the
versions only they touch are grey and dashed, so the export shows what compile threw away.
"""
from __future__ import annotations

from dataclasses import dataclass

from .plan import Plan
from .resources import ResourceVersion

__all__ = ["to_dot", "to_mermaid"]


@dataclass(frozen=True)
class _Node:
    id: str
    label: str
    culled: bool
    imported: bool = False
    is_pass: bool = True


def _graph(plan: Plan):
    """Nodes and edges (src, dst, culled) shared by both formats."""
    nodes: dict[object, _Node] = {}
    edges: list[tuple[str, str, bool]] = []
    live_versions = {v for p in plan.passes for v in p.reads + p.writes}
    entries = [(p, False, f"{p.index} {p.name}") for p in plan.passes]
    entries += [(c, True, f"{c.name} (culled)") for c in plan.culled]

    def version(v: ResourceVersion) -> str:
        if v not in nodes:
            slot = plan.logical[v.name].slot if v.name in plan.logical else "-"
            nodes[v] = _Node(f"R{sum(not n.is_pass for n in nodes.values())}",
                             f"{v} [{slot}]", v not in live_versions,
                             v.name in plan.imported, is_pass=False)
        return nodes[v].id

    for k, (p, culled, label) in enumerate(entries):
        pid = f"P{k}"
        nodes[("pass", p.name)] = _Node(pid, f"{label}\n{p.kind}", culled)
        for v in p.reads:
            edges.append((version(v), pid, culled))
        for v in p.writes:
            edges.append((pid, version(v), culled))
    return list(nodes.values()), edges


def _dot_text(s: str) -> str:
    return s.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")


def to_dot(plan: Plan) -> str:
    w, h = plan.output_size
    title = f"plan {w}x{h}" + (" skip" if plan.skip else "")
    lines = ["digraph plan {",
             f'  graph [rankdir=LR, label="{title}", fontname="helvetica"];',
             '  node [fontname="helvetica", fontsize=10];']
    nodes, edges = _graph(plan)
    for n in nodes:
        if n.is_pass:
            style = ('shape=box, style="rounded,dashed", color=grey, fontcolor=grey'
                     if n.culled else 'shape=box, style="rounded,filled", fillcolor=orange')
        else:
            fill = "lightsteelblue" if n.imported else "skyblue"
            style = ('shape=ellipse, style=dashed, color=grey, fontcolor=grey' if n.culled
                     else f'shape=ellipse, style=filled, fillcolor={fill}')
        lines.append(f'  {n.id} [{style}, label="{_dot_text(n.label)}"];')
    for src, dst, culled in edges:
        style = "style=dashed, color=grey" if culled else \
            ("color=orangered" if src.startswith("P") else "color=olivedrab3")
        lines.append(f"  {src} -> {dst} [{style}];")
    lines.append("}")
    return "\n".join(lines) + "\n"


def _mermaid_text(s: str) -> str:
    return s.replace('"', "#quot;").replace("\n", "<br/>")


def to_mermaid(plan: Plan) -> str:
    lines = ["flowchart LR"]
    nodes, edges = _graph(plan)
    if plan.skip:
        w, h = plan.output_size
        lines.append(f'  skip["plan {w}x{h}: skip"]')
    for n in nodes:
        label = _mermaid_text(n.label)
        shape = f'["{label}"]' if n.is_pass else f'(["{label}"])'
        cls = "culled" if n.culled else ("pass" if n.is_pass else
                                         "imported" if n.imported else "transient")
        lines.append(f"  {n.id}{shape}:::{cls}")
    for src, dst, culled in edges:
        lines.append(f"  {src} {'-.->' if culled else '-->'} {dst}")
    lines += ["  classDef pass fill:#ffa500,stroke:#333",
              "  classDef transient fill:#87ceeb,stroke:#333",
              "  classDef imported fill:#b0c4de,stroke:#333",
              "  classDef culled fill:#eeeeee,stroke:#999999,color:#999999,stroke-dasharray:5 5"]
    return "\n".join(lines) + "\n"
