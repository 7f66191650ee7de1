"""A loaded .x file as something to draw: frames -> hierarchy, animation sets -> controller,
meshes -> per-material subsets, skins -> SOFTWARE-skinned vertices, posed at any time.

Vertices are expanded once at load so that each (position, normal index) corner pair becomes one
GPU vertex (the .x format indexes normals per face corner); skin data follows the expanded
vertices through that map. Rigid meshes are placed by their frame's world matrix; skinned ones
by their bones (bone = offset x combined) with an identity world, as in D3D's SkinnedMesh sample.
"""
from __future__ import annotations

import functools
import logging
from dataclasses import dataclass

import numpy as np
from xframe import d3dx
from xframe.anim.controller import AnimationController
from xframe.anim.keys import CLOSED, LINEAR, OPEN, SPLINE, TICKS_OVERRIDE
from xframe.anim.keys import Animation as AnimTrack
from xframe.anim.keys import AnimationKey as AnimKey
from xframe.anim.keys import AnimationSet as AnimSet
from xframe.drawlist import Camera, DrawList, Light, Material, MeshData, SkinBinding, Texture
from xframe.errors import InputError, warn
from xframe.pose.hierarchy import Hierarchy
from xframe.pose.palette import palette
from xframe.skin.methods import SOFTWARE_HINT, SkinMethod, too_many_bones
from xframe.skin.software import skin_vertices
from xframe.skin.weights import SkinError, SkinWeights, build_skin
from xframe.vertex_cache import vertex_cache_order


def hierarchy_of(xf) -> tuple[Hierarchy, dict[int, int]]:
    """Hierarchy over every Frame (file order, parents first); id(frame) -> index."""
    names, parents, locals_, index = [], [], [], {}
    for frame, parent in xf.walk_frames():
        index[id(frame)] = len(names)
        names.append(frame.name or "")
        parents.append(-1 if parent is None else index[id(parent)])
        locals_.append(frame.matrix)
    if not names:  # a file of bare meshes: one implicit root
        names, parents, locals_ = [""], [-1], [np.eye(4)]
    return Hierarchy(tuple(names), np.array(parents), np.array(locals_, np.float32)), index


def animation_sets_of(xf, ticks_per_second: float | None = None) -> list[AnimSet]:
    """The file's sets for the animation controller; ``ticks_per_second`` overrides the file's
    AnimTicksPerSecond (or the 4800 default) in every set."""
    sets = []
    for k, s in enumerate(xf.animation_sets):
        tracks = []
        for a in s.animations:
            if a.target is None or not a.keys:
                continue
            opt = a.options
            tracks.append(AnimTrack(
                a.target, tuple(AnimKey(key.key_type, key.times, key.values) for key in a.keys),
                open_closed=CLOSED if opt is None or not opt.open else OPEN,
                position_quality=LINEAR if opt is None or opt.linear_positions else SPLINE))
        name = s.name or f"set{k}"
        if ticks_per_second is not None:
            sets.append(AnimSet(name, tuple(tracks), float(ticks_per_second), TICKS_OVERRIDE))
            continue
        tps = s.ticks_per_second if s.ticks_per_second_source == "file" else None
        sets.append(AnimSet.from_x(name, tracks, tps))
    return sets


def triangle_corners(mesh) -> np.ndarray:
    """(T, 3) positions in the flat face_indices list of each triangle's corners (fan order)."""
    sizes = mesh.face_sizes.astype(np.int64)
    per_face = np.maximum(sizes - 2, 0)
    first_tri = np.cumsum(per_face) - per_face
    f = mesh.triangle_faces.astype(np.int64)
    start = mesh.face_starts[f]
    i = np.arange(len(f)) - first_tri[f] + 1
    return np.stack([start, start + i, start + i + 1], axis=1)


def smooth_normals(positions: np.ndarray, tris: np.ndarray) -> np.ndarray:
    p0, p1, p2 = (positions[tris[:, k]] for k in range(3))
    fn = np.cross(p1 - p0, p2 - p0)  # outward for clockwise-front triangles (left-handed)
    n = np.zeros_like(positions)
    for k in range(3):
        np.add.at(n, tris[:, k], fn)
    length = np.linalg.norm(n, axis=1, keepdims=True)
    return np.divide(n, length, out=np.zeros_like(n), where=length > 0)


@dataclass
class XMesh:
    """One .x Mesh expanded for drawing: shared vertices, one index list per material."""

    name: str
    frame: int  # hierarchy index placing it (rigid meshes)
    source: np.ndarray  # (V',) original vertex of each expanded vertex
    positions: np.ndarray
    normals: np.ndarray
    uvs: np.ndarray
    subsets: list[tuple[int, np.ndarray]]  # (material index in the XScene, triangle indices)
    skin: object | None = None


log = logging.getLogger("xframe.scene")


def _file_numbers(method):
    """A file's numbers are whatever it says (1e30 positions, say): arithmetic on them may
    overflow to inf, which draws as nothing rather than failing; the caller's np.seterr must
    not turn that into an exception from deep inside."""
    @functools.wraps(method)
    def wrapper(*args, **kwargs):
        with np.errstate(all="ignore"):
            return method(*args, **kwargs)
    return wrapper

class XScene:
    @_file_numbers
    def __init__(self, xf, set_name: str | None = None, texture_loader=None,
                 skin_method: SkinMethod | str | None = None,
                 ticks_per_second: float | None = None):
        # None: the vertex shader, or software where a skeleton is too big for a GPU palette (as
        # the SDK sample fell back to software vertex processing past the hardware's palette)
        self._asked = None if skin_method is None else SkinMethod.parse(skin_method, "skinning method")
        self.skin_method = self._asked or SkinMethod.VERTEX_SHADER
        self._too_big: list[str] = []
        from xframe.xfile.textures import read_texture

        self.xf = xf
        self.hierarchy, frame_index = hierarchy_of(xf)
        self.sets = animation_sets_of(xf, ticks_per_second)
        self.controller = AnimationController(self.hierarchy, self.sets, tracks=1)
        self.posed = None  # (local, combined) matrices of the latest pose (pose())
        if set_name is not None:
            names = [s.name for s in self.sets]
            if set_name not in names:
                raise InputError(f"{xf.source}: no animation set {set_name!r} (sets: {', '.join(names) or 'none'})")
            self.controller.set_track_animation_set(0, set_name)
        self.set_name = set_name or (self.sets[0].name if self.sets else None)
        load = texture_loader or read_texture
        textures: dict[str, Texture] = {}
        self.materials: list[Material] = []
        mat_index: dict[int, int] = {}
        # the file's materials, then the stand-ins a mesh's material list made for the ones it
        # counts but omits (those belong to no object of the file)
        invisible = []
        for m in [*xf.materials, *(m for mesh in xf.meshes for m in mesh.materials)]:
            if id(m) in mat_index:
                continue
            tex = None
            if m.texture is not None:
                key = str(m.texture.resolved or m.texture.name)
                if key not in textures:
                    textures[key] = Texture(m.texture.name, load(m.texture), source=key)
                tex = textures[key]
            mat_index[id(m)] = len(self.materials)
            diffuse = tuple(float(c) for c in m.diffuse)
            if diffuse[3] == 0.0:  # exporters write 0 for "unused"; D3D9 drew it opaque (blending off)
                diffuse = (*diffuse[:3], 1.0)
                invisible.append(m.name or f"material{len(self.materials)}")
            self.materials.append(Material(m.name or f"material{len(self.materials)}", diffuse=diffuse,
                                           specular=tuple(float(c) for c in m.specular), power=float(m.power),
                                           emissive=tuple(float(c) for c in m.emissive), texture=tex))
        if invisible:
            warn(f"{xf.source}: {len(invisible)} material(s) with diffuse alpha 0 ({', '.join(invisible[:3])}"
                 f"{', ...' if len(invisible) > 3 else ''}) drawn opaque, as Direct3D 9 draws them with "
                 "alpha blending off; alpha between 0 and 1 is drawn translucent")
        # a mesh hangs on the frame object holding it (its frame may be unnamed)
        frame_of = {id(m): frame_index[id(f)] for f, _ in xf.walk_frames() for m in f.meshes}
        self.meshes = [self._expand(m, frame_of.get(id(m), 0), mat_index) for m in xf.meshes]
        if self._too_big:
            self.skin_method = SkinMethod.SOFTWARE
            warn(f"{xf.source}:{self._too_big[0]}: skinned in software"
                 + (f" (and {len(self._too_big) - 1} more meshes)" if len(self._too_big) > 1 else ""))

    def _expand(self, m, frame: int, mat_index) -> XMesh:
        corners = triangle_corners(m)
        vert = m.face_indices[corners].astype(np.int64)
        if m.normals is not None and m.normal_indices is not None and len(m.normal_indices) == len(m.face_indices):
            nrm = m.normal_indices[corners].astype(np.int64)
        else:
            nrm = None
        key = vert if nrm is None else vert * (len(m.normals) + 1) + nrm
        _, first, inverse = np.unique(key.reshape(-1), return_index=True, return_inverse=True)
        source = vert.reshape(-1)[first]
        positions = m.positions[source]
        tris = inverse.reshape(-1, 3).astype(np.uint32)
        if nrm is not None:
            normals = m.normals[nrm.reshape(-1)[first]]
        else:
            normals = smooth_normals(positions, tris.astype(np.int64))
        uvs = m.texcoords[source] if m.texcoords is not None else np.zeros((len(source), 2), np.float32)
        subsets = []
        if m.materials and m.material_ids is not None:
            tri_mat = m.material_ids[m.triangle_faces]
            for k, mat in enumerate(m.materials):
                sel = np.flatnonzero(tri_mat == k)
                if sel.size:
                    subsets.append((mat_index[id(mat)], tris[sel].reshape(-1)))
        else:
            if not any(mt.name == "default" for mt in self.materials):
                self.materials.append(Material("default", diffuse=(0.8, 0.8, 0.8, 1.0)))
            subsets.append((len(self.materials) - 1, tris.reshape(-1)))
        xm = XMesh(m.name or "mesh", frame, source, positions, normals, uvs, subsets)
        if m.skin_weights:
            sws = [SkinWeights(s.bone, s.vertices, s.weights, s.offset) for s in m.skin_weights]
            dup = m.duplicates if m.duplicates is not None and len(m.duplicates) == len(m.positions) else None
            try:
                # a bone naming no frame (the loader warned) keeps its vertices on the mesh's frame
                xm.skin = build_skin(sws, len(m.positions), self.hierarchy, duplication=dup,
                                     unbound_frame=frame)
            except SkinError as exc:
                raise InputError(f"{self.xf.source}:{m.position}: mesh {xm.name!r}: {exc}") from None
            why = too_many_bones(xm.name, len(xm.skin.bone_names))
            if why and self._asked is None:
                self._too_big.append(f"{m.position}: {why}")
            elif why and self._asked is not SkinMethod.SOFTWARE:
                raise InputError(f"{self.xf.source}:{m.position}: {why}; {SOFTWARE_HINT}")
            st = xm.skin.stats
            if st.vertices_over_limit:
                log.info("%s: mesh %r: %d vertices had more than 4 influences; largest weight dropped %.4f",
                         self.xf.source, xm.name, st.vertices_over_limit, st.max_dropped_weight)
        return xm

    def ticks_fact(self) -> str | None:
        """The animation's tick rate for the viewer: the file's (or the default) and the
        --tps override when there is one, with the loop length it gives; None without sets."""
        k = next((i for i, s in enumerate(self.sets) if s.name == self.set_name), None)
        if k is None:
            return None
        played, filed = self.sets[k], self.xf.animation_sets[k]
        source = "from the file" if filed.ticks_per_second_source == "file" else "default"
        text = f"{filed.ticks_per_second:g}/s {source}"
        if played.ticks_source == TICKS_OVERRIDE:
            text += f", --tps {played.ticks_per_second:g}/s in use"
        return f"{text}; loop {played.period:.4g} s"

    def retime(self, ticks_per_second: float | None) -> None:
        """The sets again at another tick rate (None: the file's, or the default) on a new
        controller playing the same set: the viewer's override for keys at frame numbers."""
        self.sets = animation_sets_of(self.xf, ticks_per_second)
        self.controller = AnimationController(self.hierarchy, self.sets, tracks=1)
        if self.set_name is not None:
            self.controller.set_track_animation_set(0, self.set_name)

    def worlds(self, t: float) -> np.ndarray:
        self.controller.set_time(t)
        return self.controller.world_matrices()

    def posed_vertices(self, xm: XMesh, worlds: np.ndarray):
        """SOFTWARE skinning of one mesh's expanded vertices (skin data via the corner map)."""
        pal = palette(worlds, xm.skin.bone_frames, xm.skin.offsets)
        idx, w = xm.skin.indices[xm.source], xm.skin.weights[xm.source]
        return skin_vertices(xm.positions, xm.normals, idx, w, pal)

    # --- as a DrawList -------------------------------------------------------------------------
    @_file_numbers
    def draw_list(self, t: float = 0.0) -> DrawList:
        """Meshes in bind pose; skinned ones carry a SkinBinding the renderer skins with."""
        worlds = self.worlds(t)
        meshes, placed, skins, framing = [], [], [], []
        self._slots = []  # (xmesh, binding index or None) per instance
        for xm in self.meshes:
            world = np.eye(4, dtype=np.float32) if xm.skin else worlds[xm.frame]
            posed = self.posed_vertices(xm, worlds)[0] if xm.skin else xm.positions
            for mat, idx in xm.subsets:
                if xm.skin and self.materials[mat].diffuse[3] >= 1.0:
                    # drawn opaque: its triangles in vertex-cache order, as the SDK's skinned
                    # meshes are converted (D3DXMESHOPT_VERTEXCACHE); blended ones keep the file's
                    idx = vertex_cache_order(idx)
                meshes.append(MeshData(f"{xm.name}/{self.materials[mat].name}", xm.positions, xm.normals,
                                       xm.uvs, idx))
                placed.append((len(meshes) - 1, mat, world))
                framing.append(posed[np.unique(idx)] if len(idx) else posed[:0])
                if xm.skin is not None:
                    skins.append(SkinBinding(len(meshes) - 1, len(placed) - 1, xm.skin.indices[xm.source],
                                             xm.skin.weights[xm.source], np.zeros((len(xm.skin.bone_names), 4, 4), np.float32)))
                    self._slots.append((xm, len(skins) - 1))
                else:
                    self._slots.append((xm, None))
        # pose() sets the rigid instances' worlds in one gather and walks only the skinned ones
        self._rigid = (np.array([k for k, (_, b) in enumerate(self._slots) if b is None], np.intp),
                       np.array([xm.frame for xm, b in self._slots if b is None], np.intp))
        self._skinned = [(xm, b) for xm, b in self._slots if b is not None]
        scene = DrawList.place(meshes, self.materials, placed, self.auto_camera(framing, placed),
                               light=Light(direction=(0.3, -0.8, 0.6)), clear_color=(0.3, 0.35, 0.45, 1.0),
                               skins=skins, skin_method=self.skin_method)
        ticks = self.ticks_fact()
        if ticks is not None:
            scene.state["facts"] = {"ticks": ticks}  # the viewer's panel shows them
        self.animate(scene, t)
        return scene

    @_file_numbers
    def animate(self, scene: DrawList, t: float) -> None:
        """Pose at time t: rigid worlds, and each skin's palette (and, SOFTWARE, its vertices)."""
        self.controller.set_time(t)
        self.pose(scene)

    @_file_numbers
    def pose(self, scene: DrawList) -> None:
        """Pose as the controller stands (the viewer advances and edits its tracks itself);
        `posed` keeps this pose's (local, combined) matrices."""
        if not self.sets and self.posed is not None:
            locals_, worlds = self.posed  # no animation sets: the rest pose, every frame
        else:
            locals_ = self.controller.local_matrices()
            worlds = self.hierarchy.world_matrices(locals_)
            self.posed = (locals_, worlds)
        slots, frames = self._rigid
        scene.worlds[slots] = worlds[frames]  # every rigid instance at once (static.x: 202)
        done = {}
        for xm, b in self._skinned:
            binding = scene.skins[b]
            if id(xm) not in done:
                done[id(xm)] = (palette(worlds, xm.skin.bone_frames, xm.skin.offsets),
                                self.posed_vertices(xm, worlds) if scene.skin_method is SkinMethod.SOFTWARE else None)
            binding.palette[:] = done[id(xm)][0]
            binding.software = done[id(xm)][1]

    @staticmethod
    def auto_camera(framing, placed) -> Camera:
        """Frame the posed bounding box from the front (-z), a little above, 45 degree fov."""
        pts = [d3dx.transform_coord(p, np.asarray(w)) for p, (_, _, w) in zip(framing, placed) if len(p)]
        if not pts:
            return Camera(eye=(0, 0, -5), at=(0, 0, 0))
        allp = np.concatenate(pts)
        allp = allp[np.isfinite(allp).all(axis=1)]
        if not len(allp):
            return Camera(eye=(0, 0, -5), at=(0, 0, 0))
        lo, hi = allp.min(axis=0), allp.max(axis=0)
        centre = (lo + hi) / 2
        radius = float(np.linalg.norm(np.asarray(hi, np.float64) - lo)) / 2 or 1.0
        dist = radius / np.sin(np.pi / 8) * 1.05
        if not (np.isfinite(centre).all() and np.isfinite(dist * 4) and dist * 4 < 1e300):
            return Camera(eye=(0, 0, -5), at=(0, 0, 0))  # a model too large to frame in floats
        direction = np.array([0.35, 0.35, -1.0])
        direction /= np.linalg.norm(direction)
        eye = centre + direction * dist
        return Camera(eye=tuple(eye), at=tuple(centre), fovy=np.pi / 4,
                      znear=max(dist - radius * 1.5, dist * 0.01), zfar=dist + radius * 1.5)
