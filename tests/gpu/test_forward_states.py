"""The forward pass runs under D3D9 render states: fog and alpha test change its pixels."""
from __future__ import annotations

import numpy as np
import pytest
from xframe.render import SceneRenderer
from xframe.renderstate import RenderState, changed
from xframe.scenes import demo
from xframe.targets.offscreen import OffscreenTarget
from xframe.texels import linear_to_srgb, srgb_to_linear

W, H = 160, 90


def render(gpu, state=None):
    tgt = OffscreenTarget(gpu, W, H)
    # without the mirror (translucent glass), the skybox (not geometry) and the billboard trees
    # (alpha-tested by their own pass), the glass panes and the projected slide (blended): the
    # forward pass alone
    r = SceneRenderer(gpu, demo.build(mirror=False, sky=False, trees=False, fountain=False, glass=False, label=False,
                                      projector=False), tgt.format)
    if state is not None:  # the states given, over the frame's own (its colour space)
        r.set_state(r.base_state.set(**changed(state)))
    r.render(tgt.output, W, H)
    return tgt.read()[..., :3].astype(int)


def test_linear_fog_turns_far_geometry_into_fog_colour(gpu):
    plain = render(gpu)
    # everything beyond 2 units of view depth is fully fogged; the sky (the clear) is not geometry
    fogged = render(gpu, RenderState(FOGENABLE=True, FOGTABLEMODE="LINEAR", FOGSTART=0.5, FOGEND=2.0,
                                     FOGCOLOR=0xFF808080))
    sky = plain[0, 0]
    assert np.array_equal(fogged[0], plain[0])
    geometry = np.any(plain != sky, axis=2)
    fog = np.round(linear_to_srgb(srgb_to_linear(128 / 255.0)) * 255)  # the D3DCOLOR is sRGB bytes
    assert np.all(np.abs(fogged[geometry] - fog) <= 1)


def test_alpha_test_greater_than_255_discards_everything(gpu):
    plain = render(gpu)
    # ALPHAREF 255 with GREATER: no 8-bit alpha passes, only the clear colour is left
    gone = render(gpu, RenderState(ALPHATESTENABLE=True, ALPHAFUNC="GREATER", ALPHAREF=255))
    assert np.all(gone == plain[0, 0])
    kept = render(gpu, RenderState(ALPHATESTENABLE=True, ALPHAFUNC="GREATEREQUAL", ALPHAREF=255))
    assert np.array_equal(kept, plain)


def test_changing_state_reuses_pipelines(gpu):
    tgt = OffscreenTarget(gpu, W, H)
    r = SceneRenderer(gpu, demo.build(mirror=False, sky=False, trees=False, fountain=False, glass=False, label=False), tgt.format)
    r.layer("scene").drawer.set_state(r.base_state.set(ALPHATESTENABLE=True, ALPHAFUNC="GREATER", ALPHAREF=1))
    r.render(tgt.output, W, H)
    before, bundles = gpu.pipelines.pipelines_created, r.layer("scene").drawer.bundles_recorded
    for ref in (10, 20, 30):  # ALPHAREF is a uniform, STENCILREF dynamic state: same pipeline
        r.layer("scene").drawer.set_state(r.base_state.set(ALPHATESTENABLE=True, ALPHAFUNC="GREATER", ALPHAREF=ref,
                                                           STENCILREF=ref))
        r.render(tgt.output, W, H)
    assert gpu.pipelines.pipelines_created == before
    assert r.layer("scene").drawer.bundles_recorded == bundles


def test_user_clip_plane_removes_geometry_behind_it(gpu):
    from xframe import d3dx
    from xframe.scenes.demo import build

    plain = render(gpu)
    # keep x >= 0: the crate (x = -1.2) goes, the ball (x = +1.0) stays
    clipped = render(gpu, RenderState(CLIPPLANEENABLE=0b100, CLIPPLANES=[(0, 0, 0, 0), (0, 0, 0, 0),
                                                                            (1.0, 0.0, 0.0, 0.0)]))
    cam = build().camera
    vp = d3dx.multiply(cam.view(), cam.projection(W / H))

    def px(p):
        x, y, _ = d3dx.transform_coord(np.asarray(p, np.float32), vp)
        return int((1 - y) / 2 * H), int((x + 1) / 2 * W)

    crate, ball = px((-1.2, 0.5, 0.5)), px((1.0, 0.6, -0.2))
    assert np.array_equal(clipped[ball], plain[ball])
    assert not np.array_equal(clipped[crate], plain[crate])
    assert np.array_equal(clipped[crate], plain[0, 0])  # nothing left there: the clear colour
    # the planes are uniforms: moving one keeps the pipeline
    tgt_state = RenderState(CLIPPLANEENABLE=1, CLIPPLANES=[(1, 0, 0, 0.5)])
    from xframe.renderstate import pipeline_key
    assert pipeline_key(tgt_state, "rgba8unorm-srgb", "depth24plus-stencil8") == pipeline_key(
        tgt_state.set(CLIPPLANES=[(0, 1, 0, 3)]), "rgba8unorm-srgb", "depth24plus-stencil8")


# --- D3DRS_FILLMODE: the rasteriser's polygon mode --------------------------------------------
def render_quad(gpu, fill: str) -> np.ndarray:
    from xframe.drawlist import Camera, DrawList, Light, Material
    from xframe.scenes import primitives

    scene = DrawList.place([primitives.quad("q", size=3.2)], [Material("white", lit=False)], [(0, 0, None)],
                           Camera(eye=(0.0, 0.0, -2.0), at=(0.0, 0.0, 0.0), fovy=np.pi / 2), light=Light(),
                           clear_color=(0.0, 0.0, 0.0, 1.0))
    tgt = OffscreenTarget(gpu, 64, 64, "linear")
    r = SceneRenderer(gpu, scene, tgt.format)
    r.set_state(r.base_state.set(FILLMODE=fill))
    r.render(tgt.output, 64, 64)
    return tgt.read()[..., 0].astype(int) > 128


def test_wireframe_draws_the_triangles_edges_only(gpu):
    solid, wire, points = (render_quad(gpu, f) for f in ("SOLID", "WIREFRAME", "POINT"))
    ys, xs = np.nonzero(solid)
    y0, y1, x0, x1 = ys.min(), ys.max() + 1, xs.min(), xs.max() + 1
    n = y1 - y0
    assert n > 40 and x1 - x0 == n and solid[y0:y1, x0:x1].all()  # the square, filled
    assert wire.sum() < 0.15 * solid.sum() and not wire[:y0].any() and not wire[:, :x0].any()
    edges = wire[y0:y1, x0:x1]
    assert edges[:, :2].any(axis=1).mean() > 0.9 and edges[:, -2:].any(axis=1).mean() > 0.9  # left, right
    assert edges[:2].any(axis=0).mean() > 0.9 and edges[-2:].any(axis=0).mean() > 0.9  # top, bottom
    # the edge the two triangles share, one of the diagonals
    main_d = np.mean([edges[k, max(k - 1, 0):k + 2].any() for k in range(n)])
    anti_d = np.mean([edges[k, max(n - 2 - k, 0):n + 1 - k].any() for k in range(n)])
    assert max(main_d, anti_d) > 0.9 and min(main_d, anti_d) < 0.3
    yy, xx = np.mgrid[0:n, 0:n]
    away = (np.minimum.reduce([yy, xx, n - 1 - yy, n - 1 - xx]) >= 3) & (np.abs(yy - xx) >= 3) & \
        (np.abs(yy + xx - (n - 1)) >= 3)
    assert not edges[away].any()  # nothing between the edges
    assert 1 <= points.sum() <= 16  # the four corners


def test_fillmode_needs_the_polygon_mode_features():
    from xframe.renderstate import RenderStateError, pipeline_descriptor_parts, validate

    state = RenderState(FILLMODE="WIREFRAME")
    with pytest.raises(RenderStateError, match="FILLMODE=WIREFRAME needs the device feature polygon-mode-line"):
        validate(state, "rgba8unorm", "depth24plus-stencil8", 1)
    parts = pipeline_descriptor_parts(state, "rgba8unorm", "depth24plus-stencil8", features=("polygon-mode-line",))
    assert parts["primitive"]["polygon_mode"] == "Line"
    assert "polygon_mode" not in pipeline_descriptor_parts(RenderState(), "rgba8unorm", "depth24plus-stencil8")["primitive"]


def test_clip_planes_clip_triangles_where_the_device_can_and_discard_where_it_cannot(gpu, monkeypatch):
    from xframe.passes.meshes import forward_defines

    state = RenderState(CLIPPLANEENABLE=0b100, CLIPPLANES=[(0, 0, 0, 0), (0, 0, 0, 0), (1.0, 0.0, 0.0, 0.0)])
    assert forward_defines(state, ("clip-distances",))["CLIP_DISTANCES"] == 1
    assert "CLIP_DISTANCES" not in forward_defines(state, ())
    assert "CLIP_DISTANCES" not in forward_defines(RenderState(), ("clip-distances",))
    if "clip-distances" not in gpu.features:
        pytest.skip("the adapter has no clip-distances: only the discard path runs here")
    plain, clipped = render(gpu), render(gpu, state)
    monkeypatch.setattr(gpu, "features", tuple(f for f in gpu.features if f != "clip-distances"))
    made = gpu.pipelines.pipelines_created
    discarded = render(gpu, state)
    assert gpu.pipelines.pipelines_created > made  # the discard variant: pipelines of its own
    cut = np.any(clipped != plain, axis=2).mean()
    assert cut > 0.05  # the crate and the floor's left half are gone
    # the same picture both ways: the rasteriser's clipped edge against the per-pixel test
    assert np.any(np.abs(clipped - discarded) > 2, axis=2).mean() < 0.005


@pytest.mark.parametrize("fog", ["none", "vertex", "pixel"])
@pytest.mark.parametrize("clip", [None, "distances", "discard"])
@pytest.mark.parametrize("stage", [(), ("STAGE_PLAIN",), ("STAGE_PLAIN", "STAGE_OUT"), ("WORLD_POSITION_OUT",)])
def test_varyings_the_fragment_stage_does_not_read_are_left_out_and_every_variant_compiles(gpu, fog, clip, stage):
    from xframe.passes.meshes import SHADER, forward_defines

    state = RenderState(**({"FOGENABLE": True, "FOGCOLOR": 0xFF808080} if fog != "none" else {}),
                        **({"FOGVERTEXMODE": "LINEAR"} if fog == "vertex" else {}),
                        **({"FOGTABLEMODE": "LINEAR"} if fog == "pixel" else {}),
                        **({"CLIPPLANEENABLE": 1, "CLIPPLANES": [(1.0, 0.0, 0.0, 0.0)]} if clip else {}))
    features = ("clip-distances",) if clip == "distances" else ()
    defines = forward_defines(state, features, variants=stage)
    reads_position = (fog == "pixel" or clip == "discard" or "WORLD_POSITION_OUT" in stage)
    assert ("NO_WORLD_POS" not in defines) == reads_position
    assert ("LEAN_TC" in defines) == (stage == ("STAGE_PLAIN",))
    for skinned in ({}, {"SKINNED": 1}):
        if clip == "distances" and "clip-distances" not in gpu.features:
            continue
        gpu.shaders.get(SHADER, defines | skinned)  # WGSL that compiles, with its structs in step
