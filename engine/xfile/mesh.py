"""Mesh objects -> Mesh: arrays, index checks, fan triangulation, the mesh's child objects.

Members are read by position, not name, so a file that declares the standard templates with
other member names still loads. The big arrays are the tree's own when their type is already
right (no copy: the reader made them for this file). Index policy: a face, normal-face, colour, material or
duplication index out of range is an XFileError naming the object and the element; a
SkinWeights vertex index out of range is a warning and that weight is dropped.
"""
from __future__ import annotations

import numpy as np

from .errors import XFileError
from .model import Mesh, SkinHeader, SkinWeights, VertexElement
from .tokens import short
from .tree import DataObject
from .vertex_data import decode_decl, decode_fvf

_MAX_DEFAULT_MATERIALS = 256  # stand-ins for materials a MeshMaterialList counts but omits


def fail(ctx, obj: DataObject, message: str) -> XFileError:
    label = f"{short(obj.type)} '{short(obj.name)}'" if obj.name else short(obj.type)
    return XFileError(ctx.source, obj.position, f"{label}: {message}")


def members(ctx, obj: DataObject, count: int) -> list:
    values = list(obj.values.values())
    if len(values) < count:
        raise fail(ctx, obj, f"expected {count} members, its template declares {len(values)}")
    return values


def numbers(ctx, obj, value, shape: tuple, what: str) -> np.ndarray:
    """A member that must be a numeric array of ``shape`` (-1: any length)."""
    got = value.shape if isinstance(value, np.ndarray) else None
    if got == shape or got is not None and len(got) == len(shape) and (
            (shape[0] == -1 or shape[0] == got[0]) if len(shape) == 1 else
            all(want in (-1, n) for want, n in zip(shape, got))):  # 1-D without a generator
        return value
    found = got if got is not None else type(value).__name__
    raise fail(ctx, obj, f"{what}: expected numbers shaped {shape}, found {found}")


def faces(ctx, obj, value, what: str):
    """A MeshFace array (dict of two columns) -> (sizes, flat indices)."""
    cols = list(value.values()) if isinstance(value, dict) else []
    if len(cols) != 2:
        raise fail(ctx, obj, f"{what}: expected MeshFace records (a count and its indices)")
    sizes = numbers(ctx, obj, cols[0], (-1,), what).astype(np.uint32, copy=False)
    return sizes, numbers(ctx, obj, cols[1], (-1,), what).astype(np.uint32, copy=False)


def check_indices(ctx, obj, indices: np.ndarray, limit: int, what: str, of: str) -> None:
    if len(indices) and int(indices.max()) >= limit:
        e = int(np.argmax(indices >= limit))
        raise fail(ctx, obj, f"{what}[{e}] = {int(indices[e])} is out of range: there are "
                   f"{limit} {of}")


def triangulate(sizes: np.ndarray, flat: np.ndarray):
    """Fan triangulation of polygons: (T, 3) indices and the polygon of each triangle."""
    if len(sizes) and int(sizes.min()) == int(sizes.max()) == 3:  # the usual: all triangles
        return flat.reshape(-1, 3).astype(np.uint32, copy=False), np.arange(len(sizes), dtype=np.uint32)
    sizes = sizes.astype(np.int64)
    per = np.maximum(sizes - 2, 0)
    total = int(per.sum())
    face = np.repeat(np.arange(len(sizes)), per)
    starts = np.cumsum(sizes) - sizes
    j = np.arange(total) - np.repeat(np.cumsum(per) - per, per) + 1
    base = starts[face]
    tris = np.stack([flat[base], flat[base + j], flat[base + j + 1]], axis=1) if total else \
        np.zeros((0, 3), np.uint32)
    return tris.astype(np.uint32), face.astype(np.uint32)


def build_mesh(ctx, obj: DataObject, frame: str | None) -> Mesh:
    v = members(ctx, obj, 4)
    positions = numbers(ctx, obj, v[1], (-1, 3), "vertices").astype(np.float32, copy=False)
    sizes, flat = faces(ctx, obj, v[3], "faces")
    check_indices(ctx, obj, flat, len(positions), "face vertex index", "vertices")
    tris, tri_faces = triangulate(sizes, flat)
    mesh = Mesh(obj.name, frame, positions, sizes, flat, tris, tri_faces, obj.position)
    for part in obj.parts:
        child = ctx.resolve(part, obj)
        handler = _PARTS.get(child.kind)
        if handler is not None:
            handler(ctx, child, mesh)
    return mesh


def _normals(ctx, obj, mesh):
    v = members(ctx, obj, 4)
    normals = numbers(ctx, obj, v[1], (-1, 3), "normals").astype(np.float32, copy=False)
    sizes, flat = faces(ctx, obj, v[3], "faceNormals")
    if len(sizes) != len(mesh.face_sizes) or not np.array_equal(sizes, mesh.face_sizes):
        bad = _first_mismatch(sizes, mesh.face_sizes)
        raise fail(ctx, obj, f"normal faces must match the mesh's {len(mesh.face_sizes)} faces "
                   f"corner for corner; they differ at face {bad}")
    check_indices(ctx, obj, flat, len(normals), "normal index", "normals")
    mesh.normals, mesh.normal_indices = normals, flat


def _first_mismatch(a, b) -> int:
    n = min(len(a), len(b))
    diff = np.flatnonzero(a[:n] != b[:n])
    return int(diff[0]) if len(diff) else n


def _texcoords(ctx, obj, mesh):
    coords = numbers(ctx, obj, members(ctx, obj, 2)[1], (-1, 2), "textureCoords")
    if len(coords) != len(mesh.positions):
        raise fail(ctx, obj, f"{len(coords)} texture coordinates for {len(mesh.positions)} vertices")
    mesh.texcoords = coords.astype(np.float32, copy=False)


def _colors(ctx, obj, mesh):
    cols = members(ctx, obj, 2)[1]
    parts = list(cols.values()) if isinstance(cols, dict) else []
    if len(parts) != 2:
        raise fail(ctx, obj, "vertexColors: expected IndexedColor records (index, RGBA)")
    index = numbers(ctx, obj, parts[0], (-1,), "vertexColors.index")
    rgba = numbers(ctx, obj, parts[1], (-1, 4), "vertexColors.indexColor")
    check_indices(ctx, obj, index, len(mesh.positions), "vertex color index", "vertices")
    colors = np.ones((len(mesh.positions), 4), np.float32)
    colors[index] = rgba
    mesh.colors, mesh.color_count = colors, len(index)


def _material_list(ctx, obj, mesh):
    v = members(ctx, obj, 3)
    count, ids = int(v[0]), numbers(ctx, obj, v[2], (-1,), "faceIndexes").astype(np.uint32)
    parts = [ctx.resolve(p, obj) for p in obj.parts]
    materials = [ctx.material(p) for p in parts if p.kind == "Material"]
    nfaces = len(mesh.face_sizes)
    if len(materials) > count:
        raise fail(ctx, obj, f"{len(materials)} materials, but nMaterials says {count}")
    if len(ids) > nfaces:
        raise fail(ctx, obj, f"{len(ids)} face material indices for {nfaces} faces")
    check_indices(ctx, obj, ids, count, "face material index", "materials")
    if count == 0:
        return
    if len(ids) < nfaces:
        if len(ids) > 1:  # one index meaning "every face" is common; anything else is odd
            ctx.warn("face_materials", mesh.name or "", f"{ctx.source}:{obj.position}: "
                     f"{len(ids)} face material indices for {nfaces} faces; the last one is "
                     "repeated")
        fill = ids[-1] if len(ids) else 0
        ids = np.concatenate([ids, np.full(nfaces - len(ids), fill, np.uint32)])
    if len(materials) < count:
        # defaults only for the ids faces use: nMaterials alone never allocates anything
        used = int(ids.max()) + 1 if len(ids) else 0
        if used > len(materials) + _MAX_DEFAULT_MATERIALS:
            raise fail(ctx, obj, f"faces use material {used - 1}, but only {len(materials)} "
                       f"of the {count} materials follow")
        ctx.warn("missing_materials", mesh.name or "", f"{ctx.source}:{obj.position}: "
                 f"nMaterials is {count} but {len(materials)} materials follow; faces that use "
                 "the missing ones get a default white material")
        materials += [ctx.default_material() for _ in range(used - len(materials))]
    mesh.material_ids, mesh.materials = ids, materials


def _skin_header(ctx, obj, mesh):
    v = members(ctx, obj, 3)
    mesh.skin_header = SkinHeader(int(v[0]), int(v[1]), int(v[2]))


def _skin_weights(ctx, obj, mesh):
    v = members(ctx, obj, 5)
    bone = v[0] if isinstance(v[0], str) else ""
    index = numbers(ctx, obj, v[2], (-1,), "vertexIndices").astype(np.uint32, copy=False)
    weights = numbers(ctx, obj, v[3], (-1,), "weights").astype(np.float32, copy=False)
    offset = numbers(ctx, obj, v[4], (16,), "matrixOffset").astype(np.float64).reshape(4, 4)
    bad = index >= len(mesh.positions)
    dropped = int(bad.sum())
    if dropped:
        ctx.warn("dropped_influences", bone, f"{ctx.source}:{obj.position}: SkinWeights "
                 f"'{bone}': {dropped} vertex indices out of range 0..{len(mesh.positions) - 1} "
                 f"(first {int(index[bad][0])}); their weights are dropped")
        index, weights = index[~bad], weights[~bad]
    mesh.skin_weights.append(SkinWeights(bone, index, weights, offset, dropped))


def _duplicates(ctx, obj, mesh):
    v = members(ctx, obj, 3)
    index = numbers(ctx, obj, v[2], (-1,), "indices").astype(np.uint32)
    if len(index) != len(mesh.positions):
        raise fail(ctx, obj, f"{len(index)} indices for {len(mesh.positions)} vertices")
    check_indices(ctx, obj, index, len(mesh.positions), "index", "vertices")
    mesh.duplicates, mesh.original_vertices = index, int(v[1])


def _decl(ctx, obj, mesh):
    v = members(ctx, obj, 4)
    elements = numbers(ctx, obj, v[1], (-1, 4), "Elements")
    data = numbers(ctx, obj, v[3], (-1,), "data").astype(np.uint32)
    mesh.vertex_elements = [VertexElement(*e) for e in elements.tolist()]
    mesh.attributes.update(decode_decl(elements, data, len(mesh.positions),
                                       lambda m: fail(ctx, obj, m)))


def _fvf(ctx, obj, mesh):
    v = members(ctx, obj, 3)
    data = numbers(ctx, obj, v[2], (-1,), "data").astype(np.uint32)
    elements, attributes = decode_fvf(int(v[0]), data, len(mesh.positions),
                                      lambda m: fail(ctx, obj, m))
    mesh.fvf, mesh.fvf_elements = int(v[0]), [VertexElement(*e) for e in elements]
    mesh.attributes.update(attributes)


_PARTS = {
    "MeshNormals": _normals, "MeshTextureCoords": _texcoords, "MeshVertexColors": _colors,
    "MeshMaterialList": _material_list, "XSkinMeshHeader": _skin_header,
    "SkinWeights": _skin_weights, "VertexDuplicationIndices": _duplicates, "DeclData": _decl,
    "FVFData": _fvf,
}
