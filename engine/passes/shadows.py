"""Planar shadows (xframe.shadows): the receivers mark the stencil, then the casters, flattened
by D3DXMatrixShadow into their own object slots, blend once over the marked pixels. A skinned
caster's shadow draws its skinned vertices (through the skinning technique)."""
from __future__ import annotations

from xframe.passes.base import ORDER_RECEIVERS, ORDER_SHADOWS, Layer, Setup, Technique
from xframe.passes.meshes import MeshPass
from xframe.shadows import closed_mesh, receiver_state, shadow_state


class PlanarShadows(Technique):
    name = "planar-shadows"

    def __init__(self, s: Setup):
        scene = s.scene
        skinned = {b.instance for b in scene.skins}
        self.receivers = sorted({i for sh in scene.shadows for i in sh.receivers})
        if skinned & set(self.receivers):
            raise ValueError(f"planar shadow: skinned instances {sorted(skinned & set(self.receivers))} "
                             "cannot be receivers")
        s.apart |= set(self.receivers)  # receivers are plain geometry: other views draw them

    def layers(self, s: Setup, wrap) -> list[Layer]:
        scene, sg = s.scene, s.scene_gpu
        skinned = {b.instance: k for k, b in enumerate(scene.skins)}
        closed = {}  # mesh index -> closed_mesh, once per mesh
        rigid = {False: [], True: []}  # by whether the caster is closed
        flat_skinned = {False: [], True: []}
        for sh, start in zip(scene.shadows, sg.shadow_slots):
            for k, c in enumerate(sh.casters):
                mesh = scene.instances[c].mesh
                if mesh not in closed:
                    closed[mesh] = closed_mesh(scene.meshes[mesh].positions, scene.meshes[mesh].indices)
                if c in skinned:
                    flat_skinned[closed[mesh]].append((skinned[c], sh.material, start + k))
                else:
                    rigid[closed[mesh]].append((sh.material, mesh, start + k))

        def receivers(st):
            return wrap(receiver_state(st))

        def shadows(st):
            return wrap(shadow_state(st))

        def closed_shadows(st):
            return wrap(shadow_state(st, closed=True))

        plain = s.base
        out = [Layer("receivers", ORDER_RECEIVERS, MeshPass(sg, *s.formats(), state=receivers(plain), draws=[
                   (scene.instances[i].material, scene.instances[i].mesh, i) for i in self.receivers]), receivers),
               Layer("shadows", ORDER_SHADOWS, MeshPass(sg, *s.formats(), state=shadows(plain), draws=rigid[False]),
                     shadows)]
        if rigid[True]:
            out.append(Layer("shadows-closed", ORDER_SHADOWS, MeshPass(sg, *s.formats(), state=closed_shadows(plain),
                                                                       draws=rigid[True]), closed_shadows))
        if flat_skinned[False] or flat_skinned[True]:  # the skinning technique is there
            from xframe.passes.skinning import SkinnedDraw

            for name, fn, found in (("skinned-shadows", shadows, flat_skinned[False]),
                                    ("skinned-shadows-closed", closed_shadows, flat_skinned[True])):
                if found:
                    draws = [SkinnedDraw(s.skinned.meshes[j], mat, slot) for j, mat, slot in found]
                    out.append(Layer(name, ORDER_SHADOWS + 1, s.skinned.pass_for(s, draws, fn(plain)), fn))
        return out


def setup(s: Setup) -> PlanarShadows | None:
    return PlanarShadows(s) if s.scene.shadows else None
