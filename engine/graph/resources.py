"""Resource descriptors of the render graph: sizes, formats, versions, physical descriptors.

A pass names a resource and (once) describes it with a TextureDesc or BufferDesc. Compile resolves
the description against the output size and the usages the passes need into a PhysicalTexture or
PhysicalBuffer: a hashable value that is the transient pool's key.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

__all__ = [
    "BUFFER_USAGES",
    "TEXTURE_FORMATS",
    "TEXTURE_USAGES",
    "BufferDesc",
    "GraphError",
    "PhysicalBuffer",
    "PhysicalTexture",
    "ResourceVersion",
    "Size",
    "TextureDesc",
    "as_size",
    "has_depth",
    "has_stencil",
    "is_depth_format",
]


class GraphError(ValueError):
    """A render graph that cannot be compiled; the message names the passes and resources."""


# Uncompressed WebGPU formats, spelled as WebGPU spells them: a typo fails at declaration,
# not as a validation error deep inside the executor.
_COLOR_FORMATS = [
    "r8unorm", "r8snorm", "r8uint", "r8sint", "r16uint", "r16sint", "r16float", "r16unorm",
    "r16snorm", "rg8unorm", "rg8snorm", "rg8uint", "rg8sint", "r32uint", "r32sint", "r32float",
    "rg16uint", "rg16sint", "rg16float", "rg16unorm", "rg16snorm", "rgba8unorm",
    "rgba8unorm-srgb", "rgba8snorm", "rgba8uint", "rgba8sint", "bgra8unorm", "bgra8unorm-srgb",
    "rgb9e5ufloat", "rgb10a2uint", "rgb10a2unorm", "rg11b10ufloat", "rg32uint", "rg32sint",
    "rg32float", "rgba16uint", "rgba16sint", "rgba16float", "rgba16unorm", "rgba16snorm",
    "rgba32uint", "rgba32sint", "rgba32float",
]
_DEPTH_FORMATS = ("depth16unorm", "depth24plus", "depth24plus-stencil8", "depth32float",
                  "depth32float-stencil8", "stencil8")
TEXTURE_FORMATS = frozenset(_COLOR_FORMATS + list(_DEPTH_FORMATS))
TEXTURE_USAGES = frozenset({"COPY_SRC", "COPY_DST", "TEXTURE_BINDING", "STORAGE_BINDING",
                            "RENDER_ATTACHMENT"})
BUFFER_USAGES = frozenset({"MAP_READ", "MAP_WRITE", "COPY_SRC", "COPY_DST", "INDEX", "VERTEX",
                           "UNIFORM", "STORAGE", "INDIRECT", "QUERY_RESOLVE"})
_SAMPLE_COUNTS = (1, 2, 4, 8, 16)


def is_depth_format(fmt: str) -> bool:
    return fmt in _DEPTH_FORMATS


def has_depth(fmt: str) -> bool:
    return fmt in _DEPTH_FORMATS and fmt != "stencil8"


def has_stencil(fmt: str) -> bool:
    # WebGPU forbids stencil load/store ops on formats without a stencil aspect.
    return fmt in ("depth24plus-stencil8", "depth32float-stencil8", "stencil8")


@dataclass(frozen=True)
class Size:
    """Absolute pixels, or a scale of the output size (Granite's swapchain-relative sizes)."""

    mode: str  # "absolute" | "relative"
    width: float
    height: float

    def __post_init__(self):
        if self.mode == "absolute":
            ok = all(isinstance(v, int) and v > 0 for v in (self.width, self.height))
        elif self.mode == "relative":
            ok = all(isinstance(v, (int, float)) and v > 0 for v in (self.width, self.height))
        else:
            ok = False
        if not ok:
            raise GraphError(f"bad size {self!r}: absolute needs positive ints, "
                             "relative positive scales")

    @classmethod
    def absolute(cls, width: int, height: int) -> Size:
        return cls("absolute", width, height)

    @classmethod
    def relative(cls, sx: float = 1.0, sy: float | None = None) -> Size:
        return cls("relative", sx, sx if sy is None else sy)

    def resolve(self, output: tuple[int, int]) -> tuple[int, int]:
        if self.mode == "absolute":
            return (self.width, self.height)
        # Floor like D3D mip sizes; never 0 so a 1x1 output still gets a texture.
        return (max(1, math.floor(output[0] * self.width)),
                max(1, math.floor(output[1] * self.height)))

    def __str__(self) -> str:
        if self.mode == "absolute":
            return f"{self.width}x{self.height}"
        return f"output*{self.width:g}" if self.width == self.height else \
            f"output*({self.width:g},{self.height:g})"


def as_size(value) -> Size:
    """Size, (w, h) ints, ("relative", s) or ("relative", sx, sy), ("absolute", w, h)."""
    if isinstance(value, Size):
        return value
    if isinstance(value, tuple):
        if len(value) in (2, 3) and value[0] == "relative":
            return Size.relative(*value[1:])
        if len(value) == 3 and value[0] == "absolute":
            return Size.absolute(value[1], value[2])
        if len(value) == 2 and all(isinstance(v, int) for v in value):
            return Size.absolute(*value)
    raise GraphError(f"bad size {value!r}: use Size, (w, h) or ('relative', scale)")


def _usage_set(usage, allowed: frozenset, what: str) -> frozenset:
    usage = frozenset(usage)
    unknown = usage - allowed
    if unknown:
        raise GraphError(f"unknown {what} usage {sorted(unknown)}; known: {sorted(allowed)}")
    return usage


@dataclass(frozen=True)
class TextureDesc:
    """A 2D texture. usage: extra flags for a transient (e.g. COPY_SRC), or the real texture's
    full usage for an imported one (compile checks that it covers what the passes need)."""

    format: str
    size: Size = field(default_factory=Size.relative)
    sample_count: int = 1
    usage: frozenset = frozenset()

    def __post_init__(self):
        if self.format not in TEXTURE_FORMATS:
            raise GraphError(f"unknown texture format {self.format!r} (WebGPU spelling, "
                             "e.g. 'rgba8unorm-srgb', 'depth24plus-stencil8')")
        if self.sample_count not in _SAMPLE_COUNTS:
            raise GraphError(f"bad sample_count {self.sample_count}; one of {_SAMPLE_COUNTS}")
        object.__setattr__(self, "size", as_size(self.size))
        object.__setattr__(self, "usage", _usage_set(self.usage, TEXTURE_USAGES, "texture"))


@dataclass(frozen=True)
class BufferDesc:
    size: int  # bytes
    usage: frozenset = frozenset()

    def __post_init__(self):
        if not (isinstance(self.size, int) and self.size > 0):
            raise GraphError(f"bad buffer size {self.size!r}: positive bytes")
        object.__setattr__(self, "usage", _usage_set(self.usage, BUFFER_USAGES, "buffer"))


@dataclass(frozen=True)
class PhysicalTexture:
    """What the allocator creates: every field is resolved, so equal values are interchangeable."""

    width: int
    height: int
    format: str
    sample_count: int
    usage: frozenset

    kind = "texture"

    def __str__(self) -> str:
        msaa = f" x{self.sample_count}" if self.sample_count > 1 else ""
        return f"{self.width}x{self.height} {self.format}{msaa} {{{','.join(sorted(self.usage))}}}"


@dataclass(frozen=True)
class PhysicalBuffer:
    size: int
    usage: frozenset

    kind = "buffer"

    def __str__(self) -> str:
        return f"buffer {self.size} B {{{','.join(sorted(self.usage))}}}"


@dataclass(frozen=True, order=True)
class ResourceVersion:
    """One written state of a named resource; v0 is an imported resource's incoming contents."""

    name: str
    version: int

    def __str__(self) -> str:
        return f"{self.name}@v{self.version}"
