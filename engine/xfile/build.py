"""Data-object tree -> XFile: frames, meshes, materials, animation sets, textures.

References resolve to a named object (top-level objects first, which is where a material used
by several meshes lives), or to an object whose instance GUID matches. A reference that names
nothing is an error where its target is needed (a mesh's material, a frame's mesh); an
animation's frame reference is kept as a name for the scene graph to bind.
"""
from __future__ import annotations

from collections import Counter
from pathlib import Path

import numpy as np

from .anim import build_animation_set
from .errors import XFileError, warn
from .mesh import build_mesh, fail, members, numbers
from .model import (
    DEFAULT_TICKS_PER_SECOND,
    Effect,
    Frame,
    LoadWarning,
    Material,
    TextureRef,
    XFile,
)
from .templates import is_standard
from .textures import lookup, missing_message
from .tokens import short
from .tree import DataObject, Reference, Tree

_IDENTITY = np.eye(4)


class _Context:
    def __init__(self, tree: Tree, base_dir: Path | None, texture_dirs, every: list[DataObject]):
        """every: the tree's objects, parents first (tree.walk())."""
        self.tree = tree
        self.source = tree.source
        self.base_dir = base_dir
        self.texture_roots = [*([base_dir] if base_dir is not None else []), *map(Path, texture_dirs)]
        self.by_name: dict[str, DataObject] = {}
        self.by_guid: dict[str, DataObject] = {}
        for obj in tree.objects:  # top level wins over nested objects of the same name
            if obj.name:
                self.by_name.setdefault(obj.name, obj)
        for obj in every:
            if obj.name:
                self.by_name.setdefault(obj.name, obj)
            if obj.guid:
                self.by_guid.setdefault(obj.guid, obj)
        self.materials: dict[int, Material] = {}
        self.meshes: dict[int, object] = {}
        self.textures: dict[str, TextureRef] = {}
        self.ticks_per_second, self.ticks_source = DEFAULT_TICKS_PER_SECOND, "default"
        self.warnings: list[LoadWarning] = []

    def warn(self, kind: str, subject: str, message: str, warned: bool = True) -> None:
        """Record what was accepted degraded; ``warned`` also issues it as an XFileWarning."""
        self.warnings.append(LoadWarning(kind, subject, message, warned))
        if warned:
            warn(message)

    def resolve(self, part: DataObject | Reference, owner: DataObject) -> DataObject:
        if isinstance(part, DataObject):
            return part
        target = self.by_guid.get(part.guid) if part.guid else None
        if target is None and part.name:
            target = self.by_name.get(part.name)
        if target is None:
            label = short(part.name) if part.name else f"<{part.guid}>"
            raise XFileError(self.source, part.position, f"reference {{ {label} }} in "
                             f"{owner.type}: no object has that name")
        return target

    def texture(self, name: str) -> TextureRef:
        ref = self.textures.get(name)
        if ref is None:
            found, outside = lookup(name, self.texture_roots)
            ref = self.textures[name] = TextureRef(name, found)
            if found is None:
                self.warn("texture_outside" if outside is not None else "missing_texture", name,
                          missing_message(name, self.source, self.base_dir, outside))
        return ref

    def material(self, obj: DataObject) -> Material:
        cached = self.materials.get(id(obj))
        if cached is None:
            cached = self.materials[id(obj)] = build_material(self, obj)
        return cached

    def default_material(self) -> Material:
        return Material(None, np.ones(4, np.float32), 0.0, np.zeros(3, np.float32),
                        np.zeros(3, np.float32), None, None, None)

    def mesh(self, obj: DataObject, frame: str | None):
        cached = self.meshes.get(id(obj))
        if cached is None:
            cached = self.meshes[id(obj)] = build_mesh(self, obj, frame)
        return cached


def build_material(ctx, obj: DataObject) -> Material:
    v = members(ctx, obj, 4)
    diffuse = numbers(ctx, obj, v[0], (4,), "faceColor").astype(np.float32)
    specular = numbers(ctx, obj, v[2], (3,), "specularColor").astype(np.float32)
    emissive = numbers(ctx, obj, v[3], (3,), "emissiveColor").astype(np.float32)
    texture = effect = None
    for child in obj.children:
        if child.kind == "TextureFilename" and texture is None:
            name = members(ctx, child, 1)[0]
            if isinstance(name, str) and name:
                texture = ctx.texture(name)
        elif child.kind == "EffectInstance":
            effect = build_effect(ctx, child)
    return Material(obj.name, diffuse, float(v[1]), specular, emissive, texture, effect,
                    obj.position)


def build_effect(ctx, obj: DataObject) -> Effect:
    effect = Effect(str(members(ctx, obj, 1)[0]))
    for i, child in enumerate(obj.children):
        v = list(child.values.values())
        if child.kind in ("EffectParamFloats", "EffectParamDWord", "EffectParamString") and v:
            effect.params[str(v[0])] = v[-1]
        elif child.kind in ("EffectFloats", "EffectDWord", "EffectString") and v:
            effect.params[f"#{i}"] = v[-1]  # the old templates carry no parameter name
    return effect


def build_frame(ctx, obj: DataObject) -> Frame:
    frame = Frame(obj.name, _IDENTITY.copy(), obj.position)
    for part in obj.parts:
        child = ctx.resolve(part, obj)
        if child.kind == "FrameTransformMatrix":
            m = numbers(ctx, child, members(ctx, child, 1)[0], (16,), "frameMatrix")
            frame.matrix = m.astype(np.float64).reshape(4, 4)
        elif child.kind == "Mesh":
            frame.meshes.append(ctx.mesh(child, obj.name or ""))
        elif child.kind == "Frame" and isinstance(part, DataObject):
            frame.children.append(build_frame(ctx, child))  # depth <= parse.MAX_DEPTH
    return frame


def build(tree: Tree, base_dir: Path | None = None, texture_dirs=()) -> XFile:
    every = list(tree.walk())
    ctx = _Context(tree, base_dir, texture_dirs, every)
    kinds = [o.kind for o in every]
    ticks = next((o for o, k in zip(every, kinds) if k == "AnimTicksPerSecond"), None)
    if ticks is not None:
        value = members(ctx, ticks, 1)[0]
        if not isinstance(value, int) or value <= 0:
            raise fail(ctx, ticks, f"expected a positive tick rate, found {value}")
        ctx.ticks_per_second, ctx.ticks_source = value, "file"
    frames = [build_frame(ctx, o) for o in tree.objects if o.kind == "Frame"]
    meshes = [ctx.mesh(o, None) for o, k in zip(every, kinds) if k == "Mesh"]
    materials = [ctx.material(o) for o, k in zip(every, kinds) if k == "Material"]
    sets = [build_animation_set(ctx, o) for o in tree.objects if o.kind == "AnimationSet"]
    odd = [o for o, k in zip(every, kinds) if o.template is None or not is_standard(k)]
    unknown = Counter(o.type for o in odd)
    declared = {o.type for o in odd if o.template is not None}
    _check_bones(ctx, frames, meshes)
    for kind, n in unknown.items():
        how = "a template that is not standard" if kind in declared else "no template"
        ctx.warn("unknown_object", kind, f"{ctx.source}: {n} object{'s' * (n != 1)} of type "
                 f"'{short(kind)}' ({how}) kept in the tree, not used", warned=False)
    return XFile(
        source=tree.source, header=tree.header, templates=tree.templates, objects=tree.objects,
        frames=frames, meshes=meshes, materials=materials,
        animation_sets=sets, ticks_per_second=ctx.ticks_per_second,
        ticks_per_second_source=ctx.ticks_source, textures=list(ctx.textures.values()),
        unknown_objects=dict(unknown), counts=dict(Counter(kinds)),
        warnings=ctx.warnings)


def _check_bones(ctx, frames: list[Frame], meshes) -> None:
    """A bone naming no frame of the hierarchy loads (assimp loads such files): one warning
    per bone; the scene keeps the vertices it weights on the mesh's own frame."""
    names = {f.name for root in frames for f, _ in root.walk() if f.name}  # unnamed: unbindable
    warned = set()
    for mesh in meshes:
        for sw in mesh.skin_weights:
            if sw.bone in names:
                continue
            sw.frame_found = False
            if sw.bone not in warned:
                warned.add(sw.bone)
                if mesh.frame is None:
                    where = "stay where the mesh is (it is in no frame)"
                else:
                    where = "follow the mesh's own frame" + (f" '{short(mesh.frame)}'" if mesh.frame else "")
                ctx.warn("missing_bone", sw.bone, f"{ctx.source}: SkinWeights bone "
                         f"'{short(sw.bone)}' of mesh '{short(mesh.name or '')}' names no frame "
                         f"in the hierarchy; the vertices it weights {where}")
