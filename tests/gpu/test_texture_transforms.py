"""Texture transforms and generated coordinates (xframe.texgen, docs/texture-transforms.md).

The numbers: what the GPU's texture stage 0 interpolates (the forward shader's STAGE_OUT check
variant into an rgba32float target) against the formulas -- the per-vertex input vector x M at
the three corners of a triangle, interpolated perspective-correct (barycentric in world space,
as the rasteriser does), for every source, flag and space. The pixels: a texture projected onto
a ground plane shows the colour its projector puts at each point; a sphere reflecting a cube
map of six coloured faces shows, at each pixel, the face its reflection vector points at."""
from __future__ import annotations

import numpy as np
import pytest
from xframe import d3dx, texgen
from xframe.drawlist import Camera, DrawList, Light, Material, MeshData, Texture
from xframe.sky import Sky

CAM = Camera(eye=(0.7, 1.6, -3.0), at=(0.0, 0.3, 0.5), fovy=np.pi / 2.2, znear=0.1, zfar=50.0)
# one triangle receding from the eye, its corner normals apart so that they interpolate
CORNERS = np.array([[-2.0, -0.5, 0.0], [0.2, 2.5, 3.0], [2.4, -0.4, 1.0]])
NORMALS = np.array([[-0.5, 0.3, -1.0], [0.1, 0.9, -0.6], [0.7, -0.2, -1.0]])
UVS = np.array([[0.0, 1.0], [0.5, 0.0], [1.0, 1.0]])
FW = FH = 48


def triangle() -> MeshData:
    n = NORMALS / np.linalg.norm(NORMALS, axis=1, keepdims=True)
    return MeshData("tri", CORNERS.astype(np.float32), n.astype(np.float32), UVS.astype(np.float32),
                    np.array([0, 1, 2], np.uint32))


def read_back(gpu, material: Material, variant: str) -> np.ndarray:
    """(FH, FW, 4) float: what `variant` writes for the triangle drawn with `material`."""
    from float_frame import float_frame
    from xframe.renderstate import RenderState

    scene = DrawList.place([triangle()], [material], [(0, 0, None)], CAM, light=Light())
    return float_frame(gpu, scene, CAM, FW, FH, draws=[(0, 0, 0)], state=RenderState(CULLMODE="NONE"),
                       variant=variant).astype(np.float64)


def barycentric(points: np.ndarray) -> np.ndarray:
    """(N, 3) weights of world points on the triangle's plane."""
    a, b, c = CORNERS
    v0, v1, v2 = b - a, c - a, points - a
    d00, d01, d11 = v0 @ v0, v0 @ v1, v1 @ v1
    d20, d21 = v2 @ v0, v2 @ v1
    den = d00 * d11 - d01 * d01
    wb = (d11 * d20 - d01 * d21) / den
    wc = (d00 * d21 - d01 * d20) / den
    return np.stack([1 - wb - wc, wb, wc], axis=1)


SCROLL = ((np.cos(0.4), np.sin(0.4), 0.0), (-np.sin(0.4), np.cos(0.4), 0.0), (0.25, -0.5, 1.0))
M4 = ((1.0, 0.2, 0.1, 0.0), (0.0, 0.9, -0.3, 0.2), (0.3, 0.0, 1.1, 0.1), (0.5, -0.2, 0.4, 1.0))
CASES = [
    ("PASSTHRU", "DISABLE", "camera", SCROLL),
    ("PASSTHRU", "COUNT2", "camera", SCROLL),
    ("CAMERASPACEPOSITION", "COUNT3", "camera", M4),
    ("CAMERASPACEPOSITION", "COUNT4", "world", M4),
    ("CAMERASPACENORMAL", "COUNT3", "camera", M4),
    ("CAMERASPACENORMAL", "DISABLE", "world", M4),
    ("CAMERASPACEREFLECTIONVECTOR", "COUNT3", "camera", M4),
    ("CAMERASPACEREFLECTIONVECTOR", "COUNT3", "world", M4),
    # identity matrices: written as DISABLE for the shader (xframe.gpu.scene.material_record)
    ("PASSTHRU", "COUNT2", "camera", tuple(map(tuple, np.eye(3)))),
    ("CAMERASPACEPOSITION", "COUNT4", "world", tuple(map(tuple, np.eye(4)))),
    ("CAMERASPACEPOSITION", "COUNT3|PROJECTED", "world",
     texgen.projector(d3dx.look_at_lh((0.0, 4.0, -1.0), (0.0, 0.0, 1.0), (0.0, 1.0, 0.0)),
                      d3dx.perspective_fov_lh(1.2, 1.0, 0.5, 20.0))),
]


@pytest.fixture(scope="module")
def world_points(gpu):
    px = read_back(gpu, Material("m", lit=False), "WORLD_POSITION_OUT")
    hit = px[..., 3] > 0.5
    assert hit.sum() > 200
    return hit, px[hit][:, :3]


@pytest.mark.parametrize("source, flags, space, matrix", CASES, ids=[f"{c[0]}-{c[1]}-{c[2]}" for c in CASES])
def test_stage_output_is_the_interpolated_vertex_formula(gpu, world_points, source, flags, space, matrix):
    hit, pts = world_points
    mat = Material("m", lit=False, uv_transform=matrix, texcoord_index=source,
                   texture_transform_flags=flags, texture_space=space)
    got = read_back(gpu, mat, "STAGE_OUT")[hit]
    view = np.asarray(CAM.view(), np.float64)
    # per vertex, as D3D9's fixed function: camera-space position and normal, generated input
    pos_cam = (np.c_[CORNERS, np.ones(3)] @ view)[:, :3]
    nrm_cam = np.c_[NORMALS, np.zeros(3)] @ view
    inputs = texgen.generated(source, pos_cam, nrm_cam[:, :3], UVS)
    corner_out = texgen.transformed(inputs, texgen.effective_matrix(matrix, source, space, view, flags))
    expect = barycentric(pts) @ corner_out
    scale = np.abs(corner_out).max()
    np.testing.assert_allclose(got, expect, rtol=0, atol=2e-4 * scale)


def test_an_identity_transform_reaches_the_shader_as_disable():
    from xframe.gpu.scene import material_record

    def count(**kw):
        return float(material_record(Material("m", **kw))["tex_gen"][1])

    assert count() == 0.0  # the default: COUNT2 with the identity, which changes nothing
    assert count(texture_transform_flags="COUNT3", uv_transform=tuple(map(tuple, np.eye(4)))) == 0.0
    assert count(uv_transform=SCROLL) == 2.0
    assert count(texture_transform_flags="COUNT3|PROJECTED", uv_transform=tuple(map(tuple, np.eye(4)))) == 3.0


def test_world_space_matrices_are_view_independent():
    # the same world point gives the same coordinates from any eye: inverse(view) x M cancels the view
    m = M4
    p = np.array([[0.3, 0.2, 1.5]])
    outs = []
    for eye in ((0.0, 1.0, -3.0), (4.0, 2.0, 1.0)):
        view = d3dx.look_at_lh(eye, (0.0, 0.0, 0.0), (0.0, 1.0, 0.0))
        pc = (np.c_[p, [1.0]] @ np.asarray(view, np.float64))[:, :3]
        inputs = texgen.generated("CAMERASPACEPOSITION", pc, np.array([[0.0, 1.0, 0.0]]))
        outs.append(texgen.transformed(inputs, texgen.effective_matrix(m, "CAMERASPACEPOSITION", "world", view)))
    np.testing.assert_allclose(outs[0], outs[1], atol=1e-5)
    np.testing.assert_allclose(outs[0], np.c_[p, [1.0]] @ np.asarray(m), atol=1e-5)


def test_projector_matrix_maps_its_frustum_to_the_unit_square():
    view = d3dx.look_at_lh((0.0, 5.0, 0.0), (0.0, 0.0, 0.001), (0.0, 0.0, 1.0))
    proj = d3dx.perspective_fov_lh(0.8, 1.0, 0.5, 20.0)
    corners = texgen.footprint(view, proj, height=0.0)
    uv = texgen.lookup(np.c_[corners, np.ones(4)] @ texgen.projector(view, proj), "COUNT3|PROJECTED")
    np.testing.assert_allclose(uv, [[0, 1], [1, 1], [1, 0], [0, 0]], atol=1e-6)
    centre = texgen.lookup(np.array([[0.0, 0.0, 0.001, 1.0]]) @ texgen.projector(view, proj), "COUNT3|PROJECTED")
    np.testing.assert_allclose(centre, [[0.5, 0.5]], atol=1e-6)


@pytest.mark.parametrize("bad, match", [
    ({"texture_transform_flags": "COUNT1"}, "1D textures"),
    ({"texture_transform_flags": "DISABLE|PROJECTED"}, "COUNT2, COUNT3 or COUNT4"),
    ({"texcoord_index": "SPHEREMAP"}, "PASSTHRU, CAMERASPACENORMAL"),
    ({"texture_space": "object"}, "camera or world"),
    ({"uv_transform": ((1.0, 0.0), (0.0, 1.0))}, r"3 x 3 or 4 x 4, got \(2, 2\)"),
    ({"cube": Sky("s", np.zeros((6, 1, 1, 4), np.uint8))}, "a cube map needs three coordinates"),
])
def test_bad_stage_settings_are_refused(bad, match):
    with pytest.raises(ValueError, match=match):
        Material("m", **bad)


# --- pixels ----------------------------------------------------------------------------------
PW, PH = 96, 72
QUADS = {(0, 0): (1.0, 0.0, 0.0), (0, 1): (0.0, 1.0, 0.0), (1, 0): (0.0, 0.0, 1.0), (1, 1): (1.0, 1.0, 0.0)}


def render(gpu, scene: DrawList) -> np.ndarray:
    from xframe.render import SceneRenderer
    from xframe.targets.offscreen import OffscreenTarget

    target = OffscreenTarget(gpu, PW, PH, "linear")
    SceneRenderer(gpu, scene, target.format).render(target.output, PW, PH)
    return target.read()[..., :3].astype(np.float64) / 255.0


def pixel_rays(cam: Camera) -> tuple[np.ndarray, np.ndarray]:
    """Eye and (PH, PW, 3) unit directions through every pixel centre."""
    vp = np.asarray(cam.view(), np.float64) @ np.asarray(cam.projection(PW / PH), np.float64)
    inv = np.linalg.inv(vp)
    x = (np.arange(PW) + 0.5) / PW * 2 - 1
    y = 1 - (np.arange(PH) + 0.5) / PH * 2
    gx, gy = np.meshgrid(x, y)
    far = np.stack([gx, gy, np.ones_like(gx), np.ones_like(gx)], -1) @ inv
    eye = np.asarray(cam.eye, np.float64)
    d = far[..., :3] / far[..., 3:] - eye
    return eye, d / np.linalg.norm(d, axis=-1, keepdims=True)


def test_a_projected_texture_lands_where_its_projector_casts_it(gpu):
    from xframe.scenes import primitives

    px = np.full((16, 16, 4), 255, np.uint8)
    for (r, c), rgb in QUADS.items():
        px[r * 8:(r + 1) * 8, c * 8:(c + 1) * 8, :3] = np.array(rgb) * 255
    pview = d3dx.look_at_lh((0.5, 6.0, 0.8), (0.0, 0.0, 1.5), (0.0, 0.0, 1.0))
    pproj = d3dx.perspective_fov_lh(0.9, 1.0, 0.5, 30.0)
    m = texgen.projector(pview, pproj)
    cam = Camera(eye=(0.0, 4.0, -4.0), at=(0.0, 0.0, 1.5), fovy=np.pi / 3)
    mat = Material("ground", texture=Texture("q", px, srgb=False), lit=False, uv_transform=tuple(map(tuple, m)),
                   texcoord_index="CAMERASPACEPOSITION", texture_transform_flags="COUNT3|PROJECTED",
                   texture_space="world")
    scene = DrawList.place([primitives.grid("g", size=40.0)], [mat], [(0, 0, None)], cam, light=Light(),
                           clear_color=(0.0, 0.0, 0.0, 1.0))
    img = render(gpu, scene)
    eye, d = pixel_rays(cam)
    ground = eye + d * (-eye[1] / d[..., 1:2])  # every pixel sees the ground (the camera looks down)
    uv = texgen.lookup(np.c_[ground.reshape(-1, 3), np.ones(PW * PH)] @ m, "COUNT3|PROJECTED").reshape(PH, PW, 2)
    frac = uv % 1.0  # the sampler repeats: the slide tiles the plane
    inside = np.all(np.abs(frac * 2 % 1.0 - 0.5) < 0.35, axis=-1)  # away from the quadrant edges
    # and where a pixel spans less than a texel of the slide: deeper mips blend the quadrants
    step = np.maximum(np.abs(np.gradient(uv, axis=0)), np.abs(np.gradient(uv, axis=1))).max(-1)
    inside &= step < 1.0 / 16
    quadrant = (frac[..., 1] >= 0.5).astype(int) * 2 + (frac[..., 0] >= 0.5).astype(int)
    expect = np.array([QUADS[(0, 0)], QUADS[(0, 1)], QUADS[(1, 0)], QUADS[(1, 1)]])[quadrant]
    assert inside.sum() > PW * PH // 4
    close = np.all(np.abs(img - expect) < 0.1, axis=-1)
    assert close[inside].mean() > 0.99


FACE_COLOURS = np.array([(1, 0, 0), (0, 1, 1), (0, 1, 0), (1, 0, 1), (0, 0, 1), (1, 1, 0)], np.float64)


def test_a_sphere_reflects_the_cube_face_its_reflection_vector_points_at(gpu):
    from xframe.scenes import primitives

    faces = np.zeros((6, 8, 8, 4), np.uint8)
    faces[..., :3] = (FACE_COLOURS * 255)[:, None, None, :]
    faces[..., 3] = 255
    cam = Camera(eye=(0.4, 0.9, -2.6), at=(0.0, 0.0, 0.0), fovy=np.pi / 4)
    mat = Material("mirror-ball", lit=False, cube=Sky("faces", faces), texcoord_index="CAMERASPACEREFLECTIONVECTOR",
                   texture_transform_flags="COUNT3", texture_space="world")
    scene = DrawList.place([primitives.sphere("s", radius=1.0, slices=96, stacks=48)], [mat], [(0, 0, None)], cam,
                           light=Light(), clear_color=(0.0, 0.0, 0.0, 1.0))
    img = render(gpu, scene)
    eye, d = pixel_rays(cam)
    b = np.sum(d * eye, -1)  # ray-sphere at the origin, radius 1
    disc = b * b - (eye @ eye - 1.0)
    hit = disc > 0.05
    t = -b - np.sqrt(np.maximum(disc, 0.0))
    n = eye + d * t[..., None]
    r = d - 2 * np.sum(d * n, -1, keepdims=True) * n
    axis = np.argmax(np.abs(r), -1)
    sign = np.take_along_axis(r, axis[..., None], -1)[..., 0] < 0
    face = axis * 2 + sign
    major = np.sort(np.abs(r), -1)
    clear = hit & (major[..., 2] - major[..., 1] > 0.08)  # away from the cube's edges
    assert clear.sum() > 500
    close = np.all(np.abs(img - FACE_COLOURS[face]) < 0.15, axis=-1)
    assert close[clear].mean() > 0.97
    assert np.all(img[~hit & (disc < -0.3)] == 0.0)  # around it, the black clear
