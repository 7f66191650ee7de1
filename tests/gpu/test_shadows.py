"""Planar shadows (xframe.shadows): darkened exactly once, only on the receiver, where
D3DXMatrixShadow puts them; skinned casters through both GPU methods. Pixel properties on flat
unlit colours in a linear target, no goldens."""
from __future__ import annotations

import numpy as np
import pytest
from xframe import d3dx
from xframe.drawlist import Camera, DrawList, Light, Material
from xframe.scenes import primitives
from xframe.shadows import closed_mesh, light_vector

W, H = 320, 240
GROUND, BOX = 204, (200, 30, 30)  # unlit colours as stored in the linear target
LIGHT = (0.8, -1.0, -0.5)  # travels right, down and towards the camera


def flat_scene(opacity: float = 0.5, casters=None, light=LIGHT, with_shadow=True) -> DrawList:
    """An 8 x 8 ground and two boxes close enough for their shadows to overlap; the right box
    stands near the ground's right edge, so its shadow runs past it."""
    meshes = [primitives.grid("ground", size=8.0), primitives.box("box", (0.8, 2.0, 0.8))]
    materials = [Material("ground", diffuse=(GROUND / 255,) * 3 + (1.0,), lit=False),
                 Material("box", diffuse=(*(c / 255 for c in BOX), 1.0), lit=False)]
    placed = [(0, 0, None), (1, 1, d3dx.translation(-1.0, 1.0, 0.0)), (1, 1, d3dx.translation(0.2, 1.0, -0.6)),
              (1, 1, d3dx.translation(3.2, 1.0, -1.5))]
    cam = Camera(eye=(0.8, 5.5, -5.0), at=(1.0, 0.0, 0.0), fovy=0.9, znear=0.5, zfar=40.0)
    scene = DrawList.place(meshes, materials, placed, cam, light=Light(direction=light),
                           clear_color=(0.0, 0.0, 0.5, 1.0))
    if with_shadow:
        scene.add_planar_shadow((0.0, 1.0, 0.0, 0.0), receivers=[0], casters=casters, opacity=opacity)
    return scene


def render(ctx, scene, method="vertex-shader", size=(W, H), color_space="linear") -> np.ndarray:
    from xframe.render import SceneRenderer
    from xframe.targets.offscreen import OffscreenTarget

    scene.skin_method = method
    target = OffscreenTarget(ctx, *size, color_space)
    SceneRenderer(ctx, scene, target.format).render(target.output, *size)
    return target.read()[..., :3].astype(int)


def ground_mask(img) -> np.ndarray:
    """Pixels showing the ground, lit or shadowed (grey, r = g = b), not a box or the sky."""
    return (img[..., 0] == img[..., 1]) & (img[..., 1] == img[..., 2]) & (img[..., 0] > 20)


@pytest.fixture(scope="module")
def renders(gpu):
    plain = render(gpu, flat_scene(with_shadow=False))
    return {"plain": plain, "both": render(gpu, flat_scene()),
            "left": render(gpu, flat_scene(casters=[1])), "mid": render(gpu, flat_scene(casters=[2]))}


def shadowed(img, plain):
    return ground_mask(plain) & (np.abs(img[..., 0] - GROUND // 2) <= 1)


def test_every_ground_pixel_is_lit_or_darkened_exactly_once(renders):
    both, plain = renders["both"], renders["plain"]
    g = ground_mask(plain)
    assert g.mean() > 0.4
    values = set(np.unique(both[g][:, 0]).tolist())
    assert values <= {GROUND, GROUND // 2, GROUND // 2 + 1}, values  # never 51: no double blend
    overlap = shadowed(renders["left"], plain) & shadowed(renders["mid"], plain)
    assert overlap.sum() > 100  # the two shadows do overlap ...
    assert np.all(np.abs(both[overlap][:, 0] - GROUND // 2) <= 1)  # ... and darken once there
    # and one box's own flattened triangles darken once too
    assert shadowed(renders["left"], plain).sum() > 200


def test_nothing_but_the_ground_changes(renders):
    both, plain = renders["both"], renders["plain"]
    off_ground = ~ground_mask(plain)
    assert np.array_equal(both[off_ground], plain[off_ground])  # boxes and sky untouched
    # the right box's shadow runs past the ground's edge: it stops there, not in the sky
    s = d3dx.shadow(light_vector(LIGHT), (0.0, 1.0, 0.0, 0.0))
    tip = d3dx.transform_coord(np.array([3.6, 2.0, -1.9]), s)
    assert tip[0] > 4.0  # the top corner's shadow falls beyond x = 4, off the ground


def screen(points, cam: Camera) -> np.ndarray:
    vp = d3dx.multiply(cam.view(), cam.projection(W / H))
    h = np.c_[points, np.ones(len(points))] @ vp
    ndc = h[:, :2] / h[:, 3:4]
    return np.c_[(ndc[:, 0] + 1) * W / 2, (1 - ndc[:, 1]) * H / 2]


def _cross(a, b) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def inside_hull(px, hull_pts) -> np.ndarray:
    """Pixels (N, 2) inside the convex hull of hull_pts (monotone chain)."""
    pts = sorted(map(tuple, hull_pts))

    def half(seq):
        out = []
        for p in seq:
            while len(out) >= 2 and _cross(np.subtract(out[-1], out[-2]), np.subtract(p, out[-2])) <= 0:
                out.pop()
            out.append(p)
        return out

    hull = np.array(half(pts)[:-1] + half(pts[::-1])[:-1])
    edges = np.roll(hull, -1, axis=0) - hull
    rel = px[:, None, :] - hull[None]
    cross = edges[None, :, 0] * rel[..., 1] - edges[None, :, 1] * rel[..., 0]
    return np.all(cross >= 0, axis=1) | np.all(cross <= 0, axis=1)


def test_the_shadow_is_where_d3dx_matrix_shadow_puts_it(renders):
    plain, left = renders["plain"], renders["left"]
    scene = flat_scene(casters=[1])
    s = d3dx.shadow(light_vector(LIGHT), (0.0, 1.0, 0.0, 0.0))
    box = primitives.box("box", (0.8, 2.0, 0.8)).positions
    flat = d3dx.transform_coord(d3dx.transform_coord(box, scene.worlds[1]), s)
    assert np.allclose(flat[:, 1], 0.0, atol=1e-5)  # on the plane
    ys, xs = np.mgrid[0:H, 0:W]
    centres = np.c_[xs.ravel() + 0.5, ys.ravel() + 0.5]
    want = inside_hull(centres, screen(flat, scene.camera)).reshape(H, W) & ground_mask(plain)
    got = shadowed(left, plain)
    inter, union = (want & got).sum(), (want | got).sum()
    assert want.sum() > 200 and inter / union > 0.95, (want.sum(), got.sum(), inter / union)


def test_a_light_below_the_plane_casts_nothing(gpu, renders):
    up = render(gpu, flat_scene(light=(0.3, 1.0, 0.2)))
    assert np.array_equal(up, renders["plain"])


def test_shadow_follows_the_light(gpu, renders):
    other = render(gpu, flat_scene(casters=[1], light=(-0.6, -1.0, 0.25)))
    plain = renders["plain"]
    right = np.nonzero(shadowed(renders["left"], plain))[1].mean()
    left = np.nonzero(shadowed(other, plain))[1].mean()
    assert left < right - 20  # light travelling left puts the shadow on the box's left


def test_skinned_character_shadow_is_the_same_for_both_gpu_methods(gpu):
    from xframe.scenes import demo

    imgs = {}
    for method in ("vertex-shader", "compute"):
        scene = demo.build()
        demo.animate(scene, 0.7)
        imgs[method] = render(gpu, scene, method, size=(320, 180), color_space="srgb")
    assert np.array_equal(imgs["vertex-shader"], imgs["compute"])
    bare = demo.build()
    bare.shadows.clear()
    demo.animate(bare, 0.7)
    no_shadow = render(gpu, bare, size=(320, 180), color_space="srgb")
    darker = (no_shadow.sum(axis=2) - imgs["compute"].sum(axis=2)) > 60
    # the character (left of the crate) casts a shadow of its own next to its feet
    assert darker[:, :110].sum() > 30
    assert darker.sum() > 300


def test_closed_mesh():
    box = primitives.box("box")  # 24 vertices: each corner three times, one per face
    assert closed_mesh(box.positions, box.indices)
    sphere = primitives.sphere("ball")  # a seam and two poles of coincident vertices
    assert closed_mesh(sphere.positions, sphere.indices)
    two = np.concatenate([box.indices, box.indices + len(box.positions)])
    assert closed_mesh(np.concatenate([box.positions, box.positions + 3.0]), two)
    for open_mesh in (primitives.quad("q"), primitives.grid("g", tiles=3)):
        assert not closed_mesh(open_mesh.positions, open_mesh.indices)
    tris = box.indices.reshape(-1, 3)
    assert not closed_mesh(box.positions, tris[1:])  # a hole
    flipped = tris.copy()
    flipped[0] = flipped[0, ::-1]
    assert not closed_mesh(box.positions, flipped)  # one triangle wound the wrong way
    assert not closed_mesh(box.positions, np.zeros(0, np.uint32))
    broken = box.positions.copy()
    broken[0] = np.nan
    with np.errstate(all="raise"):
        assert not closed_mesh(broken, box.indices)  # not a surface to judge: both faces


def test_closed_casters_draw_one_face_and_the_shadow_is_the_same(gpu, renders, monkeypatch):
    from xframe.passes import shadows as shadow_pass
    from xframe.render import SceneRenderer
    from xframe.targets.offscreen import OffscreenTarget

    target = OffscreenTarget(gpu, W, H, "linear")
    names = [layer.name for layer in SceneRenderer(gpu, flat_scene(), target.format).layers]
    assert "shadows-closed" in names  # the boxes are closed: their shadows cull back faces
    monkeypatch.setattr(shadow_pass, "closed_mesh", lambda positions, indices: False)
    both_faces = render(gpu, flat_scene())
    assert np.array_equal(both_faces, renders["both"])


def test_an_open_caster_casts_with_either_face_to_the_light(gpu, renders):
    """A sheet has no other half: drawn with both faces, its shadow is there whichever way it faces."""
    plain = renders["plain"]
    areas = []
    for normal in ((0.0, 0.0, -1.0), (0.0, 0.0, 1.0)):
        scene = flat_scene(with_shadow=False)
        scene.meshes.append(primitives.quad("sheet", size=1.5, normal=normal))
        scene.instances.append(type(scene.instances[0])(len(scene.meshes) - 1, 1))
        scene.worlds = np.ascontiguousarray(np.concatenate([scene.worlds, d3dx.translation(-1.0, 2.5, 1.5)[None]]))
        scene.add_planar_shadow((0.0, 1.0, 0.0, 0.0), receivers=[0], casters=[4], opacity=0.5)
        img = render(gpu, scene)
        g = ground_mask(plain)
        assert set(np.unique(img[g][:, 0]).tolist()) <= {GROUND, GROUND // 2, GROUND // 2 + 1}
        areas.append(int(shadowed(img, plain).sum()))
    assert areas[0] > 200 and areas[0] == areas[1], areas


def test_bad_shadows_are_refused():
    scene = flat_scene(with_shadow=False)
    with pytest.raises(ValueError, match="non-zero normal"):
        scene.add_planar_shadow((0, 0, 0, 1), receivers=[0])
    with pytest.raises(ValueError, match="opacity"):
        scene.add_planar_shadow((0, 1, 0, 0), receivers=[0], opacity=1.5)
    with pytest.raises(ValueError, match="instances 0..3"):
        scene.add_planar_shadow((0, 1, 0, 0), receivers=[7])
    s = scene.add_planar_shadow((0, 1, 0, 0), receivers=[0])
    assert s.casters == (1, 2, 3) and scene.materials[s.material].lit is False
