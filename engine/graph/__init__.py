"""The render graph, CPU half: declare passes, compile to a plan, pool transients, export.

No wgpu here (a test imports this package and checks): the GPU executor walks the Plan and
plugs its texture factory into TransientPool as the allocator.
"""
from .compile import compile_graph
from .export import to_dot, to_mermaid
from .graph import PassBuilder, RenderGraph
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
from .pool import Allocator, FakeAllocator, Lifetime, TransientPool
from .resources import (
    BufferDesc,
    GraphError,
    PhysicalBuffer,
    PhysicalTexture,
    ResourceVersion,
    Size,
    TextureDesc,
)

__all__ = [
    "Allocator",
    "BufferDesc",
    "ColorAttachment",
    "CulledPass",
    "DepthStencilAttachment",
    "FakeAllocator",
    "GraphError",
    "Lifetime",
    "LogicalResource",
    "PassBuilder",
    "PassPlan",
    "PhysicalBuffer",
    "PhysicalResource",
    "PhysicalTexture",
    "Plan",
    "RenderGraph",
    "ResourceUse",
    "ResourceVersion",
    "Size",
    "TextureDesc",
    "TransientPool",
    "compile_graph",
    "to_dot",
    "to_mermaid",
]
