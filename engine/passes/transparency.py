"""Alpha-blended transparency, sorted (Direct3D 9 practice): the instances whose material is
translucent (diffuse alpha below 1) and that no other technique draws are drawn after the opaque
layers, one object at a time from the farthest to the nearest by view depth, depth-tested but
not depth-written, blended with the frame's SRCBLEND/DESTBLEND (SRCALPHA/INVSRCALPHA when the
frame leaves them at D3D9's ONE/ZERO), both faces drawn (a pane is seen from either side).

The order is worked out per view and per frame from each object's centre (its mesh's box centre
through its world matrix, then the view matrix: the view-space z), so a mirror's reflection
sorts by its own reflected view; the draws are encoded in that order each frame (a handful of
objects: cheaper than keeping a bundle per order).
"""
from __future__ import annotations

import numpy as np
from xframe import layouts
from xframe.gpu.scene import ViewUniforms
from xframe.passes.base import ORDER_TRANSLUCENT, Layer, Setup, Technique
from xframe.passes.meshes import MeshPass
from xframe.renderstate import D3DBLEND, RenderState


def translucent_state(base: RenderState) -> RenderState:
    """`base` with blending on, depth writes off and both faces drawn; blend factors of its own
    are kept, D3D9's defaults become the usual over operator."""
    s = base.set(ALPHABLENDENABLE=True, ZWRITEENABLE=False, CULLMODE="NONE")
    if base.SRCBLEND is D3DBLEND.ONE and base.DESTBLEND is D3DBLEND.ZERO:
        s = s.set(SRCBLEND="SRCALPHA", DESTBLEND="INVSRCALPHA")
    return s


def back_to_front(centres: np.ndarray, view_proj: np.ndarray) -> np.ndarray:
    """Indices of `centres` (world points, row vectors) ordered by view depth, farthest first;
    equal depths keep their order (a stable sort). The depth is clip-space w, which for a D3D
    perspective projection is the view-space z."""
    m = np.asarray(view_proj, np.float64)
    return np.argsort(-(centres @ m[:3, 3] + m[3, 3]), kind="stable")


class SortedMeshPass(MeshPass):
    """MeshPass whose draws are put in back-to-front order for each view, every frame."""

    def __init__(self, scene_gpu, color_format, depth_format, sample_count, state, draws, local_centres):
        super().__init__(scene_gpu, color_format, depth_format, sample_count, state=state, draws=draws)
        self._slots = np.array([slot for _, _, slot in self.draws], np.intp)
        self._local = np.asarray(local_centres, np.float64)  # (n, 3) box centre of each draw's mesh
        self.last_order: np.ndarray | None = None

    def order(self, view_proj: np.ndarray) -> np.ndarray:
        worlds = self.sg.scene.worlds[self._slots].astype(np.float64)
        centres = np.einsum("ni,nij->nj", self._local, worlds[:, :3, :3]) + worlds[:, 3, :3]
        return back_to_front(centres, view_proj)

    def draw(self, rpass, view: ViewUniforms) -> None:
        sg = self.sg
        self.last_order = order = self.order(view.view_proj)
        ranges, groups = sg.geometry.ranges, sg.groups(self.state.SRGBTEXTURE)
        self._dynamic.apply(rpass)
        rpass.set_pipeline(self.pipeline())
        rpass.set_bind_group(layouts.GROUP_FRAME, view.group)
        rpass.set_bind_group(layouts.GROUP_RENDER, self._params_group)
        rpass.set_vertex_buffer(0, sg.geometry.vertex_buffer)
        rpass.set_index_buffer(sg.geometry.index_buffer, "uint32")
        bound = None
        for k in order:
            mat, mesh, slot = self.draws[k]
            group = groups[sg.texture_of[mat]]
            if ranges[mesh] is None or not ranges[mesh][1] or group is None:
                continue
            if group is not bound:
                rpass.set_bind_group(layouts.GROUP_TEXTURE, group)
                bound = group
            first, count, base = ranges[mesh]
            sg.slots.draw_indexed(rpass, count, first, base, slot, False)  # panes: small draws


class Transparency(Technique):
    name = "transparency"

    def __init__(self, s: Setup):
        scene = s.scene
        # instances other techniques draw themselves (a mirror's tinted glass) keep their way
        self.instances = [i for i, inst in enumerate(scene.instances)
                          if i not in s.apart and scene.materials[inst.material].diffuse[3] < 1.0]
        s.apart |= set(self.instances)

    def layers(self, s: Setup, wrap) -> list[Layer]:
        scene = s.scene
        draws = [(scene.instances[i].material, scene.instances[i].mesh, i) for i in self.instances]
        centres = []
        for i in self.instances:
            p = scene.meshes[scene.instances[i].mesh].positions
            centres.append((p.min(axis=0) + p.max(axis=0)) / 2 if len(p) else np.zeros(3))

        def fn(st):
            return wrap(translucent_state(st))

        return [Layer("translucent", ORDER_TRANSLUCENT,
                      SortedMeshPass(s.scene_gpu, *s.formats(), fn(s.base), draws, centres), fn)]


def setup(s: Setup) -> Transparency | None:
    scene = s.scene
    if not any(scene.materials[inst.material].diffuse[3] < 1.0 for i, inst in enumerate(scene.instances)
               if i not in s.apart):
        return None
    return Transparency(s)
