"""How a skinned mesh is skinned: the one spelling of the methods, from the command line to the
GPU (DirectX SDK SkinnedMesh sample's names, as xframe implements them)."""
from __future__ import annotations

from enum import Enum

from xframe import layouts
from xframe.errors import InputError


class SkinMethod(str, Enum):
    SOFTWARE = "software"  # NumPy (xframe.skin.software), vertices uploaded each frame
    VERTEX_SHADER = "vertex-shader"  # the forward pass's vertex stage blends the bones
    COMPUTE = "compute"  # a compute pass skins once a frame into a vertex buffer every pass draws

    @classmethod
    def parse(cls, value: str | SkinMethod, what: str = "--skinning") -> SkinMethod:
        """The method named `value`; InputError naming `what` and the choices otherwise."""
        try:
            return cls(value)
        except ValueError:
            raise InputError(f"{what} {value!r}: expected one of {', '.join(m.value for m in cls)}") from None

    def __str__(self) -> str:
        return self.value


SOFTWARE_HINT = "skin it in software (--skinning software)"


def too_many_bones(mesh: str, bone_count: int) -> str | None:
    """Why `mesh` cannot be skinned by a GPU method (None: it can): its palette must fit one
    64 KiB uniform binding (layouts.MAX_BONES bones); SOFTWARE skins any number."""
    if bone_count <= layouts.MAX_BONES:
        return None
    return f"skinned mesh {mesh!r}: {bone_count} bones, more than the {layouts.MAX_BONES} a GPU palette holds"


def require_gpu_palette(mesh: str, bone_count: int) -> None:
    """InputError (naming SOFTWARE_HINT) when a GPU method cannot skin `mesh`."""
    why = too_many_bones(mesh, bone_count)
    if why:
        raise InputError(f"{why}; {SOFTWARE_HINT}")
