"""Every pipeline the renderer can make compiles: each built-in scene and the project's skinned
character, at 1 and 4 samples, under every render state the viewer's panel can set (each fog
mode per pixel and per vertex, range fog, a clip plane, alpha test), every pass of every
technique (main view, reflection, other views), plus the compute and read-back shaders. A shader
or variant that does not compile fails here, not in front of a user."""
from __future__ import annotations

import itertools

import pytest
from xframe.apps.panel import FOG_MODES, ViewerControls
from xframe.capture import load_scene
from xframe.render import SceneRenderer
from xframe.renderstate import changed
from xframe.resources import asset_path
from xframe.scenes import BUILTIN

SCENES = [*BUILTIN, str(asset_path("character/character.x"))]


def panel_states():
    out = []
    for fog, vertex, ranged, clip in itertools.product(FOG_MODES, (False, True), (False, True), (False, True)):
        if ranged and not vertex:
            continue  # range fog is a vertex-fog switch
        out.append(ViewerControls(fog_mode=fog, vertex_fog=vertex, range_fog=ranged, clip=clip).render_state())
    return out


def drawers(r: SceneRenderer):
    return [*(layer.drawer for layer in r.layers), *(d for t in r.techniques for d, _ in t.states())]


@pytest.mark.parametrize("samples", [1, 4])
@pytest.mark.parametrize("scene", SCENES, ids=[s.rsplit("/", 1)[-1] for s in SCENES])
def test_every_pipeline_a_scene_can_use_compiles(gpu, scene, samples):
    loaded, _ = load_scene(scene)
    r = SceneRenderer(gpu, loaded, "rgba8unorm-srgb", samples=samples)
    made = set()
    gamma_space = {"SRGBWRITEENABLE": False, "SRGBTEXTURE": False}  # D3D9's own defaults
    for state in [*panel_states(), state_with_alpha_test()]:
        r.set_state(r.base_state.set(**changed(state)))
        for d in drawers(r):
            made.add(id(d.pipeline()))
            if hasattr(d, "commands"):  # mesh passes: the plain texture stage's twin too
                made.add(id(d.pipeline(plain=True)))
        r.set_state(r.base_state.set(**changed(state), **gamma_space))
        for d in drawers(r):
            made.add(id(d.pipeline()))  # raises on a shader or pipeline that does not compile
    assert len(made) >= len(drawers(r))


def state_with_alpha_test():
    from xframe.renderstate import RenderState

    return RenderState(ALPHATESTENABLE=True, ALPHAFUNC="GREATER", ALPHAREF=10)


@pytest.mark.parametrize("method", ["vertex-shader", "compute", "software"])
def test_every_skinning_method_compiles(gpu, method):
    loaded, _ = load_scene("demo", skinning=method)
    r = SceneRenderer(gpu, loaded, "rgba8unorm-srgb")
    for d in drawers(r):
        d.pipeline()


def test_compute_and_read_back_shaders_compile(gpu):
    from xframe.gpu.skinning import SkinnedMeshGpu, read_back_vertex_shader, skin_compute_pipeline
    from xframe.passes.particles import ParticlesGpu
    from xframe.scenes import demo

    skin_compute_pipeline(gpu)
    skin_compute_pipeline(gpu, copy_only=True)
    scene = demo.build()
    ParticlesGpu(gpu, scene.particles[0]).pipeline()
    b = scene.skins[0]
    mesh = SkinnedMeshGpu(gpu, scene.meshes[b.mesh], b.indices, b.weights, len(b.palette))
    positions, _ = read_back_vertex_shader(mesh)
    assert positions.shape == (len(scene.meshes[b.mesh].positions), 3)
